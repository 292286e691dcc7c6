"""Closed-loop simulation: true plant, stick-slip friction, noise, disturbance, ZOH, RK4.

Plant. Eq. (1) of the paper, M(θ)θ̈ + h(θ, θ̇) + τ_d = τ, for a "true" :class:`Robot`
(nominal, perturbed or sampled); the disturbance τ_d enters with the sign of Eq. (1).
Forward dynamics by Pinocchio's ABA; h holds C θ̇ + g and the friction F_v θ̇ + F_c sgn.

Control. The controller is sampled every ``dt`` [s] (default 1 kHz) from the measurement
(θ + n_θ, θ̇ + n_θ̇), Gaussian noise drawn from ``seed``; τ and τ_d are held constant
(zero-order hold) over the tick, which is integrated with ``substeps`` fixed RK4 steps.
Because τ is constant across the RK4 stages, the law is evaluated once per tick.

Stick-slip (``friction="stick_slip"``, default), a per-step static-friction check in the
spirit of Karnopp (1985). At the start of each RK4 step, joints with |θ̇_i| ≤ ``v_eps``
are stick candidates: their velocity is set to 0 and the torque λ that static friction
must supply to hold them (with a = 0 on the stuck set S, the free joints F obeying
M_FF a_F = τ_F − b_F − f_F, b = C θ̇ + g) is λ_S = τ_S − b_S − M_SF a_F. A joint stays
stuck while |λ_i| ≤ F_c,i; otherwise the worst violator is released and slips with
kinetic friction −F_c,i sign(λ_i), and the check is repeated. During a step the Coulomb
sign of every moving joint is frozen at its value at the start of the step; a joint whose
velocity changes sign within a step is stopped (θ̇_i := 0) and re-checked at the next step
(a velocity error ≤ |θ̈_i| h per reversal). ``friction="sign"`` is the exact sign model
(sign(0) = 0) without any stiction treatment.

Stiffness. With the H∞ gain of Eq. (39) the fastest closed-loop pole is ≈ −98 1/s and the
viscous pole of the lightest joint is −F_v φ₂₂ ≈ −320 1/s, so |λh| ≈ 0.32 at h = 1 ms,
well inside RK4's stability interval (|λh| < 2.78).
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from .checks import as_vector, finite_scalar
from .controller import V_EPS, ComputedTorque
from .errors import DivergenceError, InvalidInputError, SimulationError

__all__ = [
    "MAX_SAMPLES",
    "SensorNoise",
    "SimulationResult",
    "StepDisturbance",
    "benchmark_simulation",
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


class _Plant:
    """RK4 steps of the true plant with the stick-slip check (numpy, any n)."""

    def __init__(self, robot, friction: str, v_eps: float) -> None:
        self.m, self.d = robot.model, robot.model.createData()
        self.n, self.euclid = robot.nv, robot.nq == robot.nv
        self.Fv, self.Fc = np.array(robot.viscous), np.array(robot.coulomb)
        self.stick = friction == "stick_slip" and bool(np.any(self.Fc > 0))
        self.v_eps = v_eps
        self._cache: dict = {}

    def _int(self, q, dq):
        return q + dq if self.euclid else pin.integrate(self.m, q, dq)

    def step(self, q, v, net, h):
        """One RK4 step of size h [s] under the held net torque τ − τ_d."""
        if self.stick:
            cand = np.abs(v) <= self.v_eps
            if cand.any():
                v, stuck, sgn = self.stick_check(q, v, net, cand)
                if stuck.any():
                    return self._constrained(q, v, net, h, stuck, sgn)
                return self._free(q, v, net, h, sgn)
        return self._free(q, v, net, h, np.sign(v))

    def _free(self, q, v, net, h, sgn):
        """RK4 with the Coulomb signs ``sgn`` frozen over the step (one ABA per stage)."""
        m, d, Fv = self.m, self.d, self.Fv
        netc = net - self.Fc * sgn
        a1 = pin.aba(m, d, q, v, netc - Fv * v)
        q2, v2 = self._int(q, 0.5 * h * v), v + 0.5 * h * a1
        a2 = pin.aba(m, d, q2, v2, netc - Fv * v2)
        q3, v3 = self._int(q, 0.5 * h * v2), v + 0.5 * h * a2
        a3 = pin.aba(m, d, q3, v3, netc - Fv * v3)
        q4, v4 = self._int(q, h * v3), v + h * a3
        a4 = pin.aba(m, d, q4, v4, netc - Fv * v4)
        qn = self._int(q, (h / 6.0) * (v + 2.0 * v2 + 2.0 * v3 + v4))
        vn = v + (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
        if self.stick:
            vn[vn * sgn < 0] = 0.0
        return qn, vn

    def stick_check(self, q, v, net, cand):
        """Static-friction check of the candidates ``cand`` (mask, |q̇_i| ≤ v_eps).

        Returns:
            (q̇ with the candidates zeroed, mask of the joints that stay stuck, Coulomb
            signs for the step: sign(q̇) if moving, sign(λ) if released, 0 if stuck).
        """
        v = np.where(cand, 0.0, v)
        stuck = cand.copy()
        slip = np.where(cand, 0.0, np.sign(v))
        while True:
            _, lam = self._accel(q, v, net, stuck, slip)
            viol = np.where(stuck, np.abs(lam) - self.Fc, -np.inf)
            i = int(np.argmax(viol))
            if viol[i] <= 0.0:
                return v, stuck, slip
            stuck[i], slip[i] = False, np.sign(lam[i])
            if not stuck.any():
                return v, stuck, slip

    def _reduced(self, stuck, q):
        """Pinocchio model with the ``stuck`` joints locked at q (cached per episode)."""
        m = self.m
        locked = [j for j in range(1, m.njoints) if stuck[m.idx_vs[j]]]
        lq = np.concatenate([q[m.idx_qs[j] : m.idx_qs[j] + m.nqs[j]] for j in locked])
        key = (tuple(locked), lq.tobytes())
        hit = self._cache.get(key)
        if hit is None:
            if len(self._cache) > 32:
                self._cache.clear()
            rm = pin.buildReducedModel(m, locked, q)
            free = [j for j in range(1, m.njoints) if j not in locked]
            fv = np.concatenate([np.arange(m.idx_vs[j], m.idx_vs[j] + m.nvs[j]) for j in free])
            fq = np.concatenate([np.arange(m.idx_qs[j], m.idx_qs[j] + m.nqs[j]) for j in free])
            hit = self._cache[key] = (rm, rm.createData(), fv, fq)
        return hit

    def _accel(self, q, v, net, stuck, slip, need_lam=True):
        """Accelerations with a = 0 on ``stuck`` (ABA of the model with those joints
        locked), and the torques λ = τ − τ_d − RNEA(q, q̇, a) static friction must supply."""
        a = np.zeros(self.n)
        if stuck.all():
            pass
        elif stuck.any():
            rm, rd, fv, fq = self._reduced(stuck, q)
            rhs = net - self.Fv * v - self.Fc * slip
            a[fv] = pin.aba(rm, rd, q[fq], v[fv], rhs[fv])
        else:
            a = pin.aba(self.m, self.d, q, v, net - self.Fv * v - self.Fc * slip)
        if not need_lam:
            return a, None
        return a, net - pin.rnea(self.m, self.d, q, v, a)

    def _constrained(self, q, v, net, h, stuck, slip):
        """RK4 of the free joints with the ``stuck`` ones held (a = 0, q̇ = 0)."""
        if stuck.all():
            return q, v
        a1, _ = self._accel(q, v, net, stuck, slip, False)
        q2, v2 = self._int(q, 0.5 * h * v), v + 0.5 * h * a1
        a2, _ = self._accel(q2, v2, net, stuck, slip, False)
        q3, v3 = self._int(q, 0.5 * h * v2), v + 0.5 * h * a2
        a3, _ = self._accel(q3, v3, net, stuck, slip, False)
        q4, v4 = self._int(q, h * v3), v + h * a3
        a4, _ = self._accel(q4, v4, net, stuck, slip, False)
        qn = self._int(q, (h / 6.0) * (v + 2.0 * v2 + 2.0 * v3 + v4))
        vn = v + (h / 6.0) * (a1 + 2.0 * a2 + 2.0 * a3 + a4)
        vn[vn * slip < 0] = 0.0
        return qn, vn


def _grid(duration, dt, substeps) -> tuple[int, float, int]:
    try:
        T = finite_scalar(duration, "duration [s]", low=0.0, strict_low=True)
        dt = finite_scalar(dt, "dt [s]", low=0.0, strict_low=True)
    except InvalidInputError as exc:
        raise SimulationError(exc.message, **exc.context) from exc
    if int(substeps) != substeps or substeps < 1:
        raise SimulationError(f"substeps must be a positive integer, got {substeps!r}")
    N = round(T / dt)
    if N < 1 or abs(N * dt - T) > 1e-9 * max(T, 1.0):
        raise SimulationError(
            f"the control period dt = {dt} s does not divide the horizon {T} s",
            value=(T, dt),
        )
    return N, dt, int(substeps)


def simulate(
    plant,
    controller: ComputedTorque,
    trajectory,
    *,
    duration: float,
    dt: float = 1e-3,
    substeps: int = 1,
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
        plant: True :class:`~rbctrl.model.Robot` (same joints as the controller's model).
        controller: :class:`ComputedTorque` built on the identified model.
        trajectory: Object with ``sample(t) -> (q_d, qd_d, qdd_d)``.
        duration: Horizon T [s]; ``dt`` must divide it.
        dt: Control period [s] (ZOH). substeps: RK4 steps per control period.
        q0, v0: Initial state (default: the reference at t = 0).
        disturbance: τ_d — callable t(N,) → (N, nv) [N·m], constant (nv,) or None.
        noise: :class:`SensorNoise` or None (no noise). seed: Seed of the noise.
        friction: ``"stick_slip"`` or ``"sign"`` (see module docstring).
        v_eps: Stiction velocity band of the plant [rad/s].
        max_speed: |θ̇| above this [rad/s] (or non-finite state) raises DivergenceError.
        fast: Use the unrolled scalar loop for two-joint arms (same numbers, faster).

    Raises:
        SimulationError: Bad horizon/period, oversized request, mismatched robots.
        InvalidInputError: Non-finite or mis-shaped reference, gains, state or noise.
        DivergenceError: The state diverged (``time`` [s], ``state``).
    """
    N, dt, sub = _grid(duration, dt, substeps)
    nq, nv = plant.nq, plant.nv
    hat = controller.robot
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
    q = Qd[0].copy() if q0 is None else as_vector(q0, nq, "q0").copy()
    v = Vd[0].copy() if v0 is None else as_vector(v0, nv, "v0").copy()
    rng = np.random.default_rng(seed)
    if noise is not None and (noise.sigma_q > 0 or noise.sigma_v > 0):
        sig = np.concatenate([np.full(nv, noise.sigma_q), np.full(nv, noise.sigma_v)])
        NX = rng.standard_normal((N + 1, 2 * nv)) * sig
    else:
        NX = None
    pl = _Plant(plant, friction, v_eps)
    args = (pl, controller, q, v, Qd, Vd, Ad, TD, NX, dt, sub, max_speed)
    if fast and nq == nv == 2:
        Q, V, TAU = _run_two_joint(*args)
    else:
        Q, V, TAU = _run_generic(*args)
    if nq == nv:
        E = Qd - Q
    else:
        E = np.array([plant.difference(a, b) for a, b in zip(Q, Qd)])
    res = dict(t=t, q=Q, v=V, q_ref=Qd, v_ref=Vd, a_ref=Ad, tau=TAU, tau_d=TD, e=E, ed=Vd - V)
    for arr in res.values():
        arr.setflags(write=False)
    meta = {"friction": friction, "substeps": sub, "noise": noise is not None and NX is not None}
    return SimulationResult(**res, controller=controller.name, dt=dt, meta=meta)


def _diverged(k, dt, q, v, max_speed):
    if not (np.all(np.isfinite(q)) and np.all(np.abs(v) <= max_speed)):
        raise DivergenceError(
            f"simulation diverged at t = {k * dt:.4g} s (|q̇| = {np.max(np.abs(v)):.3g} rad/s)",
            time=k * dt,
            state=np.concatenate([q, v]),
        )


def _run_generic(pl, ctrl, q, v, Qd, Vd, Ad, TD, NX, dt, sub, max_speed):
    """Reference implementation of the control loop (numpy, any n)."""
    N = Qd.shape[0] - 1
    n = v.size
    Q, V, TAU = np.empty((N + 1, q.size)), np.empty((N + 1, n)), np.empty((N + 1, n))
    Kp, Kd = np.array(ctrl.Kp), np.array(ctrl.Kd)
    h = dt / sub
    diff = None if q.size == n else ctrl.robot.model
    Q[0], V[0] = q, v
    for k in range(N + 1):
        if NX is None:
            qm, vm = q, v
        else:
            qm = q + NX[k, :n] if diff is None else pin.integrate(diff, q, NX[k, :n])
            vm = v + NX[k, n:]
        e = Qd[k] - qm if diff is None else pin.difference(diff, qm, Qd[k])
        a_cmd = Ad[k] + Kp @ e + Kd @ (Vd[k] - vm)
        tau = ctrl.torque_from_command(qm, vm, a_cmd)
        TAU[k] = tau
        if k == N:
            break
        net = tau - TD[k]
        for _ in range(sub):
            q, v = pl.step(q, v, net, h)
        Q[k + 1], V[k + 1] = q, v
        if k % 64 == 63:
            _diverged(k + 1, dt, q, v, max_speed)
    _diverged(N, dt, q, v, max_speed)
    return Q, V, TAU


def _sgn(x: float) -> float:
    return 1.0 if x > 0.0 else (-1.0 if x < 0.0 else 0.0)


def _run_two_joint(pl, ctrl, q, v, Qd, Vd, Ad, TD, NX, dt, sub, max_speed):
    """The loop of :func:`_run_generic` unrolled in Python floats for n = 2.

    Same law, same plant and the same order of operations; small numpy arrays cost about
    a microsecond per operation, which here would dominate the Pinocchio calls.
    """
    aba, rnea = pin.aba, pin.rnea
    m, d = pl.m, pl.d
    hat = ctrl.robot
    mh, dh = hat.model, ctrl._data
    (k00, k01, k02, k03), (k10, k11, k12, k13) = ctrl.K.tolist()
    fvh0, fvh1 = hat.viscous.tolist()
    fch0, fch1 = hat.coulomb.tolist()
    lim0, lim1 = hat.effort_limit.tolist()
    sat, ceps = ctrl.saturate, ctrl.v_eps
    fv0, fv1 = pl.Fv.tolist()
    fc0, fc1 = pl.Fc.tolist()
    stick, peps = pl.stick, pl.v_eps
    Qdl, Vdl, Adl, TDl = Qd.tolist(), Vd.tolist(), Ad.tolist(), TD.tolist()
    NXl = None if NX is None else NX.tolist()
    N = len(Qdl) - 1
    h = dt / sub
    h2, h6 = 0.5 * h, h / 6.0
    X, W, T = np.zeros(2), np.zeros(2), np.zeros(2)
    q0, q1 = q.tolist()
    v0, v1 = v.tolist()
    Ql, Vl, TAUl = [(q0, q1)], [(v0, v1)], []
    for k in range(N + 1):
        if NXl is None:
            qm0, qm1, vm0, vm1 = q0, q1, v0, v1
        else:
            n0, n1, n2, n3 = NXl[k]
            qm0, qm1, vm0, vm1 = q0 + n0, q1 + n1, v0 + n2, v1 + n3
        qd0, qd1 = Qdl[k]
        vd0, vd1 = Vdl[k]
        ad0, ad1 = Adl[k]
        e0, e1, f0, f1 = qd0 - qm0, qd1 - qm1, vd0 - vm0, vd1 - vm1
        c0 = ad0 + ((k00 * e0 + k01 * e1) + (k02 * f0 + k03 * f1))
        c1 = ad1 + ((k10 * e0 + k11 * e1) + (k12 * f0 + k13 * f1))
        X[0], X[1], W[0], W[1], T[0], T[1] = qm0, qm1, vm0, vm1, c0, c1
        t0, t1 = rnea(mh, dh, X, W, T).tolist()
        s0 = _sgn(vm0) if abs(vm0) > ceps else _sgn(c0)
        s1 = _sgn(vm1) if abs(vm1) > ceps else _sgn(c1)
        t0 += fvh0 * vm0 + fch0 * s0
        t1 += fvh1 * vm1 + fch1 * s1
        if sat:
            t0 = min(max(t0, -lim0), lim0)
            t1 = min(max(t1, -lim1), lim1)
        TAUl.append((t0, t1))
        if k == N:
            break
        d0, d1 = TDl[k]
        n0, n1 = t0 - d0, t1 - d1
        for _ in range(sub):
            if stick and (abs(v0) <= peps or abs(v1) <= peps):
                qa, net = np.array([q0, q1]), np.array([n0, n1])
                cand = np.array([abs(v0) <= peps, abs(v1) <= peps])
                va, stuck, sg = pl.stick_check(qa, np.array([v0, v1]), net, cand)
                if stuck.any():
                    qn, vn = pl._constrained(qa, va, net, h, stuck, sg)
                    q0, q1 = qn.tolist()
                    v0, v1 = vn.tolist()
                    continue
                v0, v1 = va.tolist()
                g0, g1 = sg.tolist()
            else:
                g0, g1 = _sgn(v0), _sgn(v1)
            u0, u1 = n0 - fc0 * g0, n1 - fc1 * g1
            X[0], X[1], W[0], W[1], T[0], T[1] = q0, q1, v0, v1, u0 - fv0 * v0, u1 - fv1 * v1
            a0, a1 = aba(m, d, X, W, T).tolist()
            x0, x1, w0, w1 = q0 + h2 * v0, q1 + h2 * v1, v0 + h2 * a0, v1 + h2 * a1
            X[0], X[1], W[0], W[1], T[0], T[1] = x0, x1, w0, w1, u0 - fv0 * w0, u1 - fv1 * w1
            b0, b1 = aba(m, d, X, W, T).tolist()
            y0, y1, z0, z1 = q0 + h2 * w0, q1 + h2 * w1, v0 + h2 * b0, v1 + h2 * b1
            X[0], X[1], W[0], W[1], T[0], T[1] = y0, y1, z0, z1, u0 - fv0 * z0, u1 - fv1 * z1
            c0, c1 = aba(m, d, X, W, T).tolist()
            x0, x1, r0, r1 = q0 + h * z0, q1 + h * z1, v0 + h * c0, v1 + h * c1
            X[0], X[1], W[0], W[1], T[0], T[1] = x0, x1, r0, r1, u0 - fv0 * r0, u1 - fv1 * r1
            p0, p1 = aba(m, d, X, W, T).tolist()
            q0 += h6 * (((v0 + 2.0 * w0) + 2.0 * z0) + r0)
            q1 += h6 * (((v1 + 2.0 * w1) + 2.0 * z1) + r1)
            v0 += h6 * (((a0 + 2.0 * b0) + 2.0 * c0) + p0)
            v1 += h6 * (((a1 + 2.0 * b1) + 2.0 * c1) + p1)
            if stick:
                if v0 * g0 < 0.0:
                    v0 = 0.0
                if v1 * g1 < 0.0:
                    v1 = 0.0
        Ql.append((q0, q1))
        Vl.append((v0, v1))
        if k % 64 == 63 and not (abs(v0) <= max_speed and abs(v1) <= max_speed):
            _diverged(k + 1, dt, np.array(Ql[-1]), np.array(Vl[-1]), max_speed)
    _diverged(N, dt, np.array(Ql[-1]), np.array(Vl[-1]), max_speed)
    return np.array(Ql), np.array(Vl), np.array(TAUl)


def benchmark_simulation(duration: float = 10.0, dt: float = 1e-3, repeats: int = 3) -> dict:
    """Speed of the RR closed loop (paper's K, circle, 1 kHz, RK4, one core).

    Returns:
        ``sim_rr_realtime_factor`` (simulated seconds per wall second, best of
        ``repeats``), ``pinocchio_floor_ratio`` (wall time over the time of the same
        Pinocchio calls alone: 4 ABA + 1 RNEA per tick), and the raw timings [s].
    """
    from .model import Robot
    from .paper import PAPER_K
    from .trajectories import Circle, circle_trajectory, planar_rr

    robot = Robot.from_name("rr_planar")
    arm = planar_rr(robot)
    circle = Circle(arm.origin + 0.3 * arm.axis1, arm.axis1, arm.axis2, 0.1, 4.0)
    traj = circle_trajectory(robot, circle)
    ctrl = ComputedTorque(robot, PAPER_K, name="paper")
    wall = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        simulate(robot, ctrl, traj, duration=duration, dt=dt)
        wall = min(wall, time.perf_counter() - t0)
    n_ticks = round(duration / dt)
    m, d = robot.model, robot.model.createData()
    q, v, x = np.array([0.1, 0.2]), np.array([0.3, 0.4]), np.array([0.5, 0.6])
    floor = math.inf
    for _ in range(repeats):
        t0 = time.perf_counter()
        for _ in range(n_ticks):
            pin.rnea(m, d, q, v, x)
            pin.aba(m, d, q, v, x)
            pin.aba(m, d, q, v, x)
            pin.aba(m, d, q, v, x)
            pin.aba(m, d, q, v, x)
        floor = min(floor, time.perf_counter() - t0)
    return {
        "sim_rr_realtime_factor": duration / wall,
        "pinocchio_floor_ratio": wall / floor,
        "sim_rr_wall_s": wall,
        "pinocchio_floor_s": floor,
        "ticks": n_ticks,
        "dt_s": dt,
    }
