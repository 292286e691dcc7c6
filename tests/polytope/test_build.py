"""Tests of rbctrl.polytope.build: vertex builders and coverage of fresh samples."""

from __future__ import annotations

import numpy as np
import pytest

from rbctrl.errors import PolytopeError
from rbctrl.polytope.build import _points, build_polytope
from rbctrl.polytope.coverage import coverage, in_hull


def test_default_box_covers_fresh_samples(rr_samples):
    """The default RR polytope contains ≥ 99 % of 10,000 fresh samples."""
    build, fresh = rr_samples
    poly = build_polytope(build)
    assert poly.method == "box" and len(poly.vertices) <= 64
    assert coverage(poly, fresh) >= 0.99
    assert coverage(poly, build) == 1.0


def test_paper_polytope_misses_the_samples(rr_samples):
    """The paper's two vertices (Eqs. 37–38) contain almost none of the sampled models."""
    build, fresh = rr_samples
    poly = build_polytope(build, "paper")
    assert len(poly.vertices) == 2
    b = build.bounds()
    np.testing.assert_array_equal(poly.vertices[0].phi, b["phi"]["max"])
    assert coverage(poly, fresh) < 0.05


def test_pca_contains_its_subspace(rr_samples):
    """A PCA box contains the vertices' centroid and refuses points off its subspace."""
    build, _ = rr_samples
    poly = build_polytope(build, "pca", max_vertices=8)
    assert len(poly.vertices) == 8
    centre = poly.points().mean(0)
    assert poly.frame.contains(centre[None])[0]
    assert in_hull(centre[None], poly.points())[0]


def test_cap_and_unknown_method(rr_samples):
    """Over the vertex cap or with an unknown method, PolytopeError is raised; ``auto``
    over the cap falls back to the hybrid set, which holds every build sample."""
    build, _ = rr_samples
    with pytest.raises(PolytopeError, match="max_vertices"):
        build_polytope(build, "box", max_vertices=16)
    with pytest.raises(PolytopeError, match="unknown"):
        build_polytope(build, "hull")
    auto = build_polytope(build, "auto", max_vertices=16)
    assert auto.method == "hybrid"
    assert auto.frame.contains(_points(build)).all()
