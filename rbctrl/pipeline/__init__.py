"""The steps as functions, each one entry point: uncertainty (:mod:`.uncertainty`) →
design with ``design.json`` (:mod:`.design`) → simulate and animate (:mod:`.simulate`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from rbctrl.core.lazy import lazy_exports

if TYPE_CHECKING:
    from rbctrl.pipeline.animate import run_animate as run_animate
    from rbctrl.pipeline.design import CALIBRATION_DRAWS as CALIBRATION_DRAWS
    from rbctrl.pipeline.design import CALIBRATION_SHARE as CALIBRATION_SHARE
    from rbctrl.pipeline.design import HYBRID_TIME_LIMIT as HYBRID_TIME_LIMIT
    from rbctrl.pipeline.design import N_CERTIFY as N_CERTIFY
    from rbctrl.pipeline.design import QUICK_CUTS as QUICK_CUTS
    from rbctrl.pipeline.design import SHAPE_DRAWS as SHAPE_DRAWS
    from rbctrl.pipeline.design import DesignRun as DesignRun
    from rbctrl.pipeline.design import calibration_points as calibration_points
    from rbctrl.pipeline.design import run_design as run_design
    from rbctrl.pipeline.early_runs import EarlyRuns as EarlyRuns
    from rbctrl.pipeline.early_runs import merge as merge
    from rbctrl.pipeline.early_runs import start_early as start_early
    from rbctrl.pipeline.experiments import EXPERIMENTS as EXPERIMENTS
    from rbctrl.pipeline.experiments import check_experiment as check_experiment
    from rbctrl.pipeline.experiments import run_one as run_one
    from rbctrl.pipeline.experiments import start_montecarlo as start_montecarlo
    from rbctrl.pipeline.results_files import PendingFigures as PendingFigures
    from rbctrl.pipeline.results_files import write_figures as write_figures
    from rbctrl.pipeline.results_files import write_results as write_results
    from rbctrl.pipeline.simulate import ENTRY_KEYS as ENTRY_KEYS
    from rbctrl.pipeline.simulate import EXIT_CLAIM_FAILED as EXIT_CLAIM_FAILED
    from rbctrl.pipeline.simulate import SimulationRun as SimulationRun
    from rbctrl.pipeline.simulate import run_simulate as run_simulate
    from rbctrl.pipeline.uncertainty import UncertaintyResult as UncertaintyResult
    from rbctrl.pipeline.uncertainty import fresh_seed as fresh_seed
    from rbctrl.pipeline.uncertainty import load_robot_and_spec as load_robot_and_spec
    from rbctrl.pipeline.uncertainty import run_uncertainty as run_uncertainty

__all__ = [
    "CALIBRATION_DRAWS",
    "CALIBRATION_SHARE",
    "DesignRun",
    "ENTRY_KEYS",
    "EXIT_CLAIM_FAILED",
    "EXPERIMENTS",
    "EarlyRuns",
    "HYBRID_TIME_LIMIT",
    "N_CERTIFY",
    "PendingFigures",
    "QUICK_CUTS",
    "SHAPE_DRAWS",
    "SimulationRun",
    "UncertaintyResult",
    "calibration_points",
    "check_experiment",
    "fresh_seed",
    "load_robot_and_spec",
    "merge",
    "run_animate",
    "run_design",
    "run_one",
    "run_simulate",
    "run_uncertainty",
    "start_early",
    "start_montecarlo",
    "write_figures",
    "write_results",
]

__getattr__, __dir__ = lazy_exports(
    __name__,
    {
        "CALIBRATION_DRAWS": "design",
        "CALIBRATION_SHARE": "design",
        "DesignRun": "design",
        "ENTRY_KEYS": "simulate",
        "EXIT_CLAIM_FAILED": "simulate",
        "EXPERIMENTS": "experiments",
        "EarlyRuns": "early_runs",
        "HYBRID_TIME_LIMIT": "design",
        "N_CERTIFY": "design",
        "PendingFigures": "results_files",
        "QUICK_CUTS": "design",
        "SHAPE_DRAWS": "design",
        "SimulationRun": "simulate",
        "UncertaintyResult": "uncertainty",
        "calibration_points": "design",
        "check_experiment": "experiments",
        "fresh_seed": "uncertainty",
        "load_robot_and_spec": "uncertainty",
        "merge": "early_runs",
        "run_animate": "animate",
        "run_design": "design",
        "run_one": "experiments",
        "run_simulate": "simulate",
        "run_uncertainty": "uncertainty",
        "start_early": "early_runs",
        "start_montecarlo": "experiments",
        "write_figures": "results_files",
        "write_results": "results_files",
    },
    (
        "animate",
        "design",
        "early_runs",
        "experiments",
        "results_files",
        "simulate",
        "uncertainty",
    ),
)
