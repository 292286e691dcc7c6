"""Tests of rbctrl.simulation.trajectories: steps, quintics and the workspace circle with IK."""

import numpy as np
import pytest

from rbctrl.errors import InvalidInputError
from rbctrl.simulation.inverse_kinematics import circle_trajectory, planar_rr
from rbctrl.simulation.trajectories import Circle, Hold, JointStep, Quintic


def _fd_consistent(t, q, qd, qdd, tol):
    h = t[1] - t[0]
    assert np.max(np.abs((q[2:] - q[:-2]) / (2 * h) - qd[1:-1])) < tol
    assert np.max(np.abs((qd[2:] - qd[:-2]) / (2 * h) - qdd[1:-1])) < tol


def test_quintic_boundary_and_derivatives():
    """The quintic starts and ends at rest at its end points and its derivatives agree."""
    tr = Quintic([0.0, 1.0], [1.0, -1.0], duration=2.0, t0=0.5)
    t = np.linspace(0.0, 3.0, 3001)
    q, qd, qdd = tr.sample(t)
    assert np.allclose(q[0], [0, 1]) and np.allclose(q[-1], [1, -1])
    assert np.allclose(qd[[0, -1]], 0) and np.allclose(qdd[[0, -1]], 0)
    inner = np.linspace(0.51, 2.49, 1981)  # the jerk jumps at the end points
    _fd_consistent(inner, *tr.sample(inner), 1e-5)


def test_step_and_hold_values():
    """A step holds q0 before t_step and q1 from t_step on, with zero derivatives."""
    q, qd, qdd = JointStep([0, 0], [np.pi / 60, np.pi / 36], t_step=0.1).sample([0.0, 0.1])
    assert np.allclose(q, [[0, 0], [np.pi / 60, np.pi / 36]]) and not qd.any() and not qdd.any()
    assert np.allclose(Hold([1.0, 2.0]).sample([0, 1])[0], [[1, 2], [1, 2]])


def test_rr_closed_form_circle_matches_forward_kinematics(rr):
    """The RR closed-form IK puts the tip on the circle to 1e-9 m with consistent rates."""
    arm = planar_rr(rr)
    assert arm is not None and arm.l1 == pytest.approx(0.25) and arm.l2 == pytest.approx(0.25)
    circle = Circle(arm.origin + 0.3 * arm.axis1, arm.axis1, arm.axis2, 0.1, 2.0)
    tr = circle_trajectory(rr, circle)
    t = np.linspace(0, 2.0, 2001)
    q, qd, qdd = tr.sample(t)
    p = circle.kinematics(t)[0]
    err = max(np.linalg.norm(rr.frame_position(a) - b) for a, b in zip(q, p))
    assert err < 1e-9
    _fd_consistent(t, q, qd, qdd, 1e-4)


def test_clik_circle_on_ur5(ur5):
    """CLIK puts the UR5 tip on the circle to 1e-6 m with θ̇ᵈ, θ̈ᵈ consistent by differences."""
    assert planar_rr(ur5) is None
    q0 = np.array([0.0, -1.2, 1.5, -1.9, -1.57, 0.0])
    p0 = ur5.frame_position(q0)
    circle = Circle(p0 - [0, 0.1, 0], [0, 1, 0], [0, 0, 1], 0.1, 2.0)
    t = np.linspace(0, 0.5, 501)
    tr = circle_trajectory(ur5, circle, t_grid=t, q0=q0)
    q, qd, qdd = tr.sample(t)
    p = circle.kinematics(t)[0]
    assert max(np.linalg.norm(ur5.frame_position(a) - b) for a, b in zip(q, p)) < 1e-6
    _fd_consistent(t, q, qd, qdd, 1e-5)


def test_bad_trajectories_are_refused(rr):
    """NaN end points, parallel circle axes and off-plane circles raise InvalidInputError."""
    with pytest.raises(InvalidInputError):
        JointStep([0, np.nan], [0, 0])
    with pytest.raises(InvalidInputError):
        Circle([0, 0, 0], [1, 0, 0], [2, 0, 0], 0.1, 1.0)
    off = Circle([0.3, 0.05, 0], [1, 0, 0], [0, 1, 0], 0.1, 1.0)
    with pytest.raises(InvalidInputError):
        circle_trajectory(rr, off).sample([0.0, 0.1])
