"""What every experiment starts from: θ₀, the step goal, the circle, the controllers.

The choices (start configuration, step size, circle geometry) are stated once, in the
docstring of :mod:`rbctrl.experiments.scenarios`; this module implements them for
:mod:`rbctrl.experiments.scenarios` and :mod:`rbctrl.experiments.montecarlo`.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from rbctrl.control.controller import ComputedTorque, check_gains
from rbctrl.errors import InvalidInputError
from rbctrl.simulation.inverse_kinematics import planar_rr
from rbctrl.simulation.trajectories import Circle

__all__ = [
    "build_controllers",
    "default_circle",
    "jsonable",
    "start_configuration",
    "start_or",
    "step_goal",
]


def jsonable(x):
    """``x`` as JSON values: mappings → dicts, sequences → lists, numbers → float
    (non-finite → None), bools and strings kept, anything else → ``str``."""
    if isinstance(x, Mapping):
        return {str(k): jsonable(v) for k, v in x.items()}
    if isinstance(x, np.ndarray | list | tuple):
        return [jsonable(v) for v in x]
    if isinstance(x, np.generic | float | int):
        x = float(x) if not isinstance(x, bool) else x
        return x if not isinstance(x, float) or np.isfinite(x) else None
    return x if x is None or isinstance(x, str | bool) else str(x)


def build_controllers(robot, gains, saturate: bool) -> dict[str, ComputedTorque]:
    """One :class:`ComputedTorque` on ``robot`` per entry name → K (n, 2n) of ``gains``.

    Raises:
        InvalidInputError: ``gains`` is not a non-empty mapping, or a K is mis-shaped.
    """
    if not isinstance(gains, Mapping) or not gains:
        raise InvalidInputError("gains must be a non-empty mapping name → K")
    return {
        str(name): ComputedTorque(robot, check_gains(K, robot.nv), saturate=saturate, name=name)
        for name, K in gains.items()
    }


def start_configuration(robot) -> np.ndarray:
    """θ₀ of the experiments (see :mod:`rbctrl.experiments.scenarios`), shape (nq,) [rad].

    θ = 0 for a planar RR arm; otherwise the largest σ_min of the tip Jacobian among the
    neutral configuration and 64 draws (seed 0) within ±1.5 rad of it.
    """
    if planar_rr(robot) is not None:
        return robot.neutral()
    rng = np.random.default_rng(0)
    lo = np.where(np.isfinite(robot.lower), robot.lower, -np.inf)
    hi = np.where(np.isfinite(robot.upper), robot.upper, np.inf)
    best, best_s = robot.neutral(), -1.0
    for k in range(65):
        dq = np.zeros(robot.nv) if k == 0 else rng.uniform(-1.5, 1.5, robot.nv)
        q = robot.integrate(robot.neutral(), dq)
        if robot.nq == robot.nv:
            q = np.clip(q, lo, hi)
        s = np.linalg.svd(robot.frame_jacobian(q), compute_uv=False)[-1]
        if s > best_s:
            best, best_s = q, s
    return best


def start_or(robot, q0) -> np.ndarray:
    """``q0`` as a float array, or :func:`start_configuration` when it is None [rad]."""
    return start_configuration(robot) if q0 is None else np.asarray(q0, float)


def step_goal(robot, q0) -> np.ndarray:
    """θ₀ + [π/60, π/36, π/60, …]: the paper's step on every joint [rad]."""
    pattern = np.resize([np.pi / 60, np.pi / 36], robot.nv)
    return robot.integrate(q0, pattern)


def default_circle(robot, q0, *, period: float = 4.0) -> Circle:
    """The workspace circle of the experiments (see :mod:`rbctrl.experiments.scenarios`).

    Args:
        robot: The arm. q0: Start configuration [rad] (non-planar arms: the circle
            passes through its tip position at t = 0). period: One turn [s].
    """
    arm = planar_rr(robot)
    if arm is not None:
        reach = arm.l1 + arm.l2
        centre = arm.origin + 0.6 * reach * arm.axis1
        return Circle(centre, arm.axis1, arm.axis2, 0.2 * reach, period)
    p = robot.frame_position(q0)
    radial = np.array([p[0], p[1], 0.0])
    a1 = np.cross([0.0, 0.0, 1.0], radial) if np.linalg.norm(radial) > 1e-6 else [1.0, 0, 0]
    a1 = np.asarray(a1) / np.linalg.norm(a1)
    return Circle(p - 0.1 * a1, a1, [0.0, 0.0, 1.0], 0.1, period)
