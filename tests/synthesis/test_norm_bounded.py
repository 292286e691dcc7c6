"""Tests of rbctrl.synthesis.norm_bounded: the S-procedure certificate over an ellipsoid."""

from __future__ import annotations

import dataclasses

import numpy as np
import pytest

from rbctrl.errors import InvalidInputError
from rbctrl.model.catalogue import locate_robot
from rbctrl.model.robot import Robot
from rbctrl.polytope.ellipsoid import ellipsoid_set
from rbctrl.polytope.hybrid import hybrid_set
from rbctrl.synthesis.norm_bounded import synthesize_norm_bounded
from rbctrl.synthesis.norms import closed_loop, hinf_norm
from rbctrl.synthesis.regions import in_region
from rbctrl.uncertainty.sampling import sample_error_models
from rbctrl.uncertainty.spec import load_spec


@pytest.fixture(scope="module")
def rr_set():
    rr = Robot.from_name("rr_planar")
    spec = load_spec(rr, locate_robot("rr_planar").uncertainty)
    return ellipsoid_set(sample_error_models(rr, spec, 300, 60, seed=3))


@pytest.fixture(scope="module")
def rr_design(rr_set):
    return synthesize_norm_bounded(rr_set)


def test_sampled_models_of_the_set_stay_within_gamma(rr_set, rr_design):
    """At 300 ξ on the unit sphere and in the ball the independent H∞ norm is ≤ γ and the
    poles lie in the region (the certificate checked without the LMI)."""
    res = rr_design
    C, D = res.weights.matrices(2)
    rng = np.random.default_rng(5)
    xi = rng.normal(size=(300, rr_set.rank))
    xi /= np.linalg.norm(xi, axis=1, keepdims=True)
    xi[150:] *= rng.uniform(size=(150, 1)) ** (1 / rr_set.rank)
    norms = []
    for z in xi:
        v = rr_set.model(z)
        norms.append(hinf_norm(*closed_loop(v, res.K, C, D)))
        assert in_region(np.linalg.eigvals(v.A - v.B @ res.K), res.region)
    assert max(norms) <= res.gamma * (1 + 1e-4)
    assert max(norms) >= 0.3 * res.gamma  # the bound is not vacuous


def test_lyapunov_inequality_holds_on_the_sphere(rr_set, rr_design):
    """H(ξ) = A_cl W + W A_clᵀ + γ⁻²B₁B₁ᵀ + W C_clᵀC_cl W ≺ 0 with the one returned W at
    200 ξ on the sphere (quadratic performance: one W for the whole set)."""
    res = rr_design
    C, D = res.weights.matrices(2)
    Ccl = C - D @ res.K
    rng = np.random.default_rng(6)
    for _ in range(200):
        z = rng.normal(size=rr_set.rank)
        v = rr_set.model(z / np.linalg.norm(z))
        Acl = v.A - v.B @ res.K
        H = Acl @ res.W + res.W @ Acl.T + v.B1 @ v.B1.T / res.gamma**2
        H += res.W @ Ccl.T @ Ccl @ res.W
        assert np.linalg.eigvalsh(H)[-1] < 0


def test_two_multipliers_are_never_worse(rr_set):
    """On a smaller set (directions × 0.2) two multipliers give γ ≤ one multiplier's γ."""
    small = dataclasses.replace(rr_set, directions=0.2 * rr_set.directions)
    small = dataclasses.replace(small, vertices=(small.center,))
    g1 = synthesize_norm_bounded(small, multipliers=1).gamma
    g2 = synthesize_norm_bounded(small, multipliers=2).gamma
    assert g2 <= g1 * (1 + 1e-4)


def test_bad_arguments_raise(rr_set):
    """A multiplier count other than 1 or 2, a gain bound or an unknown solver is refused."""
    with pytest.raises(InvalidInputError):
        synthesize_norm_bounded(rr_set, multipliers=3)
    with pytest.raises(InvalidInputError):
        synthesize_norm_bounded(rr_set, k_bound=10.0)
    with pytest.raises(InvalidInputError):
        synthesize_norm_bounded(rr_set, solver="MOSEK")


@pytest.fixture(scope="module", params=["block", "two-sided block", "ellipsoid"])
def rr_hybrid(request):
    rr = Robot.from_name("rr_planar")
    spec = load_spec(rr, locate_robot("rr_planar").uncertainty)
    samples = sample_error_models(rr, spec, 300, 60, seed=3)
    residual = "ellipsoid" if request.param == "ellipsoid" else "block"
    return hybrid_set(samples, rank=2, residual=residual, two_sided="two" in request.param)


def unit_residual(hs, rng) -> np.ndarray:
    """ξ on the unit sphere, or for a full block a random Δ (n×2n) with ‖Δ‖₂ = 1."""
    if hs.block is None:
        xi = rng.normal(size=hs.rank)
        return xi / np.linalg.norm(xi)
    delta = rng.normal(size=(hs.n, 2 * hs.n))
    return delta / np.linalg.norm(delta, 2)


@pytest.fixture(scope="module")
def rr_hybrid_design(rr_hybrid):
    return synthesize_norm_bounded(rr_hybrid, multipliers="full")


def test_hybrid_brl_holds_at_every_corner_with_random_residuals(rr_hybrid, rr_hybrid_design):
    """The bounded-real inequality A_cl W + W A_clᵀ + γ⁻²B₁B₁ᵀ + W C_clᵀC_cl W ≺ 0 (numpy
    eigenvalues) holds with the returned W at every box corner with 40 residuals ξ on the
    unit sphere each, and at 100 interior members of the set."""
    res, hs = rr_hybrid_design, rr_hybrid
    C, D = res.weights.matrices(2)
    Ccl = C - D @ res.K
    rng = np.random.default_rng(7)
    r = hs.frame.basis.shape[1]
    corners = np.array(np.meshgrid(*[[-1.0, 1.0]] * r, indexing="ij")).reshape(r, -1).T
    us = [*(u for u in corners for _ in range(40)), *rng.uniform(-1, 1, (100, r))]
    worst = -np.inf
    for u in us:
        v = hs.model(u, unit_residual(hs, rng))
        Acl = v.A - v.B @ res.K
        H = Acl @ res.W + res.W @ Acl.T + v.B1 @ v.B1.T / res.gamma**2
        H += res.W @ Ccl.T @ Ccl @ res.W
        worst = max(worst, np.linalg.eigvalsh(H)[-1])
    assert worst < 0


def test_hybrid_members_stay_within_gamma(rr_hybrid, rr_hybrid_design):
    """At 200 random members (box point, residual in the ball) the independent H∞ norm is
    ≤ γ and the poles lie in the region; the worst is not vacuous (≥ 0.3 γ)."""
    res, hs = rr_hybrid_design, rr_hybrid
    C, D = res.weights.matrices(2)
    rng = np.random.default_rng(8)
    r = hs.frame.basis.shape[1]
    norms = []
    for _ in range(200):
        xi = unit_residual(hs, rng) * rng.uniform() ** 0.5
        v = hs.model(rng.choice([-1.0, 1.0], r) * rng.uniform(0.5, 1, r), xi)
        norms.append(hinf_norm(*closed_loop(v, res.K, C, D)))
        assert in_region(np.linalg.eigvals(v.A - v.B @ res.K), res.region)
    assert max(norms) <= res.gamma * (1 + 1e-4)
    assert max(norms) >= 0.3 * res.gamma
    if hs.block is None:  # the D-scaling S of each corner
        assert len(res.epsilon) == 0 and res.multipliers == "full"
    else:  # a full block: one scalar per corner
        assert len(res.epsilon) == len(hs.centers) and res.multipliers == 1


def test_full_scaling_is_never_worse_than_two_multipliers(rr_set):
    """On the ellipsoid, the D-scaling S ≻ 0 (which contains diag(ε_η I, ε_φ I)) gives
    γ ≤ the two-multiplier γ (both solved to optimality by Clarabel)."""
    small = dataclasses.replace(rr_set, directions=0.2 * rr_set.directions)
    small = dataclasses.replace(small, vertices=(small.center,))
    kw = {"solver": "CLARABEL", "fallback": False}
    g2 = synthesize_norm_bounded(small, multipliers=2, **kw).gamma
    gf = synthesize_norm_bounded(small, multipliers="full", **kw).gamma
    assert gf <= g2 * (1 + 1e-4)


def test_an_infeasible_answer_ends_the_chain_only_when_asked(rr_set, monkeypatch):
    """A back-end that finds the LMIs infeasible ends the chain with ``stop_at_infeasible``
    (one back-end asked); without it every back-end of the chain is asked, and either way
    the error says "infeasible"."""
    from types import SimpleNamespace

    from rbctrl.errors import InfeasibleError
    from rbctrl.synthesis import norm_bounded

    asked: list[str] = []

    def infeasible(prog, c, name, opts, time_limit):
        asked.append(name)
        return SimpleNamespace(status="infeasible", info="a proof", solver=name)

    monkeypatch.setattr(norm_bounded._sdp, "solve", infeasible)
    for stop, expected in ((True, ["IPM"]), (False, ["IPM", "CLARABEL", "SCS"])):
        asked.clear()
        with pytest.raises(InfeasibleError, match="infeasible"):
            synthesize_norm_bounded(rr_set, stop_at_infeasible=stop)
        assert asked == expected


def test_grouped_corners_give_the_design_of_one_block_per_group(
    rr_hybrid, rr_hybrid_design, monkeypatch
):
    """The corners of a hybrid set solved as one batched group per block shape give the γ
    and K of the same program with every block its own group (the IPM before grouping
    blocks with their own multipliers), to 1e-6."""
    from rbctrl.synthesis import _ipm

    grouped = _ipm._groups

    def singles(prog, coords):
        out, start = [], 0
        for gr in grouped(prog, coords):
            for m in gr.members:
                out.append(_ipm._Group(prog, [m], start, coords))
                start = out[-1].sl.stop
        return out

    monkeypatch.setattr(_ipm, "_groups", singles)
    alone = synthesize_norm_bounded(rr_hybrid, multipliers="full")
    res = rr_hybrid_design
    assert len(rr_hybrid.centers) > 1  # blocks with their own multipliers or D-scaling S
    assert alone.gamma == pytest.approx(res.gamma, rel=1e-6)
    np.testing.assert_allclose(alone.K, res.K, rtol=0, atol=1e-6 * np.abs(res.K).max())
