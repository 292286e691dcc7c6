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
    coordinates scaled by the vertices' spread so the tolerance is relative.
    """
    vertices = np.asarray(vertices, dtype=float)
    scale = np.ptp(vertices, axis=0)
    scale = np.where(scale > 0, scale, np.maximum(np.abs(vertices).max(0), 1.0))
    V = vertices / scale
    ok = np.empty(len(points), dtype=bool)
    for i, p in enumerate(np.asarray(points, dtype=float) / scale):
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
