"""Fixtures of the polytope tests: RR build and fresh error-model samples."""

from __future__ import annotations

import pytest

from rbctrl.model.catalogue import locate_robot
from rbctrl.model.robot import Robot
from rbctrl.uncertainty.sampling import sample_error_models
from rbctrl.uncertainty.spec import load_spec


@pytest.fixture(scope="session")
def rr_samples():
    rr = Robot.from_name("rr_planar")
    spec = load_spec(rr, locate_robot("rr_planar").uncertainty)
    build = sample_error_models(rr, spec, 1000, 100, seed=1)
    fresh = sample_error_models(rr, spec, 100, 100, seed=2024)  # 10,000 fresh models
    return build, fresh
