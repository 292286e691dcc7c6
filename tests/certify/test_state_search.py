"""Tests of rbctrl.certify.state_search: a fresh plant searched over the states from its grid."""

from __future__ import annotations

import numpy as np
import pytest

from rbctrl.certify.samples import check_plants, plant_screen
from rbctrl.certify.state_search import state_search
from rbctrl.certify.worstcase import plant_model, searched_columns
from rbctrl.model.catalogue import locate_robot
from rbctrl.model.robot import Robot
from rbctrl.polytope.build import build_polytope
from rbctrl.polytope.vertex import error_model
from rbctrl.synthesis.lmi import synthesize
from rbctrl.synthesis.norms import closed_loop, hinf_norm
from rbctrl.uncertainty.sampling import sample_error_models
from rbctrl.uncertainty.spec import load_spec


@pytest.fixture(scope="module")
def rr():
    robot = Robot.from_name("rr_planar")
    spec = load_spec(robot, locate_robot("rr_planar").uncertainty)
    build = sample_error_models(robot, spec, 200, 40, seed=4)
    return robot, spec, synthesize(build_polytope(build).vertices)


def _norm(res, eta, phi):
    C, D = res.weights.matrices(eta.shape[0])
    return hinf_norm(*closed_loop(error_model(eta, phi), res.K, C, D))


def test_the_search_rebuilds_each_plant_from_its_draw(rr):
    """plant_model at a draw's ξ and a grid state gives that sample's η and φ (to 1e-10),
    so the search moves the state of the same plant."""
    robot, spec, _ = rr
    s = sample_error_models(robot, spec, 4, 3, seed=9)
    n = robot.nv
    eta, phi = s.eta.reshape(3, 4, n, n), s.phi.reshape(3, 4, n, n)
    cols = searched_columns(spec)
    for st in range(3):
        for k in range(4):
            dq = robot.difference(robot.neutral(), s.q[st])
            e, f = plant_model(robot, spec, s.xi[k, cols], dq)
            assert np.allclose(e, eta[st, k], atol=1e-10) and np.allclose(f, phi[st, k], atol=1e-10)


def test_the_search_finds_more_than_a_coarse_grid(rr):
    """From a two-state grid, the local search raises a plant's norm and never lowers it."""
    robot, spec, res = rr
    s = sample_error_models(robot, spec, 3, 2, seed=3)
    n = robot.nv
    eta, phi = s.eta.reshape(2, 3, n, n), s.phi.reshape(2, 3, n, n)
    search = state_search(robot, spec, res.K, res.weights, s)
    raised = 0
    for k in range(3):
        grid = [_norm(res, eta[st, k], phi[st, k]) for st in range(2)]
        found, count = search(k, int(np.argmax(grid)))
        assert found >= max(grid) * (1 - 1e-12) and count >= 1
        raised += found > max(grid) * (1 + 1e-6)
    assert raised >= 1


def test_a_searched_plant_above_gamma_is_not_within(rr):
    """A plant whose search exceeds γ counts as not within γ and sets the worst norm; the
    result counts the searched plants (at least the top ones, none beyond the cap)."""
    robot, spec, res = rr
    s = sample_error_models(robot, spec, 10, 4, seed=5)
    calls = []

    def search(k, st):
        calls.append(k)
        return (3.0 * res.gamma if k == calls[0] else 0.5 * res.gamma), 2

    out = check_plants(res.K, res.gamma, s, res.weights, search=search, top=2, cap=4)
    assert 2 <= out.searched == len(calls) <= 6 and out.search_evaluations == 2 * len(calls)
    assert out.worst_norm == pytest.approx(3.0 * res.gamma)
    assert out.within_gamma_fraction == pytest.approx(0.9)


def test_screen_reaches_a_level_exactly_when_a_state_does(rr):
    """plant_screen's per-plant test at a level agrees with the exact norms at every state,
    and its lower bound never exceeds the plant's largest norm."""
    robot, spec, res = rr
    s = sample_error_models(robot, spec, 12, 5, seed=6)
    n = robot.nv
    eta, phi = s.eta.reshape(5, 12, n, n), s.phi.reshape(5, 12, n, n)
    exact = np.array([[_norm(res, eta[st, k], phi[st, k]) for k in range(12)] for st in range(5)])
    level = float(np.median(exact.max(axis=0)))
    reach, lower, state = plant_screen(res.K, level, s, res.weights)
    far = np.abs(exact.max(axis=0) / level - 1) > 1e-6
    assert np.array_equal(reach[far], (exact.max(axis=0) >= level)[far])
    assert np.all(lower <= exact.max(axis=0) * (1 + 1e-9))
    assert np.all((0 <= state) & (state < 5))


def test_analytic_gradient_matches_central_differences_of_the_norm(rr):
    """norm_gradient's derivative along dM agrees with central differences of σ̄(G(jω*)) at
    the peak frequency (Danskin: the derivative of the norm, to 1e-5) and, loosely, of the
    norm itself (exact to 1e-8 only, 1e-2); its norm is hinf_norm's."""
    from rbctrl.certify.state_search import norm_gradient
    from rbctrl.synthesis.norms import frequency_gains, hinf_peak

    robot, _, res = rr
    n = robot.nv
    C, D = res.weights.matrices(n)
    rng = np.random.default_rng(2)
    M = robot.mass_matrix(robot.neutral() + 0.3)
    M_hat = M * 1.05
    dM = rng.standard_normal((3, n, n))
    dM = dM + np.swapaxes(dM, 1, 2)
    dMh = rng.standard_normal((3, n, n))
    dMh = dMh + np.swapaxes(dMh, 1, 2)

    def loop(M, Mh):
        phi = np.linalg.inv(M)
        phi = 0.5 * (phi + phi.T)
        return closed_loop(error_model(phi @ Mh, phi), res.K, C, D)

    value, grad = norm_gradient(res.K, C, D, M, M_hat, dM, dMh)
    assert value == pytest.approx(hinf_norm(*loop(M, M_hat)), rel=1e-12)
    w = hinf_peak(*loop(M, M_hat))[1]
    h = 1e-7 * np.abs(M).max()
    for k in range(3):
        up, down = (M + h * dM[k], M_hat + h * dMh[k]), (M - h * dM[k], M_hat - h * dMh[k])
        at_w = frequency_gains(*loop(*up), [w])[0] - frequency_gains(*loop(*down), [w])[0]
        assert grad[k] == pytest.approx(at_w / (2 * h), rel=1e-5)
        big = 1e3 * h  # the norm is exact to 1e-8: a larger step
        up, down = (M + big * dM[k], M_hat + big * dMh[k]), (M - big * dM[k], M_hat - big * dMh[k])
        fd = (hinf_norm(*loop(*up)) - hinf_norm(*loop(*down))) / (2 * big)
        assert grad[k] == pytest.approx(fd, rel=1e-2)
