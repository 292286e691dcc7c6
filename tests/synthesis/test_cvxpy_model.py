"""Tests of rbctrl.synthesis.cvxpy_model: Eq. (35) with regions as an open cvxpy model."""

import cvxpy as cp
import numpy as np
import pytest
from bench_lmi import rr_box_vertices, synthetic_vertices

from rbctrl.errors import SolverError
from rbctrl.synthesis.cvxpy_model import build_lmi_model, model_result
from rbctrl.synthesis.lmi import synthesize


@pytest.fixture(scope="module")
def small():
    """Three-joint arm-like polytope with 6 vertices and its default (IPM) design."""
    vs = synthetic_vertices(3, 6, seed=2)
    return vs, synthesize(vs)


def test_rr_box_gamma_equals_ipm():
    """On the RR 64-vertex box, cvxpy + Clarabel reaches the structured IPM's γ to 1e-5."""
    vs = rr_box_vertices()
    ipm = synthesize(vs, solver="IPM", fallback=False)
    cvx = synthesize(vs, solver="cvxpy", fallback=False)
    assert cvx.solver == "cvxpy:CLARABEL" and cvx.status == "optimal"
    assert cvx.gamma == pytest.approx(ipm.gamma, rel=1e-5)
    assert np.all(cvx.hinf_norms <= cvx.gamma * (1 + 1e-4))


@pytest.mark.slow
def test_n7_sixteen_vertices_gamma_equals_ipm():
    """On the n = 7, 16-vertex benchmark, cvxpy + Clarabel reaches the IPM's γ to 1e-5."""
    vs = synthetic_vertices(7, 16, seed=0)
    ipm = synthesize(vs, solver="IPM", fallback=False)
    cvx = synthesize(vs, solver="cvxpy:CLARABEL", fallback=False)
    assert cvx.gamma == pytest.approx(ipm.gamma, rel=1e-5)


def test_model_result_matches_the_dispatch(small):
    """Solving the model by hand and converting gives the design of solver="cvxpy"."""
    vs, _ = small
    model = build_lmi_model(vs)
    model.problem.solve(solver="CLARABEL")
    res = model_result(model)
    via = synthesize(vs, solver="cvxpy", fallback=False)
    assert res.gamma == pytest.approx(model.gamma, rel=1e-12)
    assert res.gamma == pytest.approx(via.gamma, rel=1e-9)
    np.testing.assert_allclose(res.K, model.K, rtol=1e-9, atol=1e-9)
    assert res.lmi_margin <= 1e-7


def test_entry_bound_on_z_raises_gamma_and_holds(small):
    """A user bound |Z_ij| ≤ c, below the free optimum's max|Z|, raises γ and is met."""
    vs, free = small
    model = build_lmi_model(vs)
    model.problem.solve(solver="CLARABEL")
    c = 0.5 * np.abs(model.Z.value).max()
    bounded = model.with_constraints(cp.abs(model.Z) <= c)
    bounded.problem.solve(solver="CLARABEL")
    res = model_result(bounded)
    assert res.gamma > free.gamma * (1 + 1e-3)
    assert np.abs(bounded.Z.value).max() <= c * (1 + 1e-6)
    assert len(model.problem.constraints) + 1 == len(bounded.problem.constraints)


def test_user_gain_surrogate_equals_builtin_k_bound(small):
    """The linear surrogate W ⪰ tI, ‖Z‖₂ ≤ κt added by hand gives the built-in k_bound's γ,
    above the free γ, and ‖K‖₂ ≤ κ."""
    vs, free = small
    kappa = 0.5 * np.linalg.norm(free.K, 2)
    model = build_lmi_model(vs)
    t = cp.Variable(name="t")
    n2 = model.W.shape[0]
    user = model.with_constraints(model.W >> t * np.eye(n2), cp.sigma_max(model.Z) <= kappa * t)
    user.problem.solve(solver="CLARABEL")
    res = model_result(user)
    builtin = synthesize(vs, k_bound=kappa)
    assert res.gamma == pytest.approx(builtin.gamma, rel=1e-5)
    assert res.gamma > free.gamma * (1 + 1e-3)
    assert np.linalg.norm(res.K, 2) <= kappa * (1 + 1e-6)


def test_unknown_cvxpy_solver_is_a_solver_error(small):
    """A cvxpy solver name that is not installed fails as SolverError naming the attempt."""
    vs, _ = small
    with pytest.raises(SolverError):
        synthesize(vs, solver="cvxpy:NO_SUCH_SOLVER", fallback=False)
