"""Tests of benchmarks/bench_lmi.py: the known-answer LMI problems and the timing helper."""

import numpy as np
import pytest
from bench_lmi import (
    RR_LENGTHS,
    RR_MASSES,
    benchmark_lmi,
    rr_box_vertices,
    rr_mass,
    synthetic_vertices,
)


def test_rr_mass_determinant():
    """det M(θ2) = m2 l2² (m1 l1² + m2 l1² sin²θ2), the closed form of the RR point-mass arm."""
    (m1, m2), (l1, l2) = RR_MASSES, RR_LENGTHS
    for t in np.linspace(0.0, np.pi, 7):
        M = rr_mass(t)
        expected = m2 * l2**2 * (m1 * l1**2 + m2 * l1**2 * np.sin(t) ** 2)
        assert np.linalg.det(M) == pytest.approx(expected, rel=1e-12)
        np.testing.assert_array_equal(M, M.T)


def test_rr_box_contains_the_arm():
    """The 64-vertex box holds φ = M(θ2)⁻¹ for θ2 ∈ [0, π] and η ∈ [1, 0, 1] ± 2e-3."""
    vs = rr_box_vertices()
    assert len(vs) == 64
    phi = np.array([v.phi for v in vs])
    eta = np.array([v.eta for v in vs])
    for t in np.random.default_rng(0).uniform(0, np.pi, 50):
        p = np.linalg.inv(rr_mass(t))
        assert np.all(p >= phi.min(0)) and np.all(p <= phi.max(0))
    np.testing.assert_allclose(eta.min(0), [[1 - 2e-3, 0], [-2e-3, 1 - 2e-3]])
    np.testing.assert_allclose(eta.max(0), [[1 + 2e-3, 0], [2e-3, 1 + 2e-3]])


def test_synthetic_vertices_are_arm_like_and_seeded():
    """η ∈ I ± 1e-3, φ⁻¹ has eigenvalues in [0.01, 5] kg·m², and a seed fixes the draw."""
    vs = synthetic_vertices(4, 5, seed=2)
    for v in vs:
        assert np.abs(v.eta - np.eye(4)).max() <= 1e-3
        lam = np.linalg.eigvalsh(np.linalg.inv(v.phi))
        assert lam.min() >= 0.01 * (1 - 1e-9) and lam.max() <= 5.0 * (1 + 1e-9)
    again = synthetic_vertices(4, 5, seed=np.random.default_rng(2))
    for a, b in zip(vs, again):
        np.testing.assert_array_equal(a.B, b.B)


def test_benchmark_helper_reports_times():
    """benchmark_lmi returns separate compile and solve times and the status."""
    out = benchmark_lmi(2, 4, seed=0)
    assert out["status"] == "optimal" and out["compile_s"] >= 0 and out["solve_s"] > 0
