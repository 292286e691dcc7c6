"""Tests of rbctrl.polytope.calibrated: the hybrid set shaped and scaled on independent
draws."""

from __future__ import annotations

import numpy as np
import pytest

from rbctrl.errors import PolytopeError
from rbctrl.model.catalogue import locate_robot
from rbctrl.model.robot import Robot
from rbctrl.polytope.build import _points
from rbctrl.polytope.calibrated import (
    CALIBRATION_SHARE,
    calibrate,
    calibrated_hybrid,
    calibration_points,
    shaped_hybrid,
)
from rbctrl.polytope.hybrid import hybrid_set
from rbctrl.uncertainty.spec import load_spec


@pytest.fixture(scope="module")
def rr_hybrid(rr_samples):
    return hybrid_set(rr_samples[0], rank=2)


@pytest.fixture(scope="module")
def rr_and_spec():
    rr = Robot.from_name("rr_planar")
    return rr, load_spec(rr, locate_robot("rr_planar").uncertainty)


def test_calibration_holds_the_share_of_its_points(rr_samples, rr_hybrid):
    """After calibrate(share) at least that share of the calibration points is inside (0.99
    and 0.9999), and the 0.99 set holds fewer than 99.99 % (calibrated, not only enlarged)."""
    _, fresh = rr_samples
    pts = _points(fresh)
    small, large = calibrate(rr_hybrid, pts, 0.99), calibrate(rr_hybrid, pts, 0.9999)
    assert small.frame.contains(pts).mean() >= 0.99
    assert large.frame.contains(pts).mean() >= 0.9999
    assert small.frame.contains(pts).mean() < 0.9999  # calibrated, not merely enlarged
    assert "calibrated" in large.description and large.calibrated and not rr_hybrid.calibrated


def test_bad_shares_raise(rr_samples, rr_hybrid):
    """A share outside (0, 1) or a box part outside (0, 1) is refused."""
    pts = _points(rr_samples[0])
    with pytest.raises(PolytopeError):
        calibrate(rr_hybrid, pts, 1.0)
    with pytest.raises(PolytopeError):
        calibrate(rr_hybrid, pts, 0.99, box_part=1.5)


def test_the_three_batches_are_independent_and_seeded(rr_and_spec):
    """The shape and calibration draws of one seed differ from each other and from another
    seed's, and the same seed gives the same calibrated set."""
    rr, spec = rr_and_spec
    a = calibration_points(rr, spec, seed=0, count=200)
    b = calibration_points(rr, spec, seed=1, count=200)
    shape = shaped_hybrid(rr, spec, seed=0, count=200)
    assert not np.allclose(a, b)
    assert not np.allclose(a[:, shape.frame.idx].mean(0), shape.frame.mean)
    one, two = calibrated_hybrid(rr, spec, seed=0), calibrated_hybrid(rr, spec, seed=0)
    np.testing.assert_array_equal(one.frame.half, two.frame.half)
    np.testing.assert_array_equal(one.frame.block, two.frame.block)


def test_the_calibrated_set_holds_the_share_of_further_draws(rr_and_spec):
    """The calibrated set holds at least CALIBRATION_SHARE − 0.1 % of 20 000 further draws
    (its own calibration points aside: out of sample), and names its shape and calibration."""
    rr, spec = rr_and_spec
    uset = calibrated_hybrid(rr, spec, seed=0)
    further = calibration_points(rr, spec, seed=77, count=20_000)
    assert uset.frame.contains(further).mean() >= CALIBRATION_SHARE - 1e-3
    assert "calibrated" in uset.description and "shaped on" in uset.description
