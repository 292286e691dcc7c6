"""Tests of rbctrl.control.controller: the computed-torque law of Eq. (10) and its gains."""

import numpy as np
import pytest

from rbctrl.control.baselines import PAPER_K
from rbctrl.control.baselines import pd_gain as pd_gains
from rbctrl.control.controller import ComputedTorque, check_gains, closed_loop_poles
from rbctrl.errors import InvalidInputError


def test_paper_gain_is_stable_with_u_minus_kx():
    """Eq. (39) with u = −Kx gives the roots of det(s²I + sK_d + K_p), all stable."""
    Kp, Kd = PAPER_K[:, :2], PAPER_K[:, 2:]
    # det(s²I + s Kd + Kp) as a quartic, expanded by hand for 2×2 blocks
    a = [1.0, Kd[0, 0] + Kd[1, 1], 0.0, 0.0, 0.0]
    a[2] = Kp[0, 0] + Kp[1, 1] + Kd[0, 0] * Kd[1, 1] - Kd[0, 1] * Kd[1, 0]
    a[3] = Kd[0, 0] * Kp[1, 1] + Kp[0, 0] * Kd[1, 1] - Kd[0, 1] * Kp[1, 0] - Kp[0, 1] * Kd[1, 0]
    a[4] = np.linalg.det(Kp)
    roots = np.sort_complex(np.roots(a))
    poles = np.sort_complex(closed_loop_poles(PAPER_K))
    assert np.allclose(roots, poles, rtol=1e-9)
    assert np.all(poles.real < 0)
    assert np.allclose(np.sort(poles.real)[:2], [-98.487, -54.679], atol=1e-2)


def test_pd_gains_are_critically_damped():
    """PD gains k_p = ω², k_d = 2ζω with ζ = 1 put a double pole at −ω."""
    K = pd_gains(3, omega_n=1.8, zeta=1.0)
    assert K[0, 0] == pytest.approx(3.24) and K[0, 3] == pytest.approx(3.6)
    assert np.allclose(closed_loop_poles(K), -1.8, atol=1e-6)


def test_perfect_model_gives_commanded_acceleration(rr):
    """With M̂ = M and ĥ = h the plant accelerates at θ̈ᵈ + K_p e + K_d ė."""
    ctrl = ComputedTorque(rr, PAPER_K)
    q, v = np.array([0.3, -0.7]), np.array([0.5, -0.4])
    qd, vd, ad = np.array([0.35, -0.6]), np.array([0.1, 0.2]), np.array([1.0, -2.0])
    tau = ctrl.torque(q, v, qd, vd, ad)
    acc = rr.forward_dynamics(q, v, tau)
    expected = ad + PAPER_K[:, :2] @ (qd - q) + PAPER_K[:, 2:] @ (vd - v)
    assert np.allclose(acc, expected, atol=1e-9)


def test_friction_compensation_at_rest_follows_command(rr):
    """At rest the Coulomb term takes the sign of the commanded acceleration."""
    ctrl = ComputedTorque(rr, pd_gains(2))
    q = np.zeros(2)
    tau = ctrl.torque(q, np.zeros(2), np.array([0.1, -0.1]), np.zeros(2), np.zeros(2))
    a_cmd = 3.24 * np.array([0.1, -0.1])
    rigid = rr.mass_matrix(q) @ a_cmd + rr.gravity(q)
    assert np.allclose(tau - rigid, rr.coulomb * np.sign(a_cmd))


def test_saturation_clips_at_effort_limits(rr):
    """With saturate=True no torque exceeds the URDF effort limit."""
    ctrl = ComputedTorque(rr, 1e4 * pd_gains(2), saturate=True)
    tau = ctrl.torque(np.zeros(2), np.zeros(2), np.array([3.0, -3.0]), np.zeros(2), np.zeros(2))
    assert np.allclose(np.abs(tau), rr.effort_limit)


@pytest.mark.parametrize("K", [np.zeros((2, 3)), np.full((2, 4), np.nan), np.zeros((4, 2)), "abc"])
def test_bad_gains_are_refused(rr, K):
    """Gains of the wrong shape or with NaN raise InvalidInputError."""
    with pytest.raises(InvalidInputError):
        ComputedTorque(rr, K)
    with pytest.raises(InvalidInputError):
        check_gains(K, 2)
