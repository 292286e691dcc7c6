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

from .campaign import PlantSpec, run_campaign, sample_mass_plants
from .controller import ComputedTorque, check_gains
from .errors import InvalidInputError
from .metrics import Metrics, compute_metrics
from .simulation import SensorNoise, SimulationResult, StepDisturbance, simulate
from .trajectories import Circle, Hold, JointStep, circle_trajectory, planar_rr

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
            "settings": _jsonable(self.settings),
            "metrics": {k: m.to_dict() for k, m in self.metrics.items()},
        }


@dataclass(frozen=True)
class MonteCarloResult:
    """Step responses of many plants, per controller (q: (plants, samples, nv) [rad])."""

    t: np.ndarray
    q: Mapping[str, np.ndarray]
    q_ref: np.ndarray
    masses: tuple[dict, ...]
    metrics: Mapping[str, dict]
    settings: Mapping[str, object] = field(default_factory=dict)
    name: str = "monte_carlo"

    def to_dict(self) -> dict:
        return {
            "experiment": self.name,
            "settings": _jsonable(self.settings),
            "metrics": _jsonable(self.metrics),
        }


def _jsonable(x):
    if isinstance(x, Mapping):
        return {str(k): _jsonable(v) for k, v in x.items()}
    if isinstance(x, np.ndarray | list | tuple):
        return [_jsonable(v) for v in x]
    if isinstance(x, np.generic | float | int):
        x = float(x) if not isinstance(x, bool) else x
        return x if not isinstance(x, float) or np.isfinite(x) else None
    return x if x is None or isinstance(x, str | bool) else str(x)


def _controllers(robot, gains, saturate: bool) -> dict[str, ComputedTorque]:
    if not isinstance(gains, Mapping) or not gains:
        raise InvalidInputError("gains must be a non-empty mapping name → K")
    return {
        str(name): ComputedTorque(robot, check_gains(K, robot.nv), saturate=saturate, name=name)
        for name, K in gains.items()
    }


def start_configuration(robot) -> np.ndarray:
    """θ₀ of the experiments (see the module docstring), shape (nq,)."""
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


def step_goal(robot, q0) -> np.ndarray:
    """θ₀ + [π/60, π/36, π/60, …]: the paper's step on every joint [rad]."""
    pattern = np.resize([np.pi / 60, np.pi / 36], robot.nv)
    return robot.integrate(q0, pattern)


def default_circle(robot, q0, *, period: float = 4.0) -> Circle:
    """The workspace circle of the experiments (see the module docstring)."""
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


def _run_all(name, robot, ctrls, plant, traj, metric_kw, settings, **sim_kw):
    plant = robot if plant is None else plant
    runs = {k: simulate(plant, c, traj, **sim_kw) for k, c in ctrls.items()}
    mets = {k: compute_metrics(r, robot, **metric_kw) for k, r in runs.items()}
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
    q0 = start_configuration(robot) if q0 is None else np.asarray(q0, float)
    goal = step_goal(robot, q0) if goal is None else np.asarray(goal, float)
    settings = {
        "q0": q0,
        "goal": goal,
        "duration_s": duration,
        "dt_s": dt,
        "noise": noise is not None,
        "friction": friction,
    }
    return _run_all(
        "step",
        robot,
        _controllers(robot, gains, saturate),
        plant,
        JointStep(q0, goal),
        {"step": (q0, goal)},
        settings,
        duration=duration,
        dt=dt,
        q0=q0,
        v0=np.zeros(robot.nv),
        noise=noise,
        seed=seed,
        friction=friction,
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
    q0 = start_configuration(robot) if q0 is None else np.asarray(q0, float)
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
    return _run_all(
        "circle",
        robot,
        _controllers(robot, gains, saturate),
        plant,
        traj,
        {},
        settings,
        duration=duration,
        dt=dt,
        noise=noise,
        seed=seed,
        friction=friction,
    )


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
    q0 = start_configuration(robot) if q0 is None else np.asarray(q0, float)
    mag = np.ones(robot.nv) if magnitude is None else np.asarray(magnitude, float)
    settings = {
        "q0": q0,
        "tau_d_Nm": mag,
        "t_on_s": t_on,
        "duration_s": duration,
        "dt_s": dt,
        "friction": friction,
    }
    return _run_all(
        "disturbance",
        robot,
        _controllers(robot, gains, saturate),
        plant,
        Hold(q0),
        {},
        settings,
        duration=duration,
        dt=dt,
        q0=q0,
        v0=np.zeros(robot.nv),
        disturbance=StepDisturbance(mag, t_on),
        noise=noise,
        seed=seed,
        friction=friction,
    )


def _mc_task(job: dict) -> dict:
    """One Monte Carlo plant: step responses of every controller (module-level)."""
    robot, plant = job["nominal"].build(), job["plant"].build()
    out = {}
    for name, K in job["gains"].items():
        ctrl = ComputedTorque(robot, np.asarray(K), saturate=job["saturate"], name=name)
        res = simulate(
            plant,
            ctrl,
            JointStep(job["q0"], job["goal"]),
            duration=job["duration"],
            dt=job["dt"],
            q0=job["q0"],
            v0=np.zeros(robot.nv),
            seed=job["seed"],
            friction=job["friction"],
        )
        met = compute_metrics(res, step=(job["q0"], job["goal"]))
        out[name] = (res.q[:: job["keep_every"]].copy(), met.to_dict())
    return out


def run_monte_carlo(
    robot,
    gains,
    *,
    n_plants=20,
    spread=0.01,
    distribution="normal",
    seed=0,
    q0=None,
    goal=None,
    duration=5.0,
    dt=1e-3,
    keep_every=10,
    executor=None,
    max_workers=None,
    chunksize=1,
    progress=False,
    saturate=False,
    friction="stick_slip",
) -> MonteCarloResult:
    """Step responses of ``n_plants`` mass-perturbed plants (Fig. 7), on an executor."""
    q0 = start_configuration(robot) if q0 is None else np.asarray(q0, float)
    goal = step_goal(robot, q0) if goal is None else np.asarray(goal, float)
    names = list(_controllers(robot, gains, saturate))
    specs, seeds = sample_mass_plants(
        robot, n_plants, spread=spread, distribution=distribution, seed=seed
    )
    base = PlantSpec.of(robot)
    gl = {str(k): np.asarray(v, float).tolist() for k, v in gains.items()}
    jobs = [
        dict(
            nominal=base,
            plant=s,
            gains=gl,
            q0=q0,
            goal=goal,
            duration=duration,
            dt=dt,
            seed=sd,
            keep_every=int(keep_every),
            saturate=saturate,
            friction=friction,
        )
        for s, sd in zip(specs, seeds)
    ]
    out = run_campaign(
        _mc_task,
        jobs,
        executor=executor,
        max_workers=max_workers,
        chunksize=chunksize,
        progress=progress,
        label="monte carlo",
    )
    t = (np.arange(round(duration / dt) + 1) * dt)[::keep_every]
    q = {n: np.stack([o[n][0] for o in out]) for n in names}
    metrics = {}
    for n in names:
        std = q[n].std(axis=0)
        per = [o[n][1] for o in out]
        metrics[n] = {
            "dispersion_std_max_rad": float(std.max()),
            "dispersion_spread_max_rad": float((q[n].max(0) - q[n].min(0)).max()),
            "final_std_rad": std[-1].tolist(),
            "rms_error_mean_rad": float(np.mean([p["rms_error"] for p in per])),
            "settling_time_max_s": max((p["settling_time"] or np.inf) for p in per),
            # Per joint, worst (or mean, for RMS) over the plants.
            "rms_error": np.mean([p["rms_error_per_joint"] for p in per], axis=0).tolist(),
            "max_error": np.max([p["max_error_per_joint"] for p in per], axis=0).tolist(),
            "peak_torque": float(max(p["peak_torque"] for p in per)),
        }
    settings = {
        "n_plants": n_plants,
        "spread": spread,
        "distribution": distribution,
        "seed": seed,
        "q0": q0,
        "goal": goal,
        "duration_s": duration,
        "dt_s": dt,
    }
    masses = tuple(dict(s.mass_scale) for s in specs)
    q_ref = np.tile(goal, (t.size, 1))
    return MonteCarloResult(t, q, q_ref, masses, metrics, settings)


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
