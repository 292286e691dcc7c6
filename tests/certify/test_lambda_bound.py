"""Tests of rbctrl.certify.lambda_bound: joint-error bounds from the model mismatch λ."""

from __future__ import annotations

import numpy as np
import pytest
from lambda_cases import K_RR, rr_payload_spec

from rbctrl.certify.lambda_bound import (
    LambdaBound,
    error_sentence,
    lambda_bound,
    steady_bound,
)
from rbctrl.errors import InvalidInputError
from rbctrl.experiments.pickup import run_hold_check
from rbctrl.uncertainty.sampling import sample_error_models
from rbctrl.uncertainty.spec import load_spec


def test_hold_without_friction_is_bounded_within_three_times(rr_frictionless, tmp_path):
    """Holding still after picking up 0.15 or 0.3 kg (no friction): every simulated steady
    error is within the certified bound, and the bound is ≤ 3× the largest of them."""
    spec = rr_payload_spec(rr_frictionless, tmp_path)
    s = sample_error_models(rr_frictionless, spec, 20, 20, seed=1)
    lb = lambda_bound(rr_frictionless, spec, K_RR, s, n_states=64)
    poses = np.vstack([[0.6, 0.9], lb.worst_q])
    hold = run_hold_check(
        rr_frictionless, K_RR, lb, [0.15, 0.3], poses, payload=spec.payload, duration=3.0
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


def test_lambda_range_margin_and_sentence(rr_frictionless, tmp_path):
    """λ̄ is the margin times the sampled max |λ_i|; the sentence names both channels; a
    margin below 1 is refused."""
    spec = rr_payload_spec(rr_frictionless, tmp_path)
    s = sample_error_models(rr_frictionless, spec, 10, 10, seed=2)
    lb = lambda_bound(rr_frictionless, spec, K_RR, s, margin=1.25, n_states=16)
    np.testing.assert_allclose(lb.lambda_max, 1.25 * np.abs(s.lam).max(axis=0))
    assert lb.n_samples == 100 and np.isnan(lb.peak)
    text = error_sentence(lb, gamma=2.5)
    assert f"{lb.steady:.3g} rad" in text and "(lambda)" in text and "disturbance (w" in text
    assert "2.5 ||w||_2" in text and "||w||_2" not in error_sentence(lb)
    assert lb.to_dict()["per_joint_peak_rad"] == [None, None]
    with pytest.raises(InvalidInputError, match="margin"):
        lambda_bound(rr_frictionless, spec, K_RR, s, margin=0.5)


def test_sentence_names_the_covered_set_and_round_trips(rr_frictionless, rr, tmp_path):
    """The sentence says which set the bound covers (the state box's rest poses, the
    parameters, friction or none); the design.json block reads back to the same bound."""
    spec = rr_payload_spec(rr_frictionless, tmp_path)
    s = sample_error_models(rr_frictionless, spec, 5, 5, seed=3)
    lb = lambda_bound(rr_frictionless, spec, K_RR, s, n_states=16)
    text = error_sentence(lb, gamma=1.5)
    assert (
        "over rest poses in the state box" in text
        and "declared mass parameters over their box" in text
    )
    assert "no friction" in text and "no joint-error bound in rad" in text
    back = LambdaBound.from_dict(lb.to_dict())
    np.testing.assert_allclose(back.per_joint_steady, lb.per_joint_steady)
    np.testing.assert_allclose(back.worst_q, lb.worst_q)
    assert back.covers == lb.covers and np.isnan(back.peak)
    text_rr = error_sentence(lambda_bound(rr, spec, K_RR, s, n_states=16))
    assert "Coulomb friction" in text_rr


@pytest.mark.slow
def test_ur5_payload_bound_holds_every_hold_within_three_times(ur5):
    """UR5 designed over the bundled 0–3 kg payload: holding the start pose, 3 random poses
    of the state box and (aimed at) the bound's worst poses with 1.5 and 3 kg, every
    simulated steady error is within its joint's bound and the bound is ≤ 3× the largest."""
    from rbctrl.experiments.scaling import start_pose
    from rbctrl.pipeline.design import run_design
    from rbctrl.uncertainty.options import SamplingOptions
    from rbctrl.uncertainty.payload import payload_spec_path

    d = run_design(ur5, uncertainty=payload_spec_path("ur5"), sampling=SamplingOptions(100, 30))
    lb, K, spec = d.lambda_bound, d.result.K, d.uncertainty.spec
    lo, hi = spec.q_range.T
    poses = np.vstack(
        [start_pose(ur5), lo + np.random.default_rng(4).uniform(size=(3, 6)) * (hi - lo)]
    )
    masses = [1.5, 3.0]
    held = run_hold_check(ur5, K, lb, masses, poses, payload=spec.payload)
    aimed = run_hold_check(ur5, K, lb, masses, lb.worst_q, payload=spec.payload, aim=True)
    steady = np.concatenate([held.steady.reshape(-1, 6), aimed.steady.reshape(-1, 6)])
    assert np.all(steady <= lb.per_joint_steady)
    assert lb.steady <= 3.0 * steady.max()
    assert max(held.drift.max(), aimed.drift.max()) < 1e-3 * steady.max()
    np.testing.assert_allclose(aimed.rest[1], lb.worst_q, atol=1e-4)
