"""Closed-loop simulation: the plant with stick-slip friction (:mod:`.plant`), the
zero-order-hold loop (:mod:`.loop`), :func:`~rbctrl.simulation.simulator.simulate`
(:mod:`.simulator`), reference trajectories (:mod:`.trajectories`) and the workspace circle
mapped to joint space (:mod:`.inverse_kinematics`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from rbctrl.core.lazy import lazy_exports

if TYPE_CHECKING:
    from rbctrl.simulation.inverse_kinematics import PlanarRR as PlanarRR
    from rbctrl.simulation.inverse_kinematics import PlanarRRCircle as PlanarRRCircle
    from rbctrl.simulation.inverse_kinematics import circle_trajectory as circle_trajectory
    from rbctrl.simulation.inverse_kinematics import clik as clik
    from rbctrl.simulation.inverse_kinematics import planar_rr as planar_rr
    from rbctrl.simulation.loop import check_divergence as check_divergence
    from rbctrl.simulation.loop import run_euclidean as run_euclidean
    from rbctrl.simulation.loop import run_generic as run_generic
    from rbctrl.simulation.plant import MAX_SUBSTEPS as MAX_SUBSTEPS
    from rbctrl.simulation.plant import RK4_REAL_LIMIT as RK4_REAL_LIMIT
    from rbctrl.simulation.plant import Plant as Plant
    from rbctrl.simulation.plant import auto_substeps as auto_substeps
    from rbctrl.simulation.plant import viscous_rate as viscous_rate
    from rbctrl.simulation.simulator import MAX_SAMPLES as MAX_SAMPLES
    from rbctrl.simulation.simulator import SensorNoise as SensorNoise
    from rbctrl.simulation.simulator import SimulationResult as SimulationResult
    from rbctrl.simulation.simulator import StepDisturbance as StepDisturbance
    from rbctrl.simulation.simulator import simulate as simulate
    from rbctrl.simulation.trajectories import Circle as Circle
    from rbctrl.simulation.trajectories import Hold as Hold
    from rbctrl.simulation.trajectories import JointStep as JointStep
    from rbctrl.simulation.trajectories import Quintic as Quintic
    from rbctrl.simulation.trajectories import Tabulated as Tabulated
    from rbctrl.simulation.two_joint import run_two_joint as run_two_joint

__all__ = [
    "Circle",
    "Hold",
    "JointStep",
    "MAX_SAMPLES",
    "MAX_SUBSTEPS",
    "PlanarRR",
    "PlanarRRCircle",
    "Plant",
    "Quintic",
    "RK4_REAL_LIMIT",
    "SensorNoise",
    "SimulationResult",
    "StepDisturbance",
    "Tabulated",
    "auto_substeps",
    "check_divergence",
    "circle_trajectory",
    "clik",
    "planar_rr",
    "run_euclidean",
    "run_generic",
    "run_two_joint",
    "simulate",
    "viscous_rate",
]

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "Circle": "trajectories",
        "Hold": "trajectories",
        "JointStep": "trajectories",
        "MAX_SAMPLES": "simulator",
        "MAX_SUBSTEPS": "plant",
        "PlanarRR": "inverse_kinematics",
        "PlanarRRCircle": "inverse_kinematics",
        "Plant": "plant",
        "Quintic": "trajectories",
        "RK4_REAL_LIMIT": "plant",
        "SensorNoise": "simulator",
        "SimulationResult": "simulator",
        "StepDisturbance": "simulator",
        "Tabulated": "trajectories",
        "auto_substeps": "plant",
        "check_divergence": "loop",
        "circle_trajectory": "inverse_kinematics",
        "clik": "inverse_kinematics",
        "planar_rr": "inverse_kinematics",
        "run_euclidean": "loop",
        "run_generic": "loop",
        "run_two_joint": "two_joint",
        "simulate": "simulator",
        "viscous_rate": "plant",
    },
    (
        "inverse_kinematics",
        "loop",
        "plant",
        "simulator",
        "trajectories",
        "two_joint",
    ),
)
