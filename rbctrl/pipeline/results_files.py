"""The files of a results folder: ``figures/*.png``, ``trajectories.npz`` and ``results.json``.

:func:`rbctrl.pipeline.simulate.run_simulate` writes the figures of the step, circle and
disturbance while the Monte Carlo plants still run, then the Monte Carlo figure and the
two data files (:func:`write_figures`, :func:`write_results`).
"""

from __future__ import annotations

import io
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from rbctrl.core.io import write_atomic, write_json

if TYPE_CHECKING:
    from rbctrl.model.robot import Robot

__all__ = ["write_figures", "write_results"]


def write_figures(out: Path, robot: Robot, exps: dict) -> None:
    """``out/figures/*.png`` of the experiments ``exps`` (name → result) that drew something."""
    from rbctrl.report.plots import (
        plot_circle,
        plot_disturbance_error,
        plot_disturbance_torque,
        plot_monte_carlo,
        plot_step,
    )

    figs = out / "figures"
    plotters: dict[str, list[tuple[str, Callable[..., object]]]] = {
        "step": [("step.png", plot_step)],
        "disturbance": [
            ("disturbance_error.png", plot_disturbance_error),
            ("disturbance_torque.png", plot_disturbance_torque),
        ],
        "monte_carlo": [("monte_carlo.png", plot_monte_carlo)],
    }
    for name, exp in exps.items():
        if not (getattr(exp, "q", None) if name == "monte_carlo" else exp.runs):
            continue  # every controller diverged: nothing to draw
        if name == "circle":
            plot_circle(exp, robot, figs / "circle.png")
        for fname, fn in plotters.get(name, []):
            fn(exp, figs / fname)


def write_results(out: Path, exps: dict, results: dict) -> None:
    """``trajectories.npz`` (the motion the animation replays) and ``results.json``."""
    arrays = {}
    for name, exp in exps.items():
        if name == "monte_carlo" and hasattr(exp, "q"):
            arrays["monte_carlo/t"] = exp.t
            for ctrl, q in exp.q.items():
                arrays[f"monte_carlo/{ctrl}/q"] = q
            continue
        for ctrl, run in exp.runs.items():
            arrays[f"{name}/{ctrl}/t"] = run.t
            arrays[f"{name}/{ctrl}/q"] = run.q
            arrays[f"{name}/{ctrl}/q_ref"] = run.q_ref
    buf = io.BytesIO()
    np.savez_compressed(buf, **arrays)
    write_atomic(out / "trajectories.npz", buf.getvalue())
    write_json(out / "results.json", results)
