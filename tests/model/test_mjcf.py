"""Tests of rbctrl.model.mjcf: MuJoCo models through Pinocchio's parser, with the checks."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pinocchio as pin
import pytest

from rbctrl.errors import ModelError, UnsafePathError, UrdfXmlError
from rbctrl.model.loader import RobotLoadWarning
from rbctrl.model.mjcf import is_mjcf, load_mjcf
from rbctrl.model.robot import Robot

CORPUS = Path(__file__).parents[1] / "corpus"
SO101 = CORPUS / "therobotstudio_so101_mjcf/SO101/so101_new_calib.xml"

BODY = """<body name="b1" pos="0 0 0.1"><joint name="j1" axis="0 0 1" range="-1 1"/>
<inertial pos="0.1 0 0" mass="1" diaginertia="0.01 0.01 0.01"/>
<body name="b2" pos="0.2 0 0"><joint name="j2" axis="0 1 0" range="-1 1"/>
<inertial pos="0.1 0 0" mass="0.5" diaginertia="0.005 0.005 0.005"/></body></body>"""


def _mjcf(folder: Path, inner: str, world: str = BODY, name: str = "arm.xml") -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    path = folder / name
    path.write_text(f'<mujoco model="arm"><compiler angle="radian" autolimits="true"/>'
                    f"{inner}<worldbody>{world}</worldbody></mujoco>")  # fmt: skip
    return path


def test_a_two_link_mjcf_has_the_dynamics_pinocchio_builds(tmp_path):
    """The loaded arm's M(q) equals that of Pinocchio's own MJCF model at random q, and
    its limits are the MJCF ranges."""
    path = _mjcf(tmp_path, "")
    arm = Robot.from_urdf(path)
    ref = pin.buildModelFromMJCF(str(path))
    data = ref.createData()
    rng = np.random.default_rng(1)
    for _ in range(3):
        q = rng.uniform(-1, 1, 2)
        M = pin.crba(ref, data, q)
        assert np.allclose(arm.mass_matrix(q), np.triu(M) + np.triu(M, 1).T)
    assert np.allclose(arm.lower, [-1, -1]) and np.allclose(arm.upper, [1, 1])
    assert is_mjcf(path) and not is_mjcf(tmp_path / "none.xml")


def test_so101_loads_with_its_gripper_locked_and_the_actuators_named(recwarn):
    """SO-101's MJCF (two <default> blocks, a joint named like its body) gives the five arm
    joints, the gripper locked (by the file's name, so that the same locks rebuild the same
    arm, as a worker process does), and one warning for its actuators."""
    arm = Robot.from_urdf(SO101)
    assert arm.nv == 5 and arm.locked_joints == ("gripper",)
    msgs = [str(w.message) for w in recwarn if issubclass(w.category, RobotLoadWarning)]
    assert sum("<actuator>" in m for m in msgs) == 1
    again = Robot.from_urdf(SO101, locked_joints=arm.locked_joints)
    q = np.linspace(-0.5, 0.5, 5)
    assert again.locked_joints == arm.locked_joints
    np.testing.assert_array_equal(again.mass_matrix(q), arm.mass_matrix(q))


def test_unsupported_sections_are_named_one_line_each(tmp_path):
    """A tendon and an equality constraint each give one warning line; the equality's
    joints are locked by default."""
    inner = ('<tendon><fixed name="t"><joint joint="j1" coef="1"/></fixed></tendon>'
             '<equality><joint joint1="j2" joint2="j1"/></equality>')  # fmt: skip
    with pytest.warns(RobotLoadWarning) as rec:
        with pytest.raises(ModelError, match="no moving joint"):
            load_mjcf(_mjcf(tmp_path, inner))
    lines = [str(w.message) for w in rec]
    assert any(m.startswith("MJCF <tendon>") for m in lines)
    assert any(m.startswith("MJCF <equality>") for m in lines)


def test_files_outside_the_folder_and_dtds_are_refused(tmp_path):
    """An include or mesh outside the file's folder and package dirs, a DTD, a free joint
    and a root other than <mujoco> are refused before Pinocchio reads anything."""
    (tmp_path / "outside.xml").write_text("<mujocoinclude/>")
    inc = _mjcf(tmp_path / "arm", '<include file="../outside.xml"/>')
    with pytest.raises(UnsafePathError, match="outside"):
        load_mjcf(inc)
    mesh = _mjcf(tmp_path / "arm", '<asset><mesh file="../../x.stl"/></asset>', name="m.xml")
    with pytest.raises(UnsafePathError, match="outside"):
        load_mjcf(mesh)
    dtd = tmp_path / "dtd.xml"
    dtd.write_text('<!DOCTYPE m [<!ENTITY a "b">]><mujoco model="&a;"/>')
    with pytest.raises(UrdfXmlError):
        load_mjcf(dtd)
    free = _mjcf(
        tmp_path,
        "",
        world=BODY.replace('<joint name="j1"', '<freejoint/><joint name="j1"'),
        name="f.xml",
    )
    with pytest.raises(ModelError, match="free joint"):
        load_mjcf(free)


def test_a_joint_pos_moves_the_axis_also_from_a_default_class(tmp_path):
    """An explicit joint pos moves the axis (the tip of a unit-length arm turned by π/2 about
    an axis 0.5 m off the origin lands where the geometry says); the same pos given by a
    default class (which Pinocchio's parser drops; rbctrl applies it) lands the same."""
    world = ('<body name="b"><joint name="j" axis="0 0 1" pos="0.5 0 0"/>'
             '<inertial pos="1 0 0" mass="1" diaginertia="0.1 0.1 0.1"/>'
             '<site name="tip" pos="1 0 0"/></body>')  # fmt: skip
    arm = Robot.from_urdf(_mjcf(tmp_path, "", world=world), tip="tip")
    assert np.allclose(arm.frame_position([np.pi / 2]), [0.5, 0.5, 0.0], atol=1e-9)
    inner = '<default><default class="c"><joint pos="0.5 0 0"/></default></default>'
    classed = world.replace('pos="0.5 0 0"/>', 'class="c"/>', 1)
    arm = Robot.from_urdf(_mjcf(tmp_path, inner, world=classed, name="c.xml"), tip="tip")
    assert np.allclose(arm.frame_position([np.pi / 2]), [0.5, 0.5, 0.0], atol=1e-9)
