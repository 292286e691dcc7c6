"""The zero-order-hold control loop of :func:`rbctrl.simulation.simulator.simulate`.

Every control tick k (period ``dt`` [s]) the law is evaluated once on the measurement
(θ + n_θ, θ̇ + n_θ̇): ë_cmd = θ̈ᵈ + K_p e + K_d ė with e = θᵈ ⊖ θ_m, ė = θ̇ᵈ − θ̇_m
(u = −K x, x = [e; ė]), τ = computed torque (Eq. (10)); τ − τ_d is then held over the
tick, which the :class:`~rbctrl.simulation.plant.Plant` integrates in ``sub`` RK4 steps.

:func:`run_generic` is the numpy reference for any n;
:func:`rbctrl.simulation.two_joint.run_two_joint` is the same loop unrolled in Python floats
for n = 2 (same operations in the same order).

Both loops take ``(pl, ctrl, q, v, Qd, Vd, Ad, TD, NX, dt, sub, max_speed)``: the plant,
the :class:`~rbctrl.control.controller.ComputedTorque`, the initial state, the reference rows
(N + 1, ·), the disturbance rows (N + 1, nv) [N·m], the noise rows (N + 1, 2 nv) or
None, the control period [s], the RK4 steps per tick and the divergence bound [rad/s];
both return the (N + 1)-row arrays (θ, θ̇, τ).
"""

from __future__ import annotations

import struct

import numpy as np
import pinocchio as pin

from rbctrl.errors import DivergenceError

__all__ = ["check_divergence", "run_euclidean", "run_generic"]


def check_divergence(k, dt, q, v, max_speed):
    """Raise DivergenceError at tick k if q is non-finite or some |q̇_i| > max_speed [rad/s]."""
    if not (np.all(np.isfinite(q)) and np.all(np.abs(v) <= max_speed)):
        raise DivergenceError(
            f"simulation diverged at t = {k * dt:.4g} s (|q̇| = {np.max(np.abs(v)):.3g} rad/s)",
            time=k * dt,
            state=np.concatenate([q, v]),
        )


def run_generic(pl, ctrl, q, v, Qd, Vd, Ad, TD, NX, dt, sub, max_speed):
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
            check_divergence(k + 1, dt, q, v, max_speed)
    check_divergence(N, dt, q, v, max_speed)
    return Q, V, TAU


def run_euclidean(pl, ctrl, q, v, Qd, Vd, Ad, TD, NX, dt, sub, max_speed):
    """:func:`run_generic` for arms with θ̇ = dθ/dt (nq = nv), every tick in Python floats.

    For n ≈ 6 a numpy operation on an n-vector costs a microsecond, more than the operation on
    every joint in floats, and a tick has about sixty of them (the gain product K [θ_m; θ̇_m]
    stays one numpy call: n² products in floats cost more). The law's reference part
    r = θ̈ᵈ + K_p θᵈ + K_d θ̇ᵈ is taken for the whole grid in one product (ë_cmd = r − K_p θ_m −
    K_d θ̇_m per tick: the one reassociated operation); the law's friction and saturation and
    a plant step without stick candidates (:meth:`Plant._free
    <rbctrl.simulation.plant.Plant>`) are the reference's IEEE operations in the same order;
    a step with candidates is :meth:`Plant.step` itself. The numbers equal the reference's
    to rounding (1e-10 in the tests).
    """
    N = Qd.shape[0] - 1
    n = v.size
    rows = (Ad + Qd @ ctrl.Kp.T + Vd @ ctrl.Kd.T).tolist()
    TDl = TD.tolist()
    NXl = None if NX is None else NX.tolist()
    K = np.array(ctrl.K)
    hat = ctrl.robot
    mh, dh = hat.model, hat.model.createData()
    fvh, fch = hat.viscous.tolist(), hat.coulomb.tolist()
    lim, sat, ceps = hat.effort_limit.tolist(), ctrl.saturate, ctrl.v_eps
    h = dt / sub
    h2, h6 = 0.5 * h, h / 6.0
    m, d, stick, eps = pl.m, pl.d, pl.stick, pl.v_eps
    aba, rnea = pin.aba, pin.rnea
    Fv, Fc = pl.Fv.tolist(), pl.Fc.tolist()
    buf = bytearray(24 * n)  # θ, θ̇ and the third argument of a call: one pack fills all
    XWT = np.frombuffer(buf, dtype=np.float64)
    X, W, T = XWT[:n], XWT[n : 2 * n], XWT[2 * n :]
    put = struct.Struct(f"{3 * n}d").pack_into
    out = bytearray(24 * n * N)  # per tick τ_k, θ_k+1, θ̇_k+1
    ql, vl = q.tolist(), v.tolist()
    for k, r in enumerate(rows):
        if NXl is None:
            qm, vm = ql, vl
        else:
            qm = [x + y for x, y in zip(ql, NXl[k][:n])]
            vm = [x + y for x, y in zip(vl, NXl[k][n:])]
        a = [c - y for c, y in zip(r, K.dot(qm + vm).tolist())]  # one gemv: K [θ_m; θ̇_m]
        put(buf, 0, *qm, *vm, *a)
        tau = rnea(mh, dh, X, W, T).tolist()
        tau = [t + (fv * x + fc * (_sgn(x) if (x > ceps or x < -ceps) else _sgn(c)))
               for t, fv, fc, x, c in zip(tau, fvh, fch, vm, a)]  # fmt: skip
        if sat:
            tau = [min(max(t, -e), e) for t, e in zip(tau, lim)]
        if k == N:
            break
        net = [t - y for t, y in zip(tau, TDl[k])]
        for _ in range(sub):
            if stick and any(-eps <= x <= eps for x in vl):
                qa, va = pl.step(np.array(ql), np.array(vl), np.array(net), h)
                ql, vl = qa.tolist(), va.tolist()
                continue
            g = [_sgn(x) for x in vl]
            u = [y - c * s for y, c, s in zip(net, Fc, g)]
            put(buf, 0, *ql, *vl, *[y - f * x for y, f, x in zip(u, Fv, vl)])
            a1 = aba(m, d, X, W, T).tolist()
            v2 = [x + h2 * y for x, y in zip(vl, a1)]
            put(buf, 0, *[x + h2 * y for x, y in zip(ql, vl)], *v2,
                *[y - f * x for y, f, x in zip(u, Fv, v2)])  # fmt: skip
            a2 = aba(m, d, X, W, T).tolist()
            v3 = [x + h2 * y for x, y in zip(vl, a2)]
            put(buf, 0, *[x + h2 * y for x, y in zip(ql, v2)], *v3,
                *[y - f * x for y, f, x in zip(u, Fv, v3)])  # fmt: skip
            a3 = aba(m, d, X, W, T).tolist()
            v4 = [x + h * y for x, y in zip(vl, a3)]
            put(buf, 0, *[x + h * y for x, y in zip(ql, v3)], *v4,
                *[y - f * x for y, f, x in zip(u, Fv, v4)])  # fmt: skip
            a4 = aba(m, d, X, W, T).tolist()
            ql = [x + h6 * (((a + 2.0 * b) + 2.0 * c) + e)
                  for x, a, b, c, e in zip(ql, vl, v2, v3, v4)]  # fmt: skip
            vl = [x + h6 * (((a + 2.0 * b) + 2.0 * c) + e)
                  for x, a, b, c, e in zip(vl, a1, a2, a3, a4)]  # fmt: skip
            if stick:
                vl = [0.0 if x * s < 0.0 else x for x, s in zip(vl, g)]
        put(out, 24 * n * k, *tau, *ql, *vl)
        if k % 64 == 63 and not all(-max_speed <= x <= max_speed for x in vl):
            check_divergence(k + 1, dt, np.array(ql), np.array(vl), max_speed)
    check_divergence(N, dt, np.array(ql), np.array(vl), max_speed)
    ticks = np.frombuffer(out, np.float64).reshape(N, 3 * n)
    Q, V, TAU = np.empty((N + 1, n)), np.empty((N + 1, n)), np.empty((N + 1, n))
    Q[0], V[0], TAU[N] = q, v, tau
    Q[1:], V[1:], TAU[:N] = ticks[:, n : 2 * n], ticks[:, 2 * n :], ticks[:, :n]
    return Q, V, TAU


def _sgn(x: float) -> float:
    return 1.0 if x > 0.0 else (-1.0 if x < 0.0 else 0.0)
