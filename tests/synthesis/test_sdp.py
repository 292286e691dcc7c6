"""Tests of rbctrl.synthesis._sdp and ._ipm: LMI programs in term form and the interior point."""

import numpy as np
import pytest
from bench_lmi import synthetic_vertices

from rbctrl.synthesis import _sdp
from rbctrl.synthesis._program import build_program
from rbctrl.synthesis.regions import PoleRegion, region_blocks
from rbctrl.synthesis.weights import Weights


def test_term_blocks_equal_the_closures():
    """Blocks built from terms equal Eq. (35) and the region blocks written directly."""
    vs = synthetic_vertices(2, 2, seed=3)
    region = PoleRegion(alpha=1.0, radius=50.0, damping=0.5)
    C, D = Weights().matrices(2)
    prog, _ = build_program(vs, region, C, D, 200.0, 1.0, "all", 1e-6)
    rng = np.random.default_rng(0)
    x = rng.standard_normal(prog.nx)
    W, Z, mu = prog.value("W", x), prog.value("Z", x), prog.value("mu", x)[0, 0]
    got = dict(zip(prog.labels, prog.evaluate(x)))
    v = vs[1]
    Q = v.A @ W + W @ v.A.T - v.B @ Z - Z.T @ v.B.T + v.B1 @ v.B1.T
    G = C @ W - D @ Z
    np.testing.assert_allclose(got["hinf[1]"], np.block([[Q, G.T], [G, -mu * np.eye(6)]]))
    for j, blk in enumerate(region_blocks(region, v.A @ W - v.B @ Z, W, 1e-6)):
        np.testing.assert_allclose(got[f"region{j}[1]"], blk, atol=1e-12)
    t = prog.value("t", x)[0, 0]
    np.testing.assert_allclose(got["W>tI"], t * np.eye(4) - W)
    norm = np.block([[200 * t * np.eye(2), Z], [Z.T, 200 * t * np.eye(4)]])
    np.testing.assert_allclose(got["|K|<k"], -norm)


def test_ipm_finds_the_largest_eigenvalue():
    """min t s.t. A − tI ⪯ 0 has the optimum t = λ_max(A), for a few random symmetric A."""
    rng = np.random.default_rng(1)
    for d in (3, 8):
        a = rng.standard_normal((d, d))
        a = a + a.T
        prog = _sdp.LmiProgram([("t", (1, 1), False)])
        prog.add_terms("A<tI", a, [("t", -0.5 * np.eye(d), np.eye(d), d)])
        sol = _sdp.solve(prog, np.ones(1), "IPM")
        assert sol.status == "optimal"
        assert sol.x[0] == pytest.approx(np.linalg.eigvalsh(a)[-1], rel=1e-7, abs=1e-7)


def test_ipm_refuses_blocks_without_terms():
    """A block given only as a closure cannot be solved by the IPM (ValueError)."""
    prog = _sdp.LmiProgram([("t", (1, 1), False)])
    prog.add("t>1", lambda b: 1.0 - b["t"])
    with pytest.raises(ValueError, match="add_terms"):
        _sdp.solve(prog, np.ones(1), "IPM")
    assert _sdp.solve(prog, np.ones(1), "CLARABEL").x[0] == pytest.approx(1.0, abs=1e-7)


def _mixed_program(rng):
    """Three blocks of one shape over a shared W (sym), Z and each its own multiplier."""
    prog = _sdp.LmiProgram(
        [("W", (3, 3), True), ("Z", (2, 3), False)] + [(f"e{c}", (1, 1), False) for c in range(3)]
    )
    d = 7
    for c in range(3):
        a = rng.standard_normal((d, d))
        prog.add_terms(
            f"b[{c}]",
            a + a.T,
            [
                ("W", rng.standard_normal((d, 3)), rng.standard_normal((d, 3)), 1),
                ("Z", rng.standard_normal((d, 2)), rng.standard_normal((d, 3)), 1),
                (f"e{c}", rng.standard_normal((d, 2)), rng.standard_normal((d, 2)), 2),
                (f"e{c}", rng.standard_normal((d, 1)), rng.standard_normal((d, 1)), 1),
            ],
        )
    return prog


def test_grouped_schur_equals_the_dense_sum():
    """Blocks sharing W, Z but each with its own multiplier form one group, and its normal
    matrix equals Σ_b ⟨F_bk, W_b F_bl W_b⟩ computed from the dense blocks."""
    from rbctrl.synthesis import _ipm

    rng = np.random.default_rng(4)
    prog = _mixed_program(rng)
    coords = _ipm._coords(prog)
    groups = _ipm._groups(prog, coords)
    assert [gr.g for gr in groups] == [3]
    Gs = rng.standard_normal((3, 7, 7))
    M = np.zeros((prog.nx, prog.nx))
    groups[0].schur(Gs, M, coords)
    dense = sum(
        np.einsum("kij,jl,mlp,pi->km", fk, G @ G.T, fk, G @ G.T)
        for (_, fk), G in zip(prog.blocks, Gs)
    )
    np.testing.assert_allclose(M, dense, rtol=1e-10, atol=1e-10 * np.abs(dense).max())
