"""Polytopes of error models, Eqs. (21)-(22) and (37)-(38) of the paper.

A vertex is the triple (A_i, B_i, B1_i) of Eq. (21) with A = [[0, I], [0, 0]],
B = [0; η] and B1 = [0; φ] (w = τ_d). The sign convention is stated once in the
README: x = [e; ė], e = θᵈ − θ, u = −K x.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rbctrl.errors import PolytopeError
from rbctrl.polytope.affine_box import AffineBox, _coordinates, _expand
from rbctrl.polytope.vertex import Vertex, error_model

__all__ = [
    "AffineBox",
    "DEFAULT_MAX_VERTICES",
    "POLYTOPE_METHODS",
    "Polytope",
    "Vertex",
    "build_polytope",
    "error_model",
]

#: Vertex cap of the default polytope (the synthesis cost grows linearly with it).
DEFAULT_MAX_VERTICES = 64
#: Vertex count of a PCA box (``"pca"`` with the default cap keeps 6–7-joint syntheses short).
AUTO_PCA_VERTICES = 16
#: ``"auto"`` takes the box up to this many joints (when it fits ``max_vertices``), else the
#: calibrated hybrid set (issue 19: it holds ≥ 99.9 % of fresh draws at 6–7 joints).
AUTO_BOX_JOINTS = 2
POLYTOPE_METHODS = ("auto", "box", "pca", "paper", "ellipsoid", "hybrid")


@dataclass(frozen=True)
class Polytope:
    """A polytope of error models: its vertices and how it was built.

    Attributes:
        method: ``"paper"``, ``"box"`` or ``"pca"``.
        vertices: The vertices (A_i, B_i, B1_i).
        description: Human-readable summary (coordinates used, margin).
    """

    method: str
    vertices: tuple[Vertex, ...]
    description: str = ""
    frame: AffineBox | None = None

    @property
    def n(self) -> int:
        """Number of joints."""
        return self.vertices[0].n

    def points(self) -> np.ndarray:
        """Vertices as points p = [vec η; vec φ], shape (κ, 2n²)."""
        return np.array([_point(v.eta, v.phi) for v in self.vertices])

    def to_dict(self) -> dict:
        """JSON-ready vertices (A, B, B1 as nested lists)."""
        return {
            "method": self.method,
            "description": self.description,
            "vertices": [
                {"A": v.A.tolist(), "B": v.B.tolist(), "B1": v.B1.tolist()} for v in self.vertices
            ],
        }


def _point(eta: np.ndarray, phi: np.ndarray) -> np.ndarray:
    return np.concatenate([np.ravel(eta), np.ravel(phi)])


def _points(samples) -> np.ndarray:
    n = samples.eta.shape[-1]
    return np.concatenate([samples.eta.reshape(-1, n * n), samples.phi.reshape(-1, n * n)], 1)


def _vertices_from_points(points: np.ndarray, n: int) -> tuple[Vertex, ...]:
    nn = n * n
    return tuple(
        error_model(p[:nn].reshape(n, n), _symmetrize(p[nn:].reshape(n, n))) for p in points
    )


def _symmetrize(phi: np.ndarray) -> np.ndarray:
    return 0.5 * (phi + phi.T)


def paper_polytope(samples) -> Polytope:
    """The two vertices of Eqs. (37)–(38): element-wise max and element-wise min.

    A faithful reproduction of the paper. It does *not* contain the sampled models: the
    element-wise extremes are not attained jointly (φ11 is largest where φ22 is largest
    but φ12 smallest), so almost no sample is a convex combination of the two.
    """
    b = samples.bounds()
    vmax = error_model(b["eta"]["max"], b["phi"]["max"])
    vmin = error_model(b["eta"]["min"], b["phi"]["min"])
    return Polytope("paper", (vmax, vmin), "element-wise max and min (Eqs. 37-38)")


def _varying(coords: np.ndarray, rtol: float = 1e-9) -> np.ndarray:
    span = coords.max(axis=0) - coords.min(axis=0)
    return span > rtol * max(1.0, np.abs(coords).max())


def box_polytope(samples, *, max_vertices: int = DEFAULT_MAX_VERTICES, margin: float = 0.01):
    """Interval box over the entries of (η, φ) that vary: it contains every sample.

    Coordinates are all entries of η and the upper triangle of φ (φ = M⁻¹ is symmetric).
    Entries that do not vary (spread below 1e-9 of the scale, e.g. η12 of the RR arm) are
    held at their mean; each varying entry spans [min − m·Δ, max + m·Δ] with Δ its sampled
    spread and m = ``margin``, so fresh samples slightly beyond the drawn extremes are covered.
    With k varying entries the box has 2^k vertices (the interval-matrix polytope, e.g.
    Barmish (1994), *New Tools for Robustness of Linear Systems*, Ch. 5).

    Raises:
        PolytopeError: 2^k exceeds ``max_vertices`` (use ``"pca"``).
    """
    n = samples.eta.shape[-1]
    coords, idx = _coordinates(_points(samples), n)
    vary = _varying(coords)
    k = int(vary.sum())
    if 2**k > max_vertices:
        raise PolytopeError(
            f"a box over the {k} varying entries of (η, φ) has 2^{k} vertices, more than "
            f"max_vertices={max_vertices}; use method='pca' or raise the cap",
            value=k,
        )
    mean = coords.mean(axis=0)
    lo, hi = coords.min(axis=0)[vary] - mean[vary], coords.max(axis=0)[vary] - mean[vary]
    pad = margin * (hi - lo)
    frame = AffineBox(idx, mean, np.ones_like(mean), np.eye(len(mean))[:, vary], lo - pad, hi + pad)
    desc = f"box over {k} varying entries of (eta, phi), margin {margin:g}"
    verts = _expand(frame.corners(), idx, n)
    return Polytope("box", _vertices_from_points(verts, n), desc, frame)


def pca_polytope(samples, *, max_vertices: int = DEFAULT_MAX_VERTICES, margin: float = 0.01):
    """Box in the leading principal directions of the (standardised) sampled models.

    For arms with many joints a box over every entry explodes (2^77 vertices for 7 joints).
    The samples are standardised per coordinate, their k = ⌊log₂ max_vertices⌋ leading
    principal directions kept (Jolliffe (2002), *Principal Component Analysis*), and a box
    with the given margin drawn there. Models off that k-dimensional subspace are not
    contained: the coverage reports it, and the synthesis is certified on fresh plants.
    """
    n = samples.eta.shape[-1]
    coords, idx = _coordinates(_points(samples), n)
    mean, scale = coords.mean(0), coords.std(0)
    scale = np.where(scale > 1e-12 * max(1.0, np.abs(coords).max()), scale, 1.0)
    z = (coords - mean) / scale
    k = max(1, min(int(np.floor(np.log2(max_vertices))), z.shape[1]))
    _, sv, vt = np.linalg.svd(z[:: max(1, len(z) // 20000)], full_matrices=False)
    basis = vt[:k].T
    c = z @ basis
    lo, hi = c.min(0), c.max(0)
    pad = margin * (hi - lo)
    frame = AffineBox(idx, mean, scale, basis, lo - pad, hi + pad)
    from rbctrl.polytope.physical_box import physical_frame

    frame, shrink = physical_frame(frame, n, samples.eta)
    verts = _expand(frame.corners(), idx, n)
    kept = float((sv[:k] ** 2).sum() / (sv**2).sum())
    desc = (
        f"box in {k} principal directions ({100 * kept:.1f} % of the variance), margin {margin:g}"
    )
    if shrink < 1.0:
        desc += f", shrunk to {shrink:.3g} about the mean so every vertex's eta stays invertible"
    return Polytope("pca", _vertices_from_points(verts, n), desc, frame)


def build_polytope(
    samples,
    method: str = "auto",
    *,
    max_vertices: int = DEFAULT_MAX_VERTICES,
    margin: float = 0.01,
) -> Polytope:
    """Vertices of the error-model polytope from Monte Carlo samples.

    Args:
        samples: :class:`rbctrl.uncertainty.sampling.ErrorModelSamples`.
        method: ``"paper"`` (Eqs. 37–38), ``"box"`` (contains every sample), ``"pca"``
            (reduced), ``"ellipsoid"`` (a norm-bounded set holding every sample,
            :func:`rbctrl.polytope.ellipsoid.ellipsoid_set`: an
            :class:`~rbctrl.polytope.ellipsoid.EllipsoidSet`, not a Polytope), ``"hybrid"``
            (a PCA box plus a norm-bounded residual, :func:`rbctrl.polytope.hybrid.hybrid_set`,
            uncalibrated: :func:`rbctrl.pipeline.design.run_design` calibrates it), or
            ``"auto"``: the box up to :data:`AUTO_BOX_JOINTS` joints when it fits
            ``max_vertices``, else the hybrid set.
        max_vertices: Vertex cap.
        margin: Relative padding of the box edges.
    """
    if method not in POLYTOPE_METHODS:
        raise PolytopeError(
            f"unknown polytope method {method!r}; choose from {', '.join(POLYTOPE_METHODS)}",
            value=method,
        )
    if int(max_vertices) < 2:
        raise PolytopeError(f"max_vertices must be ≥ 2, got {max_vertices}", value=max_vertices)
    if method == "paper":
        return paper_polytope(samples)
    if method == "box":
        return box_polytope(samples, max_vertices=max_vertices, margin=margin)
    if method == "pca":
        return pca_polytope(samples, max_vertices=max_vertices, margin=margin)
    if method == "ellipsoid":
        from rbctrl.polytope.ellipsoid import ellipsoid_set

        return ellipsoid_set(samples)
    if method == "hybrid":
        from rbctrl.polytope.hybrid import hybrid_set

        return hybrid_set(samples)
    if samples.eta.shape[-1] <= AUTO_BOX_JOINTS:
        try:
            return box_polytope(samples, max_vertices=max_vertices, margin=margin)
        except PolytopeError:
            pass
    from rbctrl.polytope.hybrid import hybrid_set

    return hybrid_set(samples, margin=margin)
