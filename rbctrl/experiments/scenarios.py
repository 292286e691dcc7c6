"""The numerical experiments of Section 6.2 of the paper, for any arm and any set of gains.

Every experiment takes ``gains``, a mapping controller name → K (shape (n, 2n), u = −K x),
e.g. ``{"hinf": K_hinf, "pd": pd_gain(n), "paper": PAPER_K}``, runs each on the same
plant and returns a frozen result whose ``to_dict()`` is JSON-ready.

Choices (documented here once):

* Start configuration: θ = 0 for a planar RR arm (fully extended, as in the paper);
  for other arms the best-conditioned tip Jacobian (largest σ_min) among the neutral
  configuration and 64 seeded draws within ±1.5 rad of it (:func:`start_configuration`).
* Step (Fig. 3): θᵈ = θ₀ + [π/60, π/36, π/60, …] [rad] at t = 0, plant at rest at θ₀.
* Circle (Fig. 4): planar RR arm — centre 0.6 (l₁ + l₂) along the extended arm (0.3 m
  for the paper's arm), radius 0.2 (l₁ + l₂) (0.1 m), in the arm plane, period 4 s,
  two turns; other arms — radius 0.1 m in the vertical plane facing the base through the
  start tip position, which the circle passes through at t = 0. The plant starts on the
  reference (θᵈ(0), θ̇ᵈ(0)). Sensor noise on: σ_θ = 5·10⁻⁴ rad, σ_θ̇ = 5·10⁻³ rad/s.
* Disturbance (Figs. 5, 6): at rest at θ₀, τ_d = 1 N·m on every joint from t = 0.1 s.
* Monte Carlo (Fig. 7): every link mass scaled by s ~ N(1, 0.01²) (1 % standard
  deviation), independently per plant, step input, no noise.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from rbctrl.experiments.metrics import Metrics, compute_metrics
from rbctrl.experiments.montecarlo import MonteCarloResult, run_monte_carlo
from rbctrl.experiments.setup import (
    build_controllers,
    default_circle,
    jsonable,
    start_configuration,
    start_or,
    step_goal,
)
from rbctrl.simulation.inverse_kinematics import circle_trajectory
from rbctrl.simulation.simulator import SensorNoise, SimulationResult, StepDisturbance, simulate
from rbctrl.simulation.trajectories import Hold, JointStep

__all__ = [
    "CIRCLE_NOISE",
    "ExperimentResult",
    "MonteCarloResult",
    "claims",
    "default_circle",
    "run_circle",
    "run_disturbance",
    "run_monte_carlo",
    "run_step",
    "start_configuration",
    "step_goal",
]

#: Sensor noise of the circle experiment.
CIRCLE_NOISE = SensorNoise(sigma_q=5e-4, sigma_v=5e-3)


@dataclass(frozen=True)
class ExperimentResult:
    """Runs and metrics of one experiment, per controller name."""

    name: str
    runs: Mapping[str, SimulationResult]
    metrics: Mapping[str, Metrics]
    settings: Mapping[str, object] = field(default_factory=dict)

    def to_dict(self) -> dict:
        """``{"experiment", "settings", "metrics": {controller: {...}}}``."""
        return {
            "experiment": self.name,
            "settings": jsonable(self.settings),
            "metrics": {k: m.to_dict() for k, m in self.metrics.items()},
        }


def _experiment(name, robot, gains, traj, settings, opts, *, metric_kw=None, rest_at=None, **kw):
    """Run every controller of ``gains`` on the same plant along ``traj`` and score it.

    ``opts`` holds the options every experiment shares (``plant`` — default ``robot`` —,
    ``saturate``, ``dt``, ``noise``, ``seed``, ``friction``); ``rest_at`` starts the plant
    at rest at that θ₀ [rad]; ``kw`` goes on to :func:`simulate`.
    """
    opts = dict(opts)
    plant, ctrls = opts.pop("plant"), build_controllers(robot, gains, opts.pop("saturate"))
    plant = robot if plant is None else plant
    if rest_at is not None:
        kw.update(q0=rest_at, v0=np.zeros(robot.nv))
    runs = {k: simulate(plant, c, traj, **opts, **kw) for k, c in ctrls.items()}
    mets = {k: compute_metrics(r, robot, **(metric_kw or {})) for k, r in runs.items()}
    return ExperimentResult(name, runs, mets, settings)


def run_step(
    robot,
    gains,
    *,
    plant=None,
    q0=None,
    goal=None,
    duration=5.0,
    dt=1e-3,
    noise=None,
    seed=0,
    saturate=False,
    friction="stick_slip",
) -> ExperimentResult:
    """Step response (Fig. 3): at rest at θ₀, θᵈ jumps to ``goal`` at t = 0."""
    opts = dict(plant=plant, saturate=saturate, dt=dt, noise=noise, seed=seed, friction=friction)
    q0 = start_or(robot, q0)
    goal = step_goal(robot, q0) if goal is None else np.asarray(goal, float)
    settings = {
        "q0": q0,
        "goal": goal,
        "duration_s": duration,
        "dt_s": dt,
        "noise": noise is not None,
        "friction": friction,
    }
    traj, step = JointStep(q0, goal), {"step": (q0, goal)}
    return _experiment(
        "step", robot, gains, traj, settings, opts, metric_kw=step, rest_at=q0, duration=duration
    )


def run_circle(
    robot,
    gains,
    *,
    plant=None,
    q0=None,
    circle=None,
    turns=2,
    dt=1e-3,
    noise=CIRCLE_NOISE,
    seed=0,
    saturate=False,
    friction="stick_slip",
) -> ExperimentResult:
    """Circular workspace path (Fig. 4): joint and workspace tracking errors."""
    opts = dict(plant=plant, saturate=saturate, dt=dt, noise=noise, seed=seed, friction=friction)
    q0 = start_or(robot, q0)
    circle = default_circle(robot, q0) if circle is None else circle
    duration = turns * circle.period
    t = np.arange(round(duration / dt) + 1) * dt
    traj = circle_trajectory(robot, circle, t_grid=t, q0=q0)
    settings = {
        "center_m": circle.center,
        "axis1": circle.axis1,
        "axis2": circle.axis2,
        "radius_m": circle.radius,
        "phase_rad": circle.phase,
        "period_s": circle.period,
        "turns": turns,
        "dt_s": dt,
        "friction": friction,
        "noise": None if noise is None else [noise.sigma_q, noise.sigma_v],
    }
    return _experiment("circle", robot, gains, traj, settings, opts, duration=duration)


def run_disturbance(
    robot,
    gains,
    *,
    plant=None,
    q0=None,
    magnitude=None,
    t_on=0.1,
    duration=3.0,
    dt=1e-3,
    noise=None,
    seed=0,
    saturate=False,
    friction="stick_slip",
) -> ExperimentResult:
    """Disturbance rejection (Figs. 5, 6): at rest at θ₀, τ_d from ``t_on`` [s]."""
    opts = dict(plant=plant, saturate=saturate, dt=dt, noise=noise, seed=seed, friction=friction)
    q0 = start_or(robot, q0)
    mag = np.ones(robot.nv) if magnitude is None else np.asarray(magnitude, float)
    settings = {
        "q0": q0,
        "tau_d_Nm": mag,
        "t_on_s": t_on,
        "duration_s": duration,
        "dt_s": dt,
        "friction": friction,
    }
    tau_d = StepDisturbance(mag, t_on)
    return _experiment(
        "disturbance",
        robot,
        gains,
        Hold(q0),
        settings,
        opts,
        rest_at=q0,
        duration=duration,
        disturbance=tau_d,
    )


def claims(*, circle=None, disturbance=None, monte_carlo=None, hinf="hinf", pd="pd") -> dict:
    """The paper's three claims as ratios pd_metric / hinf_metric (> 1: claim holds).

    * circle: H∞ tracks the circle better — workspace RMS error [m];
    * disturbance: H∞ rejects the disturbance better — max joint error [rad];
    * monte_carlo: H∞ disperses less under mass variation — max across-plant std [rad].
    """
    out = {}

    def add(key, metric, a, b):
        ratio = a / b if b > 0 else np.inf
        out[key] = {
            "metric": metric,
            "pd": a,
            "hinf": b,
            "ratio": float(ratio),
            "holds": bool(ratio > 1.0),
        }

    if circle is not None:
        add(
            "circle_tracking",
            "workspace_rms_m",
            circle.metrics[pd].workspace_rms,
            circle.metrics[hinf].workspace_rms,
        )
    if disturbance is not None:
        add(
            "disturbance_rejection",
            "max_error_rad",
            disturbance.metrics[pd].max_error,
            disturbance.metrics[hinf].max_error,
        )
    if monte_carlo is not None:
        add(
            "mass_dispersion",
            "dispersion_std_max_rad",
            monte_carlo.metrics[pd]["dispersion_std_max_rad"],
            monte_carlo.metrics[hinf]["dispersion_std_max_rad"],
        )
    return out
