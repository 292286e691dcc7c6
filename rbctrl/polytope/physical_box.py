"""Keep a reduced (PCA) box of error models physical: every vertex's η invertible.

η = M⁻¹M̂ of a real plant is a product of two symmetric positive definite matrices, so its
eigenvalues are real and positive. The corners of a box in principal directions combine
the extremes of every direction and, when M varies a lot (a payload comparable to the
arm's wrist masses), can leave that set: a corner with a singular η, B = [0; η], makes
the LMIs of :mod:`rbctrl.synthesis.lmi` infeasible for every K (and the interior-point solver
slow to say so). :func:`physical_frame` shrinks such a box about the sample mean.
"""

from __future__ import annotations

import numpy as np

from rbctrl.polytope.affine_box import AffineBox, _expand

__all__ = ["physical_frame"]


def _min_eta_eig(frame: AffineBox, n: int) -> float:
    eta = _expand(frame.corners(), frame.idx, n)[:, : n * n].reshape(-1, n, n)
    return float(np.linalg.eigvals(eta).real.min())


def physical_frame(frame: AffineBox, n: int, eta: np.ndarray, floor: float = 0.5):
    """Shrink a PCA box about the sample mean until every corner's η has eigenvalues
    ≥ ``floor`` × the smallest sampled one (η = M⁻¹M̂ of a real plant has positive real
    eigenvalues; a corner with a singular η makes the LMIs infeasible for every K).

    Large variations of M (e.g. a payload of the arm's own wrist mass) make the corners of
    the box, which combine the extremes of every direction, leave the physical set. The
    shrink factor t ∈ (0, 1] is found by bisection; the samples the smaller box misses are
    left to the cutting planes (:mod:`rbctrl.synthesis.cutting_plane`). Returns (frame, t).
    """
    target = floor * float(np.linalg.eigvals(eta[:: max(1, len(eta) // 20000)]).real.min())
    if _min_eta_eig(frame, n) >= target:
        return frame, 1.0

    def scaled(t: float) -> AffineBox:
        return AffineBox(
            frame.idx, frame.mean, frame.scale, frame.basis, t * frame.lo, t * frame.hi
        )

    lo_t, hi_t = 0.0, 1.0
    for _ in range(30):
        mid = 0.5 * (lo_t + hi_t)
        lo_t, hi_t = (mid, hi_t) if _min_eta_eig(scaled(mid), n) >= target else (lo_t, mid)
    return scaled(lo_t), lo_t
