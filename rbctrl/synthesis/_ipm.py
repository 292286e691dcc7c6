# ruff: noqa: B023  (the closures are called within the iteration that defines them)
"""A primal-dual interior point method for structured LMI programs (private).

Standard form of SDPT3 (Toh, Todd & Tütüncü 1999): the program ``min cᵀx, F_b(x) ⪯ 0`` of
:class:`rbctrl.synthesis._sdp.LmiProgram` is the dual ``max bᵀy, S_b = C_b − Σ_k y_k A_bk ⪰ 0`` with
y = x, b = −c, A_bk = F_bk, C_b = −F_b0, of the primal ``min Σ⟨C_b, X_b⟩, Σ_b⟨A_bk, X_b⟩ =
b_k, X_b ⪰ 0``. Infeasible path following with the Nesterov–Todd direction and Mehrotra's
predictor–corrector (Todd, Toh & Tütüncü 1998): with the NT scaling W = GGᵀ (WSW = X,
G⁻¹XG⁻ᵀ = GᵀSG = V diagonal) the symmetrised complementarity is
:math:`V∘(ΔX̃ + ΔS̃) = σμI − V^2 − ΔX̃_a∘ΔS̃_a`, a∘b = (ab + ba)/2, and Δy solves the normal
equations :math:`M Δy = r`, :math:`M_{kl} = \\sum_b ⟨A_{bk}, W_b A_{bl} W_b⟩`.

The cost is in M. Every block is given as a sum of terms
:math:`\\mathrm{sym}(L_t (X_t ⊗ I_q) R_t^T)` of matrix variables X_t (sym(Y) = Y + Yᵀ), and
for elementary matrices E_ab, E_ce of two terms' variables

.. math::
    ⟨\\mathrm{sym}(L E_{ab} R^T), W\\,\\mathrm{sym}(L' E_{ce} R'^T) W⟩
    = 2\\,[(L^TWL')_{ac}(R'^TWR)_{eb} + (L^TWR')_{ae}(L'^TWR)_{cb}],

so M needs only products of d×(2n) matrices (Kronecker structure, as in LMI solvers for
control): O(d²n) per block instead of the O(n_x d³ + n_x² d²) of a generic Schur complement.
Blocks of one shape (e.g. the H∞ block of every vertex, or of every box corner of a hybrid
set, each corner with its own multipliers beside the shared W̃, Z̃, μ) are stacked and
handled in batched NumPy calls, few and large, which also keeps the BLAS thread pool busy
only on large work: the 16 corners of a 7-joint hybrid set are 5 groups, not 97 blocks.
"""

from __future__ import annotations

import time

import numpy as np
import scipy.linalg as sla
import scipy.sparse as sp

from rbctrl.synthesis._block_store import sparse_rows

__all__ = ["ipm"]

#: The primal residual may stall above ``tol`` once the gap has closed (ill-conditioned X
#: near the optimum, as for the 64-vertex RR box: 3e-8); y, the point we use, is then
#: feasible and optimal, so "optimal" asks ‖b − A(X)‖ ≤ PINF_FACTOR·tol only.
PINF_FACTOR = 1e3
#: A dual-feasible iterate with a relative gap below this is returned as "inaccurate".
INACCURATE_GAP = 1e-6
#: "infeasible" once the iterates X prove that no x with ‖x‖ ≤ INFEASIBLE_RADIUS
#: satisfies the LMIs (Farkas certificate, see :func:`ipm`). The programs of
#: :mod:`rbctrl.synthesis._program` are scaled so that their solutions have ‖x‖ of order 1–10
#: (measured: RR box 2.0, n = 7 5.4, RR with α = 10 and ‖K‖₂ ≤ 1e4 about 1e2); round-off
#: limits what X can prove: the ray of an infeasible program stalls at radii 1e7–1e8, and
#: the phase-one residual ‖b − 𝒜(X)‖ ≈ 3e-9 against s* ≈ 6e-4 proves about 2e5.
INFEASIBLE_RADIUS = 1e5


def _tr(a: np.ndarray) -> np.ndarray:
    return np.swapaxes(a, -1, -2)


class _Group:
    """Blocks with the same size and term shapes, their L_t, R_t stacked (private).

    A term's variable may differ between the members (e.g. the multipliers of each centre
    of a hybrid set, beside the shared W̃, Z̃, μ): pairs of terms whose variables are shared
    by every member are summed over the members in one product; the others are formed per
    member, batched, and added at each member's coordinates.
    """

    def __init__(self, prog, members: list[int], start: int, coords: dict) -> None:
        self.members = members
        self.g = len(members)
        self.d = prog.blocks[members[0]][0].shape[0]
        self.sl = slice(start, start + self.g * self.d * self.d)
        self.terms = []
        for t, (var, _, _, q) in enumerate(prog.terms[members[0]]):
            L = np.stack([prog.terms[i][t][1] for i in members])
            R = np.stack([prog.terms[i][t][2] for i in members])
            names = [prog.terms[i][t][0] for i in members]
            offs = np.array([coords[v][0] for v in names])
            self.terms.append((var, L, R, q, all(v == var for v in names), offs))

    def schur(self, G: np.ndarray, M: np.ndarray, coords: dict) -> None:
        """Add :math:`\\sum_b ⟨A_{bk}, W_b A_{bl} W_b⟩` (W_b = G_bG_bᵀ) to M in place."""
        GL = [_tr(G) @ L for _, L, _, _, _, _ in self.terms]
        GR = [_tr(G) @ R for _, _, R, _, _, _ in self.terms]
        g = self.g
        for i, (vi, _, _, qi, shi, offi) in enumerate(self.terms):
            ri, ci = GL[i].shape[2] // qi, GR[i].shape[2] // qi
            for j in range(i, len(self.terms)):
                vj, qj, shj, offj = self.terms[j][0], self.terms[j][3], *self.terms[j][4:]
                rj, cj = GL[j].shape[2] // qj, GR[j].shape[2] // qj
                P1 = (_tr(GL[i]) @ GL[j]).reshape(g, ri, qi, rj, qj)
                Q1 = (_tr(GR[j]) @ GR[i]).reshape(g, cj, qj, ci, qi)
                P2 = (_tr(GL[i]) @ GR[j]).reshape(g, ri, qi, cj, qj)
                Q2 = (_tr(GL[j]) @ GR[i]).reshape(g, rj, qj, ci, qi)
                (_, i1, i2, mi), (_, j1, j2, mj) = coords[vi], coords[vj]
                if shi and shj:  # summed over the members
                    # T1[a,b,c,e] = Σ_{g,s,t} P1[g,a,s,c,t] Q1[g,e,t,b,s]
                    T1 = P1.transpose(1, 3, 0, 2, 4).reshape(ri * rj, -1) @ Q1.transpose(
                        0, 4, 2, 3, 1
                    ).reshape(-1, ci * cj)
                    T1 = T1.reshape(ri, rj, ci, cj).transpose(0, 2, 1, 3)
                    # T2[a,b,c,e] = Σ_{g,s,t} P2[g,a,s,e,t] Q2[g,c,t,b,s]
                    T2 = P2.transpose(1, 3, 0, 2, 4).reshape(ri * cj, -1) @ Q2.transpose(
                        0, 4, 2, 3, 1
                    ).reshape(-1, ci * rj)
                    T2 = T2.reshape(ri, cj, ci, rj).transpose(0, 2, 3, 1)
                    el = 2.0 * (T1 + T2).reshape(ri * ci, rj * cj)
                    rows = el[i1] + mi[:, None] * el[i2]
                    blk = rows[:, j1] + rows[:, j2] * mj[None, :]
                    oi, oj = offi[0], offj[0]
                    M[oi : oi + len(i1), oj : oj + len(j1)] += blk
                    if i != j:
                        M[oj : oj + len(j1), oi : oi + len(i1)] += blk.T
                    continue
                # per member g: T1[g,a,b,c,e] = Σ_{s,t} P1[g,a,s,c,t] Q1[g,e,t,b,s]
                T1 = P1.transpose(0, 1, 3, 2, 4).reshape(g, ri * rj, qi * qj) @ Q1.transpose(
                    0, 4, 2, 3, 1
                ).reshape(g, qi * qj, ci * cj)
                T1 = T1.reshape(g, ri, rj, ci, cj).transpose(0, 1, 3, 2, 4)
                T2 = P2.transpose(0, 1, 3, 2, 4).reshape(g, ri * cj, qi * qj) @ Q2.transpose(
                    0, 4, 2, 3, 1
                ).reshape(g, qi * qj, ci * rj)
                T2 = T2.reshape(g, ri, cj, ci, rj).transpose(0, 1, 3, 4, 2)
                el = 2.0 * (T1 + T2).reshape(g, ri * ci, rj * cj)
                rows = el[:, i1] + mi[None, :, None] * el[:, i2]
                blk = rows[:, :, j1] + rows[:, :, j2] * mj[None, None, :]
                r_idx = offi[:, None, None] + np.arange(len(i1))[None, :, None]
                c_idx = offj[:, None, None] + np.arange(len(j1))[None, None, :]
                r_idx, c_idx = np.broadcast_arrays(r_idx, c_idx)
                np.add.at(M, (r_idx, c_idx), blk)
                if i != j:
                    np.add.at(M, (c_idx, r_idx), blk)


def _coords(prog) -> dict:
    """Per variable: offset and how its coordinates sum elementary entries (row-major)."""
    out = {}
    for name, (rows, cols), sym in prog.variables:
        off = prog.offsets[name][0]
        if sym:  # the order of LmiProgram's basis: upper triangle, column by column
            r = np.array([i for j in range(rows) for i in range(j + 1)])
            k = np.array([j for j in range(rows) for _ in range(j + 1)])
            out[name] = (off, r * cols + k, k * cols + r, (r != k).astype(float))
        else:
            i1 = np.arange(rows * cols)
            out[name] = (off, i1, i1, np.zeros(rows * cols))
    return out


def _max_step(V: np.ndarray, dT: np.ndarray) -> float:
    """Largest α with diag(V_b) + α dT_b ⪰ 0 for every b of a stack (dT symmetric)."""
    r = 1.0 / np.sqrt(V)
    lam = np.linalg.eigvalsh(dT * (r[:, :, None] * r[:, None, :]))[:, 0].min()
    return np.inf if lam >= 0 else -1.0 / lam


def _groups(prog, coords: dict) -> list[_Group]:
    """The blocks grouped by size and term shapes (each term's variable by its shape and
    symmetry, not its name: see :class:`_Group`), in order of first appearance."""
    if any(t is None for t in prog.terms):
        raise ValueError("the IPM needs every block in term form (LmiProgram.add_terms)")
    shapes = {name: (shape, sym) for name, shape, sym in prog.variables}
    keys: dict[tuple, list[int]] = {}
    for i, terms in enumerate(prog.terms):
        sig = (prog.blocks[i][0].shape[0],) + tuple(
            (shapes[v], L.shape, R.shape, q) for v, L, R, q in terms
        )
        keys.setdefault(sig, []).append(i)
    groups, start = [], 0
    for members in keys.values():
        groups.append(_Group(prog, members, start, coords))
        start = groups[-1].sl.stop
    return groups


def ipm(
    prog, c: np.ndarray, tol: float = 1e-8, max_iter: int = 60, time_limit: float = np.inf
) -> tuple[np.ndarray, str, int, dict]:
    """Minimise cᵀx over the program's LMIs.

    Status: "optimal" (relative gap and dual infeasibility below ``tol``, primal
    infeasibility below :data:`PINF_FACTOR`·tol), "inaccurate" (stopped early, but an
    iterate with dual infeasibility below tol and relative gap below
    :data:`INACCURATE_GAP` was met: that one is returned), else "max_iter", "diverged"
    (‖y‖ beyond 1e12), "numerical_error" or "infeasible".

    Infeasibility (Farkas): the primal iterates X_b ⪰ 0 give, for every x with
    F_b(x) ⪯ 0, i.e. S_b = C_b − Σ_k x_k A_bk ⪰ 0,
    :math:`0 \\le \\sum_b⟨S_b, X_b⟩ = ⟨C, X⟩ - x^T\\mathcal A(X)`, so
    :math:`‖x‖ \\ge -⟨C, X⟩/‖\\mathcal A(X)‖`. When an iterate has ⟨C, X⟩ < 0 and that
    radius exceeds :data:`INFEASIBLE_RADIUS`, no solution of moderate size exists (an
    infeasible program drives X along such a ray: the primal is unbounded below) and the
    status is "infeasible" and the radius is returned as ``info``.

    Returns:
        (x, status, iterations, info): info holds "radius", the radius of the Farkas
        certificate, when "infeasible"; when "optimal", "primal_obj" ⟨C, X⟩ and
        "primal_res" ‖b − 𝒜(X)‖ of the final X, from which, for every feasible x,
        :math:`b^Tx \\le ⟨C, X⟩ + ‖x‖\\,‖b - \\mathcal A(X)‖` (weak duality).
        ``time_limit`` [s] stops with status "time_limit".
    """
    t_start = time.perf_counter()
    nx = prog.nx
    b = -np.asarray(c, dtype=float)
    coords = _coords(prog)
    groups = _groups(prog, coords)
    order = [i for gr in groups for i in gr.members]
    Cv = np.concatenate([-prog.blocks[i][0].ravel() for i in order])
    A = sp.hstack([sparse_rows(prog.blocks[i][1]) for i in order]).tocsr()
    AT = A.T.tocsr()

    def split(v: np.ndarray) -> list[np.ndarray]:
        return [v[gr.sl].reshape(gr.g, gr.d, gr.d) for gr in groups]

    def flat(mats: list[np.ndarray]) -> np.ndarray:
        return np.concatenate([m.ravel() for m in mats])

    dmax = max(gr.d for gr in groups)
    anorm = float(np.abs(A.data).max()) if A.nnz else 1.0
    xi = max(10.0, np.sqrt(dmax), (1.0 + np.abs(b).max()) / (1.0 + anorm))
    et = max(10.0, np.sqrt(dmax), float(np.abs(Cv).max()) * dmax, anorm)
    X = [xi * np.broadcast_to(np.eye(gr.d), (gr.g, gr.d, gr.d)) for gr in groups]
    S = [et * np.broadcast_to(np.eye(gr.d), (gr.g, gr.d, gr.d)) for gr in groups]
    y = np.zeros(nx)
    nu = float(sum(gr.g * gr.d for gr in groups))
    normb, normC = 1.0 + np.linalg.norm(b), 1.0 + np.linalg.norm(Cv)
    status, it, best = "max_iter", 0, (np.inf, y)
    for it in range(max_iter + 1):
        xv, sv = flat(X), flat(S)
        Rp = b - A @ xv
        Rdv = Cv - sv - AT @ y
        gap = xv @ sv
        relgap = gap / (1.0 + abs(Cv @ xv) + abs(b @ y))
        pinf = np.linalg.norm(Rp) / normb
        dinf = np.linalg.norm(Rdv) / normC
        if dinf < tol and relgap < best[0]:
            best = (relgap, y.copy())
        if max(relgap, dinf) < tol and pinf < PINF_FACTOR * tol:
            status = "optimal"
            info = {"primal_obj": float(Cv @ xv), "primal_res": float(np.linalg.norm(Rp))}
            break
        cx = float(Cv @ xv)
        if cx < 0:
            radius = -cx / max(float(np.linalg.norm(A @ xv)), 1e-300)
            if radius > INFEASIBLE_RADIUS:
                return y, "infeasible", it, {"radius": radius}
        if time.perf_counter() - t_start > time_limit:
            status = "time_limit"
            break
        if it == max_iter:
            break
        if not np.all(np.isfinite(y)) or np.abs(y).max() > 1e12 * (1 + np.abs(c).max()):
            status = "diverged"
            break
        mu = gap / nu
        try:
            scal, M = [], np.zeros((nx, nx))
            for gr, x, s in zip(groups, X, S):
                Lx, Ls = np.linalg.cholesky(x), np.linalg.cholesky(s)
                Uu, sig, _ = np.linalg.svd(_tr(Lx) @ Ls)
                G = Lx @ (Uu / np.sqrt(sig)[:, None, :])
                Gi = (_tr(Uu) * np.sqrt(sig)[:, :, None]) @ np.linalg.inv(Lx)
                scal.append((G, Gi, sig))
                gr.schur(G, M, coords)
            M = 0.5 * (M + M.T)
            reg = 1e-15 * max(1.0, np.abs(np.diag(M)).max())
            # NumPy's potrf: SciPy's stalls for up to 0.5 s on a shared, busy 2-core machine
            Lm = np.linalg.cholesky(M + reg * np.eye(nx))
        except (np.linalg.LinAlgError, ValueError):
            status = "numerical_error"
            break
        WRW = [G @ (_tr(G) @ r @ G) @ _tr(G) for (G, _, _), r in zip(scal, split(Rdv))]
        base = Rp + A @ flat(WRW)

        def direction(T):
            Rc = flat([G @ t @ _tr(G) for (G, _, _), t in zip(scal, T)])
            dy = sla.solve_triangular(Lm, base - A @ Rc, lower=True)
            dy = sla.solve_triangular(Lm, dy, lower=True, trans="T")
            dS = split(Rdv - AT @ dy)
            dSt = [_tr(G) @ ds @ G for (G, _, _), ds in zip(scal, dS)]
            dXt = [t - d for t, d in zip(T, dSt)]
            return dy, [0.5 * (d + _tr(d)) for d in dXt], [0.5 * (d + _tr(d)) for d in dSt]

        def steps(dXt, dSt):
            ap = min(_max_step(sig, d) for (_, _, sig), d in zip(scal, dXt))
            ad = min(_max_step(sig, d) for (_, _, sig), d in zip(scal, dSt))
            return ap, ad

        diagV = [sig[:, :, None] * np.eye(sig.shape[1]) for _, _, sig in scal]
        try:
            dy, dXt, dSt = direction([-v for v in diagV])  # predictor, σ = 0
            ap, ad = steps(dXt, dSt)
            ap, ad = min(1.0, ap), min(1.0, ad)
            newgap = sum(
                np.sum((v + ap * dx) * (v + ad * ds)) for v, dx, ds in zip(diagV, dXt, dSt)
            )
            sigma = min(1.0, max(0.0, newgap / gap) ** max(1.0, 3.0 * min(ap, ad) ** 2))
            T = []
            for (_, _, sig), v, dx, ds in zip(scal, diagV, dXt, dSt):
                prod = dx @ ds
                rhs = sigma * mu * np.eye(sig.shape[1]) - v * v - 0.5 * (prod + _tr(prod))
                T.append(2.0 * rhs / (sig[:, :, None] + sig[:, None, :]))
            dy, dXt, dSt = direction(T)  # corrector
            ap, ad = steps(dXt, dSt)
        except np.linalg.LinAlgError:
            status = "numerical_error"
            break
        fr = 0.9 + 0.09 * min(ap, ad, 1.0)
        ap, ad = min(1.0, fr * ap), min(1.0, fr * ad)
        X = [G @ (v + ap * d) @ _tr(G) for (G, _, _), v, d in zip(scal, diagV, dXt)]
        S = [_tr(Gi) @ (v + ad * d) @ Gi for (_, Gi, _), v, d in zip(scal, diagV, dSt)]
        X = [0.5 * (x + _tr(x)) for x in X]
        S = [0.5 * (s + _tr(s)) for s in S]
        y = y + ad * dy
    if status != "optimal":
        if best[0] < INACCURATE_GAP:
            return best[1], "inaccurate", it, {}
        return best[1], status, it, {}
    return y, status, it, info
