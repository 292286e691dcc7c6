"""The zero-order-hold control loop of :func:`rbctrl.simulation.simulator.simulate`.

Every control tick k (period ``dt`` [s]) the law is evaluated once on the measurement
(θ + n_θ, θ̇ + n_θ̇): ë_cmd = θ̈ᵈ + K_p e + K_d ė with e = θᵈ ⊖ θ_m, ė = θ̇ᵈ − θ̇_m
(u = −K x, x = [e; ė]), τ = computed torque (Eq. (10)); τ − τ_d is then held over the
tick, which the :class:`~rbctrl.simulation.plant.Plant` integrates in ``sub`` RK4 steps.

:func:`run_generic` is the numpy reference for any n; :func:`run_two_joint` is the same
loop unrolled in Python floats for n = 2 (same operations in the same order).

Both loops take ``(pl, ctrl, q, v, Qd, Vd, Ad, TD, NX, dt, sub, max_speed)``: the plant,
the :class:`~rbctrl.control.controller.ComputedTorque`, the initial state, the reference rows
(N + 1, ·), the disturbance rows (N + 1, nv) [N·m], the noise rows (N + 1, 2 nv) or
None, the control period [s], the RK4 steps per tick and the divergence bound [rad/s];
both return the (N + 1)-row arrays (θ, θ̇, τ).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from rbctrl.errors import DivergenceError

__all__ = ["check_divergence", "run_generic", "run_two_joint"]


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


def _sgn(x: float) -> float:
    return 1.0 if x > 0.0 else (-1.0 if x < 0.0 else 0.0)


def run_two_joint(pl, ctrl, q, v, Qd, Vd, Ad, TD, NX, dt, sub, max_speed):
    """The loop of :func:`run_generic` unrolled in Python floats for n = 2.

    Same law, same plant and the same order of operations; small numpy arrays cost about
    a microsecond per operation, which here would dominate the Pinocchio calls.
    """
    aba, rnea = pin.aba, pin.rnea
    m, d = pl.m, pl.d
    hat = ctrl.robot
    mh = hat.model
    dh = mh.createData()  # RNEA's workspace; rnea overwrites it, so a fresh one is exact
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
                    qn, vn = pl.constrained_step(qa, va, net, h, stuck, sg)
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
            check_divergence(k + 1, dt, np.array(Ql[-1]), np.array(Vl[-1]), max_speed)
    check_divergence(N, dt, np.array(Ql[-1]), np.array(Vl[-1]), max_speed)
    return np.array(Ql), np.array(Vl), np.array(TAUl)
