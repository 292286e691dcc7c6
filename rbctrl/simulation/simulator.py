"""Closed-loop simulation: true plant, stick-slip friction, noise, disturbance, ZOH, RK4.

Plant. Eq. (1) of the paper, M(θ)θ̈ + h(θ, θ̇) + τ_d = τ, for a "true" :class:`Robot`
(nominal, perturbed or sampled); the disturbance τ_d enters with the sign of Eq. (1).
The plant, its friction models (``friction="stick_slip"``, default, a Karnopp-style
static-friction check; or ``"sign"``) and its RK4 step are :class:`rbctrl.simulation.plant.Plant`.

Control. The controller is sampled every ``dt`` [s] (default 1 kHz) from the measurement
(θ + n_θ, θ̇ + n_θ̇), Gaussian noise drawn from ``seed``; τ and τ_d are held constant
(zero-order hold) over the tick, which is integrated with ``substeps`` fixed RK4 steps (by
default as many as the plant's viscous decay needs for RK4 to stay stable,
:func:`rbctrl.simulation.plant.auto_substeps`: one for most arms).
Because τ is constant across the RK4 stages, the law is evaluated once per tick
(:mod:`rbctrl.simulation.loop`).

This module validates the request, samples the reference, disturbance and noise, runs
the loop and packs the :class:`SimulationResult`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import numpy as np

from rbctrl.control.controller import V_EPS, ComputedTorque
from rbctrl.control.named import Controller
from rbctrl.core.checks import as_vector, finite_scalar
from rbctrl.errors import InvalidInputError, SimulationError
from rbctrl.simulation.loop import run_euclidean, run_generic
from rbctrl.simulation.plant import Plant, auto_substeps
from rbctrl.simulation.two_joint import run_two_joint

if TYPE_CHECKING:
    from rbctrl.model.robot import Robot

__all__ = [
    "MAX_SAMPLES",
    "SensorNoise",
    "SimulationResult",
    "StepDisturbance",
    "simulate",
]

#: Largest number of stored floats a simulation may allocate.
MAX_SAMPLES = 100_000_000


@dataclass(frozen=True)
class SensorNoise:
    """Zero-mean Gaussian measurement noise: σ_θ [rad] and σ_θ̇ [rad/s] per joint."""

    sigma_q: float = 5e-4
    sigma_v: float = 5e-3

    def __post_init__(self) -> None:
        object.__setattr__(self, "sigma_q", finite_scalar(self.sigma_q, "sigma_q", low=0.0))
        object.__setattr__(self, "sigma_v", finite_scalar(self.sigma_v, "sigma_v", low=0.0))


@dataclass(frozen=True)
class StepDisturbance:
    """τ_d(t) = ``magnitude`` for t_on ≤ t < t_off, else 0 [N·m]."""

    magnitude: np.ndarray
    t_on: float = 0.1
    t_off: float = math.inf

    def __post_init__(self) -> None:
        mag = np.atleast_1d(np.asarray(self.magnitude, dtype=float))
        object.__setattr__(self, "magnitude", as_vector(mag, mag.size, "magnitude"))
        object.__setattr__(self, "t_on", finite_scalar(self.t_on, "t_on"))
        if not float(self.t_off) > self.t_on:
            raise InvalidInputError("t_off must exceed t_on", value=self.t_off)

    def __call__(self, t) -> np.ndarray:
        t = np.asarray(t, dtype=float)[:, None]
        return np.where((t >= self.t_on) & (t < self.t_off), self.magnitude, 0.0)


@dataclass(frozen=True)
class SimulationResult:
    """A closed-loop run sampled at the control ticks; arrays have N + 1 rows.

    Attributes:
        t: Times [s]. q, v: True position (nq) [rad], velocity (nv) [rad/s].
        q_ref, v_ref, a_ref: Reference θᵈ, θ̇ᵈ, θ̈ᵈ. tau: Applied torque (held) [N·m].
        tau_d: Disturbance [N·m]. e, ed: True errors θᵈ ⊖ θ [rad], θ̇ᵈ − θ̇ [rad/s].
        controller: Controller name. dt: Control period [s].
    """

    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    q_ref: np.ndarray
    v_ref: np.ndarray
    a_ref: np.ndarray
    tau: np.ndarray
    tau_d: np.ndarray
    e: np.ndarray
    ed: np.ndarray
    controller: str
    dt: float
    meta: dict = field(default_factory=dict)


def _grid(duration, dt, substeps) -> tuple[int, float, int | None]:
    try:
        T = finite_scalar(duration, "duration [s]", low=0.0, strict_low=True)
        dt = finite_scalar(dt, "dt [s]", low=0.0, strict_low=True)
    except InvalidInputError as exc:
        raise SimulationError(exc.message, **exc.context) from exc
    if substeps is not None and (int(substeps) != substeps or substeps < 1):
        raise SimulationError(f"substeps must be a positive integer, got {substeps!r}")
    N = round(T / dt)
    if N < 1 or abs(N * dt - T) > 1e-9 * max(T, 1.0):
        raise SimulationError(
            f"the control period dt = {dt} s does not divide the horizon {T} s",
            value=(T, dt),
        )
    return N, dt, None if substeps is None else int(substeps)


def simulate(
    plant: Robot,
    controller: ComputedTorque | Controller,
    trajectory,
    *,
    duration: float,
    dt: float = 1e-3,
    substeps: int | None = None,
    q0=None,
    v0=None,
    disturbance=None,
    noise: SensorNoise | None = None,
    seed: int | np.random.SeedSequence | None = 0,
    friction: str = "stick_slip",
    v_eps: float = V_EPS,
    max_speed: float = 1e3,
    fast: bool = True,
) -> SimulationResult:
    """Simulate the closed loop of ``controller`` on the true ``plant``.

    Args:
        plant: True :class:`~rbctrl.model.robot.Robot` (same joints as the controller's model).
        controller: :class:`ComputedTorque` built on the identified model, or a named
            :class:`~rbctrl.control.named.Controller` (its K drives Eq. (10) with the
            plant's own model, M̂ = M, ĥ = h).
        trajectory: Object with ``sample(t) -> (q_d, qd_d, qdd_d)``.
        duration: Horizon T [s]; ``dt`` must divide it.
        dt: Control period [s] (ZOH). substeps: RK4 steps per control period (``None``:
            the fewest that keep RK4 stable on the plant's viscous decay at q0,
            :func:`~rbctrl.simulation.plant.auto_substeps`).
        q0, v0: Initial state (default: the trajectory's ``start`` if it has one, e.g.
            :class:`~rbctrl.simulation.trajectories.JointStep`'s q0, else the reference at
            t = 0; at rest for a JointStep).
        disturbance: τ_d — callable t(N,) → (N, nv) [N·m], constant (nv,) or None.
        noise: :class:`SensorNoise` or None (no noise). seed: Seed of the noise.
        friction: ``"stick_slip"`` or ``"sign"`` (see module docstring).
        v_eps: Stiction velocity band of the plant [rad/s].
        max_speed: |θ̇| above this [rad/s] (or non-finite state) raises DivergenceError.
        fast: Use the float loops (unrolled for two joints, the plant's free RK4 per joint
            for any arm with nq = nv): the same numbers, faster.

    Raises:
        SimulationError: Bad horizon/period, oversized request, mismatched robots.
        InvalidInputError: Non-finite or mis-shaped reference, gains, state or noise.
        DivergenceError: The state diverged (``time`` [s], ``state``).
    """
    if isinstance(controller, Controller):
        controller = ComputedTorque(plant, controller.K, name=controller.name)
    N, dt, sub = _grid(duration, dt, substeps)
    nq, nv = plant.nq, plant.nv
    hat: Robot = controller.robot  # type: ignore[assignment]  # ComputedTorque.robot: object
    if (hat.nq, hat.nv) != (nq, nv) or tuple(hat.joint_names) != tuple(plant.joint_names):
        raise SimulationError("plant and controller model have different joints")
    if friction not in ("stick_slip", "sign"):
        raise SimulationError(f"unknown friction model {friction!r}", value=friction)
    if (N + 1) * (3 * nq + 6 * nv) > MAX_SAMPLES:
        raise SimulationError(
            f"{N + 1} samples of {nq + nv} states would exceed {MAX_SAMPLES} stored floats",
            value=N + 1,
        )
    v_eps = finite_scalar(v_eps, "v_eps", low=0.0)
    t = np.arange(N + 1) * dt
    Qd, Vd, Ad = trajectory.sample(t)
    if nq != nv:  # a reference at rest (Hold, JointStep) gives its zero velocity with nq
        Vd, Ad = (np.zeros((N + 1, nv)) if np.shape(a) == (N + 1, nq) and not np.any(a) else a
                  for a in (Vd, Ad))  # fmt: skip
    for arr, cols, name in ((Qd, nq, "q_d"), (Vd, nv, "qd_d"), (Ad, nv, "qdd_d")):
        if np.shape(arr) != (N + 1, cols) or not np.all(np.isfinite(arr)):
            raise InvalidInputError(
                f"trajectory {name} must be finite with shape {(N + 1, cols)}", name=name
            )
    if disturbance is None:
        TD = np.zeros((N + 1, nv))
    elif callable(disturbance):
        TD = np.asarray(disturbance(t), dtype=float)
    else:
        TD = np.tile(as_vector(disturbance, nv, "disturbance"), (N + 1, 1))
    if TD.shape != (N + 1, nv) or not np.all(np.isfinite(TD)):
        raise InvalidInputError("disturbance must be finite with shape (N + 1, nv)")
    # A trajectory's own start (JointStep: its q0, not the target it jumps to at t = 0).
    start = getattr(trajectory, "start", None)
    first = Qd[0] if start is None else as_vector(start, nq, "trajectory start")
    q = first.copy() if q0 is None else as_vector(q0, nq, "q0").copy()
    v = Vd[0].copy() if v0 is None else as_vector(v0, nv, "v0").copy()
    rng = np.random.default_rng(seed)
    if noise is not None and (noise.sigma_q > 0 or noise.sigma_v > 0):
        sig = np.concatenate([np.full(nv, noise.sigma_q), np.full(nv, noise.sigma_v)])
        NX = rng.standard_normal((N + 1, 2 * nv)) * sig
    else:
        NX = None
    if sub is None:
        try:
            sub = auto_substeps(plant, q, dt)
        except ValueError as exc:
            raise SimulationError(
                f"the plant's viscous decay needs {exc.args[0]} RK4 steps per control period "
                f"dt = {dt} s; use a shorter dt",
                value=dt,
            ) from None
    pl = Plant(plant, friction, v_eps)
    args = (pl, controller, q, v, Qd, Vd, Ad, TD, NX, dt, sub, max_speed)
    if fast and nq == nv == 2:
        Q, V, TAU = run_two_joint(*args)
    elif fast and nq == nv:
        Q, V, TAU = run_euclidean(*args)
    else:
        Q, V, TAU = run_generic(*args)
    if nq == nv:
        E = Qd - Q
    else:
        E = np.array([plant.difference(a, b) for a, b in zip(Q, Qd)])
    res = dict(t=t, q=Q, v=V, q_ref=Qd, v_ref=Vd, a_ref=Ad, tau=TAU, tau_d=TD, e=E, ed=Vd - V)
    for arr in res.values():
        arr.setflags(write=False)
    meta = {"friction": friction, "substeps": sub, "noise": noise is not None and NX is not None}
    return SimulationResult(**res, controller=controller.name, dt=dt, meta=meta)
