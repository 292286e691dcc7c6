"""The pick-up experiment: the arm grasps a payload mid-trajectory, the model does not know.

The plant is the identified arm until t_pick, then the arm holding the payload
(:func:`rbctrl.uncertainty.payload.attach_payload`: a step of the tip body's inertial
parameters); the controllers' computed-torque model (Eq. 10) stays the identified one
throughout, so the payload acts on the error dynamics as the unmodelled η, λ of
Eqs. (12)–(13). Every controller runs the same reference — by default the workspace
circle of :mod:`rbctrl.experiments.scenarios` with its sensor noise — and is scored per
joint before and after the pick-up.

The run is two calls of :func:`rbctrl.simulation.simulator.simulate` joined at the control tick
t_pick (which ``dt`` must divide): the computed-torque law is static, so restarting the
loop from the state reached at t_pick is the continuous run up to the noise draws
(seeded per segment).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field, replace

import numpy as np

from rbctrl.core.io import save_figure
from rbctrl.errors import SimulationError
from rbctrl.experiments.hold import HOLD_DURATION, HoldCheck, rest_reference, run_hold_check
from rbctrl.experiments.metrics import Metrics, compute_metrics
from rbctrl.experiments.scenarios import CIRCLE_NOISE
from rbctrl.experiments.setup import build_controllers, default_circle, jsonable, start_or
from rbctrl.simulation.inverse_kinematics import circle_trajectory
from rbctrl.simulation.simulator import SimulationResult, simulate
from rbctrl.uncertainty.payload import PayloadSpec, attach_payload, make_payload

__all__ = [
    "HOLD_DURATION",
    "HoldCheck",
    "PickupResult",
    "bound_ratios",
    "plot_pickup",
    "rest_reference",
    "run_hold_check",
    "run_pickup",
]


@dataclass(frozen=True)
class PickupResult:
    """Runs and per-joint metrics of the pick-up, per controller name.

    Attributes:
        runs: The whole run (t from 0 to the horizon) per controller.
        before: Metrics over t < t_pick. after: Metrics over t ≥ t_pick.
        t_pick: Pick-up time [s]. mass: Payload mass [kg].
    """

    runs: Mapping[str, SimulationResult]
    before: Mapping[str, Metrics]
    after: Mapping[str, Metrics]
    t_pick: float
    mass: float
    settings: Mapping[str, object] = field(default_factory=dict)
    name: str = "pickup"
    bound_check: Mapping[str, object] | None = None

    def per_joint(self) -> dict[str, dict[str, list]]:
        """Controller → max and RMS joint error after the pick-up, per joint [rad]."""
        return {
            k: {
                "max_error_after_rad": list(m.max_error_per_joint_rad),
                "rms_error_after_rad": list(m.rms_error_per_joint_rad),
                "max_error_before_rad": list(self.before[k].max_error_per_joint_rad),
            }
            for k, m in self.after.items()
        }

    def to_dict(self) -> dict:
        """``{"experiment", "settings", "metrics": {controller: {"before", "after"}}}``."""
        return {
            "experiment": self.name,
            "settings": jsonable(self.settings),
            "metrics": {
                k: {"before": self.before[k].to_dict(), "after": m.to_dict()}
                for k, m in self.after.items()
            },
            "per_joint": jsonable(self.per_joint()),
            "lambda_bound_check": jsonable(self.bound_check),
        }

    def steady_error(self, name: str, tail: float = 0.2) -> np.ndarray:
        """Mean |e_i| over the last ``tail`` seconds of controller ``name``'s run [rad]."""
        run = self.runs[name]
        return np.abs(run.e[run.t >= run.t[-1] - tail]).mean(axis=0)


class _Shifted:
    """``trajectory`` seen from t₀: sample(t) = trajectory.sample(t + t₀)."""

    def __init__(self, trajectory, t0: float) -> None:
        self.trajectory, self.t0 = trajectory, t0

    def sample(self, t):
        return self.trajectory.sample(np.asarray(t, dtype=float) + self.t0)


def _join(a: SimulationResult, b: SimulationResult, t_pick: float) -> SimulationResult:
    keys = ("q", "v", "q_ref", "v_ref", "a_ref", "tau", "tau_d", "e", "ed")
    out = {k: np.concatenate([getattr(a, k)[:-1], getattr(b, k)]) for k in keys}
    out["t"] = np.concatenate([a.t[:-1], b.t + t_pick])
    for arr in out.values():
        arr.setflags(write=False)
    meta = dict(a.meta, t_pick=t_pick)
    return replace(a, meta=meta, **out)


def run_pickup(
    robot,
    gains,
    mass: float = 3.0,
    *,
    payload: PayloadSpec | None = None,
    t_pick: float = 2.0,
    duration: float = 4.0,
    trajectory=None,
    q0=None,
    dt: float = 1e-3,
    noise=CIRCLE_NOISE,
    seed: int = 0,
    saturate: bool = False,
    friction: str = "stick_slip",
    lambda_bound=None,
    hold_duration: float = HOLD_DURATION,
) -> PickupResult:
    """Every controller of ``gains`` tracks the reference; the payload is picked at t_pick.

    Args:
        robot: The identified model (the controllers' model, and the plant before t_pick).
        gains: Controller name → K, shape (n, 2n), u = −Kx (e.g. ``{"hinf": K, "pd": …}``).
        mass: Payload mass [kg] (overrides ``payload.mass``).
        payload: Where and what (:func:`rbctrl.uncertainty.payload.make_payload`); default a point
            mass at the tip frame's origin.
        t_pick: Pick-up time [s], a multiple of ``dt`` inside (0, duration).
        duration: Horizon [s]. dt: Control period [s].
        trajectory: Object with ``sample(t)``; default the experiments' workspace circle
            (period 4 s) through the start configuration ``q0``.
        noise, seed, saturate, friction: As :func:`rbctrl.experiments.scenarios.run_circle`.
        lambda_bound: A :class:`~rbctrl.certify.lambda_bound.LambdaBound` of the first
            controller: the result records bound / error per joint (:func:`bound_ratios`);
            the steady error is that of one more run of the first controller holding
            θᵈ = q0 still with the payload, for ``hold_duration`` [s] (the steady
            bound is a bound at rest; the circle never comes to rest).

    Raises:
        SimulationError: t_pick not a control tick inside the horizon.
        UncertaintyError: Negative mass or a payload refused by
            :func:`rbctrl.uncertainty.payload.make_payload`.
    """
    k_pick = round(t_pick / dt)
    if not (0 < k_pick < round(duration / dt)) or abs(k_pick * dt - t_pick) > 1e-9:
        raise SimulationError(
            f"t_pick = {t_pick} s must be a control tick (dt = {dt} s) inside (0, {duration})",
            value=t_pick,
        )
    q0 = start_or(robot, q0)
    payload = make_payload(robot, mass) if payload is None else payload
    loaded = attach_payload(robot, payload, mass)
    if trajectory is None:
        circle = default_circle(robot, q0)
        grid = np.arange(round(duration / dt) + 1) * dt
        trajectory = circle_trajectory(robot, circle, t_grid=grid, q0=q0)
    ctrls = build_controllers(robot, gains, saturate)
    opts = dict(dt=dt, noise=noise, friction=friction)
    runs, before, after = {}, {}, {}
    for name, ctrl in ctrls.items():
        first = simulate(robot, ctrl, trajectory, duration=t_pick, seed=[seed, 0], **opts)
        second = simulate(
            loaded,
            ctrl,
            _Shifted(trajectory, t_pick),
            duration=duration - t_pick,
            q0=first.q[-1],
            v0=first.v[-1],
            seed=[seed, 1],
            **opts,
        )
        runs[name] = _join(first, second, t_pick)
        before[name] = compute_metrics(first, robot)
        after[name] = compute_metrics(second, robot)
    settings = {
        "t_pick_s": t_pick,
        "duration_s": duration,
        "dt_s": dt,
        "payload": payload.to_dict(),
        "mass_kg": float(mass),
        "friction": friction,
        "noise": None if noise is None else [noise.sigma_q, noise.sigma_v],
        "q0": q0,
    }
    res = PickupResult(runs, before, after, t_pick, float(mass), settings)
    if lambda_bound is not None:
        first = next(iter(runs))
        hold = run_hold_check(
            robot, gains[first], lambda_bound, [mass], [q0], payload=payload,
            duration=hold_duration, dt=dt, friction=friction, saturate=saturate, seed=seed,
        )  # fmt: skip
        check = bound_ratios(res, first, lambda_bound, steady=hold.steady[0, 0])
        check["steady_from"] = f"holding q0 still with the payload for {hold_duration:g} s"
        res = replace(res, bound_check={first: check})
    return res


def bound_ratios(result: PickupResult, name: str, bound, steady=None) -> dict:
    """Bound / simulated error per joint: the steady bound against ``steady`` (default the
    error at the end of the run, :meth:`PickupResult.steady_error`) and the peak bound
    against max |e| after t_pick; ``holds`` says whether every error is within its bound."""
    steady = result.steady_error(name) if steady is None else np.asarray(steady, float)
    peak = np.asarray(result.after[name].max_error_per_joint_rad, dtype=float)
    with np.errstate(divide="ignore", invalid="ignore"):
        r_s = bound.per_joint_steady / steady
        r_p = bound.per_joint_peak / peak
    return {
        "steady_error_rad": steady,
        "steady_bound_rad": bound.per_joint_steady,
        "steady_ratio": r_s,
        "steady_ratio_of_largest": (
            bound.steady / float(steady.max()) if steady.max() > 0 else float("inf")
        ),
        "peak_error_rad": peak,
        "peak_bound_rad": bound.per_joint_peak,
        "peak_ratio": r_p,
        "holds": bool(np.all(steady <= bound.per_joint_steady)),
        "covers": getattr(bound, "covers", ""),
    }


def plot_pickup(result: PickupResult, path=None):
    """Joint errors e_i(t) [rad] of every controller, one panel per joint, t_pick marked.

    Returns the :class:`matplotlib.figure.Figure`, also written as PNG to ``path`` if given.
    """
    from matplotlib.figure import Figure

    names = list(result.runs)
    n = result.runs[names[0]].e.shape[1]
    fig = Figure(figsize=(8, 1.6 * n + 0.6))
    axes = fig.subplots(n, 1, sharex=True, squeeze=False)[:, 0]
    for i, ax in enumerate(axes):
        for name in names:
            run = result.runs[name]
            ax.plot(run.t, run.e[:, i], lw=1.0, label=name)
        ax.axvline(result.t_pick, color="k", lw=0.8, ls="--")
        ax.set_ylabel(f"e{i + 1} [rad]")
    axes[0].set_title(f"pick-up of {result.mass:g} kg at t = {result.t_pick:g} s")
    axes[0].legend(loc="upper left", fontsize="small")
    axes[-1].set_xlabel("t [s]")
    if path is not None:
        save_figure(fig, path)
    return fig
