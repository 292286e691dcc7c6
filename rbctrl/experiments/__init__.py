"""The paper's four experiments (:mod:`.scenarios`, :mod:`.setup`), their metrics
(:mod:`.metrics`) and Monte Carlo campaigns on any executor (:mod:`.montecarlo`,
:mod:`.campaign`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from rbctrl.core.lazy import lazy_exports

if TYPE_CHECKING:
    from rbctrl.experiments.campaign import Campaign as Campaign
    from rbctrl.experiments.campaign import PlantSpec as PlantSpec
    from rbctrl.experiments.campaign import cached_robot as cached_robot
    from rbctrl.experiments.campaign import run_campaign as run_campaign
    from rbctrl.experiments.campaign import sample_mass_plants as sample_mass_plants
    from rbctrl.experiments.campaign import start_campaign as start_campaign
    from rbctrl.experiments.campaign import worker_pool as worker_pool
    from rbctrl.experiments.claims import CLAIMS as CLAIMS
    from rbctrl.experiments.claims import MAX_ERROR as MAX_ERROR
    from rbctrl.experiments.claims import RANGE_TOLERANCE as RANGE_TOLERANCE
    from rbctrl.experiments.claims import Divergence as Divergence
    from rbctrl.experiments.claims import judge as judge
    from rbctrl.experiments.claims import left_range as left_range
    from rbctrl.experiments.dask_cluster import dask_executor as dask_executor
    from rbctrl.experiments.hold import HOLD_DURATION as HOLD_DURATION
    from rbctrl.experiments.hold import HoldCheck as HoldCheck
    from rbctrl.experiments.hold import rest_reference as rest_reference
    from rbctrl.experiments.hold import run_hold_check as run_hold_check
    from rbctrl.experiments.metrics import Dispersion as Dispersion
    from rbctrl.experiments.metrics import Metrics as Metrics
    from rbctrl.experiments.metrics import compute_metrics as compute_metrics
    from rbctrl.experiments.metrics import overshoot as overshoot
    from rbctrl.experiments.metrics import settling_time as settling_time
    from rbctrl.experiments.metrics import workspace_error as workspace_error
    from rbctrl.experiments.montecarlo import MonteCarloResult as MonteCarloResult
    from rbctrl.experiments.montecarlo import PendingMonteCarlo as PendingMonteCarlo
    from rbctrl.experiments.montecarlo import run_monte_carlo as run_monte_carlo
    from rbctrl.experiments.montecarlo import start_monte_carlo as start_monte_carlo
    from rbctrl.experiments.options import DEFAULT_EXPERIMENT as DEFAULT_EXPERIMENT
    from rbctrl.experiments.options import ExperimentOptions as ExperimentOptions
    from rbctrl.experiments.payload_sweep import PayloadSweep as PayloadSweep
    from rbctrl.experiments.payload_sweep import plot_payload_sweep as plot_payload_sweep
    from rbctrl.experiments.pickup import PickupResult as PickupResult
    from rbctrl.experiments.pickup import bound_ratios as bound_ratios
    from rbctrl.experiments.pickup import plot_pickup as plot_pickup
    from rbctrl.experiments.pickup import run_pickup as run_pickup
    from rbctrl.experiments.scaling import ACCEL_BUDGET as ACCEL_BUDGET
    from rbctrl.experiments.scaling import CIRCLE_CANDIDATES as CIRCLE_CANDIDATES
    from rbctrl.experiments.scaling import DISTURBANCE_FRACTION as DISTURBANCE_FRACTION
    from rbctrl.experiments.scaling import LIMIT_MARGIN as LIMIT_MARGIN
    from rbctrl.experiments.scaling import DisturbanceScale as DisturbanceScale
    from rbctrl.experiments.scaling import circle_for as circle_for
    from rbctrl.experiments.scaling import disturbance_for as disturbance_for
    from rbctrl.experiments.scaling import start_pose as start_pose
    from rbctrl.experiments.scaling import step_size as step_size
    from rbctrl.experiments.scenarios import CIRCLE_NOISE as CIRCLE_NOISE
    from rbctrl.experiments.scenarios import ExperimentResult as ExperimentResult
    from rbctrl.experiments.scenarios import default_circle as default_circle
    from rbctrl.experiments.scenarios import run_circle as run_circle
    from rbctrl.experiments.scenarios import run_disturbance as run_disturbance
    from rbctrl.experiments.scenarios import run_step as run_step
    from rbctrl.experiments.scenarios import start_configuration as start_configuration
    from rbctrl.experiments.scenarios import step_goal as step_goal
    from rbctrl.experiments.setup import build_controllers as build_controllers
    from rbctrl.experiments.setup import circle_fits as circle_fits
    from rbctrl.experiments.setup import circle_rule as circle_rule
    from rbctrl.experiments.setup import jsonable as jsonable
    from rbctrl.experiments.setup import start_or as start_or
    from rbctrl.experiments.summary import HEADLINES as HEADLINES
    from rbctrl.experiments.summary import outcome as outcome
    from rbctrl.experiments.summary import summary_table as summary_table

__all__ = [
    "ACCEL_BUDGET",
    "CIRCLE_CANDIDATES",
    "CIRCLE_NOISE",
    "CLAIMS",
    "Campaign",
    "DEFAULT_EXPERIMENT",
    "DISTURBANCE_FRACTION",
    "Dispersion",
    "DisturbanceScale",
    "Divergence",
    "ExperimentOptions",
    "ExperimentResult",
    "HEADLINES",
    "HOLD_DURATION",
    "HoldCheck",
    "LIMIT_MARGIN",
    "MAX_ERROR",
    "Metrics",
    "MonteCarloResult",
    "PayloadSweep",
    "PendingMonteCarlo",
    "PickupResult",
    "PlantSpec",
    "RANGE_TOLERANCE",
    "bound_ratios",
    "build_controllers",
    "cached_robot",
    "circle_fits",
    "circle_for",
    "circle_rule",
    "compute_metrics",
    "dask_executor",
    "default_circle",
    "disturbance_for",
    "jsonable",
    "judge",
    "left_range",
    "outcome",
    "overshoot",
    "plot_payload_sweep",
    "plot_pickup",
    "rest_reference",
    "run_campaign",
    "run_circle",
    "run_disturbance",
    "run_hold_check",
    "run_monte_carlo",
    "run_pickup",
    "run_step",
    "sample_mass_plants",
    "settling_time",
    "start_campaign",
    "start_configuration",
    "start_monte_carlo",
    "start_or",
    "start_pose",
    "step_goal",
    "step_size",
    "summary_table",
    "worker_pool",
    "workspace_error",
]

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "ACCEL_BUDGET": "scaling",
        "CIRCLE_CANDIDATES": "scaling",
        "CIRCLE_NOISE": "scenarios",
        "CLAIMS": "claims",
        "Campaign": "campaign",
        "DEFAULT_EXPERIMENT": "options",
        "DISTURBANCE_FRACTION": "scaling",
        "Dispersion": "metrics",
        "DisturbanceScale": "scaling",
        "Divergence": "claims",
        "ExperimentOptions": "options",
        "ExperimentResult": "scenarios",
        "HEADLINES": "summary",
        "HOLD_DURATION": "hold",
        "HoldCheck": "hold",
        "LIMIT_MARGIN": "scaling",
        "MAX_ERROR": "claims",
        "Metrics": "metrics",
        "MonteCarloResult": "montecarlo",
        "PayloadSweep": "payload_sweep",
        "PendingMonteCarlo": "montecarlo",
        "PickupResult": "pickup",
        "PlantSpec": "campaign",
        "RANGE_TOLERANCE": "claims",
        "bound_ratios": "pickup",
        "build_controllers": "setup",
        "cached_robot": "campaign",
        "circle_fits": "setup",
        "circle_for": "scaling",
        "circle_rule": "setup",
        "compute_metrics": "metrics",
        "dask_executor": "dask_cluster",
        "default_circle": "scenarios",
        "disturbance_for": "scaling",
        "jsonable": "setup",
        "judge": "claims",
        "left_range": "claims",
        "outcome": "summary",
        "overshoot": "metrics",
        "plot_payload_sweep": "payload_sweep",
        "plot_pickup": "pickup",
        "rest_reference": "hold",
        "run_campaign": "campaign",
        "run_circle": "scenarios",
        "run_disturbance": "scenarios",
        "run_hold_check": "hold",
        "run_monte_carlo": "montecarlo",
        "run_pickup": "pickup",
        "run_step": "scenarios",
        "sample_mass_plants": "campaign",
        "settling_time": "metrics",
        "start_campaign": "campaign",
        "start_configuration": "scenarios",
        "start_monte_carlo": "montecarlo",
        "start_or": "setup",
        "start_pose": "scaling",
        "step_goal": "scenarios",
        "step_size": "scaling",
        "summary_table": "summary",
        "worker_pool": "campaign",
        "workspace_error": "metrics",
    },
    (
        "campaign",
        "claims",
        "dask_cluster",
        "hold",
        "metrics",
        "montecarlo",
        "options",
        "payload_sweep",
        "pickup",
        "scaling",
        "scenarios",
        "setup",
        "summary",
    ),
)
