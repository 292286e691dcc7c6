"""Independent checks of a designed gain: H∞ norms and fresh-plant samples.

Nothing here uses the LMI certificate: norms come from the Hamiltonian test of
Boyd, Balakrishnan & Kabamba (1989) with the quadratically convergent level-set
iteration of Boyd & Balakrishnan (1990) / Bruinsma & Steinbuch (1990).
Sign convention: x = [e; ė], u = −Kx, so :math:`A_{cl} = A - BK`, :math:`C_{cl} = C - DK`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rbctrl.errors import InvalidInputError
from rbctrl.polytope.build import error_model

__all__ = ["SampleCheck", "check_samples", "closed_loop", "hinf_norm"]


def _sigma_max(A, B, C, D, w: float) -> float:
    n = A.shape[0]
    G = C @ np.linalg.solve(1j * w * np.eye(n) - A, B) + D
    return float(np.linalg.svd(G, compute_uv=False)[0])


def hinf_norm(A, B, C, D, *, rtol: float = 1e-8) -> float:
    """H∞ norm :math:`\\sup_ω \\bar\\sigma(C(jωI-A)^{-1}B + D)` of a stable system.

    γ is a singular value of G(jω) iff jω is an eigenvalue of the Hamiltonian
    :math:`H(γ) = [[A + BR^{-1}D^TC, BR^{-1}B^T], [-C^T(I + DR^{-1}D^T)C, -(A + BR^{-1}D^TC)^T]]`,
    :math:`R = γ^2I - D^TD`. Starting from a lower bound, each step sets γ = (1+2 rtol)·γ_lb,
    reads the imaginary eigenvalues ω_i of H(γ) and raises γ_lb to the largest
    :math:`\\bar\\sigma(G(j(ω_i+ω_{i+1})/2))` (Boyd & Balakrishnan 1990); it stops when H(γ)
    has none. Returns ``inf`` if A has an eigenvalue with Re ≥ 0.
    """
    A, B, C, D = (np.atleast_2d(np.asarray(m, dtype=float)) for m in (A, B, C, D))
    n = A.shape[0]
    ev = np.linalg.eigvals(A)
    if np.any(ev.real >= -1e-12 * max(1.0, np.abs(ev).max())):
        return float("inf")
    cands = [0.0] + [abs(e.imag) for e in ev] + [abs(e) for e in ev]
    glb = max(
        float(np.linalg.svd(D, compute_uv=False)[0]), *(_sigma_max(A, B, C, D, w) for w in cands)
    )
    if glb == 0.0:
        return 0.0
    for _ in range(100):
        g = (1.0 + 2.0 * rtol) * glb
        R = g * g * np.eye(D.shape[1]) - D.T @ D
        Ri = np.linalg.inv(R)
        Ah = A + B @ Ri @ D.T @ C
        H = np.block(
            [
                [Ah, B @ Ri @ B.T],
                [-C.T @ (np.eye(C.shape[0]) + D @ Ri @ D.T) @ C, -Ah.T],
            ]
        )
        lam = np.linalg.eigvals(H)
        tol = 1e-7 * max(1.0, np.abs(lam).max())
        w = np.sort(np.abs(lam[np.abs(lam.real) < tol].imag))
        w = np.unique(np.round(w, 12))
        if w.size == 0:
            return float(g)
        if w.size == 1:
            mids = w
        else:
            mids = 0.5 * (w[:-1] + w[1:])
        new = max(_sigma_max(A, B, C, D, m) for m in mids)
        if new <= glb * (1.0 + rtol):
            return float(g)
        glb = new
    del n
    return float(glb)


def closed_loop(vertex, K, C, D) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """(A − BK, B1, C − DK, 0) for one vertex and the performance output z = Cx + Du."""
    K = np.asarray(K, dtype=float)
    return vertex.A - vertex.B @ K, vertex.B1, C - D @ K, np.zeros((C.shape[0], vertex.B1.shape[1]))


@dataclass(frozen=True)
class SampleCheck:
    """Fresh-plant check of a gain.

    Attributes:
        n: Number of samples.
        stable_fraction: Share of samples with Re λ(A − BK) < 0.
        within_gamma_fraction: Share with independent H∞ norm ≤ γ(1 + 1e-4).
        worst_norm: Largest H∞ norm over the samples (inf if one is unstable).
        max_real_pole: Largest real part of any closed-loop pole [1/s].
    """

    n: int
    stable_fraction: float
    within_gamma_fraction: float
    worst_norm: float
    max_real_pole: float

    def to_dict(self) -> dict:
        """JSON-able form (inf as the string "inf")."""
        return {k: (v if np.isfinite(v) else "inf") for k, v in self.__dict__.items()}


def check_samples(K, gamma: float, eta_samples, phi_samples, weights) -> SampleCheck:
    """Check K on frozen-state models (η_i, φ_i) that did not build the polytope.

    Args:
        K: Gain, shape (n, 2n), u = −Kx.
        gamma: Claimed bound on the H∞ norm from w to z.
        eta_samples: η = M⁻¹M̂, shape (N, n, n).
        phi_samples: φ = M⁻¹, shape (N, n, n) [1/(kg·m²)].
        weights: Object with ``matrices(n) -> (C, D)`` (e.g.
            :class:`rbctrl.synthesis.weights.Weights`).
    """
    eta = np.asarray(eta_samples, dtype=float)
    phi = np.asarray(phi_samples, dtype=float)
    if eta.ndim != 3 or eta.shape != phi.shape or eta.shape[1] != eta.shape[2]:
        raise InvalidInputError(
            f"eta/phi samples must both have shape (N, n, n), got {eta.shape} and {phi.shape}",
            value=(eta.shape, phi.shape),
        )
    n = eta.shape[1]
    C, D = weights.matrices(n)
    norms, maxre = [], -np.inf
    for e, p in zip(eta, phi):
        v = error_model(e, p)
        Acl, B1, Ccl, Dcl = closed_loop(v, K, C, D)
        maxre = max(maxre, float(np.linalg.eigvals(Acl).real.max()))
        norms.append(hinf_norm(Acl, B1, Ccl, Dcl))
    norms = np.array(norms)
    N = len(norms)
    return SampleCheck(
        n=N,
        stable_fraction=float(np.mean(np.isfinite(norms))) if N else 0.0,
        within_gamma_fraction=float(np.mean(norms <= gamma * (1 + 1e-4))) if N else 0.0,
        worst_norm=float(norms.max()) if N else 0.0,
        max_real_pole=maxre,
    )
