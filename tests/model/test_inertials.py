"""Tests of rbctrl.model.inertials: per-link dynamic parameters from the URDF."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from rbctrl.errors import ModelError
from rbctrl.model.catalogue import locate_robot
from rbctrl.model.inertials import link_parameters


def test_rr_point_masses():
    """Each RR link is a point mass m at (ℓ, 0, 0): π = [m, mℓ, 0, 0, 0, 0, mℓ², 0, 0, mℓ²]."""
    urdf = locate_robot("rr_planar").urdf
    model = pin.buildModelFromUrdf(str(urdf))
    links = link_parameters(model, urdf)
    assert [lp.link for lp in links] == ["link1", "link2"]
    for lp, m in zip(links, (0.2504, 0.2498)):
        expect = np.array([m, m * 0.25, 0, 0, 0, 0, m * 0.0625, 0, 0, m * 0.0625])
        np.testing.assert_allclose(lp.pi, expect, atol=1e-15)


def test_mismatch_is_detected():
    """Link parameters that do not sum to Pinocchio's body inertia raise ModelError."""
    urdf = locate_robot("rr_planar").urdf
    model = pin.buildModelFromUrdf(str(urdf))
    model.inertias[1] = pin.Inertia.FromDynamicParameters(
        np.asarray(model.inertias[1].toDynamicParameters()) * 1.5
    )
    with pytest.raises(ModelError, match="joint1"):
        link_parameters(model, urdf)
