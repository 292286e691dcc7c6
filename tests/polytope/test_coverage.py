"""Tests of rbctrl.polytope.coverage: LP membership and the coverage of a polytope."""

from __future__ import annotations

import numpy as np

from rbctrl.polytope.build import _points, build_polytope
from rbctrl.polytope.coverage import in_hull


def test_box_membership_agrees_with_lp(rr_samples):
    """The box's exact membership test agrees with the LP membership test."""
    build, fresh = rr_samples
    poly = build_polytope(build, "box", margin=0.0)
    pts = _points(fresh)[::97]
    lp = in_hull(pts, poly.points(), tol=1e-7)
    exact = poly.frame.contains(pts, rtol=1e-7)
    assert np.mean(lp == exact) >= 0.98
    outside = pts[0] + 10.0  # far away
    assert not in_hull(outside[None], poly.points())[0]


def _lp_inside(p, V, tol):
    """The LP of in_hull, alone: min Σ|Vᵀβ − p| over the simplex, scaled by V's spread."""
    from scipy.optimize import linprog

    scale = np.ptp(V, axis=0)
    Vs, ps, d = V / scale, p / scale, len(p)
    res = linprog(
        np.concatenate([np.zeros(len(V)), np.ones(d)]),
        A_ub=np.block([[Vs.T, -np.eye(d)], [-Vs.T, -np.eye(d)]]),
        b_ub=np.concatenate([ps, -ps]),
        A_eq=np.concatenate([np.ones(len(V)), np.zeros(d)])[None],
        b_eq=[1.0],
        bounds=[(0, None)] * (len(V) + d),
        method="highs",
    )
    return res.status == 0 and res.fun <= tol * d


def test_segment_and_box_screen_decide_as_the_lp():
    """For two vertices (the closed-form segment distance) and for five (the bounding-box
    screen), in_hull decides every point as the LP alone does, inside and outside."""
    rng = np.random.default_rng(3)
    for k in (2, 5):
        V = rng.standard_normal((k, 6))
        inside = rng.dirichlet(np.ones(k), size=20) @ V
        pts = np.concatenate([inside, inside + 0.05 * rng.standard_normal(inside.shape), V + 3])
        got = in_hull(pts, V, tol=1e-7)
        ref = np.array([_lp_inside(p, V, 1e-7) for p in pts])
        assert got[:20].all() and not got[-k:].any()
        assert np.array_equal(got, ref)
