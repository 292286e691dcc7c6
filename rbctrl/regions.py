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

__all__ = ["PoleRegion", "in_region", "region_blocks"]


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


def in_region(poles: np.ndarray, region: PoleRegion, rtol: float = 1e-6) -> bool:
    """Whether every pole lies in the (closed, slightly enlarged by ``rtol``) region."""
    p = np.asarray(poles, dtype=complex).ravel()
    scale = max(1.0, region.alpha, region.radius or 1.0)
    ok = np.all(p.real <= -region.alpha + rtol * scale)
    if region.radius is not None:
        ok &= np.all(np.abs(p) <= region.radius * (1 + rtol))
    if region.damping is not None:
        ok &= np.all(-p.real >= region.damping * np.abs(p) - rtol * scale)
    return bool(ok)
