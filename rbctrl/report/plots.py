"""Figures of the experiments (Figs. 3–7 of the paper) as matplotlib figures and PNG files.

Figures are built on :class:`matplotlib.figure.Figure` with an Agg canvas (no global
pyplot state) with margins fixed in inches, decade ticks on log axes and long traces
thinned to their per-pixel envelope (:mod:`rbctrl.report.figure_layout`: the layout pass
of constrained layout cost more than the draw), drawn once at :data:`DPI` and written atomically
(temporary file in the target folder, then ``os.replace``). Each ``*_figure`` function
returns the :class:`~matplotlib.figure.Figure` (what
:meth:`rbctrl.api.simulation.Simulation.plot` shows); each ``plot_*`` function writes it as a
PNG and returns the path written.
"""

from __future__ import annotations

import os
import tempfile
from pathlib import Path

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.ticker import MaxNLocator

from rbctrl.report.figure_layout import Margins, fixed_margins, log_decades, thin

__all__ = [
    "COLORS",
    "NAMES",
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


#: PNG resolution [dots per inch].
DPI = 120
#: zlib level of the PNG files: 3 writes the five demo figures about 0.1 s faster than
#: Pillow's default 6, for files about 10 % larger (measured on the RR quick demo).
PNG_LEVEL = 3


def _save(fig: Figure, path) -> Path:
    """Write ``fig`` once: every figure's margins are fixed when it is built, so no
    layout pass and no second ``bbox_inches="tight"`` draw is needed to trim it."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    FigureCanvasAgg(fig)
    fd, tmp = tempfile.mkstemp(suffix=".png", dir=path.parent)
    try:
        with os.fdopen(fd, "wb") as fh:
            fig.savefig(fh, format="png", dpi=DPI, pil_kwargs={"compress_level": PNG_LEVEL})
        os.replace(tmp, path)
    except BaseException:
        if os.path.exists(tmp):
            os.unlink(tmp)
        raise
    return path


#: Controller colours and names, shared with the animation (H∞ blue, PD orange, paper green).
COLORS = {"hinf": "#2659cc", "pd": "#d94d1a", "paper": "#339933", "reference": "k"}
NAMES = {"hinf": "H∞ (rbctrl)", "pd": "PD", "paper": "paper's K"}


def _style(name: str) -> dict:
    return {"color": COLORS.get(name), "label": NAMES.get(name, name)}


def _panel_height(n: int) -> float:
    """Height of one joint's panel [in]: lower for many joints, so 7 panels stay on a screen."""
    return 1.9 if n <= 3 else 1.35


def _joint_panels(n: int, title: str):
    fig = Figure(figsize=(7.2, _panel_height(n) * n + 0.8))
    fixed_margins(fig, n, 1)
    axes = [fig.add_subplot(n, 1, 1)]
    axes += [fig.add_subplot(n, 1, i + 1, sharex=axes[0]) for i in range(1, n)]
    for ax in axes[:-1]:
        ax.tick_params(labelbottom=False)
    axes[0].set_title(title, y=1.0)
    axes[-1].set_xlabel("time [s]")
    return fig, axes


def _per_joint(exp, key: str, ylabel: str, title: str, reference: bool = False) -> Figure:
    runs = exp.runs
    n = next(iter(runs.values())).v.shape[1]
    fig, axes = _joint_panels(n, title)
    for i, ax in enumerate(axes):
        for name, r in runs.items():
            ax.plot(*thin(r.t, getattr(r, key)[:, i]), lw=1.2, **_style(name))
        if reference:
            r = next(iter(runs.values()))
            ax.plot(*thin(r.t, r.q_ref[:, i]), "k--", lw=0.8, label="reference")
        ax.set_ylabel(f"{ylabel} {i + 1}")
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc="best", fontsize=8)
    return fig


def _log_error(exp, title: str) -> Figure:
    """|e| per joint on a log axis, so curves 10×–1000× apart are all readable."""
    runs = exp.runs
    n = next(iter(runs.values())).v.shape[1]
    fig, axes = _joint_panels(n, title)
    for i, ax in enumerate(axes):
        for name, r in runs.items():
            y = np.abs(r.e[:, i])
            floor = max(float(np.max(y)) * 1e-6, 1e-12)
            ax.semilogy(*thin(r.t, np.maximum(y, floor)), lw=1.2, **_style(name))
        log_decades(ax)
        ax.set_ylabel(f"|e| [rad] joint {i + 1}")
        ax.grid(True, alpha=0.3)
    axes[0].legend(loc="best", fontsize=8)
    return fig


def _split_torque(exp, title: str) -> Figure:
    """τ per joint; when some controller's peak torque is below a tenth of the largest on
    some joint, a right-hand column repeats those controllers on their own scale."""
    runs = exp.runs
    n = next(iter(runs.values())).v.shape[1]
    peaks = np.array([[np.max(np.abs(r.tau[:, i])) for i in range(n)] for r in runs.values()])
    top = peaks.max(axis=0)
    small = [k for k, p in zip(runs, peaks) if np.any(p < top / 10)]
    cols = 2 if small and len(small) < len(runs) else 1
    fig = Figure(figsize=(7.2 if cols == 1 else 11.0, _panel_height(n) * n + 0.8))
    fixed_margins(fig, n, cols, Margins(hgap=0.45, wgap=0.7))
    for i in range(n):
        ax = fig.add_subplot(n, cols, cols * i + 1)
        for name, r in runs.items():
            ax.plot(*thin(r.t, r.tau[:, i]), lw=1.2, **_style(name))
        ax.set_ylabel(f"τ [N·m] joint {i + 1}")
        ax.grid(True, alpha=0.3)
        if i == 0:
            ax.set_title(title, y=1.0)
            ax.legend(loc="best", fontsize=8)
        if cols == 2:
            zoom = fig.add_subplot(n, cols, cols * i + 2)
            for name in small:
                zoom.plot(*thin(runs[name].t, runs[name].tau[:, i]), lw=1.2, **_style(name))
            zoom.grid(True, alpha=0.3)
            if i == 0:
                zoom.set_title("zoom: " + ", ".join(NAMES.get(k, k) for k in small), y=1.0)
            if i == n - 1:
                zoom.set_xlabel("time [s]")
        if i == n - 1:
            ax.set_xlabel("time [s]")
    return fig


def step_figure(exp) -> Figure:
    """Joint positions of the step response (Fig. 3)."""
    return _per_joint(exp, "q", "θ [rad] joint", "Step response", reference=True)


def disturbance_error_figure(exp) -> Figure:
    """Joint errors under the disturbance torque (Fig. 5), |e| on a log axis."""
    return _log_error(exp, "Disturbance rejection: joint error")


def disturbance_torque_figure(exp) -> Figure:
    """Joint torques under the disturbance torque (Fig. 6), split axes where needed."""
    return _split_torque(exp, "Disturbance rejection: torque")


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


def plot_monte_carlo(mc, path) -> Path:
    """:func:`monte_carlo_figure` as a PNG file."""
    return _save(monte_carlo_figure(mc), path)


def circle_figure(exp, robot) -> Figure:
    """Workspace path in the circle's plane (Fig. 4a) and the tracking error
    along it on a log axis (Fig. 4b, the paper draws it in polar form)."""
    s = exp.settings
    c, a1, a2 = (np.asarray(s[k], float) for k in ("center_m", "axis1", "axis2"))
    fig = Figure(figsize=(11, 5))
    fixed_margins(fig, 1, 2, Margins(bottom=0.6, wgap=1.0))
    ax = fig.add_subplot(1, 2, 1)
    pol = fig.add_subplot(1, 2, 2)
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
    ang = np.degrees(np.unwrap(np.arctan2(ref @ a2, ref @ a1)))
    ang -= ang[0]
    for name, r in exp.runs.items():
        p = tip(r.q) - c
        ax.plot(p @ a1, p @ a2, lw=1.0, **_style(name))
        err = 1e3 * np.linalg.norm(p - ref, axis=1)
        pol.semilogy(*thin(ang, np.maximum(err, 1e-6)), lw=0.9, **_style(name))
    ax.set_xlabel("in-plane axis 1 from the centre [m]")
    ax.set_ylabel("in-plane axis 2 from the centre [m]")
    ax.xaxis.set_major_locator(MaxNLocator(5))
    ax.set_aspect("equal")
    ax.set_title("Circular workspace path", y=1.0)
    ax.legend(loc="best")
    ax.grid(True, alpha=0.3)
    log_decades(pol)
    pol.set_title("Workspace tracking error (log scale)", y=1.0)
    pol.set_xlabel("path angle travelled [°]")
    pol.set_ylabel("|tip − reference| [mm]")
    pol.grid(True, alpha=0.3)
    pol.legend(loc="best", fontsize=8)
    return fig


def monte_carlo_figure(mc) -> Figure:
    """Joint positions of every sampled plant per controller (Fig. 7)."""
    names = list(mc.q)
    n = mc.q_ref.shape[1]
    fig = Figure(figsize=(4.4 * len(names), _panel_height(n) * n + 0.8))
    fixed_margins(fig, n, len(names), Margins(hgap=0.45, wgap=0.85))
    for col, name in enumerate(names):
        for i in range(n):
            ax = fig.add_subplot(n, len(names), i * len(names) + col + 1)
            for q in mc.q[name][:, :, i]:
                ax.plot(*thin(mc.t, q, 500), lw=0.7, alpha=0.6, color=COLORS.get(name))
            ax.plot(*thin(mc.t, mc.q_ref[:, i], 500), "k--", lw=0.8)
            ax.set_ylabel(f"θ [rad] joint {i + 1}")
            ax.grid(True, alpha=0.3)
            if i == 0:
                ax.set_title(f"{NAMES.get(name, name)}: {mc.q[name].shape[0]} plants", y=1.0)
            if i == n - 1:
                ax.set_xlabel("time [s]")
    return fig
