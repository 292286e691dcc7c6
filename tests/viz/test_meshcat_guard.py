"""Tests of rbctrl.viz.meshcat_guard: meshcat imported host-free, without its live viewer."""

from __future__ import annotations

import subprocess
import sys
import textwrap

import numpy as np

from rbctrl.viz.recorder import RecorderWindow

LIGHT = textwrap.dedent("""
    import sys
    from rbctrl.viz.animation import export_animation
    viewer = [m for m in sys.modules if m.split(".")[0] in ("zmq", "tornado", "IPython")]
    assert not viewer and "meshcat.visualizer" not in sys.modules, viewer
    import meshcat
    geometry = sys.modules["meshcat.geometry"]
    assert meshcat.geometry is geometry and meshcat.Visualizer.__module__ == "meshcat.visualizer"
    assert meshcat.commands.SetObject.__module__ == "meshcat.commands"
    assert geometry.uuid.uuid1 is __import__("uuid").uuid4
    print("ok")
""")


def test_export_path_skips_the_live_viewer_and_the_package_stays_whole():
    """In a fresh interpreter the animation module loads no zmq / tornado / IPython; then
    ``import meshcat`` still gives Visualizer, the same geometry module and the guard."""
    proc = subprocess.run([sys.executable, "-c", LIGHT], capture_output=True, text=True)
    assert proc.returncode == 0 and proc.stdout.strip() == "ok", proc.stderr[-2000:]


def test_scene_node_records_what_the_visualizer_records():
    """The same commands through RecorderWindow.scene() and meshcat.Visualizer give the
    same recorded scene."""
    import meshcat.geometry as mg
    from meshcat.animation import Animation

    pages = []
    for root in ("scene", "visualizer"):
        window = RecorderWindow()
        vis = getattr(window, root)()
        vis["a/b"].set_object(mg.Box([1, 2, 3]), mg.MeshPhongMaterial(color=0x123456))
        vis["a"]["b"].set_transform(np.diag([1.0, 2.0, 3.0, 1.0]))
        vis["/Axes"].set_property("visible", False)
        vis["c"].set_object(mg.Sphere(0.5))
        vis["c"].delete()
        anim = Animation(default_framerate=10)
        anim.at_frame(vis, 1)["a/b"].set_transform(np.eye(4))
        vis.set_animation(anim, play=True, repetitions=1)
        pages.append(window.commands())
    assert pages[0] == pages[1]
