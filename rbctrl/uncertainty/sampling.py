"""Latin-Hypercube Monte Carlo of the error-dynamics model (Section 4 of the paper).

For every pair (parameter sample k, state s) the "true" plant M, h (sampled parameters)
is compared with the identified model M̂, ĥ (means) through Eqs. (12)–(13):

.. math:: η = M^{-1}\\hat M, \\qquad λ = M^{-1}(h - \\hat h), \\qquad φ = M^{-1}.

The dynamic parameters enter linearly, so the joint-torque regressor is evaluated once per
state and each link's share of M and h is kept; every parameter sample then costs one small
matrix product plus a batched inverse (closed form for n = 2, batch-vectorised Gauss–Jordan up
to n = 8). :func:`rbctrl.uncertainty._reference.sample_error_models_naive` is the
cross-check used by the tests and benchmarks (one perturbed copy per sample, CRBA/RNEA per
state).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.special import ndtr, ndtri

from rbctrl.core.checks import check_seed
from rbctrl.errors import UncertaintyError
from rbctrl.uncertainty.batch_inverse import spd_inverse as _inverse
from rbctrl.uncertainty.lhs import latin_hypercube, stream_generator
from rbctrl.uncertainty.spec import UncertaintySpec

__all__ = [
    "ErrorModelSamples",
    "MAX_SAMPLE_BYTES",
    "draw_parameters",
    "draw_states",
    "link_dynamics",
    "needs_body_parameters",
    "parameter_factors",
    "sample_error_models",
]

#: Refuse sampling requests whose kept samples would exceed this many bytes.
MAX_SAMPLE_BYTES = 2 * 1024**3


@dataclass(frozen=True)
class ErrorModelSamples:
    """η, λ, φ for every (parameter sample, state) pair, P = N·S of them.

    Attributes:
        eta: η = M⁻¹M̂, shape (P, n, n).
        lam: λ = M⁻¹(h − ĥ), shape (P, n) [rad/s²].
        phi: φ = M⁻¹, shape (P, n, n) [1/(kg·m²)].
        q: Sampled configurations, shape (S, nq).
        v: Sampled velocities, shape (S, nv) [rad/s].
        xi: Draws of the parameters, shape (N, p) (standard normal, or U[−1, 1] for
            uniform parameters; see :func:`draw_parameters`).
        seed: Seed of the draw.
    """

    eta: np.ndarray
    lam: np.ndarray
    phi: np.ndarray
    q: np.ndarray
    v: np.ndarray
    xi: np.ndarray
    seed: int

    @property
    def n_parameter_samples(self) -> int:
        """N."""
        return self.xi.shape[0]

    @property
    def n_state_samples(self) -> int:
        """S."""
        return self.q.shape[0]

    def bounds(self) -> dict[str, dict[str, np.ndarray]]:
        """Element-wise min and max of η, λ, φ (Tables 2–4 of the paper)."""
        return {
            key: {"min": arr.min(axis=0), "max": arr.max(axis=0)}
            for key, arr in (("eta", self.eta), ("lambda", self.lam), ("phi", self.phi))
        }

    def lambda_ratio(self) -> float:
        """max |λ_i| over max_i Σ_j |φ_ij| · 1 N·m: is Λ ≪ B1 w (Eq. 14's assumption)?"""
        return float(np.abs(self.lam).max() / np.abs(self.phi).sum(axis=2).max())


def _check_counts(n: int, s: int, nv: int) -> None:
    for label, count in (("parameter samples N", n), ("state samples S", s)):
        if int(count) != count or count < 2:
            raise UncertaintyError(f"{label} must be an integer ≥ 2, got {count}", value=count)
    need = n * s * (2 * nv * nv + nv) * 8
    if need > MAX_SAMPLE_BYTES:
        raise UncertaintyError(
            f"{n} × {s} samples would keep {need / 1024**3:.1f} GiB of models (limit "
            f"{MAX_SAMPLE_BYTES / 1024**3:.0f} GiB); use fewer samples or states",
            value=need,
        )


def draw_parameters(
    spec: UncertaintySpec, n: int, seed: int, *, truncate: float | None = None
) -> np.ndarray:
    """Latin-Hypercube draws ξ, shape (n, p): standard normal (inverse normal CDF) for
    normal parameters, ξ = 2u − 1 ~ U[−1, 1] for uniform ones.

    Args:
        truncate: If given, ξ of every normal parameter follows the normal truncated to
            [−c, c]; c = 1 reads σ as the paper's "maximum percentual standard deviation"
            (Eq. 15), which reproduces its Table 2. A parameter's own ``truncate`` (e.g.
            the payload mass, ±3σ) applies in any case (the smaller c wins).
    """
    p = len(spec.parameters)
    if p == 0:
        return np.zeros((n, 0))
    u = latin_hypercube(n, p, stream_generator(check_seed(seed), 1))
    if truncate is not None and (not np.isfinite(truncate) or truncate <= 0):
        raise UncertaintyError(f"truncate must be > 0, got {truncate}", value=truncate)
    own = [getattr(par, "truncate", None) for par in spec.parameters]
    uniform = [getattr(par, "distribution", "normal") == "uniform" for par in spec.parameters]
    if truncate is None and not any(uniform) and all(c is None for c in own):
        return ndtri(u)
    xi = np.empty_like(u)
    for k in range(p):
        if uniform[k]:
            xi[:, k] = 2.0 * u[:, k] - 1.0
            continue
        cs = [c for c in (truncate, own[k]) if c is not None]
        if not cs:
            xi[:, k] = ndtri(u[:, k])
            continue
        c = min(cs)
        lo, hi = ndtr(-c), ndtr(c)
        xi[:, k] = ndtri(lo + u[:, k] * (hi - lo))
    return xi


def draw_states(robot, spec: UncertaintySpec, s: int, seed: int) -> tuple[np.ndarray, np.ndarray]:
    """Latin-Hypercube states in the box: q (s, nq) and v (s, nv)."""
    nv = robot.nv
    u = latin_hypercube(s, 2 * nv, stream_generator(check_seed(seed), 2))
    lo = np.concatenate([spec.q_range[:, 0], spec.v_range[:, 0]])
    hi = np.concatenate([spec.q_range[:, 1], spec.v_range[:, 1]])
    x = lo + u * (hi - lo)
    return robot.integrate_many(robot.neutral(), x[:, :nv]), x[:, nv:]


def _factors(robot, spec: UncertaintySpec, xi: np.ndarray):
    """Per-sample link mass scales (N, L), viscous (N, nv) and Coulomb (N, nv)."""
    n = xi.shape[0]
    links = [lp.link for lp in robot.links]
    scale = np.ones((n, len(links)))
    viscous = np.tile(robot.viscous, (n, 1))
    coulomb = np.tile(robot.coulomb, (n, 1))
    joint_index = {j: robot.model.idx_vs[robot.model.getJointId(j)] for j in robot.joint_names}
    for col, par in enumerate(spec.parameters):
        if par.kind not in ("mass", "damping", "friction") or par.target == "payload":
            continue  # COM, inertia and payload: rbctrl.uncertainty.inertia_sampling
        factor = par.factor(xi[:, col])
        if par.kind == "mass":
            scale[:, links.index(par.target)] *= factor
            continue
        table = viscous if par.kind == "damping" else coulomb
        if par.distribution == "uniform":
            table[:, joint_index[par.target]] = par.value(xi[:, col])
        else:
            table[:, joint_index[par.target]] *= factor
    return scale, viscous, coulomb


def parameter_factors(robot, spec: UncertaintySpec, xi: np.ndarray):
    """(link mass scales (N, L), viscous (N, nv) [N·m·s/rad], Coulomb (N, nv) [N·m]) at ξ."""
    return _factors(robot, spec, np.atleast_2d(np.asarray(xi, dtype=float)))


def needs_body_parameters(spec: UncertaintySpec) -> bool:
    """Does ``spec`` vary COMs, inertias or a payload (beyond link-mass scales)?"""
    return spec.payload is not None or any(
        p.kind not in ("mass", "damping", "friction") for p in spec.parameters
    )


def _draws(robot, spec, n_parameters, n_states, seed, truncate=None):
    """Checked counts, then ξ, the states and the per-sample factors, and empty outputs."""
    _check_counts(n_parameters, n_states, robot.nv)
    xi = draw_parameters(spec, n_parameters, seed, truncate=truncate)
    q, v = draw_states(robot, spec, n_states, seed)
    n = robot.nv
    out = (
        np.empty((n_states, n_parameters, n, n)),
        np.empty((n_states, n_parameters, n)),
        np.empty((n_states, n_parameters, n, n)),
    )
    return xi, q, v, _factors(robot, spec, xi), out


def _pack(eta, lam, phi, q, v, xi, seed) -> ErrorModelSamples:
    n = eta.shape[-1]
    return ErrorModelSamples(
        eta=eta.reshape(-1, n, n),
        lam=lam.reshape(-1, n),
        phi=phi.reshape(-1, n, n),
        q=q,
        v=v,
        xi=xi,
        seed=seed,
    )


def link_dynamics(robot, q: np.ndarray, v: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Each massive link's share of M(q) and of C(q, q̇)q̇ + g(q).

    Returns:
        M_l of shape (L, n, n) and h_l of shape (L, n), with Σ_l M_l = M(q) and
        Σ_l h_l = C q̇ + g. A mass-matrix column is Y(q, 0, e_j)π − Y(q, 0, 0)π.
    """
    n = robot.nv
    zero = np.zeros(n)
    y0 = robot.regressor(q, zero, zero)
    yv = robot.regressor(q, v, zero)
    ya = np.stack([robot.regressor(q, zero, e) - y0 for e in np.eye(n)], axis=2)  # (n, 10B, n)
    Ml = np.empty((len(robot.links), n, n))
    hl = np.empty((len(robot.links), n))
    for i, lp in enumerate(robot.links):
        blk = slice(10 * (lp.joint - 1), 10 * lp.joint)
        Ml[i] = np.einsum("ipj,p->ij", ya[:, blk, :], lp.pi)
        hl[i] = yv[:, blk] @ lp.pi
    return Ml, hl


def sample_error_models(
    robot,
    spec: UncertaintySpec,
    n_parameters: int = 1000,
    n_states: int = 100,
    *,
    seed: int = 0,
    truncate: float | None = None,
    progress: Callable[[int, int], None] | None = None,
) -> ErrorModelSamples:
    """Latin-Hypercube Monte Carlo of η, λ, φ over parameters × states (batched).

    Args:
        robot: The identified model (means k̂).
        spec: Uncertain parameters and state box.
        n_parameters: N parameter samples.
        n_states: S state samples.
        seed: Seed of both Latin Hypercubes.
        truncate: Truncate ξ to [−c, c] (see :func:`draw_parameters`).
        progress: Called as ``progress(done_states, n_states)``.
    """
    xi, q, v, (scale, viscous, coulomb), (eta, lam, phi) = _draws(
        robot, spec, n_parameters, n_states, seed, truncate
    )
    if needs_body_parameters(spec):
        from rbctrl.uncertainty.body_sampling import fill_error_models

        fill_error_models(
            robot, spec, xi, (scale, viscous, coulomb), q, v, (eta, lam, phi), progress
        )
        return _pack(eta, lam, phi, q, v, xi, seed)
    n, N = robot.nv, n_parameters
    chunk = max(1, min(n_states, 2_000_000 // max(1, N * n * n)))
    if progress is not None:  # the bar starts with the work and moves in ~20 steps
        chunk = min(chunk, max(1, -(-n_states // 20)))
        progress(0, n_states)
    for start in range(0, n_states, chunk):
        sl = slice(start, min(start + chunk, n_states))
        shares = [link_dynamics(robot, qs, vs) for qs, vs in zip(q[sl], v[sl])]
        Ml = np.stack([m for m, _ in shares])  # (s, L, n, n)
        hl = np.stack([h for _, h in shares])  # (s, L, n)
        vel, sgn = v[sl], np.sign(v[sl])
        M_hat = Ml.sum(axis=1)  # (s, n, n)
        h_hat = hl.sum(axis=1) + robot.viscous * vel + robot.coulomb * sgn  # (s, n)
        ns = Ml.shape[0]
        M = np.matmul(scale, Ml.reshape(ns, -1, n * n)).reshape(ns, N, n, n)
        dh = (
            np.matmul(scale, hl)
            + viscous[None] * vel[:, None]
            + coulomb[None] * sgn[:, None]
            - h_hat[:, None]
        )
        inv = _inverse(M.reshape(-1, n, n)).reshape(M.shape)
        phi[sl] = inv
        eta[sl] = np.matmul(inv.reshape(ns, N * n, n), M_hat).reshape(ns, N, n, n)
        lam[sl] = np.einsum("skij,skj->ski", inv, dh)
        if progress is not None:
            progress(sl.stop, n_states)
    return _pack(eta, lam, phi, q, v, xi, seed)
