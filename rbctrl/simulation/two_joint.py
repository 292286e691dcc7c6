"""The control loop of :func:`rbctrl.simulation.loop.run_generic` unrolled in floats for n = 2.

Same law, same plant (:class:`~rbctrl.simulation.plant.Plant`: RK4, frozen Coulomb signs,
the stick-slip check) and the same floating-point operations in the same order, except the
law's reference part r = θ̈ᵈ + K_p θᵈ + K_d θ̇ᵈ, taken for the whole time grid in one product
(ë_cmd = r − (K_p θ_m + K_d θ̇_m) per tick): the numbers equal the numpy reference's to
rounding (1e-12 in the tests). Small numpy arrays cost about a microsecond per operation, more
than Pinocchio's ABA of a two-joint arm; here every quantity is a Python float and the only
arrays are the three buffers handed to Pinocchio and the output buffer. What is left per tick
(five Pinocchio calls on a free step) is the RK4 and law arithmetic, about 480 bytecodes.

The static-friction check of the plant for two joints. The candidates (|θ̇_i| ≤ v_eps) are
stopped and held; the torque static friction must supply is λ = τ − τ_d − RNEA(θ, θ̇, a)
with a = 0 on the held set S and, when one joint f is free,
a_f = (τ_f − τ_d,f − F_v,f θ̇_f − F_c,f s_f − b_f) / M_ff (the free row of M a = τ − b,
b = RNEA(θ, θ̇, 0), M = CRBA(θ)). The held joint with the largest |λ_i| − F_c,i > 0 is released
with s_i = sign λ_i and the check repeated (:meth:`Plant.stick_check`).
"""

from __future__ import annotations

import itertools
import struct

import numpy as np
import pinocchio as pin

from rbctrl.simulation.loop import check_divergence

__all__ = ["run_two_joint"]

_NINF = -float("inf")


def run_two_joint(pl, ctrl, q, v, Qd, Vd, Ad, TD, NX, dt, sub, max_speed):
    """The loop of :func:`~rbctrl.simulation.loop.run_generic` for n = 2, in Python floats."""
    aba, rnea, crba = pin.aba, pin.rnea, pin.crba
    m, d = pl.m, pl.d
    hat = ctrl.robot
    mh = hat.model
    dh = mh.createData()  # RNEA's workspace; rnea overwrites it, so a fresh one is exact
    (k00, k01, k02, k03), (k10, k11, k12, k13) = ctrl.K.tolist()
    fvh0, fvh1 = hat.viscous.tolist()
    fch0, fch1 = hat.coulomb.tolist()
    lim0, lim1 = hat.effort_limit.tolist()
    nfch0, nfch1, zfch0, zfch1 = -fch0, -fch1, 0.0 * fch0, 0.0 * fch1
    sat, ceps = ctrl.saturate, ctrl.v_eps
    nceps = -ceps
    fv0, fv1 = pl.Fv.tolist()
    fc0, fc1 = pl.Fc.tolist()
    stick, peps = pl.stick, pl.v_eps
    npeps = -peps
    # The law's reference part r = θ̈ᵈ + K_p θᵈ + K_d θ̇ᵈ for the whole grid in one product,
    # so that a tick computes ë_cmd = r − (K_p θ_m + K_d θ̇_m); with τ_d one row per tick.
    R = Ad + Qd @ ctrl.Kp.T + Vd @ ctrl.Kd.T
    if TD.any():
        it = iter(np.concatenate([R, TD], axis=1).ravel().tolist())
        rows = zip(it, it, it, it)
    else:  # no disturbance: τ − 0.0 is τ exactly
        it, zero = iter(R.ravel().tolist()), itertools.repeat(0.0)
        rows = zip(it, it, zero, zero)
    NXl = None if NX is None else NX.tolist()
    N = Qd.shape[0] - 1
    subs = range(sub)
    h = dt / sub
    h2, h6 = 0.5 * h, h / 6.0
    # θ, θ̇ and the third argument of a Pinocchio call are views of one buffer, filled by a
    # single struct.pack_into (six numpy item assignments cost three times as much).
    buf = bytearray(48)
    XWT = np.frombuffer(buf, dtype=np.float64)  # no closure over buf (a cell costs per use)
    X, W, T = XWT[0:2], XWT[2:4], XWT[4:6]
    put = struct.Struct("6d").pack_into
    put2 = struct.Struct("2d").pack_into  # the third argument alone (offset 32)
    Z = np.zeros(2)
    q0, q1 = q.tolist()
    v0, v1 = v.tolist()
    start = (q0, q1, v0, v1)
    # per tick τ_k, θ_k+1, θ̇_k+1 packed into one preallocated buffer (no Python object kept per
    # tick, so no garbage collection either; numpy reads the buffer without a copy)
    out = bytearray(48 * N)
    for k, (r0, r1, d0, d1) in enumerate(rows):
        if NXl is None:
            qm0 = q0
            qm1 = q1
            vm0 = v0
            vm1 = v1
        else:
            n0, n1, n2, n3 = NXl[k]
            qm0 = q0 + n0
            qm1 = q1 + n1
            vm0 = v0 + n2
            vm1 = v1 + n3
        c0 = r0 - ((k00 * qm0 + k01 * qm1) + (k02 * vm0 + k03 * vm1))
        c1 = r1 - ((k10 * qm0 + k11 * qm1) + (k12 * vm0 + k13 * vm1))
        put(buf, 0, qm0, qm1, vm0, vm1, c0, c1)
        t0, t1 = rnea(mh, dh, X, W, T).tolist()
        # f̂ = F_v θ̇ + F_c sgn: the sign of θ̇ outside the band |θ̇| ≤ ε, of ë_cmd inside it
        if vm0 > ceps:
            t0 += fvh0 * vm0 + fch0
        elif vm0 < nceps:
            t0 += fvh0 * vm0 + nfch0
        else:
            t0 += fvh0 * vm0 + (fch0 if c0 > 0.0 else (nfch0 if c0 < 0.0 else zfch0))
        if vm1 > ceps:
            t1 += fvh1 * vm1 + fch1
        elif vm1 < nceps:
            t1 += fvh1 * vm1 + nfch1
        else:
            t1 += fvh1 * vm1 + (fch1 if c1 > 0.0 else (nfch1 if c1 < 0.0 else zfch1))
        if sat:
            t0 = min(max(t0, -lim0), lim0)
            t1 = min(max(t1, -lim1), lim1)
        if k == N:
            break
        n0, n1 = t0 - d0, t1 - d1
        for _ in subs:
            if stick and (npeps <= v0 <= peps or npeps <= v1 <= peps):
                h0 = npeps <= v0 <= peps  # |θ̇| ≤ ε without a call to abs
                h1 = npeps <= v1 <= peps
                # Static-friction check (Plant.stick_check): candidates stopped and held.
                if h0:
                    v0, g0 = 0.0, 0.0
                else:
                    g0 = 1.0 if v0 > 0.0 else (-1.0 if v0 < 0.0 else 0.0)
                if h1:
                    v1, g1 = 0.0, 0.0
                else:
                    g1 = 1.0 if v1 > 0.0 else (-1.0 if v1 < 0.0 else 0.0)
                put(buf, 0, q0, q1, v0, v1, 0.0, 0.0)  # θ̇ with the candidates stopped
                while True:
                    if h0 and h1:
                        l0, l1 = rnea(m, d, X, Z, Z).tolist()
                    else:
                        M = crba(m, d, X)
                        b0, b1 = rnea(m, d, X, W, Z).tolist()
                        if h0:
                            put2(buf, 32, 0.0, (((n1 - fv1 * v1) - fc1 * g1) - b1) / M.item(1, 1))
                        else:
                            put2(buf, 32, (((n0 - fv0 * v0) - fc0 * g0) - b0) / M.item(0, 0), 0.0)
                        l0, l1 = rnea(m, d, X, W, T).tolist()
                    l0, l1 = n0 - l0, n1 - l1
                    x0 = abs(l0) - fc0 if h0 else _NINF
                    x1 = abs(l1) - fc1 if h1 else _NINF
                    if x0 >= x1:
                        if x0 <= 0.0:
                            break
                        h0, g0 = False, (1.0 if l0 > 0.0 else (-1.0 if l0 < 0.0 else 0.0))
                    else:
                        if x1 <= 0.0:
                            break
                        h1, g1 = False, (1.0 if l1 > 0.0 else (-1.0 if l1 < 0.0 else 0.0))
                    if not (h0 or h1):
                        break
                if h0 and h1:
                    continue  # both held: θ and θ̇ = 0 stay
                if h0 or h1:
                    held = 0 if h0 else 1
                    # RK4 of the free joint j, the other held (Plant.constrained_step).
                    j = 1 - held
                    fvj, fcj, gj = (fv0, fc0, g0) if j == 0 else (fv1, fc1, g1)
                    nj = n0 if j == 0 else n1
                    qj, vj = (q0, v0) if j == 0 else (q1, v1)
                    X[held] = q0 if held == 0 else q1
                    W[held] = 0.0
                    X[j], W[j] = qj, vj
                    M = crba(m, d, X)
                    aj = (((nj - fvj * vj) - fcj * gj) - rnea(m, d, X, W, Z).item(j)) / M.item(j, j)
                    x, w = qj + h2 * vj, vj + h2 * aj
                    X[j], W[j] = x, w
                    M = crba(m, d, X)
                    bj = (((nj - fvj * w) - fcj * gj) - rnea(m, d, X, W, Z).item(j)) / M.item(j, j)
                    y, z = qj + h2 * w, vj + h2 * bj
                    X[j], W[j] = y, z
                    M = crba(m, d, X)
                    cj = (((nj - fvj * z) - fcj * gj) - rnea(m, d, X, W, Z).item(j)) / M.item(j, j)
                    x, r = qj + h * z, vj + h * cj
                    X[j], W[j] = x, r
                    M = crba(m, d, X)
                    pj = (((nj - fvj * r) - fcj * gj) - rnea(m, d, X, W, Z).item(j)) / M.item(j, j)
                    qj += h6 * (((vj + 2.0 * w) + 2.0 * z) + r)
                    vj += h6 * (((aj + 2.0 * bj) + 2.0 * cj) + pj)
                    if vj * gj < 0.0:
                        vj = 0.0
                    if j == 0:
                        q0, v0, v1 = qj, vj, 0.0
                    else:
                        q1, v1, v0 = qj, vj, 0.0
                    continue
            else:
                g0 = 1.0 if v0 > 0.0 else (-1.0 if v0 < 0.0 else 0.0)
                g1 = 1.0 if v1 > 0.0 else (-1.0 if v1 < 0.0 else 0.0)
            u0, u1 = n0 - fc0 * g0, n1 - fc1 * g1
            put(buf, 0, q0, q1, v0, v1, u0 - fv0 * v0, u1 - fv1 * v1)
            # the stage's θ goes straight into the buffer; θ̇ is kept for the final sum
            a0, a1 = aba(m, d, X, W, T).tolist()
            w0 = v0 + h2 * a0
            w1 = v1 + h2 * a1
            put(buf, 0, q0 + h2 * v0, q1 + h2 * v1, w0, w1, u0 - fv0 * w0, u1 - fv1 * w1)
            b0, b1 = aba(m, d, X, W, T).tolist()
            z0 = v0 + h2 * b0
            z1 = v1 + h2 * b1
            put(buf, 0, q0 + h2 * w0, q1 + h2 * w1, z0, z1, u0 - fv0 * z0, u1 - fv1 * z1)
            c0, c1 = aba(m, d, X, W, T).tolist()
            r0 = v0 + h * c0
            r1 = v1 + h * c1
            put(buf, 0, q0 + h * z0, q1 + h * z1, r0, r1, u0 - fv0 * r0, u1 - fv1 * r1)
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
        put(out, 48 * k, t0, t1, q0, q1, v0, v1)
        if k % 64 == 63 and not (abs(v0) <= max_speed and abs(v1) <= max_speed):
            check_divergence(k + 1, dt, np.array([q0, q1]), np.array([v0, v1]), max_speed)
    check_divergence(N, dt, np.array([q0, q1]), np.array([v0, v1]), max_speed)
    ticks = np.frombuffer(out, np.float64).reshape(N, 6)
    Q, V, TAU = np.empty((N + 1, 2)), np.empty((N + 1, 2)), np.empty((N + 1, 2))
    Q[0], V[0], TAU[N] = start[:2], start[2:], (t0, t1)
    Q[1:], V[1:], TAU[:N] = ticks[:, 2:4], ticks[:, 4:6], ticks[:, 0:2]
    return Q, V, TAU
