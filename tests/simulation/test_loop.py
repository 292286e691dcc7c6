"""Tests of rbctrl.simulation.loop: the divergence check and the float loop for any arm
against the numpy reference (the two-joint loop is compared in test_two_joint.py)."""

import numpy as np
import pytest

from rbctrl.errors import DivergenceError
from rbctrl.simulation.loop import check_divergence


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


def _agree(a, b, tol=1e-10):
    for name in ("q", "v", "tau"):
        np.testing.assert_allclose(getattr(a, name), getattr(b, name), rtol=0, atol=tol)


def test_float_loop_equals_reference_on_ur5(ur5):
    """On UR5 (no friction) a minimum-jerk motion with sensor noise and two RK4 steps per tick
    gives θ, θ̇, τ of the numpy loop to 1e-10."""
    from rbctrl.control.controller import ComputedTorque
    from rbctrl.simulation.simulator import SensorNoise, simulate
    from rbctrl.simulation.trajectories import Quintic

    n = ur5.nv
    ctrl = ComputedTorque(ur5, np.hstack([100 * np.eye(n), 20 * np.eye(n)]))
    q0 = np.array([0.0, -1.2, 1.5, -1.9, -1.57, 0.0])
    traj = Quintic(q0, q0 + 0.3, 0.3)
    kw = dict(duration=0.4, noise=SensorNoise(), seed=5, substeps=2)
    _agree(simulate(ur5, ctrl, traj, fast=True, **kw), simulate(ur5, ctrl, traj, fast=False, **kw))


def test_float_loop_equals_reference_on_ur5_through_stick_and_slip(ur5, monkeypatch):
    """On a UR5 plant with Coulomb friction (2 N·m) and 10 % more mass on a wrist link than
    the model, a motion that comes to rest mixes free steps and stick checks, and the float
    loop's θ, θ̇, τ equal the numpy loop's to 1e-10."""
    from rbctrl.control.controller import ComputedTorque
    from rbctrl.simulation.plant import Plant
    from rbctrl.simulation.simulator import simulate
    from rbctrl.simulation.trajectories import Quintic

    names = ur5.joint_names
    model = ur5.perturbed(damping={j: 0.5 for j in names}, friction={j: 2.0 for j in names})
    plant = model.perturbed(mass_scale={"wrist_1_link": 1.1})
    n = ur5.nv
    ctrl = ComputedTorque(model, np.hstack([100 * np.eye(n), 20 * np.eye(n)]))
    q0 = np.array([0.0, -1.2, 1.5, -1.9, -1.57, 0.0])
    traj = Quintic(q0, q0 + np.array([0.2, 0.1, -0.1, 0.05, 0.08, 0.1]), 0.2)
    checked = []
    step = Plant.step
    monkeypatch.setattr(Plant, "step", lambda self, *a: checked.append(1) or step(self, *a))
    kw = dict(duration=0.5, q0=q0, v0=np.zeros(n))
    fast = simulate(plant, ctrl, traj, fast=True, **kw)
    assert 0 < len(checked) < 500  # the float loop hands only the stick checks to the Plant
    _agree(fast, simulate(plant, ctrl, traj, fast=False, **kw))
