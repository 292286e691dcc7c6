"""A box on the leading principal coordinates plus a norm-bounded residual.

An ellipsoid around every sampled model of a 6–7-joint arm is far larger than the models
(its worst member is several times worse than the worst plant), and a PCA box holds none
of them. This set mixes the two: in standardised coordinates z = (c − m)/s of the
independent entries c of p = [vec η; vec φ] (all of η, φ's upper triangle),

.. math:: \\mathcal{H} = \\{m + s ∘ (V_r t + c_ρ + L_ρ ξ) :
    |t_j − t_j^0| \\le σ h_j,\\ \\|ξ\\|_2 \\le σ\\},

with V_r the r leading principal directions of the build samples (Jolliffe 2002), t their
coordinates in a box of centre t⁰ and half-widths h, and the residual ρ = z − V_rV_rᵀz (on
the orthogonal complement) in the ellipsoid {c_ρ + L_ρξ} of
:func:`rbctrl.polytope.ellipsoid.ellipsoid_set`'s covariance or Khachiyan method, or (the
default) ρ's matrix δ(ρ) = [δη, δφ/φ_s] in the full block {FΔ : ‖Δ‖₂ ≤ σ}
(:mod:`rbctrl.polytope.residual`; the set is then {box models} + {FΔ}, in which the
orthogonal decomposition is one admissible split, so its membership test is sufficient).
The decomposition z = V_r t + ρ is unique: the *gauge* g(z) = max(maxⱼ |t_j − t_j^0|/h_j,
‖ξ(ρ)‖ or ‖F⁻¹δ(ρ)‖₂) is at most σ. With σ = 1 + margin every build sample is inside by
construction; :func:`rbctrl.polytope.calibrated.calibrate` rescales the box and the
residual apart until an independent calibration batch lies inside at a stated share
(issue 19: coverage calibrated, not hoped for; the share printed is then measured on
further independent draws).

For the LMI (:mod:`rbctrl.synthesis.norm_bounded`) every corner of the box is a centre
with the residual around it (Petersen's lemma per corner, each with its own
multiplier). The set is the hull of those corner ellipsoids, and the condition at the
corners implies it everywhere: the Schur-form block is affine in the centre and the
multipliers jointly, so the convex combination of the corner blocks is the block at the
combined centre with the combined multipliers.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rbctrl.errors import PolytopeError
from rbctrl.polytope.affine_box import expand_coordinates, independent_coordinates
from rbctrl.polytope.ellipsoid import ELLIPSOID_METHODS
from rbctrl.polytope.residual import residual_block, residual_ellipsoid, residual_matrices
from rbctrl.polytope.vertex import Vertex, error_model

__all__ = [
    "BOX_PART",
    "DEFAULT_BOX_RANK",
    "HybridFrame",
    "HybridSet",
    "RESIDUALS",
    "assemble",
    "hybrid_set",
]

#: Principal directions in the box (2^r corners, each a block of the LMI): 4 (with the
#: full-block residual 16 blocks of 7 joints take about 9 s CPU; measured with seed 0,
#: γ / worst fresh plant: Panda 1.507 with 3 and 1.502 with 4, xArm7 1.430 and 1.377).
DEFAULT_BOX_RANK = {6: 4, 7: 4}
#: Share of the outside budget 1 − share that :func:`rbctrl.polytope.calibrated.calibrate`
#: gives the box (the residual then takes the rest; a small box part keeps the residual,
#: where the S-procedure is conservative, small).
BOX_PART = 0.1
#: Residual axes (longest first, this many per joint) whose ends join the check models.
CHECK_AXES = 2
#: Residual descriptions of :func:`hybrid_set`.
RESIDUALS = ("block", "ellipsoid")


@dataclass(frozen=True)
class HybridFrame:
    """Exact membership in {gauge ≤ σ} (see the module docstring).

    Attributes:
        idx: Independent coordinates of p. mean, scale: m and s, shape (d,).
        basis: V_r, shape (d, r), orthonormal. t0, half: Box centre and half-widths (r,).
        res_center: c_ρ, shape (d,). res_basis: L_ρ, shape (d, k), columns ⟂ V_r.
        sigma: The set's scale σ.
    """

    idx: np.ndarray
    mean: np.ndarray
    scale: np.ndarray
    basis: np.ndarray
    t0: np.ndarray
    half: np.ndarray
    res_center: np.ndarray
    res_basis: np.ndarray
    sigma: float
    block: np.ndarray | None = None
    phi_scale: float = 1.0
    block_right: np.ndarray | None = None

    @property
    def right(self) -> np.ndarray:
        """G of the full block δ = FΔG (2n×2n; the identity for a left shape alone)."""
        return np.eye(2 * self.n) if self.block_right is None else self.block_right

    @property
    def n(self) -> int:
        """Joints: len(idx) = n² + n(n + 1)/2."""
        return int(round((np.sqrt(1 + 24 * len(self.idx)) - 1) / 6))

    def residual_gauge(self, rho: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Gauge of residuals ρ (rows, z-coordinates) and their distance off the set's
        subspace: ‖ξ‖ of the ellipsoid, or ‖F⁻¹[δη, δφ/φ_s]‖₂ of the full block (which
        holds every residual direction: distance 0)."""
        if self.block is None:
            xi, *_ = np.linalg.lstsq(self.res_basis, rho.T, rcond=None)
            off = np.linalg.norm(rho - (self.res_basis @ xi).T, axis=1)
            return np.linalg.norm(xi, axis=0), off
        d = residual_matrices(rho, self.idx, self.scale, self.n, self.phi_scale)
        X = np.linalg.solve(self.block, d)
        if self.block_right is not None:  # F⁻¹δG⁻¹ (G symmetric)
            X = np.linalg.solve(self.block_right, X.transpose(0, 2, 1)).transpose(0, 2, 1)
        g = np.linalg.norm(X, ord=2, axis=(1, 2))
        return g, np.zeros(len(rho))

    def gauge(self, points: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """g(z) of points p (shape (P, 2n²)) and their distance off the set's subspace."""
        z = (np.asarray(points, dtype=float)[:, self.idx] - self.mean) / self.scale
        t = z @ self.basis
        rho = z - t @ self.basis.T - self.res_center
        g, off = self.residual_gauge(rho)
        box = np.max(np.abs(t - self.t0) / self.half, axis=1)
        return np.maximum(box, g), off

    def contains(self, points: np.ndarray, *, rtol: float = 1e-9) -> np.ndarray:
        """Membership: g ≤ σ(1 + rtol) and on the subspace to rtol·(1 + ‖z‖ scale)."""
        g, off = self.gauge(points)
        tol = rtol * (1.0 + float(np.linalg.norm(self.half)) + self.res_basis.shape[1])
        return (g <= self.sigma * (1.0 + rtol)) & (off <= tol)


@dataclass(frozen=True)
class HybridSet:
    """The set of the module docstring, as the synthesis reads it.

    Attributes:
        method: ``"hybrid"``.
        vertices: Check models: the box corners, then the ends of the
            :data:`CHECK_AXES`·n longest residual axes at the centre (models of the set at
            which the norms and poles are re-checked independently, not its extreme points).
        description: How it was built.
        frame: The membership test.
        centers: The box corners (with the residual centre) as models: one LMI block each.
        center: The model at the box centre.
        directions: The residual directions (η_k, φ_k), shape (k, 2, n, n), times σ.
        residual_method: ``"covariance"`` or ``"mvee"``.
        explained: Share of the build samples' variance in the box directions.
        calibrated: Scaled on independent draws
            (:func:`rbctrl.polytope.calibrated.calibrate`).
    """

    method: str
    vertices: tuple[Vertex, ...]
    description: str
    frame: HybridFrame
    centers: tuple[Vertex, ...]
    center: Vertex
    directions: np.ndarray
    residual_method: str = "covariance"
    explained: float = 1.0
    calibrated: bool = False

    @property
    def n(self) -> int:
        """Number of joints."""
        return self.center.n

    @property
    def rank(self) -> int:
        """k, the dimension of the residual ξ."""
        return int(self.directions.shape[0])

    @property
    def block(self) -> tuple[np.ndarray, float] | None:
        """(σF, φ_s) of a full-block residual: [δη, δφ] = σFΔ·diag(I, φ_s I), ‖Δ‖₂ ≤ 1;
        None for an ellipsoid."""
        f = self.frame
        return None if f.block is None else (f.sigma * f.block, f.phi_scale)

    @property
    def block_right(self) -> np.ndarray | None:
        """G of a two-sided full block [δη, δφ/φ_s] = σFΔG (2n×2n); None for δ = σFΔ or an
        ellipsoid."""
        return self.frame.block_right

    def points(self) -> np.ndarray:
        """The check models as points p = [vec η; vec φ]."""
        return np.array([np.concatenate([v.eta.ravel(), v.phi.ravel()]) for v in self.vertices])

    def model(self, u: np.ndarray, xi: np.ndarray) -> Vertex:
        """The model at box coordinates u ∈ [−1, 1]^r (relative) and residual ξ (‖ξ‖ ≤ 1;
        for a full block, Δ of shape (n, 2n), ‖Δ‖₂ ≤ 1)."""
        f = self.frame
        z = f.basis @ (f.t0 + f.sigma * np.asarray(u) * f.half) + f.res_center
        n = self.n
        if f.block is None:
            z = z + f.sigma * f.res_basis @ np.asarray(xi, dtype=float)
        p = expand_coordinates((f.mean + f.scale * z)[None], f.idx, n)[0]
        eta, phi = p[: n * n].reshape(n, n), p[n * n :].reshape(n, n)
        if f.block is not None:
            d = f.sigma * f.block @ np.asarray(xi, dtype=float) @ f.right
            eta, phi = eta + d[:, :n], phi + f.phi_scale * d[:, n:]
        return error_model(eta, phi)

    def to_dict(self) -> dict:
        """JSON-ready corners, residual directions and σ."""
        return {
            "method": self.method,
            "description": self.description,
            "sigma": self.frame.sigma,
            "centers": [{"eta": v.eta.tolist(), "phi": v.phi.tolist()} for v in self.centers],
            "directions": self.directions.tolist(),
        }


def hybrid_set(
    samples,
    *,
    rank: int | None = None,
    method: str = "covariance",
    margin: float = 0.01,
    sigma: float | None = None,
    scaling: str = "lmi",
    residual: str = "block",
    two_sided: bool = False,
) -> HybridSet:
    """The box-plus-residual set holding every build sample, scaled by σ.

    Args:
        samples: :class:`rbctrl.uncertainty.sampling.ErrorModelSamples` (the build samples).
        rank: r, principal directions in the box (2^r corners); None:
            :data:`DEFAULT_BOX_RANK`.
        method: Residual ellipsoid, ``"covariance"`` or ``"mvee"``.
        margin: σ = 1 + margin when ``sigma`` is None.
        sigma: The scale σ ≥ 1 (e.g. from :func:`rbctrl.polytope.calibrated.calibrate`).
        scaling: s of z = (c − m)/s: ``"lmi"`` (1 on η, max|φ| on φ: the units in which
            the LMI sees B and B₁, so the box takes the directions that move the H∞ norm
            most) or ``"standard"`` (each coordinate's standard deviation).
        residual: ``"block"`` (default): the residual matrices δ = [δη, δφ/φ_s] (φ_s the
            largest |φ|) in {FΔ : ‖Δ‖₂ ≤ σ}, Δ a full n×2n block, F from their second
            moment (one scalar multiplier eliminates it, Petersen 1987; it bounds the
            residual's effect by its largest singular value, where an ellipsoid over the
            2n² − r residual coordinates bounds it by the sum over its axes), or
            ``"ellipsoid"`` (``method``'s ellipsoid over the residual coordinates).
        two_sided: The full block as δ = FΔG, G (2n×2n) shaping its columns
            (:func:`rbctrl.polytope.residual.residual_block`); False (default): δ = FΔ.
            Measured on quick designs shaped on paired draws (seed 0), γ with / without:
            Schunk LWA4P 45.2 / 48.8, Kinova Gen3 162 / 151: no default either way.

    Raises:
        PolytopeError: Bad rank, method, margin, σ or residual, or samples that do not vary.
    """
    if residual not in RESIDUALS:
        raise PolytopeError(f"unknown residual {residual!r} (block or ellipsoid)", value=residual)
    if method not in ELLIPSOID_METHODS:
        raise PolytopeError(f"unknown residual method {method!r}", value=method)
    if not margin >= 0 or (sigma is not None and not sigma >= 1.0):
        raise PolytopeError(f"need margin >= 0 and sigma >= 1, got {margin}, {sigma}", value=sigma)
    n = samples.eta.shape[-1]
    pts = np.concatenate([samples.eta.reshape(-1, n * n), samples.phi.reshape(-1, n * n)], 1)
    coords, idx = independent_coordinates(pts, n)
    mean = coords.mean(0)
    if scaling == "standard":
        scale = coords.std(0)
        scale = np.where(scale > 1e-12 * max(1.0, np.abs(coords).max()), scale, 1.0)
    elif scaling == "lmi":
        phi_max = max(float(np.abs(coords[:, idx >= n * n]).max()), 1e-300)
        scale = np.where(idx < n * n, 1.0, phi_max)
    else:
        raise PolytopeError(f"unknown scaling {scaling!r} (lmi or standard)", value=scaling)
    z = (coords - mean) / scale
    if rank is None:
        rank = DEFAULT_BOX_RANK[6] if n <= 6 else DEFAULT_BOX_RANK[7]
    if not 1 <= int(rank) <= min(10, z.shape[1]):
        raise PolytopeError(f"rank must be in 1..{min(10, z.shape[1])}, got {rank}", value=rank)
    _, sv, vt = np.linalg.svd(z[:: max(1, len(z) // 20000)], full_matrices=False)
    if sv[0] <= 0:
        raise PolytopeError("the samples do not vary: no set to build", value=0)
    basis = vt[: int(rank)].T
    t = z @ basis
    lo, hi = t.min(0), t.max(0)
    t0, half = 0.5 * (lo + hi), np.maximum(0.5 * (hi - lo), 1e-300)
    # The residual in an orthonormal basis Q of the complement of V_r (exactly ⟂ V_r).
    s = float(1.0 + margin if sigma is None else sigma)
    kept = float((sv[: int(rank)] ** 2).sum() / (sv**2).sum())
    if residual == "block":
        phi_s = max(float(np.abs(samples.phi).max()), 1e-300)
        F, G = residual_block(z - t @ basis.T, idx, scale, n, phi_s, two_sided=two_sided)
        d = len(idx)
        frame = HybridFrame(
            idx, mean, scale, basis, t0, half, np.zeros(d), np.zeros((d, 0)), s, F, phi_s,
            G if two_sided else None,
        )  # fmt: skip
        return assemble(frame, n, "block", kept)
    Q = np.linalg.svd(np.eye(len(basis)) - basis @ basis.T)[0][:, : len(basis) - int(rank)]
    c_y, L_y = residual_ellipsoid(z @ Q, method)
    c_rho, L_rho = Q @ c_y, Q @ L_y
    frame = HybridFrame(idx, mean, scale, basis, t0, half, c_rho, L_rho, s)
    return assemble(frame, n, method, kept)


def assemble(frame: HybridFrame, n: int, method: str, kept: float) -> HybridSet:
    """Corner models, residual directions (times σ) and check models of ``frame``."""
    f, nn, r = frame, n * n, frame.basis.shape[1]
    bits = np.array(np.meshgrid(*[[-1.0, 1.0]] * r, indexing="ij")).reshape(r, -1).T
    zc = (f.t0 + f.sigma * bits * f.half) @ f.basis.T + f.res_center
    full = expand_coordinates(f.mean + f.scale * zc, f.idx, n)
    centers = tuple(error_model(p[:nn].reshape(n, n), p[nn:].reshape(n, n)) for p in full)
    p0 = expand_coordinates((f.mean + f.scale * (f.basis @ f.t0 + f.res_center))[None], f.idx, n)
    center = error_model(p0[0, :nn].reshape(n, n), p0[0, nn:].reshape(n, n))
    dirs_c = expand_coordinates((f.sigma * f.scale[:, None] * f.res_basis).T, f.idx, n)
    dirs = dirs_c.reshape(-1, 2, n, n)  # rows [vec η_k; vec φ_k]
    checks = list(centers)
    if f.block is not None:  # Δ = ±[I, 0] and ±[0, I]: δ = ±σF[I, 0]G and ±σF[0, I]G
        for sgn in (1.0, -1.0):
            for rows in (f.right[:n], f.right[n:]):
                d = sgn * f.sigma * f.block @ rows
                checks.append(
                    error_model(center.eta + d[:, :n], center.phi + f.phi_scale * d[:, n:])
                )
        desc = (
            f"box in {r} principal directions ({100 * kept:.1f} % of the variance) plus a "
            f"full-block residual [d_eta, d_phi/{f.phi_scale:.3g}] = F Delta"
            f"{' G' if f.block_right is not None else ''}, "
            f"||Delta||_2 <= 1, scale {f.sigma:.4g}"
        )
        return HybridSet("hybrid", tuple(checks), desc, frame, centers, center, dirs, method, kept)
    longest = np.argsort(-np.linalg.norm(f.res_basis, axis=0))[: CHECK_AXES * n]
    for d in dirs[np.sort(longest)]:
        for sgn in (1.0, -1.0):
            checks.append(error_model(center.eta + sgn * d[0], center.phi + sgn * d[1]))
    desc = (
        f"box in {r} principal directions ({100 * kept:.1f} % of the variance) plus a "
        f"{method} ellipsoid in the {dirs.shape[0]} residual directions, scale {f.sigma:.4g}"
    )
    return HybridSet("hybrid", tuple(checks), desc, frame, centers, center, dirs, method, kept)
