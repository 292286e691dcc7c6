"""Tests of rbctrl.experiments.hold: holding still with an unknown payload."""

from __future__ import annotations

import numpy as np
from lambda_cases import K_RR, stand_in_bound

from rbctrl.experiments.hold import rest_reference, run_hold_check


def test_aimed_hold_rests_at_the_pose(rr_frictionless):
    """Holding θᵈ = rest_reference(q) with the payload, the arm comes to rest at q itself,
    and its steady error is θᵈ − q."""
    from rbctrl.uncertainty.payload import attach_payload, make_payload

    robot, q = rr_frictionless, np.array([1.2, -0.4])
    bound = stand_in_bound([1.0, 1.0], [1.0, 1.0])
    hold = run_hold_check(robot, K_RR, bound, [0.3], [q], duration=8.0, aim=True)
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
    hold = run_hold_check(robot, K_RR, stand_in_bound([1.0, 1.0], [1.0, 1.0]), [0.0], [[0.3, 0.8]],
                          duration=8.0, plant=plant)  # fmt: skip
    rest = hold.rest[0, 0]
    dg = plant.gravity(rest) - robot.gravity(rest)
    ref = np.abs(np.linalg.solve(K_RR[:, :2], np.linalg.solve(robot.mass_matrix(rest), dg)))
    assert ref.max() > 1e-3
    np.testing.assert_allclose(hold.steady[0, 0], ref, rtol=1e-4)
