"""Tests of rbctrl.experiments.hold: holding still with an unknown payload."""

from __future__ import annotations

import numpy as np
import pytest

from rbctrl.experiments.hold import rest_reference, run_hold_check


@pytest.fixture(scope="module")
def rr_frictionless(rr):
    """The RR arm without Coulomb friction (a unique rest point)."""
    from rbctrl.uncertainty.inertia_sampling import robot_with_body_parameters

    return robot_with_body_parameters(
        rr, rr.dynamic_parameters().reshape(2, 10), coulomb=np.zeros(2)
    )


K_RR = np.hstack([100.0 * np.eye(2), 20.0 * np.eye(2)])


def _bound(steady, peak):
    from rbctrl.certify.lambda_bound import LambdaBound

    return LambdaBound(
        per_joint_steady=np.array(steady),
        per_joint_peak=np.array(peak),
        lambda_max=np.ones(2),
        n_samples=1,
        method="test",
        margin=1.0,
        steady_friction=np.zeros(2),
        worst_q=np.zeros((2, 2)),
        n_corners=0,
    )


def test_aimed_hold_rests_at_the_pose(rr_frictionless):
    """Holding θᵈ = rest_reference(q) with the payload, the arm comes to rest at q itself,
    and its steady error is θᵈ − q."""
    from rbctrl.uncertainty.payload import attach_payload, make_payload

    robot, q = rr_frictionless, np.array([1.2, -0.4])
    hold = run_hold_check(robot, K_RR, _bound([1.0, 1.0], [1.0, 1.0]), [0.3], [q], duration=8.0,
                          aim=True)  # fmt: skip
    np.testing.assert_allclose(hold.rest[0, 0], q, atol=1e-6)
    qd = rest_reference(robot, attach_payload(robot, make_payload(robot, 0.3), 0.3), K_RR, q)
    np.testing.assert_allclose(hold.steady[0, 0], np.abs(qd - q), rtol=1e-4)
    assert np.abs(qd - q).min() > 1e-2  # the aim moves the reference
    assert hold.drift[0, 0] < 1e-6 and hold.holds


def test_a_perturbed_plant_rests_with_its_own_gravity_error(rr_frictionless):
    """With a plant whose link 2 is 5 % heavier and no payload, the hold's steady error is
    |K_p⁻¹M̂⁻¹(g_plant − ĝ)| at the configuration the arm rests at."""
    robot = rr_frictionless
    plant = robot.perturbed(mass_scale={"link2": 1.05})
    hold = run_hold_check(robot, K_RR, _bound([1.0, 1.0], [1.0, 1.0]), [0.0], [[0.3, 0.8]],
                          duration=8.0, plant=plant)  # fmt: skip
    rest = hold.rest[0, 0]
    dg = plant.gravity(rest) - robot.gravity(rest)
    ref = np.abs(np.linalg.solve(K_RR[:, :2], np.linalg.solve(robot.mass_matrix(rest), dg)))
    assert ref.max() > 1e-3
    np.testing.assert_allclose(hold.steady[0, 0], ref, rtol=1e-4)
