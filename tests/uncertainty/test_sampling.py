"""Tests of rbctrl.uncertainty.sampling: batched Latin-Hypercube Monte Carlo of η, λ, φ."""

from __future__ import annotations

import numpy as np
import pytest

from rbctrl.errors import UncertaintyError
from rbctrl.model.catalogue import locate_robot
from rbctrl.model.robot import Robot
from rbctrl.uncertainty import sampling
from rbctrl.uncertainty._reference import sample_error_models_naive
from rbctrl.uncertainty.sampling import link_dynamics, sample_error_models
from rbctrl.uncertainty.spec import default_spec, load_spec

#: Table 4 of the paper: min and max of φ = M⁻¹ for 0 ≤ θ ≤ π.
TABLE4_MIN = np.array([[32.0, -128.0], [-128.0, 64.0]])
TABLE4_MAX = np.array([[64.0, 0.0], [0.0, 320.0]])


@pytest.fixture(scope="module")
def rr_spec(rr):
    return load_spec(rr, locate_robot("rr_planar").uncertainty)


@pytest.mark.parametrize("name", ["rr_planar", "ur5"])
def test_batched_equals_naive(name):
    """The regressor-batched evaluation equals the naive per-sample loop to 1e-9."""
    robot = Robot.from_name(name)
    spec = load_spec(robot, locate_robot(name).uncertainty)
    fast = sample_error_models(robot, spec, 6, 5, seed=3)
    slow = sample_error_models_naive(robot, spec, 6, 5, seed=3)
    for key in ("eta", "lam", "phi"):
        a, b = getattr(fast, key), getattr(slow, key)
        assert np.abs(a - b).max() <= 1e-9 * max(1.0, np.abs(b).max())


def test_link_shares_sum_to_dynamics(rr):
    """The per-link shares of M and h sum to M(q) and C(q, q̇)q̇ + g(q)."""
    q, v = np.array([0.4, 1.2]), np.array([0.3, -0.7])
    Ml, hl = link_dynamics(rr, q, v)
    np.testing.assert_allclose(Ml.sum(0), rr.mass_matrix(q), atol=1e-14)
    rigid = rr.nonlinear_effects(q, v) - rr.friction(v)
    np.testing.assert_allclose(hl.sum(0), rigid, atol=1e-12)


def test_table4_reproduced(rr, rr_spec):
    """φ's bounds reproduce Table 4 of the paper within 1 % of each entry's range."""
    b = sample_error_models(rr, rr_spec, 200, 200, seed=0).bounds()["phi"]
    tol = 0.01 * (TABLE4_MAX - TABLE4_MIN)
    assert np.all(np.abs(b["min"] - TABLE4_MIN) <= tol)
    assert np.all(np.abs(b["max"] - TABLE4_MAX) <= tol)


def test_eta_near_identity(rr, rr_spec):
    """η stays within a few σ of the identity, and η12 vanishes (Table 2's 0.0000)."""
    b = sample_error_models(rr, rr_spec, 200, 50, seed=0).bounds()["eta"]
    assert np.abs(b["min"] - np.eye(2)).max() < 0.01
    assert np.abs(b["max"] - np.eye(2)).max() < 0.01
    assert max(abs(b["min"][0, 1]), abs(b["max"][0, 1])) < 1e-12


def test_no_uncertainty_gives_exact_identity(rr):
    """With σ = 0 everywhere η = I and λ = 0 exactly (to rounding)."""
    spec = default_spec(rr)
    spec = type(spec)(parameters=(), q_range=spec.q_range, v_range=spec.v_range)
    s = sample_error_models(rr, spec, 3, 7, seed=1)
    np.testing.assert_allclose(s.eta, np.broadcast_to(np.eye(2), s.eta.shape), atol=1e-12)
    assert np.abs(s.lam).max() < 1e-9


def test_same_seed_same_numbers(rr, rr_spec):
    """The same seed gives the same samples; another seed gives others."""
    a = sample_error_models(rr, rr_spec, 20, 10, seed=7)
    b = sample_error_models(rr, rr_spec, 20, 10, seed=7)
    c = sample_error_models(rr, rr_spec, 20, 10, seed=8)
    np.testing.assert_array_equal(a.phi, b.phi)
    np.testing.assert_array_equal(a.lam, b.lam)
    assert np.abs(a.lam - c.lam).max() > 0


def test_states_inside_box(rr, rr_spec):
    """Sampled states are Latin-Hypercube stratified inside the state box."""
    s = sample_error_models(rr, rr_spec, 2, 50, seed=2)
    assert np.all((s.q >= 0) & (s.q <= np.pi)) and np.all(np.abs(s.v) <= 1)
    strata = np.floor(s.q[:, 0] / np.pi * 50).astype(int)
    assert sorted(strata) == list(range(50))


@pytest.mark.parametrize("n, s", [(1, 10), (10, 1), (2.5, 10)])
def test_bad_counts(rr, rr_spec, n, s):
    """N or S below 2 (or not whole) raises UncertaintyError."""
    with pytest.raises(UncertaintyError):
        sample_error_models(rr, rr_spec, n, s)


def test_memory_cap(rr, rr_spec, monkeypatch):
    """A request beyond the memory cap is refused before any work."""
    monkeypatch.setattr(sampling, "MAX_SAMPLE_BYTES", 1000)
    with pytest.raises(UncertaintyError, match="GiB"):
        sample_error_models(rr, rr_spec, 100, 100)


def test_progress_reported(rr, rr_spec):
    """The progress callback counts up to S of S."""
    seen = []
    sample_error_models(rr, rr_spec, 4, 6, progress=lambda d, t: seen.append((d, t)))
    assert seen[-1] == (6, 6) and all(t == 6 for _, t in seen)
    assert [d for d, _ in seen] == sorted(d for d, _ in seen)


def test_truncated_draws_stay_in_bounds(rr, rr_spec):
    """With truncate=1 every ξ lies in [−1, 1] and still covers most of it."""
    s = sample_error_models(rr, rr_spec, 500, 2, seed=4, truncate=1.0)
    assert np.abs(s.xi).max() <= 1.0
    assert np.abs(s.xi).max() > 0.99
    with pytest.raises(UncertaintyError):
        sample_error_models(rr, rr_spec, 5, 2, truncate=-1.0)


@pytest.mark.parametrize("n", [2, 3, 6, 7, 9])
def test_batched_inverse_matches_lapack(n):
    """The batched SPD inverse equals numpy's LAPACK inverse to 1e-12 relative."""
    rng = np.random.default_rng(n)
    A = rng.standard_normal((50, n, n))
    M = A @ A.transpose(0, 2, 1) + 0.1 * np.eye(n)
    ref = np.linalg.inv(M)
    out = sampling._inverse(M)
    assert np.abs(out - ref).max() <= 1e-12 * np.abs(ref).max()
