"""Acceptance is verification: per-vertex data, repaired or refused answers, infeasibility."""

import time

import cvxpy as cp
import numpy as np
import pytest
from bench_lmi import rr_box_vertices, synthetic_vertices

from rbctrl.errors import InfeasibleError, InvalidInputError, SolverError
from rbctrl.polytope.build import Vertex
from rbctrl.synthesis import _sdp
from rbctrl.synthesis.lmi import GainBlowupWarning, synthesize
from rbctrl.synthesis.regions import PoleRegion

REGION = PoleRegion(alpha=0.5, radius=50.0)


def _damped(n_vertices: int, seed: int) -> list[Vertex]:
    """Arm-like vertices whose A differ: A = [[0, I], [−diag(k), −diag(c)]]."""
    rng = np.random.default_rng(seed)
    out = []
    for v in synthetic_vertices(2, n_vertices, seed=seed):
        A = v.A.copy()
        A[2:, :2] = -np.diag(rng.uniform(0.0, 20.0, 2))
        A[2:, 2:] = -np.diag(rng.uniform(-2.0, 5.0, 2))
        out.append(Vertex(A=A, B=v.B, B1=v.B1))
    return out


def _cvxpy_gamma(vertices, region: PoleRegion, rho: float = 0.01) -> float:
    """min γ of the bounded real lemma in Boyd et al. (1994) §7.2.3 form, linear in γ:
    [[A_clW + WA_clᵀ, B1, WC_clᵀ], [B1ᵀ, −γI, 0], [C_clW, 0, −γI]] ≺ 0 with Z = KW, a
    disk and a half-plane (Chilali & Gahinet 1996), written independently of rbctrl."""
    n = vertices[0].n
    N = 2 * n
    C = np.vstack([np.eye(N), np.zeros((n, N))])
    D = np.vstack([np.zeros((N, n)), rho * np.eye(n)])
    W = cp.Variable((N, N), symmetric=True)
    Z = cp.Variable((n, N))
    g = cp.Variable()
    cons = [W >> 1e-9 * np.eye(N)]
    for v in vertices:
        AW = v.A @ W - v.B @ Z
        CW = C @ W - D @ Z
        p, m = C.shape[0], v.B1.shape[1]
        M = cp.bmat(
            [
                [AW + AW.T, v.B1, CW.T],
                [v.B1.T, -g * np.eye(m), np.zeros((m, p))],
                [CW, np.zeros((p, m)), -g * np.eye(p)],
            ]
        )
        cons.append(0.5 * (M + M.T) << 0)
        cons.append(AW + AW.T + 2 * region.alpha * W << 0)
        disk = cp.bmat([[-region.radius * W, AW], [AW.T, -region.radius * W]])
        cons.append(0.5 * (disk + disk.T) << 0)
    cp.Problem(cp.Minimize(g), cons).solve(solver=cp.CLARABEL)
    return float(g.value)


def _lmi_holds(res) -> bool:
    """H = A_clW + WA_clᵀ + B1B1ᵀ/γ² + WC_clᵀC_clW ≺ 0 at every vertex (Eq. (35)/μ)."""
    n = res.K.shape[0]
    C, D = res.weights.matrices(n)
    for v in res.vertices:
        Acl, Ccl = v.A - v.B @ res.K, C - D @ res.K
        H = Acl @ res.W + res.W @ Acl.T + v.B1 @ v.B1.T / res.gamma**2
        H = H + res.W @ Ccl.T @ Ccl @ res.W
        if np.linalg.eigvalsh(0.5 * (H + H.T))[-1] >= 0:
            return False
    return True


def test_per_vertex_a_matches_an_independent_lmi():
    """With a different A at each vertex, γ equals an independent cvxpy + Clarabel LMI's
    (Boyd's linear-in-γ form), whatever the vertex order, and differs from A shared."""
    vs = _damped(3, seed=4)
    ref = _cvxpy_gamma(vs, REGION)
    a = synthesize(vs, region=REGION)
    b = synthesize(vs[::-1], region=REGION)
    shared = synthesize([Vertex(vs[0].A, v.B, v.B1) for v in vs], region=REGION)
    assert a.gamma == pytest.approx(ref, rel=1e-4)
    assert b.gamma == pytest.approx(ref, rel=1e-4)
    assert abs(shared.gamma - ref) > 1e-2 * ref
    assert _lmi_holds(a) and _lmi_holds(b)


def _tampered(monkeypatch, factor: float, solver: str = "IPM", jitter: float = 0.0):
    """The first back-end call returns its own answer with μ·factor (and Z̃ jittered)."""
    real, calls = _sdp.solve, []

    def fake(prog, c, name, options=None, time_limit=np.inf):
        sol = real(prog, c, name, options, time_limit)
        calls.append(name)
        if len(calls) > 1:
            return sol
        x = sol.x.copy()
        x[prog.offsets["mu"][0]] *= factor
        o, size = prog.offsets["Z"]
        x[o : o + size] *= 1 + jitter * np.random.default_rng(0).standard_normal(size)
        return _sdp.SdpSolution(x, "optimal", name, sol.iterations, 0.0, "tampered")

    monkeypatch.setattr(_sdp, "solve", fake)


def test_tampered_mu_is_raised_until_the_lmi_holds(monkeypatch):
    """An "optimal" answer with μ lowered 0.4 % is not accepted as is: the reported γ is
    one the returned (W, K) satisfy, at or above the true optimum."""
    vs = rr_box_vertices()
    opt = synthesize(vs)
    _tampered(monkeypatch, 0.996)
    res = synthesize(vs, fallback=False)
    assert res.gamma >= opt.gamma * (1 - 1e-7)
    assert "mu_raised" in res.attempts[0] and _lmi_holds(res)
    low = np.sqrt(0.996) * opt.gamma
    assert not _lmi_holds(type(res)(**{**res.__dict__, "gamma": low}))


def test_tampered_mu_beyond_the_repair_limit_is_refused(monkeypatch):
    """μ lowered by 5 % (beyond MU_REPAIR_RTOL) is refused, and the fallback answer verifies."""
    vs = synthetic_vertices(2, 4, seed=1)
    _tampered(monkeypatch, 0.95)
    with pytest.raises(SolverError, match="violates the H∞ blocks") as info:
        synthesize(vs, fallback=False)
    assert info.value.attempts == ("IPM:optimal:refused",)


def test_slightly_violating_answers_are_repaired_or_refused(monkeypatch):
    """An "optimal" answer whose Z̃ is jittered by 1e-6 (SCS-sized violations) comes back
    only with a γ its (W, K) satisfy."""
    vs = synthetic_vertices(2, 4, seed=1)
    _tampered(monkeypatch, 1.0, solver="CLARABEL", jitter=1e-6)
    try:
        res = synthesize(vs, solver="CLARABEL", fallback=False)
    except SolverError:
        return
    assert _lmi_holds(res)


def test_scs_answers_are_verified():
    """SCS's own answer (no fallback) either satisfies the LMI at the reported γ or is refused."""
    vs = synthetic_vertices(2, 2, seed=3)
    try:
        res = synthesize(vs, solver="SCS", fallback=False)
    except SolverError as exc:
        assert exc.attempts[0].startswith("SCS:")
    else:
        assert _lmi_holds(res)


def test_infeasible_rr_request_fails_fast_with_the_reason():
    """Poles left of −10 with ‖K‖₂ ≤ 1 on the RR box: the IPM alone proves infeasibility
    (Farkas) in ≤ 10 s, naming the region; Clarabel agrees."""
    vs = rr_box_vertices()
    region = PoleRegion(alpha=10.0, radius=100.0)
    t0 = time.perf_counter()
    with pytest.raises(InfeasibleError, match="alpha=10") as info:
        synthesize(vs, region=region, k_bound=1.0)
    assert time.perf_counter() - t0 <= 10.0
    assert info.value.attempts == ("IPM:infeasible",) and info.value.region == region
    with pytest.raises(InfeasibleError):
        synthesize(vs, region=region, k_bound=1.0, solver="CLARABEL", fallback=False)


def test_unknown_solver_options_raise():
    """Options a back-end does not have are an InvalidInputError, not silently ignored."""
    vs = synthetic_vertices(2, 2, seed=0)
    for solver, opts in (("IPM", {"maxiter": 2}), ("CLARABEL", {"maxiter": 2}), ("SCS", {"x": 1})):
        with pytest.raises(InvalidInputError, match="unknown"):
            synthesize(vs, solver=solver, solver_options=opts)
    with pytest.raises(InvalidInputError, match="unknown solver"):
        synthesize(vs, solver="MOSEK")


def test_a_crashing_backend_is_recorded_and_the_chain_goes_on(monkeypatch):
    """A back-end raising ValueError is an attempt "IPM:crashed(ValueError)", then Clarabel."""
    real = _sdp.solve

    def fake(prog, c, name, options=None, time_limit=np.inf):
        if name == "IPM":
            raise ValueError("boom")
        return real(prog, c, name, options, time_limit)

    monkeypatch.setattr(_sdp, "solve", fake)
    res = synthesize(synthetic_vertices(2, 2, seed=0))
    assert res.attempts == ("IPM:crashed(ValueError)", "CLARABEL:optimal")


def test_the_time_cap_ends_the_chain():
    """With a 1 ms cap the chain stops, records the skipped back-ends and raises quickly."""
    t0 = time.perf_counter()
    with pytest.raises(SolverError, match="time cap") as info:
        synthesize(rr_box_vertices(), time_limit=1e-3)
    assert time.perf_counter() - t0 < 5.0
    assert info.value.attempts[-1].endswith("skipped(time cap)")


def test_gain_blowup_warns_in_robust_mode_without_a_region():
    """region=None in robust mode returns gains above 1e4 and warns GainBlowupWarning."""
    with pytest.warns(GainBlowupWarning, match="without a pole region"):
        res = synthesize(synthetic_vertices(2, 2, seed=0), region=None)
    assert np.abs(res.K).max() > 1e4


@pytest.mark.slow
@pytest.mark.parametrize("n", [6, 7])
def test_ipm_agrees_with_clarabel_on_large_arms(n):
    """At n = 6 and 7 (16 vertices) the default IPM's γ is Clarabel's to 1e-5, both verified."""
    vs = synthetic_vertices(n, 16, seed=n)
    a = synthesize(vs, solver="CLARABEL", fallback=False)
    b = synthesize(vs, fallback=False)
    assert b.gamma == pytest.approx(a.gamma, rel=1e-5)
    assert _lmi_holds(a) and _lmi_holds(b)


@pytest.mark.slow
def test_infeasible_seven_joint_request_fails_in_bounded_time():
    """An infeasible n = 7 request raises InfeasibleError from the IPM within 30 s."""
    t0 = time.perf_counter()
    with pytest.raises(InfeasibleError):
        synthesize(synthetic_vertices(7, 16, seed=7), region=PoleRegion(alpha=10.0), k_bound=1.0)
    assert time.perf_counter() - t0 <= 30.0


@pytest.mark.parametrize(("alpha", "k_bound", "infeasible"), [(20.0, 1e3, True), (5.0, 1e3, False)])
def test_phase_one_separates_feasible_from_infeasible(alpha, k_bound, infeasible):
    """The phase-one optimum s* = min_x max_b λ_max(F_b(x)) is > 0 exactly where Clarabel
    finds the RR program infeasible, and −1 (its floor) where Clarabel solves it."""
    from rbctrl.synthesis._acceptance import prove_infeasible
    from rbctrl.synthesis._program import build_program
    from rbctrl.synthesis.weights import Weights

    vs = rr_box_vertices()
    region = PoleRegion(alpha=alpha, radius=100.0)
    C, D = Weights().matrices(2)
    s_w = max(float(np.abs(v.B1).max()) for v in vs)
    prog, c = build_program(vs, region, C, D, k_bound, s_w, "all", 1e-6, phase_one=True)
    sol = _sdp.solve(prog, c, "IPM")
    s_star = sol.x[prog.offsets["s"][0]]
    proof = prove_infeasible(vs, region, C, D, k_bound, s_w, "all", 1e-6, 10.0)
    if infeasible:
        assert sol.status == "optimal" and s_star > 1e-5 and "phase one" in proof
        with pytest.raises(InfeasibleError):
            synthesize(vs, region=region, k_bound=k_bound, solver="CLARABEL", fallback=False)
    else:
        assert s_star == pytest.approx(-1.0, abs=1e-6) and proof == ""
        synthesize(vs, region=region, k_bound=k_bound, solver="CLARABEL", fallback=False)
