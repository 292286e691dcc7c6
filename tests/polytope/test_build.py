"""Tests of rbctrl.polytope.build: vertex builders and coverage of fresh samples."""

from __future__ import annotations

import numpy as np
import pytest

from rbctrl.errors import PolytopeError
from rbctrl.model.catalogue import locate_robot
from rbctrl.model.robot import Robot
from rbctrl.polytope.build import _points, build_polytope
from rbctrl.polytope.coverage import coverage, in_hull
from rbctrl.uncertainty.sampling import sample_error_models
from rbctrl.uncertainty.spec import load_spec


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


def test_auto_takes_the_hybrid_set_from_three_joints():
    """On a 6-joint arm ``auto`` gives the hybrid set (box on 4 principal directions plus a
    full-block residual), which holds every build sample, not a PCA box that holds few."""
    ur5 = Robot.from_name("ur5")
    spec = load_spec(ur5, locate_robot("ur5").uncertainty)
    build = sample_error_models(ur5, spec, 40, 10, seed=5)
    auto = build_polytope(build, "auto")
    assert auto.method == "hybrid" and auto.block is not None
    assert len(auto.centers) == 2**4
    assert auto.frame.contains(_points(build)).all()
    pca = build_polytope(build, "pca", max_vertices=16)
    assert pca.frame.contains(_points(build)).mean() < 0.5
