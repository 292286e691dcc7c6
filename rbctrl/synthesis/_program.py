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

__all__ = ["build_program", "hinf_terms", "region_Bs"]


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


def region_Bs(vertices, region_vertices: str) -> list[np.ndarray]:
    """Input matrices B at which the region LMIs are imposed (see :func:`synthesize`)."""
    if region_vertices == "nominal":
        return [np.mean([v.B for v in vertices], axis=0)]
    out: list[np.ndarray] = []
    for v in vertices:  # the LMIs are affine in B: distinct B's suffice
        if not any(np.array_equal(v.B, s) for s in out):
            out.append(v.B)
    return out


def build_program(vertices, region, C, D, k_bound, s_w, region_vertices, region_margin):
    """The LMI program of :func:`rbctrl.synthesis.lmi.synthesize` and its cost vector (min μ).

    Variables W̃ (2n×2n, symmetric), Z̃ (n×2n), μ, and t when ``k_bound`` is given; blocks
    "W>0", "hinf[i]" per vertex, "region{j}[i]" per region block and B of
    :func:`region_Bs`, and "W>tI", "|K|<k" for the gain bound.
    """
    n = vertices[0].n
    N = 2 * n
    p = C.shape[0]
    variables = [("W", (N, N), True), ("Z", (n, N), False), ("mu", (1, 1), False)]
    if k_bound is not None:
        variables.append(("t", (1, 1), False))
    prog = _sdp.LmiProgram(variables)
    A = vertices[0].A
    eye = np.eye(N)
    prog.add_terms("W>0", np.zeros((N, N)), [("W", -0.5 * eye, eye, 1)])
    for i, v in enumerate(vertices):
        B1 = np.vstack([v.B1 / s_w, np.zeros((p, n))])
        prog.add_terms(f"hinf[{i}]", B1 @ B1.T, hinf_terms(A, v.B, C, D))  # Eq. (35)
    if region is not None:
        for i, B in enumerate(region_Bs(vertices, region_vertices)):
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
    c[prog.offsets["mu"][0]] = 1.0
    return prog, c
