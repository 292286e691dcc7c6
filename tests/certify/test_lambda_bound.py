"""Tests of rbctrl.certify.lambda_bound: joint-error bounds from the model mismatch λ."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from rbctrl.certify.lambda_bound import error_sentence, lambda_bound, steady_bound
from rbctrl.errors import InvalidInputError
from rbctrl.experiments.pickup import run_hold_check
from rbctrl.uncertainty.inertia_sampling import robot_with_body_parameters
from rbctrl.uncertainty.payload import attach_payload, fix_payload_mass
from rbctrl.uncertainty.sampling import sample_error_models
from rbctrl.uncertainty.spec import load_spec

K_RR = np.hstack([100.0 * np.eye(2), 20.0 * np.eye(2)])
STATES = "[states]\nq = [[0.0, 3.14159265], [0.0, 3.14159265]]\nv = [[-1.0, 1.0], [-1.0, 1.0]]\n"


@pytest.fixture(scope="module")
def frictionless(rr):
    """The RR arm without Coulomb friction (its rest point is unique)."""
    return robot_with_body_parameters(
        rr, rr.dynamic_parameters().reshape(2, 10), coulomb=np.zeros(2)
    )


def _spec(robot, tmp_path, payload="[0.0, 0.3]", masses=True):
    text = "[parameters]\n"
    if masses:
        text += '"link1.mass" = { sigma_percent = 0.0653 }\n'
        text += '"link2.mass" = { sigma_percent = 0.0291 }\n'
    path = tmp_path / "spec.toml"
    path.write_text(text + STATES + f"[payload]\nmass = {payload}\n")
    return load_spec(robot, path)


def test_single_pose_fixed_payload_is_the_rest_error(frictionless, tmp_path):
    """One pose, a fixed 0.3 kg payload, no friction: the steady bound is
    |K_p⁻¹M̂⁻¹(g_loaded − ĝ)| with g_loaded from a loaded copy's own gravity."""
    spec = fix_payload_mass(_spec(frictionless, tmp_path, masses=False), 0.3)
    q = np.array([0.7, 0.4])
    spec = replace(spec, q_range=np.array([q, q]).T)
    bound, widen, _, _, _ = steady_bound(frictionless, spec, K_RR, n_states=4)
    dg = attach_payload(frictionless, spec.payload, 0.3).gravity(q) - frictionless.gravity(q)
    ref = np.abs(np.linalg.solve(K_RR[:, :2], np.linalg.solve(frictionless.mass_matrix(q), dg)))
    np.testing.assert_allclose(bound, ref, rtol=1e-9)
    assert np.all(widen == 0.0)


def test_corners_give_the_extreme_over_the_parameter_box(frictionless, tmp_path):
    """At one pose the bound over masses ±3σ and payload 0–0.3 kg equals the largest
    |e_ss| over an 11 × 11 × 11 grid of the box (the map is multilinear: corners win)."""
    spec = _spec(frictionless, tmp_path)
    q = np.array([1.1, 0.5])
    spec1 = replace(spec, q_range=np.array([q, q]).T)
    bound, _, _, n_corners, _ = steady_bound(frictionless, spec1, K_RR, n_states=4)
    assert n_corners == 8
    M_hat, g_hat = frictionless.mass_matrix(q), frictionless.gravity(q)
    links = {lp.link: lp for lp in frictionless.links}
    worst = np.zeros(2)
    for x1 in np.linspace(-3, 3, 11):
        for x2 in np.linspace(-3, 3, 11):
            scale = {"link1": 1 + 0.0653e-2 * x1, "link2": 1 + 0.0291e-2 * x2}
            plant = frictionless.perturbed(mass_scale=scale)
            assert set(scale) <= set(links)
            for m in np.linspace(0.0, 0.3, 11):
                dg = attach_payload(plant, spec.payload, m).gravity(q) - g_hat
                e = np.linalg.solve(K_RR[:, :2], np.linalg.solve(M_hat, dg))
                worst = np.maximum(worst, np.abs(e))
    np.testing.assert_allclose(bound, worst, rtol=1e-6)


def test_hold_without_friction_is_bounded_within_three_times(frictionless, tmp_path):
    """Holding still after picking up 0.15 or 0.3 kg (no friction): every simulated steady
    error is within the certified bound, and the bound is ≤ 3× the largest of them."""
    spec = _spec(frictionless, tmp_path)
    s = sample_error_models(frictionless, spec, 20, 20, seed=1)
    lb = lambda_bound(frictionless, spec, K_RR, s, n_states=64)
    poses = np.vstack([[0.6, 0.9], lb.worst_q])
    hold = run_hold_check(
        frictionless, K_RR, lb, [0.15, 0.3], poses, payload=spec.payload, duration=3.0
    )
    assert hold.holds and hold.largest > 0.01
    assert hold.ratio <= 3.0
    assert hold.to_dict()["ratio_bound_over_largest"] == pytest.approx(hold.ratio)


def test_hold_with_stick_slip_friction_stays_bounded(rr, tmp_path):
    """With the RR arm's Coulomb friction (its ±3σ spread) the rest-set bound still holds
    every simulated steady error after a 0.3 kg pick-up."""
    text = rr.urdf_path.with_suffix(".uncertainty.toml").read_text()
    path = tmp_path / "rr.toml"
    path.write_text(text + "\n[payload]\nmass = [0.0, 0.3]\n")
    spec = load_spec(rr, path)
    bound, widen, qs, _, _ = steady_bound(rr, spec, K_RR, n_states=64)
    assert np.all(widen > 0)  # friction widens the rest set
    lb = lambda_bound(rr, spec, K_RR, sample_error_models(rr, spec, 10, 10), n_states=64)
    np.testing.assert_allclose(lb.per_joint_steady, bound)
    hold = run_hold_check(rr, K_RR, lb, [0.3], qs, payload=spec.payload, duration=3.0)
    assert hold.holds


def test_lambda_range_margin_and_sentence(frictionless, tmp_path):
    """λ̄ is the margin times the sampled max |λ_i|; the sentence names both channels; a
    margin below 1 is refused."""
    spec = _spec(frictionless, tmp_path)
    s = sample_error_models(frictionless, spec, 10, 10, seed=2)
    lb = lambda_bound(frictionless, spec, K_RR, s, margin=1.25, n_states=16)
    np.testing.assert_allclose(lb.lambda_max, 1.25 * np.abs(s.lam).max(axis=0))
    assert lb.n_samples == 100 and np.isnan(lb.peak)
    text = error_sentence(lb, gamma=2.5)
    assert f"{lb.steady:.3g} rad" in text and "(lambda)" in text and "disturbance (w" in text
    assert "2.5 ||w||_2" in text and "||w||_2" not in error_sentence(lb)
    assert lb.to_dict()["per_joint_peak_rad"] == [None, None]
    with pytest.raises(InvalidInputError, match="margin"):
        lambda_bound(frictionless, spec, K_RR, s, margin=0.5)


def test_rest_set_bound_is_the_closed_form_per_joint():
    """Each joint's friction rest-set bound equals √(kᵢᵀS⁻¹kᵢ)·(max_d √(Δg_dᵀS⁻¹Δg_d) +
    Σ_j δ_j √(S⁻¹)_jj) with S = sym(D M̂), computed for all joints at once."""
    from rbctrl.certify.lambda_bound import _scaled_bound  # noqa: PLC2701

    rng = np.random.default_rng(2)
    n = 4
    A = rng.normal(size=(n, n))
    M = A @ A.T + n * np.eye(n)
    dg, delta, Kinv = rng.normal(size=(5, n)), rng.uniform(0, 1, n), rng.normal(size=(n, n))
    z = rng.normal(scale=0.3, size=n)
    D = np.exp(z)
    Si = np.linalg.inv(0.5 * (D[:, None] * M + (D[:, None] * M).T))
    g = np.sqrt(np.einsum("di,ij,dj->d", dg * D, Si, dg * D)).max()
    rest = g + np.sum(delta * D * np.sqrt(np.diag(Si)))
    ref = np.sqrt(np.einsum("ri,ij,rj->r", Kinv, Si, Kinv)) * rest
    np.testing.assert_allclose(_scaled_bound(z, M, dg, delta, Kinv), ref, rtol=1e-10)
    assert _scaled_bound(z, -M, dg, delta, Kinv).tolist() == [np.inf] * n
