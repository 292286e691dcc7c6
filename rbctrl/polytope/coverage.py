"""Coverage of a polytope: the fraction of error-model samples (η, φ) inside it.

A sample lies in the polytope of Eq. (22) when its point (vec η, vec φ) is a convex
combination of the vertices' points; boxes are tested in their own frame.
"""

from __future__ import annotations

import numpy as np
from scipy.optimize import linprog

from rbctrl.polytope.build import Polytope, _points

__all__ = ["coverage", "in_hull"]


def in_hull(points: np.ndarray, vertices: np.ndarray, *, tol: float = 1e-9) -> np.ndarray:
    """LP membership test: is each point a convex combination of the vertices?

    Solves, per point p, the feasibility LP  β ≥ 0, Σβ = 1, Vᵀβ = p (HiGHS), with the
    coordinates scaled by the vertices' spread so the tolerance is relative. Every hull
    point lies in the vertices' bounding box, so the LP's optimum Σ|Vᵀβ − p| is at least
    the L1 distance from p to that box: a point farther than the tolerance from the box is
    outside without an LP. With two vertices (the paper's polytope, Eqs. 37–38) the hull is
    a segment and the same optimum is min over t ∈ [0, 1] of Σ_i |v_0i + t(v_1i − v_0i) − p_i|,
    convex and piecewise linear in t: its minimiser is a weighted median (weights
    |v_1i − v_0i|) clipped to [0, 1], so no LP is needed at all.
    """
    vertices = np.asarray(vertices, dtype=float)
    scale = np.ptp(vertices, axis=0)
    scale = np.where(scale > 0, scale, np.maximum(np.abs(vertices).max(0), 1.0))
    V = vertices / scale
    P = np.asarray(points, dtype=float) / scale
    lo, hi = V.min(axis=0), V.max(axis=0)
    gap = (np.maximum(lo - P, 0.0) + np.maximum(P - hi, 0.0)).sum(axis=1)
    if len(V) == 2:
        return _segment_l1(P, V[0], V[1]) <= tol * P.shape[1]
    ok = np.zeros(len(P), dtype=bool)
    for i in np.flatnonzero(gap <= 10 * tol * P.shape[1]):
        p = P[i]
        # Feasibility with slack s ≥ |V^T β − p| minimised: min Σs.
        d = len(p)
        A = np.block([[V.T, -np.eye(d)], [-V.T, -np.eye(d)]])
        b = np.concatenate([p, -p])
        res = linprog(
            np.concatenate([np.zeros(len(V)), np.ones(d)]),
            A_ub=A,
            b_ub=b,
            A_eq=np.concatenate([np.ones(len(V)), np.zeros(d)])[None],
            b_eq=[1.0],
            bounds=[(0, None)] * (len(V) + d),
            method="highs",
        )
        ok[i] = res.status == 0 and res.fun <= tol * d
    return ok


def _segment_l1(P: np.ndarray, a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Per row p of P, min over t ∈ [0, 1] of ‖a + t(b − a) − p‖₁."""
    d = b - a
    moving = np.abs(d) > 0
    w = np.abs(d[moving])
    knots = (P[:, moving] - a[moving]) / d[moving]  # where each term's kink lies, (N, m)
    order = np.argsort(knots, axis=1)
    cum = np.cumsum(w[order], axis=1)
    med = np.argmax(cum >= 0.5 * cum[:, -1:], axis=1)  # weighted median of the kinks
    t = np.clip(np.take_along_axis(knots, np.take_along_axis(order, med[:, None], 1), 1), 0, 1)
    return np.abs(a + t * d - P).sum(axis=1)


def coverage(polytope: Polytope, samples, *, max_lp_points: int = 300) -> float:
    """Fraction of (fresh) samples whose (η, φ) lies inside the polytope.

    Boxes (also PCA boxes) are tested exactly in their frame — equivalent to the LP, which
    the tests cross-check; other polytopes by the LP :func:`in_hull`, on an evenly spaced
    subset of at most ``max_lp_points`` samples.
    """
    pts = _points(samples)
    if polytope.frame is not None:
        return float(polytope.frame.contains(pts).mean())
    step = max(1, len(pts) // max_lp_points)
    return float(in_hull(pts[::step], polytope.points()).mean())
