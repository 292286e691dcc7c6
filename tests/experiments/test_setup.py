"""Tests of rbctrl.experiments.setup: start configuration, step goal, circle, controllers."""

import numpy as np
import pytest

from rbctrl.control.baselines import pd_gain
from rbctrl.errors import InvalidInputError
from rbctrl.experiments.setup import (
    build_controllers,
    default_circle,
    jsonable,
    start_configuration,
    start_or,
    step_goal,
)
from rbctrl.model.robot import Robot
from rbctrl.simulation.inverse_kinematics import planar_rr


def test_rr_starts_extended_and_steps_by_the_paper_angles(rr):
    """The RR arm starts at θ = 0 and its step is [π/60, π/36] rad."""
    q0 = start_configuration(rr)
    assert np.array_equal(q0, np.zeros(2))
    assert np.allclose(step_goal(rr, q0) - q0, [np.pi / 60, np.pi / 36], rtol=0, atol=1e-15)
    assert np.array_equal(start_or(rr, [0.1, 0.2]), [0.1, 0.2])


def test_rr_circle_scales_with_the_reach(rr):
    """The RR circle has centre 0.6 (l₁ + l₂) along the extended arm and radius 0.2 (l₁ + l₂)."""
    arm = planar_rr(rr)
    reach = arm.l1 + arm.l2
    c = default_circle(rr, np.zeros(2))
    assert np.allclose(c.center, arm.origin + 0.6 * reach * arm.axis1)
    assert c.radius == pytest.approx(0.2 * reach) and c.period == 4.0


def test_controllers_are_named_and_bad_gains_refused(rr):
    """One controller per name; empty, non-mapping or mis-shaped gains raise."""
    ctrls = build_controllers(rr, {"pd": pd_gain(2), 3: pd_gain(2)}, saturate=False)
    assert sorted(ctrls) == ["3", "pd"] and ctrls["pd"].name == "pd"
    for bad in ({}, [pd_gain(2)], {"pd": np.zeros((2, 3))}):
        with pytest.raises(InvalidInputError):
            build_controllers(rr, bad, saturate=False)


def test_jsonable_maps_numpy_and_non_finite_values():
    """Arrays become lists, numbers floats, non-finite numbers None, other objects str."""
    out = jsonable({1: np.array([1, np.nan]), "b": (np.int64(2), True), "c": None, "d": Robot})
    assert out == {"1": [1.0, None], "b": [2.0, True], "c": None, "d": str(Robot)}
    assert isinstance(out["b"][0], float)
