"""The residual part of a hybrid set (:mod:`rbctrl.polytope.hybrid`): what a box on the
leading principal directions leaves of the sampled models, bounded by a norm.

Two descriptions, both eliminated in the LMI by the S-procedure (Petersen 1987; Xie &
de Souza 1992, uncertainty in B and B₁):

* a **full block**: the residual as a matrix δ = [δη, δφ/φ_s] (n×2n) lies in
  {FΔ : ‖Δ‖₂ ≤ 1} (one scalar multiplier; the residual's effect is bounded by its largest
  singular value), :func:`residual_block`;
* an **ellipsoid** {c + Lξ : ‖ξ‖₂ ≤ 1} over the residual coordinates (covariance or
  minimum-volume shape, Khachiyan 1996), :func:`residual_ellipsoid`.
"""

from __future__ import annotations

import numpy as np

from rbctrl.polytope.affine_box import expand_coordinates
from rbctrl.polytope.ellipsoid import MVEE_ITER, MVEE_POINTS, khachiyan

__all__ = [
    "BLOCK_RTOL",
    "FLAT_RTOL",
    "SHAPE_ITER",
    "residual_block",
    "residual_ellipsoid",
    "residual_matrices",
]

#: Variance (relative to the largest) below which a residual direction is dropped.
FLAT_RTOL = 1e-18
#: Floor of the full block's second moment (relative to its largest eigenvalue).
BLOCK_RTOL = 1e-9
#: Alternations of the two-sided shape (Dutilleul 1999's flip-flop; 8 settle it to ~1e-3).
SHAPE_ITER = 8


def residual_matrices(rho, idx, scale, n: int, phi_scale: float) -> np.ndarray:
    """Residuals ρ (rows, z-coordinates) as matrices [δη, δφ/φ_s], shape (P, n, 2n)."""
    d = expand_coordinates(np.asarray(rho) * scale, idx, n)
    nn = n * n
    eta, phi = d[:, :nn].reshape(-1, n, n), d[:, nn:].reshape(-1, n, n) / phi_scale
    return np.concatenate([eta, phi], axis=2)


def _sym_root(M: np.ndarray, power: float) -> np.ndarray:
    """M^power of a symmetric M ⪰ 0, eigenvalues floored at BLOCK_RTOL·λ_max."""
    lam, V = np.linalg.eigh(0.5 * (M + M.T))
    lam = np.maximum(lam, BLOCK_RTOL * max(float(lam[-1]), 1e-300))
    return (V * lam**power) @ V.T


def residual_block(
    rho, idx, scale, n: int, phi_scale: float, *, two_sided: bool = False
) -> tuple[np.ndarray, np.ndarray]:
    """(F, G) with every row of ``rho`` as δ = FΔG, ‖Δ‖₂ ≤ 1 (δ = [δη, δφ/φ_s], n×2n).

    The shape is the matrix-normal fit of the residual matrices, Cov(vec δ) ≈ R ⊗ L
    (L = E[δR⁻¹δᵀ]/2n, R = E[δᵀL⁻¹δ]/n, alternated :data:`SHAPE_ITER` times from R = I:
    the flip-flop of Dutilleul 1999), F = ρ_max L^{1/2}, G = R^{1/2} (‖G‖₂ = 1), ρ_max the
    largest ‖L^{-1/2}δR^{-1/2}‖₂ over the rows. A left shape alone (``two_sided=False``,
    G = I, L the second moment E[δδᵀ]) bounds every column of δ alike: large where the
    residual's φ or η columns are small. The spectral norm is taken as the largest
    eigenvalue of the n×n XXᵀ, not an SVD.
    """
    d = residual_matrices(rho, idx, scale, n, phi_scale)
    P = max(len(d), 1)
    L = np.einsum("kij,klj->il", d, d) / P
    R = np.eye(2 * n)
    for _ in range(SHAPE_ITER if two_sided else 0):
        R_inv = _sym_root(R, -1.0)
        L = np.einsum("kij,jm,klm->il", d, R_inv, d, optimize=True) / (2 * n * P)
        L_inv = _sym_root(L, -1.0)
        R = np.einsum("kji,jm,kml->il", d, L_inv, d, optimize=True) / (n * P)
        R = R / max(float(np.linalg.eigvalsh(R)[-1]), 1e-300)
    L_inv_half = _sym_root(L, -0.5)
    R_inv_half = _sym_root(R, -0.5)
    X = L_inv_half @ d @ R_inv_half
    radius = max(float(np.sqrt(max(_largest_top(X @ X.transpose(0, 2, 1)), 0.0))), 1e-300)
    return _sym_root(L, 0.5) * radius, _sym_root(R, 0.5)


def _largest_top(G: np.ndarray, chunk: int = 512) -> float:
    """max_k λ_max(G_k) of Gram matrices G_k ⪰ 0 (0 for none), the same value as one
    ``eigvalsh`` over all: tr G_k ≥ λ_max(G_k), so the G_k are taken in decreasing trace
    and the search stops once the next trace is below the largest λ_max found."""
    if not len(G):
        return 0.0
    trace = np.einsum("kii->k", G)
    order = np.argsort(-trace, kind="stable")
    best = -np.inf
    for lo in range(0, len(order), int(chunk)):
        if trace[order[lo]] * (1.0 + 1e-9) + 1e-300 < best:
            break
        best = max(best, float(np.linalg.eigvalsh(G[order[lo : lo + int(chunk)]])[:, -1].max()))
    return best


def residual_ellipsoid(rho: np.ndarray, method: str) -> tuple[np.ndarray, np.ndarray]:
    """Centre c_ρ and basis L_ρ (in the coordinates of ``rho``'s columns) of an ellipsoid
    holding every row of ``rho`` (radius 1)."""
    mean = rho.mean(axis=0)
    lam, V = np.linalg.eigh(np.cov(rho - mean, rowvar=False))
    keep = lam > FLAT_RTOL * max(float(lam[-1]), 1e-300)
    if not keep.any():
        return mean, np.zeros((rho.shape[1], 0))
    T = V[:, keep] * np.sqrt(lam[keep])
    y = (rho - mean) @ (V[:, keep] / np.sqrt(lam[keep]))
    k = T.shape[1]
    center, shape = np.zeros(k), np.eye(k)
    if method == "mvee" and len(y) > k + 1:
        far = np.argsort(-np.einsum("ij,ij->i", y, y))[: max(MVEE_POINTS, 2 * (k + 1))]
        u = khachiyan(y[far], max_iter=MVEE_ITER)
        center = u @ y[far]
        dev = y[far] - center
        S = (dev * u[:, None]).T @ dev
        lam2, V2 = np.linalg.eigh(0.5 * (S + S.T))
        shape = V2 * np.sqrt(np.maximum(lam2, 1e-300) * k)
    z = np.linalg.solve(shape, (y - center).T).T
    radius = float(np.sqrt(np.einsum("ij,ij->i", z, z).max()))
    return mean + T @ center, T @ shape * radius
