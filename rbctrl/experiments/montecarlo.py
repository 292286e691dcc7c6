"""The Monte Carlo experiment of Fig. 7: step responses of mass-perturbed plants.

Every link mass is scaled by s ~ N(1, σ²) with σ = ``spread`` (default 1 %),
independently per plant (:func:`rbctrl.experiments.campaign.sample_mass_plants`, seeded); each plant
runs the step of :mod:`rbctrl.experiments.scenarios` (at rest at θ₀, no noise) under every
controller, as one job of :func:`rbctrl.experiments.campaign.run_campaign` on any executor. The
dispersion of θ(t) across the plants is the measure of robustness.
"""

from __future__ import annotations

import warnings
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from rbctrl.control.controller import ComputedTorque
from rbctrl.errors import DivergenceError
from rbctrl.experiments.campaign import Campaign, PlantSpec, sample_mass_plants, start_campaign
from rbctrl.experiments.claims import LEFT_RANGE, Divergence, left_range
from rbctrl.experiments.metrics import Metrics, compute_metrics
from rbctrl.experiments.setup import build_controllers, jsonable, start_or, step_goal
from rbctrl.simulation.simulator import simulate
from rbctrl.simulation.trajectories import JointStep

__all__ = ["MonteCarloResult", "PendingMonteCarlo", "run_monte_carlo", "start_monte_carlo"]


@dataclass(frozen=True)
class MonteCarloResult:
    """Step responses of many plants, per controller (q: (plants, samples, nv) [rad]).

    ``metrics`` holds one :class:`~rbctrl.experiments.metrics.Metrics` per controller
    (:meth:`~rbctrl.experiments.metrics.Metrics.aggregate` of its plants, with their
    dispersion). A controller that diverges (or leaves its range,
    :func:`~rbctrl.experiments.claims.left_range`) on any plant is left out of ``q`` and
    ``metrics`` and recorded in ``diverged`` (first such plant's time, how many plants).
    """

    t: np.ndarray
    q: Mapping[str, np.ndarray]
    q_ref: np.ndarray
    masses: tuple[dict, ...]
    metrics: Mapping[str, Metrics]
    settings: Mapping[str, object] = field(default_factory=dict)
    name: str = "monte_carlo"
    diverged: Mapping[str, Divergence] = field(default_factory=dict)

    def to_dict(self) -> dict:
        return {
            "experiment": self.name,
            "settings": jsonable(self.settings),
            "metrics": {k: m.to_dict() for k, m in self.metrics.items()},
            "diverged": {k: d.to_dict() for k, d in self.diverged.items()},
        }


def _mc_task(job: dict) -> dict:
    """One Monte Carlo plant: step responses of every controller (module-level)."""
    with warnings.catch_warnings():  # the nominal arm's loading warned already
        warnings.simplefilter("ignore", UserWarning)
        robot, plant = job["nominal"].build(), job["plant"].build()
    out = {}
    for name, K in job["gains"].items():
        ctrl = ComputedTorque(robot, np.asarray(K), saturate=job["saturate"], name=name)
        try:
            res = _simulate_plant(plant, ctrl, job)
        except DivergenceError as exc:
            out[name] = (
                None,
                {"time": float(exc.context.get("time", np.nan)), "reason": exc.message},
            )
            continue
        gone = left_range(robot, res.t, res.q, res.e)
        if gone is not None:
            out[name] = (None, {"time": gone[0], "reason": gone[1], "kind": LEFT_RANGE})
            continue
        met = compute_metrics(res, step=(job["q0"], job["goal"]))
        out[name] = (res.q[:: job["keep_every"]].copy(), met.to_dict())
    return out


def _simulate_plant(plant, ctrl, job):
    """The step response of one controller on one plant."""
    return simulate(
        plant,
        ctrl,
        JointStep(job["q0"], job["goal"]),
        duration=job["duration"],
        dt=job["dt"],
        q0=job["q0"],
        v0=np.zeros(plant.nv),
        seed=job["seed"],
        friction=job["friction"],
    )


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
    progress=None,
    saturate=False,
    friction="stick_slip",
) -> MonteCarloResult:
    """Step responses of ``n_plants`` mass-perturbed plants (Fig. 7), on an executor."""
    return start_monte_carlo(
        robot,
        gains,
        n_plants=n_plants,
        spread=spread,
        distribution=distribution,
        seed=seed,
        q0=q0,
        goal=goal,
        duration=duration,
        dt=dt,
        keep_every=keep_every,
        executor=executor,
        max_workers=max_workers,
        chunksize=chunksize,
        saturate=saturate,
        friction=friction,
    ).result(progress=progress)


@dataclass(frozen=True)
class PendingMonteCarlo:
    """A Monte Carlo campaign submitted by :func:`start_monte_carlo`; :meth:`result` waits
    for its plants and assembles the :class:`MonteCarloResult`."""

    campaign: Campaign
    names: list
    specs: list
    settings: dict
    t: np.ndarray
    goal: np.ndarray

    def result(self, *, progress=None) -> MonteCarloResult:
        """The :class:`MonteCarloResult` (the same as :func:`run_monte_carlo` returns)."""
        out = self.campaign.result(progress=progress, label="monte carlo")
        return _assemble(out, self.names, self.specs, self.settings, self.t, self.goal)


def start_monte_carlo(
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
    saturate=False,
    friction="stick_slip",
) -> PendingMonteCarlo:
    """Submit the plants of :func:`run_monte_carlo` (same arguments but ``progress``) and
    return at once: the caller's thread is free while the workers run them."""
    q0 = start_or(robot, q0)
    goal = step_goal(robot, q0) if goal is None else np.asarray(goal, float)
    names = list(build_controllers(robot, gains, saturate))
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
    campaign = start_campaign(
        _mc_task,
        jobs,
        executor=executor,
        max_workers=max_workers,
        chunksize=chunksize,
        robots=(base,),
    )
    t = (np.arange(round(duration / dt) + 1) * dt)[::keep_every]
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
    return PendingMonteCarlo(campaign, names, specs, settings, t, goal)


def _assemble(out, names, specs, settings, t, goal) -> MonteCarloResult:
    """The :class:`MonteCarloResult` of the plants' outputs ``out`` (in plant order)."""
    diverged = {}
    for n in names:
        bad = [(k, o[n][1]) for k, o in enumerate(out) if o[n][0] is None]
        if bad:
            k, info = bad[0]
            kind = info.get("kind", "diverged")
            what = "left their range" if kind == LEFT_RANGE else "diverged"
            reason = f"{len(bad)} of {len(out)} plants {what}; plant {k}: {info['reason']}"
            diverged[n] = Divergence("monte_carlo", n, info["time"], reason, kind=kind)
    names = [n for n in names if n not in diverged]
    q = {n: np.stack([o[n][0] for o in out]) for n in names}
    metrics = {n: Metrics.aggregate([Metrics.from_dict(o[n][1]) for o in out], q[n]) for n in names}
    masses = tuple(dict(s.mass_scale) for s in specs)
    q_ref = np.tile(goal, (t.size, 1))
    return MonteCarloResult(t, q, q_ref, masses, metrics, settings, diverged=diverged)
