"""Tests of rbctrl.simulation.trajectories: steps, holds, quintics and bad input."""

import numpy as np
import pytest

from rbctrl.errors import InvalidInputError
from rbctrl.simulation.inverse_kinematics import circle_trajectory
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


def test_bad_trajectories_are_refused(rr):
    """NaN end points, parallel circle axes and off-plane circles raise InvalidInputError."""
    with pytest.raises(InvalidInputError):
        JointStep([0, np.nan], [0, 0])
    with pytest.raises(InvalidInputError):
        Circle([0, 0, 0], [1, 0, 0], [2, 0, 0], 0.1, 1.0)
    off = Circle([0.3, 0.05, 0], [1, 0, 0], [0, 1, 0], 0.1, 1.0)
    with pytest.raises(InvalidInputError):
        circle_trajectory(rr, off).sample([0.0, 0.1])
