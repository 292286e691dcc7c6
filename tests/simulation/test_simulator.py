"""Tests of rbctrl.simulation.simulator: ZOH + RK4 closed loop, stick-slip, noise, bad input.

The plant step is tested in test_plant.py, the two loops against each other in
test_loop.py.
"""

import numpy as np
import pytest
import scipy.linalg

from rbctrl.control.baselines import PAPER_K
from rbctrl.control.baselines import pd_gain as pd_gains
from rbctrl.control.controller import ComputedTorque, closed_loop_matrix
from rbctrl.errors import DivergenceError, InvalidInputError, SimulationError
from rbctrl.simulation.inverse_kinematics import circle_trajectory, planar_rr
from rbctrl.simulation.simulator import (
    SensorNoise,
    StepDisturbance,
    simulate,
)
from rbctrl.simulation.trajectories import Circle, Hold, JointStep


@pytest.fixture(scope="module")
def rr_smooth(rr):
    """The RR arm without Coulomb friction (smooth dynamics)."""
    return rr.perturbed(friction={"joint1": 0.0, "joint2": 0.0})


@pytest.fixture(scope="module")
def circle_traj(rr):
    arm = planar_rr(rr)
    return circle_trajectory(
        rr, Circle(arm.origin + 0.3 * arm.axis1, arm.axis1, arm.axis2, 0.1, 2.0)
    )


@pytest.mark.parametrize("K", [pd_gains(2), PAPER_K])
def test_perfect_model_follows_linear_error_dynamics(rr_smooth, K):
    """With M̂ = M, ĥ = h the error obeys ë = −K_p e − K_d ė: x(t) = expm(A_cl t) x₀."""
    q0, goal = np.zeros(2), np.array([np.pi / 60, np.pi / 36])
    ctrl = ComputedTorque(rr_smooth, K)
    res = simulate(
        rr_smooth, ctrl, JointStep(q0, goal), duration=0.3, dt=1e-4, q0=q0, v0=np.zeros(2)
    )
    A = closed_loop_matrix(K)
    x0 = np.concatenate([goal - q0, np.zeros(2)])
    ref = np.array([scipy.linalg.expm(A * t) @ x0 for t in res.t[::50]])
    err = np.max(np.abs(res.e[::50] - ref[:, :2]))
    assert err < 2e-2 * np.max(np.abs(goal))


def test_rk4_converges_with_fourth_order(rr_smooth, circle_traj):
    """Halving the RK4 step at a fixed control period divides the error by about 16."""
    ctrl = ComputedTorque(rr_smooth, pd_gains(2))
    kw = dict(duration=0.4, dt=0.008, q0=[-0.5, 1.4], v0=[0.0, 0.0])
    ref = simulate(rr_smooth, ctrl, circle_traj, substeps=128, **kw).q[-1]
    e1 = np.abs(simulate(rr_smooth, ctrl, circle_traj, substeps=4, **kw).q[-1] - ref).max()
    e2 = np.abs(simulate(rr_smooth, ctrl, circle_traj, substeps=8, **kw).q[-1] - ref).max()
    assert 12 < e1 / e2 < 22


@pytest.mark.parametrize("fast", [True, False])
def test_stick_slip_holds_below_and_moves_above_coulomb(rr, fast):
    """At rest a torque below F_c leaves the arm at rest; above F_c it moves."""
    ctrl = ComputedTorque(rr, np.zeros((2, 4)))  # τ = g(q): gravity compensation only
    q0 = np.array([0.3, -0.4])
    kw = dict(duration=0.3, dt=1e-3, q0=q0, v0=np.zeros(2), fast=fast)
    below = simulate(rr, ctrl, Hold(q0), disturbance=0.9 * rr.coulomb, **kw)
    assert np.all(below.q == q0) and np.all(below.v == 0)
    above = simulate(rr, ctrl, Hold(q0), disturbance=1.1 * rr.coulomb, **kw)
    assert np.all(np.abs(above.q[-1] - q0) > 1e-3)
    sign_model = simulate(rr, ctrl, Hold(q0), disturbance=0.9 * rr.coulomb, friction="sign", **kw)
    assert np.any(np.abs(sign_model.q[-1] - q0) > 1e-4)


def test_same_seed_same_numbers(rr, circle_traj):
    """The same seed reproduces a noisy run bit for bit; another seed changes it."""
    ctrl = ComputedTorque(rr, pd_gains(2))

    def run(s):
        return simulate(rr, ctrl, circle_traj, duration=0.2, noise=SensorNoise(), seed=s)

    assert np.array_equal(run(1).q, run(1).q)
    assert not np.array_equal(run(1).q, run(2).q)


def test_diverging_run_raises_with_time(rr):
    """An unstable gain stops the run with DivergenceError carrying the time."""
    ctrl = ComputedTorque(rr, -pd_gains(2, omega_n=10.0))
    with pytest.raises(DivergenceError) as info:
        simulate(rr, ctrl, Hold([0.0, 0.0]), duration=10.0, q0=[0.01, 0.01], v0=[0.0, 0.0])
    assert 0 < info.value.time < 10.0 and info.value.state.shape == (4,)


def test_bad_requests_are_refused(rr):
    """dt ≤ 0, a period not dividing the horizon, oversized runs and NaN references fail."""
    ctrl = ComputedTorque(rr, pd_gains(2))
    hold = Hold([0.0, 0.0])
    for kw in (
        dict(duration=1.0, dt=0.0),
        dict(duration=1.0, dt=-1e-3),
        dict(duration=1.0, dt=3e-3),
        dict(duration=1e9, dt=1e-3),
        dict(duration=1.0, substeps=0),
    ):
        with pytest.raises(SimulationError):
            simulate(rr, ctrl, hold, **kw)

    class Bad:
        def sample(self, t):
            q = np.full((len(t), 2), np.nan)
            return q, q, q

    with pytest.raises(InvalidInputError):
        simulate(rr, ctrl, Bad(), duration=0.1)
    with pytest.raises(InvalidInputError):
        simulate(rr, ctrl, hold, duration=0.1, disturbance=[np.nan, 0.0])


def test_step_disturbance_is_on_exactly_in_its_window():
    """τ_d(t) equals the magnitude for t_on ≤ t < t_off and 0 elsewhere; t_off ≤ t_on fails."""
    d = StepDisturbance([1.0, -2.0], t_on=0.1, t_off=0.3)
    out = d(np.array([0.0, 0.1, 0.2, 0.3]))
    assert np.array_equal(out, [[0, 0], [1, -2], [1, -2], [0, 0]])
    with pytest.raises(InvalidInputError):
        StepDisturbance([1.0], t_on=0.2, t_off=0.2)
