"""Replay a results folder as one offline HTML animation: ``rbctrl animate``.

The folder is the one :func:`rbctrl.pipeline.simulate.run_simulate` wrote (``results.json``
names the design, ``trajectories.npz`` holds the motion); the page is built by
:func:`rbctrl.viz.animation.export_animation`.
"""

from __future__ import annotations

import os
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from rbctrl.core.io import read_json
from rbctrl.core.readers import read_npz
from rbctrl.errors import DesignFileError
from rbctrl.files.design_file import LoadedDesign, load_design
from rbctrl.pipeline.simulate import COLORS

if TYPE_CHECKING:  # meshcat loads when an animation is written
    from rbctrl.model.robot import Robot
    from rbctrl.viz.animation import ExportInfo, Track

__all__ = ["run_animate"]


def run_animate(
    results_dir: str | os.PathLike[str],
    out: str | os.PathLike[str],
    *,
    design: str | os.PathLike[str] | LoadedDesign | None = None,
    experiment: str | None = None,
    fps: float = 30.0,
    package_dirs: Sequence[str | os.PathLike[str]] | None = None,
) -> ExportInfo:
    """Replay a results folder as one offline HTML file (H∞ solid, baselines ghosted).

    The circle is shown with its reference path when it was simulated, else the first
    experiment found; Monte Carlo plants become translucent ghosts of the step.
    ``package_dirs`` allows package folders given explicitly (as ``--package-dir``) when
    the design records them (:func:`rbctrl.files.design_file.load_design`). ``design`` may
    be the design already loaded (as :func:`run_simulate` returns it): it is not read and
    re-verified a second time.
    """
    from rbctrl.viz.animation import Track, export_animation

    folder = Path(results_dir)
    results = read_json(folder / "results.json", what="results file")
    name = results.get("design", "design.json")
    if not isinstance(name, str) or not 0 < len(name) <= 4096 or not name.isprintable():
        raise DesignFileError(f"{folder / 'results.json'}: 'design' must name the design file")
    if isinstance(design, LoadedDesign):
        loaded = design
    else:
        design_path = Path(design) if design else folder / name
        if not design_path.is_file():
            raise DesignFileError(
                f"no design.json beside {folder} (pass design=...)", value=str(design_path)
            )
        loaded = load_design(design_path, package_dirs=package_dirs)
    data = read_npz(folder / "trajectories.npz", what="trajectories")  # sizes capped first
    keys = set(data)
    robot = loaded.robot
    if experiment == "montecarlo":
        tracks, ref, exp = _monte_carlo_tracks(robot, loaded, data, keys), None, "montecarlo"
    else:
        order = [experiment] if experiment else ["circle", "step", "disturbance"]
        present = [c for c in loaded.gains if any(f"{e}/{c}/q" in keys for e in order)]
        lead = "hinf" if "hinf" in present else next(iter(present), "hinf")
        found = next((e for e in order if f"{e}/{lead}/q" in keys), None)
        if found is None:
            raise DesignFileError(f"{folder} holds no replayable experiment", value=sorted(keys))
        exp = found
        tracks = [
            Track(
                ctrl,
                data[f"{exp}/{ctrl}/q"],
                data[f"{exp}/{ctrl}/t"],
                color=COLORS.get(ctrl, (0.5, 0.5, 0.5)),
                opacity=1.0 if ctrl == "hinf" else 0.35,
            )
            for ctrl in loaded.gains
            if f"{exp}/{ctrl}/q" in keys
        ]
        ref = None
        if exp == "circle":
            q_ref = data[f"circle/{lead}/q_ref"]
            step = max(1, len(q_ref) // 400)
            ref = np.array([robot.frame_position(q) for q in q_ref[::step]])
    return export_animation(
        robot.model,
        robot.visual_model,
        tracks,
        out,
        fps=fps,
        reference_path=ref,
        title=f"rbctrl — {robot.name}: {exp} (H∞ blue, PD orange, paper green)",
        allowed_roots=robot.mesh_files,
    )


def _monte_carlo_tracks(
    robot: Robot, loaded: LoadedDesign, data: Mapping[str, np.ndarray], keys: set[str]
) -> list[Track]:
    """Every Monte Carlo plant as a translucent ghost, one row of robots per controller."""
    from rbctrl.viz.animation import Track

    if "monte_carlo/t" not in keys:
        raise DesignFileError("no Monte Carlo run in these results", value=sorted(keys))
    t = data["monte_carlo/t"]
    reach = float(np.linalg.norm(robot.frame_position(robot.neutral()))) or 1.0
    tracks = []
    names = [c for c in loaded.gains if f"monte_carlo/{c}/q" in keys]
    for row, ctrl in enumerate(names):
        for k, q in enumerate(data[f"monte_carlo/{ctrl}/q"]):
            tracks.append(
                Track(
                    f"{ctrl}-plant{k}",
                    q,
                    t,
                    color=COLORS.get(ctrl, (0.5, 0.5, 0.5)),
                    opacity=0.3,
                    offset=(2.5 * reach * row, 0.0, 0.0),
                )
            )
    return tracks
