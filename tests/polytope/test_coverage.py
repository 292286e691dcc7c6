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
