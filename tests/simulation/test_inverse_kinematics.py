"""Tests of rbctrl.simulation.inverse_kinematics: the workspace circle in joint space."""

from __future__ import annotations

import numpy as np
import pinocchio as pin
import pytest

from rbctrl.simulation.inverse_kinematics import circle_trajectory, planar_rr
from rbctrl.simulation.trajectories import Circle


def _fd_consistent(t, q, qd, qdd, tol):
    h = t[1] - t[0]
    assert np.max(np.abs((q[2:] - q[:-2]) / (2 * h) - qd[1:-1])) < tol
    assert np.max(np.abs((qd[2:] - qd[:-2]) / (2 * h) - qdd[1:-1])) < tol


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


@pytest.mark.parametrize("elbow", [1.0, -1.0])
def test_rr_closed_form_rates_solve_pinocchios_jacobian(rr, elbow):
    """On both elbow branches the closed-form θ̇ᵈ, θ̈ᵈ satisfy J θ̇ᵈ = ṗ and J θ̈ᵈ + J̇ θ̇ᵈ = p̈ with
    J, J̇ from Pinocchio's frame Jacobian and its time variation, to 1e-11."""
    from dataclasses import replace

    arm = replace(planar_rr(rr), elbow=elbow)
    circle = Circle(arm.origin + 0.3 * arm.axis1, arm.axis1, arm.axis2, 0.12, 1.5, phase=0.4)
    t = np.linspace(0, 1.5, 61)
    q, qd, qdd = arm.inverse(*circle.kinematics(t))
    _, pd, pdd = circle.kinematics(t)
    m, d, frame = rr.model, rr.model.createData(), pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    for k in range(t.size):
        J = pin.computeFrameJacobian(m, d, q[k], rr.tip_id, frame)[:3]
        pin.computeJointJacobiansTimeVariation(m, d, q[k], qd[k])
        Jdot = pin.getFrameJacobianTimeVariation(m, d, rr.tip_id, frame)[:3]
        np.testing.assert_allclose(J @ qd[k], pd[k], rtol=0, atol=1e-11)
        np.testing.assert_allclose(J @ qdd[k] + Jdot @ qd[k], pdd[k], rtol=0, atol=1e-11)


def test_rr_circle_sample_equals_the_world_path(rr):
    """A circle with rotated in-plane axes sampled in the arm's plane coordinates gives the
    joint path of PlanarRR.inverse on its world samples to 1e-12; tilted out of the plane by
    1e-6 rad it is refused."""
    from rbctrl.errors import InvalidInputError
    from rbctrl.simulation.inverse_kinematics import PlanarRRCircle

    arm = planar_rr(rr)
    u, w = arm.axis1, arm.axis2
    a1, a2 = np.cos(0.7) * u + np.sin(0.7) * w, -np.sin(0.7) * u + np.cos(0.7) * w
    circle = Circle(arm.origin + 0.25 * u + 0.1 * w, a1, a2, 0.08, 1.3, phase=0.2)
    t = np.linspace(0, 1.3, 401)
    slow = arm.inverse(*circle.kinematics(t))
    for fast, ref in zip(PlanarRRCircle(circle, arm).sample(t), slow):
        np.testing.assert_allclose(fast, ref, rtol=0, atol=1e-12)
    normal = np.cross(u, w)
    tilted = Circle(circle.center, a1, np.cos(1e-6) * a2 + np.sin(1e-6) * normal, 0.08, 1.3)
    with pytest.raises(InvalidInputError, match="plane"):
        PlanarRRCircle(tilted, arm).sample(t)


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
