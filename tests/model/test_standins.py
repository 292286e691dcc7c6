"""Tests of rbctrl.model.standins: visual geometry with stand-ins where meshes fail."""

from __future__ import annotations

import numpy as np

import rbctrl.urdf_safety.geometry as geometry
from rbctrl.model.robot import Robot


def _summary(geom) -> list[tuple]:
    return [
        (g.name, g.parentJoint, g.parentFrame, g.placement.homogeneous.round(15).tobytes(),
         type(g.geometry).__name__, getattr(g.geometry, "num_vertices", None))
        for g in geom.geometryObjects
    ]  # fmt: skip


def test_one_build_equals_the_probed_build(monkeypatch):
    """Panda's geometry built in one pass (every mesh checked) is the one the mesh-by-mesh
    probe path builds when the first build fails: same objects, placements and meshes,
    no replacement."""
    fast = Robot.from_name("panda")
    fast_geom = fast.visual_model
    assert fast.replaced_meshes == ()
    real, calls = geometry.build_visual_model, []

    def fail_first(*args, **kwargs):
        calls.append(1)
        if len(calls) == 1:
            raise RuntimeError("refused")
        return real(*args, **kwargs)

    monkeypatch.setattr(geometry, "build_visual_model", fail_first)
    slow = Robot.from_name("panda")
    slow_geom = slow.visual_model
    assert len(calls) == 2 and slow.replaced_meshes == ()
    assert _summary(fast_geom) == _summary(slow_geom)
    assert np.array_equal(
        [g.meshScale for g in fast_geom.geometryObjects],
        [g.meshScale for g in slow_geom.geometryObjects],
    )
