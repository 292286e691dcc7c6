"""Tests of rbctrl.synthesis.norms: independent H∞ norms and fresh-plant checks."""

import control
import numpy as np
import pytest

from rbctrl.certify.samples import check_samples
from rbctrl.synthesis.lmi import Weights
from rbctrl.synthesis.norms import hinf_norm


def test_first_order_closed_form():
    """‖1/(s+a)‖∞ = 1/a (peak at ω = 0; Zhou, Doyle & Glover 1996, Ch. 4)."""
    for a in (0.1, 1.0, 37.0):
        assert hinf_norm([[-a]], [[1.0]], [[1.0]], [[0.0]]) == pytest.approx(1 / a, rel=1e-7)


def test_lightly_damped_second_order_peak():
    """ωn²/(s²+2ζωn s+ωn²) peaks at 1/(2ζ√(1−ζ²)) for ζ < 1/√2 (Ogata, resonant peak M_r)."""
    for zeta, wn in ((0.05, 3.0), (0.3, 10.0)):
        A = [[0.0, 1.0], [-(wn**2), -2 * zeta * wn]]
        val = hinf_norm(A, [[0.0], [wn**2]], [[1.0, 0.0]], [[0.0]])
        assert val == pytest.approx(1 / (2 * zeta * np.sqrt(1 - zeta**2)), rel=1e-7)


def test_matches_python_control_linfnorm():
    """hinf_norm agrees with python-control linfnorm (SLICOT AB13DD) on random stable systems."""
    rng = np.random.default_rng(3)
    for _ in range(5):
        A = rng.standard_normal((5, 5))
        A -= (np.linalg.eigvals(A).real.max() + 0.5) * np.eye(5)
        B, C, D = (
            rng.standard_normal((5, 2)),
            rng.standard_normal((3, 5)),
            rng.standard_normal((3, 2)),
        )
        ref, _ = control.linfnorm(control.ss(A, B, C, D))
        assert hinf_norm(A, B, C, D) == pytest.approx(ref, rel=1e-6)


def test_unstable_is_inf():
    """An unstable or marginally stable A gives an infinite norm."""
    assert hinf_norm([[0.5]], [[1.0]], [[1.0]], [[0.0]]) == np.inf
    assert hinf_norm([[0.0, 1.0], [0.0, 0.0]], [[0.0], [1.0]], [[1.0, 0.0]], [[0.0]]) == np.inf


def test_check_samples_counts_unstable_plants():
    """A gain that destabilises plants with negative η is counted as unstable there."""
    K = np.array([[4.0, 4.0]])
    eta = np.array([[[1.0]], [[-1.0]]])
    phi = np.array([[[1.0]], [[1.0]]])
    res = check_samples(K, 10.0, eta, phi, Weights())
    assert res.n == 2 and res.stable_fraction == 0.5 and res.worst_norm == np.inf
    assert res.max_real_pole > 0


def test_batched_check_matches_per_plant_norms(rr):
    """The batched Hamiltonian test decides each plant as its own hinf_norm does, and its
    worst norm is the largest of the per-plant norms (to 1e-7), at several levels γ."""
    from rbctrl.polytope.build import build_polytope, error_model
    from rbctrl.synthesis.lmi import synthesize
    from rbctrl.synthesis.norms import closed_loop
    from rbctrl.uncertainty.sampling import sample_error_models
    from rbctrl.uncertainty.spec import load_spec

    spec = load_spec(rr, rr.urdf_path.with_suffix(".uncertainty.toml"))
    samples = sample_error_models(rr, spec, 40, 20, seed=5)
    res = synthesize(build_polytope(samples, "box").vertices)
    eta, phi = samples.eta[::4], samples.phi[::4]
    C, D = res.weights.matrices(2)
    norms = np.array(
        [hinf_norm(*closed_loop(error_model(e, p), res.K, C, D)) for e, p in zip(eta, phi)]
    )
    for g in (res.gamma, np.median(norms), 0.999 * norms.max(), 0.5 * norms.min()):
        chk = check_samples(res.K, g, eta, phi, res.weights, chunk=37)
        assert chk.within_gamma_fraction == np.mean(norms <= g * (1 + 1e-4))
        assert chk.worst_norm == pytest.approx(norms.max(), rel=1e-7)
        assert chk.stable_fraction == 1.0 and chk.n == len(eta)


def test_frequency_gains_match_one_frequency_at_a_time():
    """The batched σ̄(G(jω)) equals the largest singular value of C(jωI−A)⁻¹B + D formed
    per frequency, to 1e-12 relative, on random systems."""
    from rbctrl.synthesis.norms import frequency_gains

    rng = np.random.default_rng(7)
    for n, m, p in ((3, 1, 2), (8, 4, 5)):
        A = rng.standard_normal((n, n)) - 3.0 * np.eye(n)
        B, C, D = (
            rng.standard_normal((n, m)),
            rng.standard_normal((p, n)),
            rng.standard_normal((p, m)),
        )
        w = np.concatenate([[0.0], np.logspace(-2, 3, 25)])
        ref = [
            np.linalg.svd(C @ np.linalg.inv(1j * x * np.eye(n) - A) @ B + D, compute_uv=False)[0]
            for x in w
        ]
        np.testing.assert_allclose(frequency_gains(A, B, C, D, w), ref, rtol=1e-12)


def test_peak_frequency_attains_the_norm():
    """hinf_peak's ω gives σ̄(G(jω)) within 1e-7 of the norm, which is hinf_norm's, for a
    lightly damped second-order system whose peak is near its natural frequency."""
    from rbctrl.synthesis.norms import frequency_gains, hinf_peak

    wn, z = 3.0, 0.05
    A = np.array([[0.0, 1.0], [-(wn**2), -2 * z * wn]])
    B, C, D = np.array([[0.0], [1.0]]), np.array([[1.0, 0.0]]), np.zeros((1, 1))
    value, w = hinf_peak(A, B, C, D)
    assert value == hinf_norm(A, B, C, D)
    assert frequency_gains(A, B, C, D, [w])[0] == pytest.approx(value, rel=1e-7)
    assert abs(w - wn * np.sqrt(1 - 2 * z * z)) < 1e-2 * wn
