"""What every experiment starts from: θ₀, the step goal, the circle, the controllers.

The sizes (start configuration, step, circle) are chosen by the rule stated in
:mod:`rbctrl.experiments.scaling`; this module applies them for
:mod:`rbctrl.experiments.scenarios` and :mod:`rbctrl.experiments.montecarlo`.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np

from rbctrl.control.controller import ComputedTorque, check_gains
from rbctrl.errors import InvalidInputError
from rbctrl.experiments.scaling import circle_for, start_pose, step_size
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
    """θ₀ of the experiments, shape (nq,) [rad] (:func:`rbctrl.experiments.scaling.start_pose`)."""
    return start_pose(robot)


def start_or(robot, q0) -> np.ndarray:
    """``q0`` as a float array, or :func:`start_configuration` when it is None [rad]."""
    return start_configuration(robot) if q0 is None else np.asarray(q0, float)


def step_goal(robot, q0) -> np.ndarray:
    """θ₀ ⊕ Δθ with Δθ of :func:`rbctrl.experiments.scaling.step_size` [rad]."""
    return robot.integrate(q0, step_size(robot, q0))


def default_circle(robot, q0, *, period: float = 4.0) -> Circle:
    """The workspace circle of :func:`rbctrl.experiments.scaling.circle_for`.

    Args:
        robot: The arm. q0: Start configuration [rad]. period: One turn [s].
    """
    return circle_for(robot, q0, period=period)
