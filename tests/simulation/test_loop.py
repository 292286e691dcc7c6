"""Tests of rbctrl.simulation.loop: the unrolled two-joint loop and the divergence check."""

import numpy as np
import pytest

from rbctrl.control.baselines import PAPER_K
from rbctrl.control.controller import ComputedTorque
from rbctrl.errors import DivergenceError
from rbctrl.simulation.inverse_kinematics import circle_trajectory, planar_rr
from rbctrl.simulation.loop import check_divergence
from rbctrl.simulation.simulator import SensorNoise, StepDisturbance, simulate
from rbctrl.simulation.trajectories import Circle, JointStep


@pytest.fixture(scope="module")
def circle_traj(rr):
    arm = planar_rr(rr)
    return circle_trajectory(
        rr, Circle(arm.origin + 0.3 * arm.axis1, arm.axis1, arm.axis2, 0.1, 2.0)
    )


def test_scalar_loop_equals_generic_loop(rr, circle_traj):
    """The unrolled two-joint loop reproduces the numpy reference loop."""
    ctrl = ComputedTorque(rr, PAPER_K)
    kw = dict(duration=0.5, noise=SensorNoise(), seed=3, disturbance=StepDisturbance([1, 1]))
    a = simulate(rr, ctrl, circle_traj, fast=True, **kw)
    b = simulate(rr, ctrl, circle_traj, fast=False, **kw)
    assert np.allclose(a.q, b.q, atol=1e-9) and np.allclose(a.tau, b.tau, atol=1e-6)


def test_loops_agree_through_stick_slip(rr):
    """Both loops agree on a step that starts, and ends, in static friction."""
    ctrl = ComputedTorque(rr, PAPER_K)
    kw = dict(duration=0.4, q0=[0.0, 0.0], v0=[0.0, 0.0], substeps=2)
    traj = JointStep(np.zeros(2), np.array([np.pi / 60, np.pi / 36]))
    a = simulate(rr, ctrl, traj, fast=True, **kw)
    b = simulate(rr, ctrl, traj, fast=False, **kw)
    assert np.allclose(a.q, b.q, atol=1e-9) and np.allclose(a.v, b.v, atol=1e-7)


def test_divergence_check_reports_time_and_state():
    """A speed above the bound or a non-finite θ raises with t = k dt and the state."""
    q, v = np.array([0.1, 0.2]), np.array([3.0, -4.0])
    check_divergence(10, 1e-3, q, v, 4.0)
    with pytest.raises(DivergenceError) as info:
        check_divergence(10, 1e-3, q, v, 3.5)
    assert info.value.time == pytest.approx(1e-2)
    assert np.array_equal(info.value.state, np.concatenate([q, v]))
    with pytest.raises(DivergenceError):
        check_divergence(1, 1e-3, np.array([np.nan, 0.0]), np.zeros(2), 4.0)
