"""Performance metrics of a closed-loop run: errors, workspace error, settling, torque."""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np
import pinocchio as pin

__all__ = ["Metrics", "compute_metrics", "settling_time", "workspace_error", "overshoot"]


def _clean(x):
    if isinstance(x, tuple | list):
        return [_clean(v) for v in x]
    x = float(x)
    return x if math.isfinite(x) else None


@dataclass(frozen=True)
class Metrics:
    """Scalar summary of a :class:`~rbctrl.simulation.simulator.SimulationResult`.

    Attributes:
        rms_error: RMS of the joint error over time and joints [rad].
        max_error: max |e_i(t)| [rad]; ``*_per_joint`` give the same per joint.
        workspace_rms, workspace_max: RMS / max of ‖p(θ) − p(θᵈ)‖ of the tip [m].
        settling_time: 2 % settling time of a step, slowest joint [s] (inf: never).
        overshoot: Largest overshoot of a step, in percent of the step [%].
        peak_torque, rms_torque: max |τ_i| and RMS of τ [N·m].
    """

    rms_error: float
    max_error: float
    rms_error_per_joint: tuple[float, ...]
    max_error_per_joint: tuple[float, ...]
    workspace_rms: float
    workspace_max: float
    settling_time: float
    overshoot: float
    peak_torque: float
    rms_torque: float

    def to_dict(self) -> dict:
        """JSON-ready dict (non-finite values become None)."""
        return {k: _clean(v) for k, v in asdict(self).items()}


def workspace_error(robot, q, q_ref, frame: str | None = None) -> np.ndarray:
    """‖p(q_k) − p(q_ref,k)‖ of a frame (default tip) for each sample, shape (N,) [m]."""
    m, d = robot.model, robot.model.createData()
    fid = robot.tip_id if frame is None else robot._frame_id(frame)
    out = np.empty(len(q))
    for k, (a, b) in enumerate(zip(np.asarray(q, float), np.asarray(q_ref, float))):
        pin.framesForwardKinematics(m, d, a)
        pa = d.oMf[fid].translation.copy()
        pin.framesForwardKinematics(m, d, b)
        out[k] = np.linalg.norm(pa - d.oMf[fid].translation)
    return out


def settling_time(t, y, start, goal, band: float = 0.02) -> float:
    """First time after which |y_i − goal_i| ≤ band·|goal_i − start_i| for all joints [s].

    Joints with a zero step are ignored; inf if the last sample is outside the band.
    """
    t, y = np.asarray(t, float), np.asarray(y, float)
    step = np.asarray(goal, float) - np.asarray(start, float)
    worst = 0.0
    for i in np.flatnonzero(np.abs(step) > 0):
        out = np.abs(y[:, i] - goal[i]) > band * abs(step[i])
        if out[-1]:
            return math.inf
        idx = np.flatnonzero(out)
        if idx.size:
            worst = max(worst, float(t[idx[-1] + 1]))
    return worst


def overshoot(y, start, goal) -> float:
    """Largest overshoot max_t (y_i − goal_i)·sign(step_i)/|step_i| over joints [%]."""
    step = np.asarray(goal, float) - np.asarray(start, float)
    y = np.asarray(y, float)
    worst = 0.0
    for i in np.flatnonzero(np.abs(step) > 0):
        over = np.max((y[:, i] - goal[i]) * np.sign(step[i])) / abs(step[i])
        worst = max(worst, 100.0 * float(over))
    return worst


def compute_metrics(result, robot=None, *, step=None, t_from: float = 0.0) -> Metrics:
    """Metrics of ``result`` from time ``t_from`` [s] on.

    Args:
        result: A :class:`~rbctrl.simulation.simulator.SimulationResult`.
        robot: Robot for the workspace error (else workspace metrics are NaN).
        step: (start, goal) joint vectors of a step input, for settling and overshoot.
    """
    sel = np.asarray(result.t) >= t_from
    e, tau = np.asarray(result.e)[sel], np.asarray(result.tau)[sel]
    if robot is not None:
        w = workspace_error(robot, np.asarray(result.q)[sel], np.asarray(result.q_ref)[sel])
        w_rms, w_max = float(np.sqrt(np.mean(w**2))), float(np.max(w))
    else:
        w_rms = w_max = math.nan
    if step is not None:
        st = settling_time(result.t, result.q, *step)
        ov = overshoot(result.q, *step)
    else:
        st = ov = math.nan
    return Metrics(
        rms_error=float(np.sqrt(np.mean(e**2))),
        max_error=float(np.max(np.abs(e))),
        rms_error_per_joint=tuple(float(x) for x in np.sqrt(np.mean(e**2, axis=0))),
        max_error_per_joint=tuple(float(x) for x in np.max(np.abs(e), axis=0)),
        workspace_rms=w_rms,
        workspace_max=w_max,
        settling_time=st,
        overshoot=ov,
        peak_torque=float(np.max(np.abs(tau))),
        rms_torque=float(np.sqrt(np.mean(tau**2))),
    )
