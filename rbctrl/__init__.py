"""rbctrl: certified robust H∞ computed-torque control of serial arms, from a URDF.

The pipeline, one module per step::

    URDF ─► model ─► uncertainty ─► sampling ─► polytope ─► synthesis ─► controller
         ─► simulation ─► plots / animation / report

Sign convention, used everywhere: e = θᵈ − θ, x = [e; ė], u = −K x.
"""

from __future__ import annotations

__version__ = "0.1.0"

from .animation import ExportInfo, Track, export_animation, render_html
from .baselines import PAPER_K, closed_loop_gamma, pd_gain
from .controller import ComputedTorque, closed_loop_poles
from .cutting_plane import CutSynthesisResult, lmi_violations, synthesize_with_cuts
from .design import Design, LoadedDesign, load_design, run_design
from .errors import (
    DesignFileError,
    DivergenceError,
    ExportError,
    InfeasibleError,
    InvalidInputError,
    ModelError,
    PolytopeError,
    RbctrlError,
    SimulationError,
    SolverError,
    SynthesisError,
    UncertaintyError,
    UnsafePathError,
    UrdfError,
)
from .experiments import claims, run_circle, run_disturbance, run_monte_carlo, run_step
from .model import Robot
from .pipeline import UncertaintyResult, run_uncertainty
from .polytope import Polytope, Vertex, build_polytope, coverage, error_model
from .regions import PoleRegion, region_violation
from .runner import run_animate, run_simulate
from .sampling import ErrorModelSamples, sample_error_models
from .simulation import SensorNoise, SimulationResult, StepDisturbance, simulate
from .synthesis import GainBlowupWarning, SynthesisResult, Weights, synthesize
from .uncertainty import UncertainParameter, UncertaintySpec, default_spec, load_spec
from .urdf_checks import UrdfReport, validate_urdf
from .verification import SampleCheck, check_samples, hinf_norm

__all__ = [
    "PAPER_K",
    "ComputedTorque",
    "CutSynthesisResult",
    "Design",
    "DesignFileError",
    "DivergenceError",
    "ErrorModelSamples",
    "ExportError",
    "ExportInfo",
    "GainBlowupWarning",
    "InfeasibleError",
    "InvalidInputError",
    "LoadedDesign",
    "ModelError",
    "PoleRegion",
    "Polytope",
    "PolytopeError",
    "RbctrlError",
    "Robot",
    "SampleCheck",
    "SensorNoise",
    "SimulationError",
    "SimulationResult",
    "SolverError",
    "StepDisturbance",
    "SynthesisError",
    "SynthesisResult",
    "Track",
    "UncertainParameter",
    "UncertaintyError",
    "UncertaintyResult",
    "UncertaintySpec",
    "UnsafePathError",
    "UrdfError",
    "UrdfReport",
    "Vertex",
    "Weights",
    "__version__",
    "build_polytope",
    "check_samples",
    "claims",
    "closed_loop_gamma",
    "closed_loop_poles",
    "coverage",
    "default_spec",
    "error_model",
    "export_animation",
    "hinf_norm",
    "load_design",
    "lmi_violations",
    "load_spec",
    "pd_gain",
    "region_violation",
    "render_html",
    "run_animate",
    "run_circle",
    "run_design",
    "run_disturbance",
    "run_monte_carlo",
    "run_simulate",
    "run_step",
    "run_uncertainty",
    "sample_error_models",
    "simulate",
    "synthesize",
    "synthesize_with_cuts",
    "validate_urdf",
]

# Payload, COM and inertia uncertainty (issue 16).
from .payload import PayloadSpec, attach_payload, make_payload, payload_spec_path  # noqa: E402
from .payload_sweep import PayloadSweep, payload_sweep, plot_payload_sweep  # noqa: E402
from .pickup import PickupResult, plot_pickup, run_pickup  # noqa: E402

__all__ += [
    "PayloadSpec",
    "PayloadSweep",
    "PickupResult",
    "attach_payload",
    "make_payload",
    "payload_spec_path",
    "payload_sweep",
    "plot_payload_sweep",
    "plot_pickup",
    "run_pickup",
]
