"""Tests of rbctrl.certify.samples: fresh plants counted as draws, independent pairs."""

from __future__ import annotations

import numpy as np
import pytest

from rbctrl.certify.samples import check_plants, check_samples, independent_models
from rbctrl.model.catalogue import locate_robot
from rbctrl.model.robot import Robot
from rbctrl.polytope.build import build_polytope
from rbctrl.synthesis.lmi import synthesize
from rbctrl.uncertainty.sampling import sample_error_models
from rbctrl.uncertainty.spec import load_spec


@pytest.fixture(scope="module")
def rr():
    robot = Robot.from_name("rr_planar")
    spec = load_spec(robot, locate_robot("rr_planar").uncertainty)
    build = sample_error_models(robot, spec, 200, 40, seed=4)
    return robot, spec, synthesize(build_polytope(build).vertices)


def test_a_plant_fails_when_one_of_its_states_fails(rr):
    """With γ set to the median model norm, a draw is within γ iff all its states are (the
    per-model decisions of check_samples), and N counts draws, not draws × states."""
    robot, spec, res = rr
    s = sample_error_models(robot, spec, 30, 12, seed=8)
    full = check_samples(res.K, res.gamma, s.eta, s.phi, res.weights)
    gamma = 0.98 * full.worst_norm
    plants = check_plants(res.K, gamma, s, res.weights)
    assert plants.n == 30 and plants.states_per_plant == 12
    eta = s.eta.reshape(12, 30, 2, 2)
    phi = s.phi.reshape(12, 30, 2, 2)
    ok = [
        check_samples(res.K, gamma, eta[:, k], phi[:, k], res.weights).within_gamma_fraction == 1.0
        for k in range(30)
    ]
    assert plants.within_gamma_fraction == pytest.approx(np.mean(ok))
    assert plants.within_gamma_fraction < 1.0
    assert plants.worst_norm == pytest.approx(full.worst_norm)


def test_independent_models_never_reuse_a_draw_or_a_state(rr):
    """Each of the 250 pairs has its own parameter draw and state: no two φ coincide, and the
    batch structure is the diagonal of separate draws."""
    robot, spec, _ = rr
    eta, phi = independent_models(sample_error_models, robot, spec, 250, seed=1, batch=100)
    assert eta.shape == (250, 2, 2) and phi.shape == (250, 2, 2)
    flat = np.round(phi.reshape(250, -1), 12)
    assert len(np.unique(flat, axis=0)) == 250
    s = sample_error_models(robot, spec, 100, 100, seed=1 * 100_003)
    i = np.arange(100)
    np.testing.assert_array_equal(eta[:100], s.eta.reshape(100, 100, 2, 2)[i, i])


def test_reduced_lower_bounds_equal_the_full_frequency_gains(rr):
    """The n×n form of the lower bounds (one ω per conjugate pair) equals max σ̄(G(jω)) over
    ω ∈ {0} ∪ |λ(A_cl)| from the 2n×2n resolvent (frequency_gains), to 1e-12 relative."""
    from rbctrl.certify.samples import _closed_loops, _lower_bounds
    from rbctrl.synthesis.norms import frequency_gains

    robot, spec, res = rr
    s = sample_error_models(robot, spec, 10, 3, seed=2)
    Acl, B1, Ccl, _ = _closed_loops(res.K, s.eta, s.phi, res.weights)
    ev = np.linalg.eigvals(Acl)
    got = _lower_bounds(Acl, B1, Ccl, ev)
    D = np.zeros((Ccl.shape[0], B1.shape[2]))
    ref = [
        frequency_gains(a, b, Ccl, D, np.concatenate([[0.0], np.abs(e)])).max()
        for a, b, e in zip(Acl, B1, ev)
    ]
    assert np.allclose(got, ref, rtol=1e-12, atol=0)


def test_the_design_w_only_prunes(rr):
    """With the design's W (which proves most models below the worst norm) the fresh-plant
    check gives the same numbers as without it, at γ and at a level some plants exceed."""
    from rbctrl.certify.samples import _below

    robot, spec, res = rr
    s = sample_error_models(robot, spec, 40, 10, seed=12)
    full = check_samples(res.K, res.gamma, s.eta, s.phi, res.weights)
    assert _below(res.K, res.W, s.eta, s.phi, res.weights, full.worst_norm).mean() > 0.5
    for gamma in (res.gamma, 0.995 * full.worst_norm):
        plain = check_plants(res.K, gamma, s, res.weights)
        pruned = check_plants(res.K, gamma, s, res.weights, lyapunov=res.W)
        assert pruned == plain


def test_the_proven_bound_skips_the_screen_with_the_same_answer(rr):
    """Once every model is proven below ν(1 + 1e-7), the screen at a level above it needs no
    Hamiltonian test, and gives the same plants, bounds and states as testing every model."""
    import dataclasses

    from rbctrl.certify import samples as smp

    robot, spec, res = rr
    s = sample_error_models(robot, spec, 40, 10, seed=12)
    found = smp._decide(res.K, res.gamma, s.eta, s.phi, res.weights, chunk=40)
    worst = found.summary.worst_norm
    assert found.below == pytest.approx(worst * (1 + 1e-7), rel=1e-12)
    slow = dataclasses.replace(found, below=np.inf)
    for level in (0.95 * worst, 1.0000001 * worst * (1 + 1e-7), 1.2 * worst):
        fast = smp._screen(res.K, level, s, res.weights, found)
        ref = smp._screen(res.K, level, s, res.weights, slow)
        for a, b in zip(fast, ref):
            np.testing.assert_array_equal(a, b)
    assert smp._screen(res.K, 0.95 * worst, s, res.weights, found)[0].any()


def test_pruned_row_maxima_equal_one_eigvalsh_over_all():
    """Per row, the largest λ_max of Hermitian Gram matrices taken in decreasing trace with a
    stop equals the maximum of one eigvalsh over the row, bit for bit, also when the row's
    largest trace does not hold its largest λ_max."""
    from rbctrl.certify.samples import _row_top

    rng = np.random.default_rng(3)
    X = (rng.standard_normal((400, 6, 3, 4)) + 1j * rng.standard_normal((400, 6, 3, 4))) * 0.2
    X[5, 2] = 3.0 * np.eye(3, 4)  # row 5: the largest trace (27), λ_max 9
    X[5, 4] = np.diag([2.5, 0, 0]) @ np.ones((3, 4))  # its largest λ_max (25), trace 25
    G = X @ np.swapaxes(X.conj(), -1, -2)
    ref = np.linalg.eigvalsh(G)[..., -1].max(axis=1)
    assert np.array_equal(_row_top(G), ref)
    assert ref[5] == np.linalg.eigvalsh(G[5, 4])[-1]
