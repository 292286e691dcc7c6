"""The files of a results folder: ``figures/*.png``, ``trajectories.npz`` and ``results.json``.

:func:`rbctrl.pipeline.simulate.run_simulate` starts the figures of the step, circle and
disturbance while the Monte Carlo plants still run, then the Monte Carlo figure, and writes
the two data files meanwhile (:func:`write_figures`, :func:`write_results`). The figures
are drawn beside the caller (:class:`PendingFigures`: forked children, each drawing what the
caller would with the same data, so the PNG files are the same), which goes on with the
rest of the run; :meth:`PendingFigures.wait` returns once they are on disk.
"""

from __future__ import annotations

import io
from collections.abc import Callable
from functools import partial
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from rbctrl.core.io import write_atomic, write_json
from rbctrl.pipeline._beside import Beside, beside

if TYPE_CHECKING:
    from rbctrl.model.robot import Robot

__all__ = ["PendingFigures", "write_figures", "write_results"]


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


class PendingFigures:
    """Figure writers started beside the caller (:func:`rbctrl.pipeline._beside.beside`: a
    forked child on Linux with two or more cores, else run here by :meth:`wait`)."""

    def __init__(self) -> None:
        self._jobs: list[Beside] = []

    def start(self, fn: Callable[[], object]) -> None:
        """Start ``fn()`` (it writes its files and returns None)."""
        self._jobs.append(beside(fn))

    def figures(self, out: Path, robot: Robot, exps: dict) -> None:
        """Start :func:`write_figures` of ``exps`` (a copy: the caller may add to its dict).

        matplotlib and Pillow's image writers are loaded here first (once per process), so
        that every writer forked from this process inherits them instead of loading them
        again (~0.4 s of CPU each).
        """
        from PIL import Image

        import rbctrl.report.plots  # noqa: F401

        Image.preinit()

        self.start(partial(write_figures, out, robot, dict(exps)))

    def wait(self) -> None:
        """Return once every writer is done; the first writer's error is raised (after
        all have been waited for)."""
        jobs, self._jobs = self._jobs, []
        error: BaseException | None = None
        for job in jobs:
            try:
                job.result()
            except BaseException as exc:
                error = error or exc
        if error is not None:
            raise error

    def cancel(self) -> None:
        """Stop the writers still running (the run failed; no-op once waited for)."""
        jobs, self._jobs = self._jobs, []
        for job in jobs:
            job.cancel()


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
