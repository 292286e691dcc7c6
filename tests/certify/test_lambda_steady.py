"""Tests of rbctrl.certify.lambda_steady: the steady joint error from λ over the box."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
from lambda_cases import K_RR, rr_payload_spec

from rbctrl.certify.lambda_steady import SEARCH_MARGIN, steady_bound
from rbctrl.uncertainty.payload import attach_payload, fix_payload_mass


def test_single_pose_fixed_payload_is_the_rest_error(rr_frictionless, tmp_path):
    """One pose, a fixed 0.3 kg payload, no friction: the steady bound is
    |K_p⁻¹M̂⁻¹(g_loaded − ĝ)| (times the search margin) with g_loaded from a loaded copy's
    own gravity."""
    spec = fix_payload_mass(rr_payload_spec(rr_frictionless, tmp_path, masses=False), 0.3)
    q = np.array([0.7, 0.4])
    spec = replace(spec, q_range=np.array([q, q]).T)
    bound, widen, _, _, _ = steady_bound(rr_frictionless, spec, K_RR, n_states=4)
    dg = attach_payload(rr_frictionless, spec.payload, 0.3).gravity(q) - rr_frictionless.gravity(q)
    ref = np.abs(np.linalg.solve(K_RR[:, :2], np.linalg.solve(rr_frictionless.mass_matrix(q), dg)))
    np.testing.assert_allclose(bound, (1 + SEARCH_MARGIN) * ref, rtol=1e-9)
    assert np.all(widen == 0.0)


def test_corners_give_the_extreme_over_the_parameter_box(rr_frictionless, tmp_path):
    """At one pose the bound over masses ±3σ and payload 0–0.3 kg equals the largest
    |e_ss| over an 11 × 11 × 11 grid of the box (the map is multilinear: corners win), times
    the search margin."""
    spec = rr_payload_spec(rr_frictionless, tmp_path)
    q = np.array([1.1, 0.5])
    spec1 = replace(spec, q_range=np.array([q, q]).T)
    bound, _, _, n_corners, _ = steady_bound(rr_frictionless, spec1, K_RR, n_states=4)
    assert n_corners == 8
    M_hat, g_hat = rr_frictionless.mass_matrix(q), rr_frictionless.gravity(q)
    links = {lp.link: lp for lp in rr_frictionless.links}
    worst = np.zeros(2)
    for x1 in np.linspace(-3, 3, 11):
        for x2 in np.linspace(-3, 3, 11):
            scale = {"link1": 1 + 0.0653e-2 * x1, "link2": 1 + 0.0291e-2 * x2}
            plant = rr_frictionless.perturbed(mass_scale=scale)
            assert set(scale) <= set(links)
            for m in np.linspace(0.0, 0.3, 11):
                dg = attach_payload(plant, spec.payload, m).gravity(q) - g_hat
                e = np.linalg.solve(K_RR[:, :2], np.linalg.solve(M_hat, dg))
                worst = np.maximum(worst, np.abs(e))
    np.testing.assert_allclose(bound, (1 + SEARCH_MARGIN) * worst, rtol=1e-6)


def test_bound_is_above_a_dense_grid_of_the_state_box(rr_frictionless, tmp_path):
    """Over the whole RR state box the searched bound is ≥ the largest exact rest error
    |K_p⁻¹M̂⁻¹(g − ĝ)| on a 41 × 41 grid of q at every corner of the parameter box (masses
    ±3σ, payload 0 or 0.3 kg, plants built by perturbing and loading the model), and within
    2 % of it (the search is not looser than the grid's resolution)."""
    spec = rr_payload_spec(rr_frictionless, tmp_path)
    bound, _, _, _, info = steady_bound(rr_frictionless, spec, K_RR, n_states=64, n_check=64)
    plants = [
        attach_payload(
            rr_frictionless.perturbed(
                mass_scale={"link1": 1 + 3 * s1 * 0.0653e-2, "link2": 1 + 3 * s2 * 0.0291e-2}
            ),
            spec.payload,
            m,
        )
        for s1 in (-1, 1)
        for s2 in (-1, 1)
        for m in (0.0, 0.3)
    ]
    (a, b), (c, d) = spec.q_range
    worst = np.zeros(2)
    for q1 in np.linspace(a, b, 41):
        for q2 in np.linspace(c, d, 41):
            q = np.array([q1, q2])
            A = np.linalg.inv(K_RR[:, :2]) @ np.linalg.inv(rr_frictionless.mass_matrix(q))
            g_hat = rr_frictionless.gravity(q)
            for plant in plants:
                worst = np.maximum(worst, np.abs(A @ (plant.gravity(q) - g_hat)))
    assert np.all(bound >= worst)
    assert np.all(bound <= 1.02 * worst)
    assert np.all(info["checked_max"] <= bound + 1e-12)


def test_rest_set_bound_is_the_closed_form_per_joint():
    """At each state of a batch, each joint's friction rest-set bound equals
    √(kᵢᵀM̂⁻¹kᵢ)·(max_d √(Δg_dᵀM̂⁻¹Δg_d) + Σ_j δ_j √(M̂⁻¹)_jj) (D = I), and a matrix
    that is not positive definite gives an infinite bound."""
    from rbctrl.certify.lambda_steady import _rest_set_bound  # noqa: PLC2701

    rng = np.random.default_rng(2)
    n, m = 4, 3
    A = rng.normal(size=(m, n, n))
    M = A @ A.transpose(0, 2, 1) + n * np.eye(n)
    dg, delta, Kinv = rng.normal(size=(m, n, 5)), rng.uniform(0, 1, n), rng.normal(size=(n, n))
    got = _rest_set_bound(M, dg, delta, Kinv)
    for k in range(m):
        Si = np.linalg.inv(M[k])
        g = np.sqrt(np.einsum("id,ij,jd->d", dg[k], Si, dg[k])).max()
        rest = g + np.sum(delta * np.sqrt(np.diag(Si)))
        ref = np.sqrt(np.einsum("ri,ij,rj->r", Kinv, Si, Kinv)) * rest
        np.testing.assert_allclose(got[k], ref, rtol=1e-10)
    assert np.all(np.isinf(_rest_set_bound(-M, dg, delta, Kinv)))
