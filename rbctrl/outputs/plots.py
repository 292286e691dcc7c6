"""Figures of the experiments (Figs. 3–7 of the paper) as PNG files, matplotlib Agg.

Figures are built on :class:`matplotlib.figure.Figure` with an Agg canvas (no global
pyplot state) and written atomically (temporary file in the target folder, then
``os.replace``). Every ``plot_*`` function returns the path written; the ``*_figure``
function of the same figure returns the :class:`~matplotlib.figure.Figure` instead.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

__all__ = [
    "circle_figure",
    "disturbance_error_figure",
    "disturbance_torque_figure",
    "monte_carlo_figure",
    "plot_circle",
    "plot_disturbance_error",
    "plot_disturbance_torque",
    "plot_monte_carlo",
    "plot_step",
    "step_figure",
]


def _save(fig: Figure, path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    FigureCanvasAgg(fig)
    fd, tmp = tempfile.mkstemp(suffix=".png", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            fig.savefig(fh, format="png", dpi=120, bbox_inches="tight")
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return path


def _joint_panels(n: int, title: str):
    fig = Figure(figsize=(6.4, 2.2 * n + 0.6))
    axes = [fig.add_subplot(n, 1, i + 1) for i in range(n)]
    axes[0].set_title(title)
    axes[-1].set_xlabel("time [s]")
    return fig, axes


def _per_joint(exp, key: str, ylabel: str, title: str, reference: bool = False) -> Figure:
    runs = exp.runs
    n = next(iter(runs.values())).v.shape[1]
    fig, axes = _joint_panels(n, title)
    for name, r in runs.items():
        y = getattr(r, key)
        for i, ax in enumerate(axes):
            ax.plot(r.t, y[:, i], label=name)
    if reference:
        r = next(iter(runs.values()))
        for i, ax in enumerate(axes):
            ax.plot(r.t, r.q_ref[:, i], "k--", lw=0.8, label="reference")
    for i, ax in enumerate(axes):
        ax.set_ylabel(f"{ylabel} {i + 1}")
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc="best")
    return fig


def step_figure(exp) -> Figure:
    """Joint positions of the step response (Fig. 3)."""
    return _per_joint(exp, "q", "θ [rad] joint", "Step response", reference=True)


def disturbance_error_figure(exp) -> Figure:
    """Joint errors under the disturbance torque (Fig. 5)."""
    return _per_joint(exp, "e", "e [rad] joint", "Disturbance rejection: joint error")


def disturbance_torque_figure(exp) -> Figure:
    """Joint torques under the disturbance torque (Fig. 6)."""
    return _per_joint(exp, "tau", "τ [N·m] joint", "Disturbance rejection: torque")


def plot_step(exp, path) -> Path:
    """:func:`step_figure` as a PNG file."""
    return _save(step_figure(exp), path)


def plot_disturbance_error(exp, path) -> Path:
    """:func:`disturbance_error_figure` as a PNG file."""
    return _save(disturbance_error_figure(exp), path)


def plot_disturbance_torque(exp, path) -> Path:
    """:func:`disturbance_torque_figure` as a PNG file."""
    return _save(disturbance_torque_figure(exp), path)


def plot_circle(exp, robot, path) -> Path:
    """:func:`circle_figure` as a PNG file."""
    return _save(circle_figure(exp, robot), path)


def circle_figure(exp, robot) -> Figure:
    """Workspace path in the circle's plane (Fig. 4a) and polar tracking error (Fig. 4b)."""
    s = exp.settings
    c, a1, a2 = (np.asarray(s[k], float) for k in ("center_m", "axis1", "axis2"))
    fig = Figure(figsize=(11, 5))
    ax = fig.add_subplot(1, 2, 1)
    pol = fig.add_subplot(1, 2, 2, projection="polar")
    m, d = robot.model, robot.model.createData()
    import pinocchio as pin

    def tip(qs):
        out = np.empty((len(qs), 3))
        for k, q in enumerate(qs):
            pin.framesForwardKinematics(m, d, q)
            out[k] = d.oMf[robot.tip_id].translation
        return out

    first = next(iter(exp.runs.values()))
    ref = tip(first.q_ref) - c
    ax.plot(ref @ a1, ref @ a2, "k--", lw=1.0, label="reference")
    ang = np.arctan2(ref @ a2, ref @ a1)
    for name, r in exp.runs.items():
        p = tip(r.q) - c
        ax.plot(p @ a1, p @ a2, lw=1.0, label=name)
        pol.plot(ang, 1e3 * np.linalg.norm(p - ref, axis=1), lw=0.8, label=name)
    ax.set_xlabel("in-plane axis 1 from the centre [m]")
    ax.set_ylabel("in-plane axis 2 from the centre [m]")
    ax.xaxis.set_major_locator(MaxNLocator(5))
    ax.set_aspect("equal")
    ax.set_title("Circular workspace path")
    ax.legend(loc="best")
    ax.grid(True, alpha=0.3)
    pol.set_title("Workspace tracking error [mm] vs path angle")
    pol.legend(loc="lower left", bbox_to_anchor=(0.9, 0.0))
    return fig


def plot_monte_carlo(mc, path) -> Path:
    """:func:`monte_carlo_figure` as a PNG file."""
    return _save(monte_carlo_figure(mc), path)


def monte_carlo_figure(mc) -> Figure:
    """Joint positions of every sampled plant per controller (Fig. 7)."""
    names = list(mc.q)
    n = mc.q_ref.shape[1]
    fig = Figure(figsize=(5.2 * len(names), 2.2 * n + 0.6))
    for col, name in enumerate(names):
        for i in range(n):
            ax = fig.add_subplot(n, len(names), i * len(names) + col + 1)
            ax.plot(mc.t, mc.q[name][:, :, i].T, lw=0.6, alpha=0.7)
            ax.plot(mc.t, mc.q_ref[:, i], "k--", lw=0.8)
            ax.set_ylabel(f"θ [rad] joint {i + 1}")
            ax.grid(True, alpha=0.3)
            if i == 0:
                ax.set_title(f"{name}: {mc.q[name].shape[0]} plants")
            if i == n - 1:
                ax.set_xlabel("time [s]")
    return fig
