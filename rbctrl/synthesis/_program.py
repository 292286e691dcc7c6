"""The LMI program of Eq. (35) with pole regions, in the term form of the IPM (private).

Every block is written as :math:`F_0 + \\sum_t \\mathrm{sym}(L_t (X_t ⊗ I_q) R_t^T)` over the
variables W̃, Z̃, μ (and t), see :meth:`rbctrl.synthesis._sdp.LmiProgram.add_terms`, so that the
interior point method of :mod:`rbctrl.synthesis._ipm` can use the Kronecker structure, while
Clarabel and SCS get the same blocks as dense coefficient matrices.
"""

from __future__ import annotations

import numpy as np

from rbctrl.synthesis import _sdp
from rbctrl.synthesis.regions import region_terms

__all__ = ["build_program", "certified_mu", "hinf_terms", "region_Bs"]


def hinf_terms(A, B, C, D):
    """Eq. (35) after the Schur step, in the term form of ``LmiProgram.add_terms``.

    With E1 = [I; 0], E2 = [0; I]: sym((E1A + E2C) W̃ E1ᵀ) − sym((E2D + E1B) Z̃ E1ᵀ) − μ E2E2ᵀ
    (the lower block is C W̃ − D Z̃ = (C − DK) W̃, since u = −Kx).
    """
    N, p = A.shape[0], C.shape[0]
    E1 = np.vstack([np.eye(N), np.zeros((p, N))])
    E2 = np.vstack([np.zeros((N, p)), np.eye(p)])
    return [
        ("W", E1 @ A + E2 @ C, E1, 1),
        ("Z", -E2 @ D - E1 @ B, E1, 1),
        ("mu", -0.5 * E2, E2, p),
    ]


def region_Bs(vertices, region_vertices: str) -> list[tuple[np.ndarray, np.ndarray]]:
    """Pairs (A, B) at which the region LMIs are imposed (see :func:`synthesize`).

    The region LMI of Chilali & Gahinet (1996) is affine in (A, B) jointly for a fixed
    (W̃, Z̃), so imposing it at every distinct pair certifies every convex combination;
    "nominal" uses the mean pair.
    """
    if region_vertices == "nominal":
        return [
            (np.mean([v.A for v in vertices], axis=0), np.mean([v.B for v in vertices], axis=0))
        ]
    out: list[tuple[np.ndarray, np.ndarray]] = []
    for v in vertices:
        if not any(np.array_equal(v.A, a) and np.array_equal(v.B, b) for a, b in out):
            out.append((v.A, v.B))
    return out


def build_program(
    vertices, region, C, D, k_bound, s_w, region_vertices, region_margin, phase_one=False
):
    """The LMI program of :func:`rbctrl.synthesis.lmi.synthesize` and its cost vector (min μ).

    Variables W̃ (2n×2n, symmetric), Z̃ (n×2n), μ, and t when ``k_bound`` is given; blocks
    "W>0", "hinf[i]" per vertex (with that vertex's own A_i, B_i, B1_i: Eq. (35) is affine
    in (A, B) and convex in B1, so the polytope may vary A too), "region{j}[i]" per region
    block and (A, B) pair of :func:`region_Bs`, and "W>tI", "|K|<k" for the gain bound.
    The performance output C, D is shared (it comes from the weights, not the plant).

    ``phase_one=True`` gives the feasibility program instead: a variable s subtracted as
    sI from every block, a block "s>-1" (s ≥ −1) and the cost min s. Its optimum s* is
    :math:`\\min_x \\max_b λ_{max}(F_b(x))` (bounded below by −1), so s* > 0 proves the
    LMIs infeasible, and its dual (X_b ⪰ 0, Σ tr X_b ≤ 1, 𝒜(X) = 0) is a normalised
    Farkas certificate.
    """
    n = vertices[0].n
    N = 2 * n
    p = C.shape[0]
    variables = [("W", (N, N), True), ("Z", (n, N), False), ("mu", (1, 1), False)]
    if k_bound is not None:
        variables.append(("t", (1, 1), False))
    if phase_one:
        variables.append(("s", (1, 1), False))
    prog = _LmiProgram(variables, phase_one)
    eye = np.eye(N)
    prog.add_terms("W>0", np.zeros((N, N)), [("W", -0.5 * eye, eye, 1)])
    for i, v in enumerate(vertices):
        B1 = np.vstack([v.B1 / s_w, np.zeros((p, n))])
        prog.add_terms(f"hinf[{i}]", B1 @ B1.T, hinf_terms(v.A, v.B, C, D))  # Eq. (35)
    if region is not None:
        for i, (A, B) in enumerate(region_Bs(vertices, region_vertices)):
            # Chilali & Gahinet (1996), Thm 2.2
            for j, terms in enumerate(region_terms(region, A, B, region_margin)):
                d = terms[0][2].shape[0]
                prog.add_terms(f"region{j}[{i}]", np.zeros((d, d)), terms)
    if k_bound is not None:
        kb = float(k_bound)
        prog.add_terms(
            "W>tI", np.zeros((N, N)), [("t", 0.5 * eye, eye, N), ("W", -0.5 * eye, eye, 1)]
        )
        d = n + N
        E1, E2 = np.eye(d)[:, :n], np.eye(d)[:, n:]
        # ‖Z̃‖ ≤ κ t and W̃ ⪰ tI give ‖K‖₂ ≤ κ
        prog.add_terms(
            "|K|<k",
            np.zeros((d, d)),
            [("t", -0.5 * kb * np.eye(d), np.eye(d), d), ("Z", -E1, E2, 1)],
        )
    c = np.zeros(prog.nx)
    if phase_one:
        prog.add_terms("s>-1", -np.eye(1), [])
        c[prog.offsets["s"][0]] = 1.0
    else:
        c[prog.offsets["mu"][0]] = 1.0
    return prog, c


class _LmiProgram(_sdp.LmiProgram):
    """An LmiProgram whose blocks all get the term −sI when ``phase_one`` (private)."""

    def __init__(self, variables, phase_one: bool) -> None:
        super().__init__(variables)
        self._phase_one = phase_one

    def add_terms(self, label, f0, terms) -> None:
        if self._phase_one:
            d = np.shape(f0)[0]
            terms = [*terms, ("s", -0.5 * np.eye(d), np.eye(d), d)]
        super().add_terms(label, f0, terms)


def certified_mu(prog, x: np.ndarray, N: int) -> tuple[float, float]:
    """The smallest μ (to a relative 1e-10..1e-6) that the (W̃, Z̃) of x provably satisfy.

    Each block "hinf[i]" is :math:`\\begin{bmatrix}P_i & Q_i^T\\\\ Q_i & -μI\\end{bmatrix}`
    with P_i, Q_i independent of μ; by a Schur complement it is ≺ 0 iff P_i ≺ 0 and
    :math:`μ > λ_{max}(Q_i(-P_i)^{-1}Q_i^T)`. The returned μ is the largest of that bound
    over the vertices (times 1 + δ) and x's own μ, checked by ``eigvalsh`` of every block:
    each largest eigenvalue is < 0, and W̃ ≻ 0.

    Returns:
        (μ, how much it exceeds x's μ, relative); μ = inf when some P_i ⊀ 0 or W̃ ⊁ 0
        (no μ makes those (W̃, Z̃) feasible).
    """
    x = np.asarray(x, dtype=float)
    k = prog.offsets["mu"][0]
    mu_x = float(x[k])
    Wt = prog.value("W", x)
    if not np.all(np.isfinite(x)) or np.linalg.eigvalsh(0.5 * (Wt + Wt.T))[0] <= 0:
        return np.inf, np.inf
    x0 = x.copy()
    x0[k] = 0.0
    idx = [i for i, lab in enumerate(prog.labels) if lab.startswith("hinf[")]
    need = 0.0
    for i in idx:
        f0, fk = prog.blocks[i]
        F = f0 + np.tensordot(x0, fk, axes=1)
        P, Q = F[:N, :N], F[N:, :N]
        try:
            L = np.linalg.cholesky(-0.5 * (P + P.T))
        except np.linalg.LinAlgError:
            return np.inf, np.inf
        Y = np.linalg.solve(L, Q.T)  # Q(−P)⁻¹Qᵀ = YᵀY
        need = max(need, float(np.linalg.eigvalsh(Y.T @ Y)[-1]))
    for delta in (1e-10, 1e-9, 1e-8, 1e-7, 1e-6):
        mu = max(mu_x, need * (1.0 + delta))
        x1 = x.copy()
        x1[k] = mu
        blocks = [prog.blocks[i] for i in idx]
        if all(np.linalg.eigvalsh(f0 + np.tensordot(x1, fk, axes=1))[-1] < 0 for f0, fk in blocks):
            return mu, (mu - mu_x) / max(abs(mu_x), 1e-300)
    return np.inf, np.inf
