"""Tests of rbctrl.polytope.hybrid: a PCA box plus a norm-bounded residual."""

from __future__ import annotations

import numpy as np
import pytest

from rbctrl.errors import PolytopeError
from rbctrl.polytope.build import _points, build_polytope
from rbctrl.polytope.hybrid import hybrid_set
from rbctrl.polytope.residual import residual_matrices


@pytest.fixture(scope="module", params=["block", "two-sided block", "ellipsoid"])
def rr_hybrid(rr_samples, request):
    build, _ = rr_samples
    residual = "ellipsoid" if request.param == "ellipsoid" else "block"
    return hybrid_set(build, rank=2, residual=residual, two_sided="two" in request.param)


def unit_residual(hs, rng, points) -> np.ndarray:
    """A residual of gauge 1: ξ on the unit sphere, or for a full block the Δ (‖Δ‖₂ = 1) of
    a random build sample's residual (on the residual subspace, its φ part symmetric)."""
    if hs.block is None:
        xi = rng.normal(size=hs.rank)
        return xi / np.linalg.norm(xi)
    f = hs.frame
    z = (points[rng.integers(len(points))][None, f.idx] - f.mean) / f.scale
    rho = z - (z @ f.basis) @ f.basis.T
    delta = np.linalg.solve(hs.block[0], residual_matrices(rho, f.idx, f.scale, 2, f.phi_scale))
    delta = np.linalg.solve(f.right, delta[0].T).T  # Δ = (σF)⁻¹δG⁻¹ (G symmetric)
    return delta / np.linalg.norm(delta, 2)


def test_every_build_sample_lies_inside(rr_samples, rr_hybrid):
    """Every build sample's gauge is ≤ 1 < σ = 1.01 and it lies on the set's subspace."""
    build, _ = rr_samples
    g, off = rr_hybrid.frame.gauge(_points(build))
    assert g.max() <= 1.0 + 1e-9 and off.max() <= 1e-9
    assert rr_hybrid.frame.contains(_points(build)).all()


def test_members_are_inside_and_a_scaled_residual_is_not(rr_samples, rr_hybrid):
    """model(u, ξ) with |u| ≤ 1, ‖ξ‖ ≤ 1 is inside; with ‖ξ‖ = 1.02 (u = 0) it is outside,
    and its gauge is 1.02 σ (the decomposition into box and residual is unique)."""
    rng = np.random.default_rng(0)
    r = rr_hybrid.frame.basis.shape[1]
    inside = []
    pts = _points(rr_samples[0])
    for _ in range(50):
        xi = unit_residual(rr_hybrid, rng, pts) * rng.uniform()
        v = rr_hybrid.model(rng.uniform(-1, 1, r), xi)
        inside.append(np.concatenate([v.eta.ravel(), v.phi.ravel()]))
    assert rr_hybrid.frame.contains(np.array(inside)).all()
    v = rr_hybrid.model(np.zeros(r), 1.02 * unit_residual(rr_hybrid, rng, pts))
    p = np.concatenate([v.eta.ravel(), v.phi.ravel()])[None]
    assert not rr_hybrid.frame.contains(p)[0]
    assert rr_hybrid.frame.gauge(p)[0][0] == pytest.approx(1.02 * rr_hybrid.frame.sigma, rel=1e-6)


def test_corners_are_the_box_corners_at_the_residual_centre(rr_hybrid):
    """The 2^r LMI centres have gauge σ (on the box's boundary) and lie inside the set."""
    pts = np.array([np.concatenate([v.eta.ravel(), v.phi.ravel()]) for v in rr_hybrid.centers])
    assert len(pts) == 2 ** rr_hybrid.frame.basis.shape[1]
    g, _ = rr_hybrid.frame.gauge(pts)
    np.testing.assert_allclose(g, rr_hybrid.frame.sigma, rtol=1e-9)


def test_bad_arguments_raise(rr_samples):
    """An unknown residual method, rank 0 or σ < 1 is refused."""
    build, _ = rr_samples
    with pytest.raises(PolytopeError):
        hybrid_set(build, method="box")
    with pytest.raises(PolytopeError):
        hybrid_set(build, rank=0)
    with pytest.raises(PolytopeError):
        hybrid_set(build, sigma=0.5)
    assert build_polytope(build, "hybrid").method == "hybrid"


@pytest.mark.parametrize("two_sided", [False, True])
def test_block_residual_holds_every_build_residual(rr_samples, two_sided):
    """For the full block, every build sample's residual matrix is FΔ (or FΔG) with
    ‖Δ‖₂ ≤ 1 (the gauge is the spectral norm, so a doubled residual has twice the gauge)
    and the frame puts no point off its subspace."""
    build, _ = rr_samples
    hs = hybrid_set(build, rank=1, residual="block", two_sided=two_sided)
    f = hs.frame
    z = (_points(build)[:, f.idx] - f.mean) / f.scale
    rho = z - (z @ f.basis) @ f.basis.T
    g, off = f.residual_gauge(rho)
    assert g.max() <= 1.0 + 1e-9 and g.max() >= 0.999  # F is as small as the samples allow
    np.testing.assert_allclose(f.residual_gauge(2 * rho)[0], 2 * g, rtol=1e-9)
    assert off.max() == 0.0


def test_unknown_residual_is_refused(rr_samples):
    """A residual other than block or ellipsoid raises PolytopeError."""
    with pytest.raises(PolytopeError, match="residual"):
        hybrid_set(rr_samples[0], residual="box")


def test_the_pruned_largest_eigenvalue_equals_the_full_one():
    """The largest λ_max over Gram matrices, found in decreasing trace with a stop, is the
    value of one eigvalsh over all of them (bit for bit), also when the largest trace does
    not hold the largest λ_max."""
    from rbctrl.polytope.residual import _largest_top

    rng = np.random.default_rng(9)
    X = rng.standard_normal((3000, 4, 6)) * rng.uniform(0.05, 0.3, (3000, 1, 1))
    X[7] = np.diag([2.2, 0, 0, 0]) @ np.ones((4, 6))  # rank one: λ_max = tr
    X[8] = 3.0 * np.eye(4, 6)  # the largest trace, a smaller λ_max
    G = X @ X.transpose(0, 2, 1)
    full = float(np.linalg.eigvalsh(G)[:, -1].max())
    assert np.einsum("kii->k", G).argmax() == 8 and full == np.linalg.eigvalsh(G[7])[-1]
    for chunk in (1, 64, 5000):
        assert _largest_top(G, chunk=chunk) == full
    assert _largest_top(G[:0]) == 0.0
