"""Performance metrics of a closed-loop run: errors, workspace error, settling, torque."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import asdict, dataclass
from typing import TYPE_CHECKING

import numpy as np
import pinocchio as pin
from numpy.typing import ArrayLike

if TYPE_CHECKING:
    from rbctrl.model.robot import Robot
    from rbctrl.simulation.simulator import SimulationResult

__all__ = [
    "Dispersion",
    "Metrics",
    "compute_metrics",
    "overshoot",
    "settling_time",
    "workspace_error",
]


def _clean(x: object) -> object:
    if isinstance(x, tuple | list):
        return [_clean(v) for v in x]
    v = float(x)  # type: ignore[arg-type]  # the fields are numbers or tuples of them
    return v if math.isfinite(v) else None


@dataclass(frozen=True)
class Dispersion:
    """How far the plants of a Monte Carlo campaign spread apart (Fig. 7), one controller.

    With θ_k(t) the angles of plant k and σ(t) their standard deviation across the plants:

    Attributes:
        std_max_rad: max over t and joints of σ_i(t) [rad].
        std_per_joint_rad: max over t of σ_i(t), per joint [rad].
        spread_max_rad: max over t and joints of max_k θ_k − min_k θ_k [rad].
        final_std_rad: σ_i at the last sample, per joint [rad].
    """

    std_max_rad: float
    std_per_joint_rad: tuple[float, ...]
    spread_max_rad: float
    final_std_rad: tuple[float, ...]

    @classmethod
    def of(cls, q: np.ndarray) -> Dispersion:
        """The dispersion of angles ``q`` of shape (plants, samples, nv) [rad]."""
        q = np.asarray(q, float)
        std = q.std(axis=0)
        return cls(
            std_max_rad=float(std.max()),
            std_per_joint_rad=tuple(float(x) for x in std.max(axis=0)),
            spread_max_rad=float((q.max(0) - q.min(0)).max()),
            final_std_rad=tuple(float(x) for x in std[-1]),
        )


@dataclass(frozen=True)
class Metrics:
    """Scalar summary of a closed-loop run, or of a Monte Carlo campaign of runs.

    Names say what they aggregate and in which unit: ``*_all_joints_*`` over time and every
    joint together, ``*_per_joint_*`` one value per joint, ``*_worst_joint_*`` the largest
    per-joint value; the suffix is the unit. With e_i(t) = θᵈ_i − θ_i:

    Attributes:
        rms_error_all_joints_rad: sqrt(mean over t and i of e_i²) [rad].
        max_error_all_joints_rad: max over t and i of |e_i| [rad].
        rms_error_per_joint_rad: sqrt(mean over t of e_i²), per joint [rad].
        max_error_per_joint_rad: max over t of |e_i|, per joint [rad].
        workspace_rms_error_m, workspace_max_error_m: RMS / max of ‖p(θ) − p(θᵈ)‖ of the
            tip [m] (NaN without a robot).
        settling_time_s: 2 % settling time of a step, slowest joint [s] (inf: never).
        overshoot_percent: Largest overshoot of a step, in percent of the step [%].
        peak_torque_nm, rms_torque_nm: max |τ_i| and RMS of τ [N·m].
        dispersion: The spread of the plants of a Monte Carlo campaign, else None. The
            campaign's RMS values are means over its plants; its max values, settling time
            and overshoot the largest over them (:meth:`aggregate`).
    """

    rms_error_all_joints_rad: float
    max_error_all_joints_rad: float
    rms_error_per_joint_rad: tuple[float, ...]
    max_error_per_joint_rad: tuple[float, ...]
    workspace_rms_error_m: float
    workspace_max_error_m: float
    settling_time_s: float
    overshoot_percent: float
    peak_torque_nm: float
    rms_torque_nm: float
    dispersion: Dispersion | None = None

    @property
    def rms_error_worst_joint_rad(self) -> float:
        """max over joints of :attr:`rms_error_per_joint_rad` [rad]."""
        return max(self.rms_error_per_joint_rad)

    @property
    def max_error_worst_joint_rad(self) -> float:
        """max over joints of :attr:`max_error_per_joint_rad` [rad] (the all-joints max)."""
        return max(self.max_error_per_joint_rad)

    @classmethod
    def aggregate(cls, runs: Sequence[Metrics], q: np.ndarray | None = None) -> Metrics:
        """The campaign's metrics: means of the RMS values, largest of the max values.

        ``q`` (plants, samples, nv) [rad] gives the :class:`Dispersion`.
        """
        runs = list(runs)

        def mean(key: str) -> float:
            return float(np.mean([getattr(r, key) for r in runs]))

        def worst(key: str) -> float:
            return float(np.max([getattr(r, key) for r in runs]))

        return cls(
            rms_error_all_joints_rad=mean("rms_error_all_joints_rad"),
            max_error_all_joints_rad=worst("max_error_all_joints_rad"),
            rms_error_per_joint_rad=tuple(
                float(x) for x in np.mean([r.rms_error_per_joint_rad for r in runs], axis=0)
            ),
            max_error_per_joint_rad=tuple(
                float(x) for x in np.max([r.max_error_per_joint_rad for r in runs], axis=0)
            ),
            workspace_rms_error_m=mean("workspace_rms_error_m"),
            workspace_max_error_m=worst("workspace_max_error_m"),
            settling_time_s=worst("settling_time_s"),
            overshoot_percent=worst("overshoot_percent"),
            peak_torque_nm=worst("peak_torque_nm"),
            rms_torque_nm=mean("rms_torque_nm"),
            dispersion=None if q is None else Dispersion.of(q),
        )

    def to_dict(self) -> dict:
        """JSON-ready dict with the field names (non-finite values become None);
        ``dispersion`` (a Monte Carlo campaign's only) is a dict of its fields."""
        out = {k: _clean(v) for k, v in asdict(self).items() if k != "dispersion"}
        if self.dispersion is not None:
            out["dispersion"] = {k: _clean(v) for k, v in asdict(self.dispersion).items()}
        return out

    @classmethod
    def from_dict(cls, data: Mapping) -> Metrics:
        """The value back from :meth:`to_dict` (None → NaN, or inf for the settling time)."""

        def num(key: str, missing: float = math.nan) -> float:
            v = data[key]
            return missing if v is None else float(v)

        def vec(v: Sequence[float | None]) -> tuple[float, ...]:
            return tuple(math.nan if x is None else float(x) for x in v)

        disp = data.get("dispersion")
        return cls(
            rms_error_all_joints_rad=num("rms_error_all_joints_rad"),
            max_error_all_joints_rad=num("max_error_all_joints_rad"),
            rms_error_per_joint_rad=vec(data["rms_error_per_joint_rad"]),
            max_error_per_joint_rad=vec(data["max_error_per_joint_rad"]),
            workspace_rms_error_m=num("workspace_rms_error_m"),
            workspace_max_error_m=num("workspace_max_error_m"),
            settling_time_s=num("settling_time_s", math.inf),
            overshoot_percent=num("overshoot_percent"),
            peak_torque_nm=num("peak_torque_nm"),
            rms_torque_nm=num("rms_torque_nm"),
            dispersion=None
            if disp is None
            else Dispersion(
                float(disp["std_max_rad"]),
                vec(disp["std_per_joint_rad"]),
                float(disp["spread_max_rad"]),
                vec(disp["final_std_rad"]),
            ),
        )


def workspace_error(
    robot: Robot, q: ArrayLike, q_ref: ArrayLike, frame: str | None = None
) -> np.ndarray:
    """‖p(q_k) − p(q_ref,k)‖ of a frame (default tip) for each sample, shape (N,) [m].

    The positions are gathered first, then the norms taken over all samples at once as
    √((Δx² + Δy²) + Δz²).
    """
    m, d = robot.model, robot.model.createData()
    fid = robot.tip_id if frame is None else robot._frame_id(frame)
    qs, refs = np.asarray(q, float), np.asarray(q_ref, float)
    pa, pb = np.empty((len(qs), 3)), np.empty((len(qs), 3))
    fk, placements = pin.framesForwardKinematics, d.oMf
    for k, (a, b) in enumerate(zip(qs, refs)):
        fk(m, d, a)
        pa[k] = placements[fid].translation
        fk(m, d, b)
        pb[k] = placements[fid].translation
    diff = pa - pb
    return np.sqrt((diff[:, 0] * diff[:, 0] + diff[:, 1] * diff[:, 1]) + diff[:, 2] * diff[:, 2])


def settling_time(
    t: ArrayLike, y: ArrayLike, start: ArrayLike, goal: ArrayLike, band: float = 0.02
) -> float:
    """First time after which |y_i − goal_i| ≤ band·|goal_i − start_i| for all joints [s].

    Joints with a zero step are ignored; inf if the last sample is outside the band.
    """
    t, y, goal = np.asarray(t, float), np.asarray(y, float), np.asarray(goal, float)
    step = goal - np.asarray(start, float)
    worst = 0.0
    for i in np.flatnonzero(np.abs(step) > 0):
        out = np.abs(y[:, i] - goal[i]) > band * abs(step[i])
        if out[-1]:
            return math.inf
        idx = np.flatnonzero(out)
        if idx.size:
            worst = max(worst, float(t[idx[-1] + 1]))
    return worst


def overshoot(y: ArrayLike, start: ArrayLike, goal: ArrayLike) -> float:
    """Largest overshoot max_t (y_i − goal_i)·sign(step_i)/|step_i| over joints [%]."""
    goal = np.asarray(goal, float)
    step = goal - np.asarray(start, float)
    y = np.asarray(y, float)
    worst = 0.0
    for i in np.flatnonzero(np.abs(step) > 0):
        over = np.max((y[:, i] - goal[i]) * np.sign(step[i])) / abs(step[i])
        worst = max(worst, 100.0 * float(over))
    return worst


def compute_metrics(
    result: SimulationResult,
    robot: Robot | None = None,
    *,
    step: tuple[np.ndarray, np.ndarray] | None = None,
    t_from: float = 0.0,
) -> Metrics:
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
        rms_error_all_joints_rad=float(np.sqrt(np.mean(e**2))),
        max_error_all_joints_rad=float(np.max(np.abs(e))),
        rms_error_per_joint_rad=tuple(float(x) for x in np.sqrt(np.mean(e**2, axis=0))),
        max_error_per_joint_rad=tuple(float(x) for x in np.max(np.abs(e), axis=0)),
        workspace_rms_error_m=w_rms,
        workspace_max_error_m=w_max,
        settling_time_s=st,
        overshoot_percent=ov,
        peak_torque_nm=float(np.max(np.abs(tau))),
        rms_torque_nm=float(np.sqrt(np.mean(tau**2))),
    )
