"""LMI pole regions of Chilali & Gahinet (1996).

An LMI region is :math:`\\mathcal{D} = \\{s : L + sM + \\bar{s}M^T \\prec 0\\}`. A matrix
:math:`A_{cl}` has all its eigenvalues in :math:`\\mathcal{D}` iff there is
:math:`W \\succ 0` with :math:`L \\otimes W + M \\otimes (A_{cl}W) + M^T \\otimes (A_{cl}W)^T
\\prec 0` (Chilali & Gahinet 1996, Thm 2.2). With :math:`Z = KW` and u = −Kx,
:math:`A_{cl}W = AW - BZ` is affine in (W, Z), so the condition is an LMI.

Regions provided (intersections of):

* half-plane :math:`\\mathrm{Re}\\, s < -\\alpha`: :math:`L = 2\\alpha`, :math:`M = 1`;
* disk :math:`|s| < r` centred at 0: :math:`L = -rI_2`, :math:`M = [[0, 1], [0, 0]]`;
* conic sector of half-angle θ = arccos ζ about the negative real axis (damping ≥ ζ):
  :math:`L = 0`, :math:`M = [[\\sin θ, \\cos θ], [-\\cos θ, \\sin θ]]`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rbctrl.errors import InvalidInputError

__all__ = ["PoleRegion", "in_region", "region_blocks", "region_terms", "region_violation"]


@dataclass(frozen=True)
class PoleRegion:
    """Intersection of a half-plane, a disk and a conic sector in the open left half-plane.

    Attributes:
        alpha: Decay rate; poles satisfy Re s < −alpha [1/s]. ``alpha >= 0``.
        radius: Poles satisfy |s| < radius [rad/s]; ``None`` for no disk.
        damping: Minimum damping ratio ζ ∈ (0, 1); ``None`` for no sector.
    """

    alpha: float = 1.0
    radius: float | None = 100.0
    damping: float | None = None

    def __post_init__(self) -> None:
        if not np.isfinite(self.alpha) or self.alpha < 0:
            raise InvalidInputError(
                f"alpha must be finite and >= 0, got {self.alpha}", value=self.alpha
            )
        if self.radius is not None and (not np.isfinite(self.radius) or self.radius <= self.alpha):
            raise InvalidInputError(
                f"radius must be finite and > alpha={self.alpha}, got {self.radius}",
                value=self.radius,
            )
        if self.damping is not None and not 0.0 < self.damping < 1.0:
            raise InvalidInputError(
                f"damping must be in (0, 1), got {self.damping}", value=self.damping
            )

    def to_dict(self) -> dict:
        """JSON-able form."""
        return {"alpha": self.alpha, "radius": self.radius, "damping": self.damping}

    def characteristic(self, margin: float = 0.0) -> list[tuple[np.ndarray, np.ndarray]]:
        """(L, M) pairs of the region, tightened by a relative ``margin`` (≥ 0)."""
        out = [(np.array([[2.0 * (self.alpha * (1 + margin) + margin)]]), np.array([[1.0]]))]
        if self.radius is not None:
            r = self.radius * (1.0 - margin)
            out.append((-r * np.eye(2), np.array([[0.0, 1.0], [0.0, 0.0]])))
        if self.damping is not None:
            th = np.arccos(min(1.0, self.damping * (1 + margin)))
            s, c = np.sin(th), np.cos(th)
            out.append((np.zeros((2, 2)), np.array([[s, c], [-c, s]])))
        return out


def region_blocks(region: PoleRegion, AW: np.ndarray, W: np.ndarray, margin: float = 0.0):
    """LMI blocks :math:`L \\otimes W + M \\otimes AW + M^T \\otimes (AW)^T` (each ⪯ 0).

    Args:
        AW: :math:`A_{cl}W`, shape (..., N, N) (a leading batch axis is allowed).
        W: Lyapunov matrix, shape (..., N, N).
        margin: Relative tightening of the region (see :meth:`PoleRegion.characteristic`).
    """
    AWt = np.swapaxes(AW, -1, -2)
    blocks = []
    for L, M in region.characteristic(margin):
        m = L.shape[0]
        rows = []
        for i in range(m):
            rows.append(
                np.concatenate(
                    [L[i, j] * W + M[i, j] * AW + M[j, i] * AWt for j in range(m)], axis=-1
                )
            )
        blocks.append(np.concatenate(rows, axis=-2))
    return blocks


def region_terms(region: PoleRegion, A: np.ndarray, B: np.ndarray, margin: float = 0.0):
    """The blocks of :func:`region_blocks` for :math:`A_{cl}W = AW - BZ`, as sums of terms.

    With :math:`R_j = e_j ⊗ I`, the block of (L, M) (m×m) is
    :math:`\\sum_j \\mathrm{sym}(L^W_j W R_j^T) + \\mathrm{sym}(L^Z_j Z R_j^T)`, sym(Y) = Y + Yᵀ,
    :math:`L^W_j = \\sum_i (\\tfrac12 L_{ij}\\, e_i ⊗ I + M_{ij}\\, e_i ⊗ A)`,
    :math:`L^Z_j = -\\sum_i M_{ij}\\, e_i ⊗ B`; the form of ``LmiProgram.add_terms``.

    Returns:
        Per block, a list of (variable "W" or "Z", L, R, 1).
    """
    N = A.shape[0]
    out = []
    for Lc, Mc in region.characteristic(margin):
        m = Lc.shape[0]
        eye = np.eye(m)
        terms = []
        for j in range(m):
            Rj = np.kron(eye[:, [j]], np.eye(N))
            LW = sum(
                np.kron(eye[:, [i]], 0.5 * Lc[i, j] * np.eye(N) + Mc[i, j] * A) for i in range(m)
            )
            terms.append(("W", LW, Rj, 1))
            if np.any(Mc[:, j] != 0):
                LZ = -sum(np.kron(eye[:, [i]], Mc[i, j] * B) for i in range(m))
                terms.append(("Z", LZ, Rj, 1))
        out.append(terms)
    return out


def region_violation(poles: np.ndarray, region: PoleRegion) -> float:
    """How far the worst pole lies outside the region, relative; ≤ 0 inside.

    The largest of (Re s + α)/σ, (|s| − r)/r and (ζ|s| + Re s)/σ over the poles, with
    σ = max(1, α, r), so ``in_region(p, region, rtol)`` is ``region_violation(p) <= rtol``.
    """
    p = np.asarray(poles, dtype=complex).ravel()
    scale = max(1.0, region.alpha, region.radius or 1.0)
    v = (p.real + region.alpha) / scale
    if region.radius is not None:
        v = np.maximum(v, (np.abs(p) - region.radius) / region.radius)
    if region.damping is not None:
        v = np.maximum(v, (region.damping * np.abs(p) + p.real) / scale)
    return float(v.max()) if v.size else -np.inf


def in_region(poles: np.ndarray, region: PoleRegion, rtol: float = 1e-6) -> bool:
    """Whether every pole lies in the (closed, slightly enlarged by ``rtol``) region."""
    return region_violation(poles, region) <= rtol
