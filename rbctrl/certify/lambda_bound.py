"""λ inside the guarantee: a certified joint-error bound from the model mismatch.

Error dynamics. The plant M θ̈ + h + τ_d = τ (Eq. 1) under the computed-torque law
τ = M̂(θ̈ᵈ − u) + ĥ (Eq. 10, :mod:`rbctrl.control.controller`), with e = θᵈ − θ and
u = −K x, gives Eqs. (11)–(13) of the paper,

.. math:: \\ddot e = η u + λ + (I - η)\\ddot θ^d - φ τ_d, \\qquad
          η = M^{-1}\\hat M,\\; λ = M^{-1}(h - \\hat h),\\; φ = M^{-1},

so λ enters like a matched acceleration: ẋ = (A − B(η)K) x + [0; I] λ + …, the exogenous
input Λ = [0; λ] of Eq. (14). Two bounds follow.

Steady state (hold: θ̈ᵈ = θ̇ᵈ = 0, at rest). ë = ė = 0 gives η K_p e = λ, and since
η K_p e = M⁻¹M̂ K_p e the plant's M cancels:

.. math:: e_{ss} = (η K_p)^{-1} λ = K_p^{-1} \\hat M(q)^{-1} (g(q) - \\hat g(q) + f),

with f the friction mismatch at rest. g − ĝ = Y_g(q)(Π − Π̂) is linear in the body parameters
Π (:mod:`rbctrl.uncertainty.body_sampling`), and Π is multilinear in the declared masses and
COMs (a mass times a COM), so at each q the extreme over the parameter box is at one of its
corners: those are enumerated (the corners of up to :data:`MAX_CORNERS`, plus the LHS draws).
At rest with Coulomb friction the rest point is a set, not a point. With a = K_p e (the
commanded acceleration), the stuck joints obey M̂a + r = Δg, r_j = F̂_c,j sgn(a_j) − f_j,
|f_j| ≤ F_c,j (static friction, :mod:`rbctrl.simulation.plant`). Write r = p + d with
p_j a_j ≥ 0 (passive) and |d_j| ≤ δ_j = max(F_c,j^max − F̂_c,j, 0). For any diagonal
D ≻ 0 with S = sym(D M̂) ≻ 0, aᵀSa = aᵀD(Δg − d) − aᵀDp ≤ aᵀD(Δg − d), so by
Cauchy–Schwarz in the S-norm (k_i: row i of K_p⁻¹)

.. math:: |e_i| \\le \\|k_i\\|_{S^{-1}} \\big(\\|DΔg\\|_{S^{-1}}
          + \\textstyle\\sum_j δ_j D_j \\|e_j\\|_{S^{-1}}\\big),

here with D = I (every D gives a valid bound; scaling did not tighten it). This set
holds the friction-free point; the bound is used whenever some joint has Coulomb friction
(both norms are convex in Π, so the corners again give the extreme). The maximum over q is
taken over random states of the box, refined by a local search per joint.

Peak (any motion): the invariant-ellipsoid bound of
:mod:`rbctrl.certify.invariant_ellipsoid` for |λ_i(t)| ≤ λ̄_i, λ̄ the sampled range over the
state box and every declared parameter, times a margin.
"""

from __future__ import annotations

import itertools
from dataclasses import dataclass

import numpy as np
from scipy.optimize import minimize

from rbctrl.certify.invariant_ellipsoid import peak_bound
from rbctrl.errors import InvalidInputError, UncertaintyError
from rbctrl.uncertainty.inertia_sampling import sample_body_parameters
from rbctrl.uncertainty.sampling import draw_parameters, parameter_factors

__all__ = [
    "DEFAULT_MARGIN",
    "MAX_CORNERS",
    "PEAK_MAX_JOINTS",
    "SEARCH_MARGIN",
    "LambdaBound",
    "covers_text",
    "error_sentence",
    "lambda_bound",
    "steady_bound",
]

#: Factor on the sampled max |λ_i| (the samples are a finite draw of the set).
DEFAULT_MARGIN = 1.1
#: Joints up to which :func:`lambda_bound` computes the peak bound by default.
PEAK_MAX_JOINTS = 3
#: Corners of the parameter box enumerated for the steady bound (beyond: draws only).
MAX_CORNERS = 1024
#: Random states, local-search starts per joint and fresh check states of the steady search.
DEFAULT_STATES, DEFAULT_STARTS, DEFAULT_CHECK = 1024, 6, 1024
#: Relative margin on the searched maximum over q: the local search stops within its
#: tolerance of a maximum (1e-6 relative on the RR arm, a maximum on the box's face), so
#: the bound is (1 + SEARCH_MARGIN) × the largest value found.
SEARCH_MARGIN = 1e-3
_GRAVITY_KINDS = ("mass", "com_x", "com_y", "com_z")


@dataclass(frozen=True)
class LambdaBound:
    """Certified joint-error bounds from λ = M⁻¹(h − ĥ).

    Attributes:
        per_joint_steady: max over the set of |e_ss,i| holding still [rad].
        per_joint_peak: max_t |e_i(t)| for any |λ_i| ≤ λ̄_i from x(0) = 0 [rad] (NaN: no
            vertices given or the LMI had no solution).
        lambda_max: λ̄, the sampled max |λ_i| times ``margin`` [rad/s²].
        n_samples: Samples behind λ̄ (parameter draws × states).
        method: How each bound was computed.
        margin: The factor on the sampled λ range.
        steady_friction: How much Coulomb friction widens ``per_joint_steady`` over the
            friction-free |K_p⁻¹M̂⁻¹Δg| at the same pose [rad].
        worst_q: Configuration where each joint's steady bound is reached, (n, nq) [rad].
        n_corners: Parameter-box corners enumerated per state.
        alpha: α of the invariant ellipsoid [1/s] (NaN without one).
        covers: The set the steady bound covers (rest poses, parameters, friction).
        checked_max: Largest per-joint value at the fresh check states [rad] (≤ the bound).
    """

    per_joint_steady: np.ndarray
    per_joint_peak: np.ndarray
    lambda_max: np.ndarray
    n_samples: int
    method: str
    margin: float
    steady_friction: np.ndarray
    worst_q: np.ndarray
    n_corners: int
    alpha: float = float("nan")
    covers: str = ""
    checked_max: np.ndarray | None = None

    @property
    def steady(self) -> float:
        """Largest per-joint steady bound [rad]."""
        return float(np.max(self.per_joint_steady))

    @property
    def peak(self) -> float:
        """Largest per-joint peak bound [rad]."""
        return float(np.max(self.per_joint_peak))

    def to_dict(self) -> dict:
        """The ``lambda_bound`` block of design.json."""

        def fin(a):
            return [float(x) if np.isfinite(x) else None for x in np.ravel(a)]

        return {
            "per_joint_steady_rad": fin(self.per_joint_steady),
            "per_joint_peak_rad": fin(self.per_joint_peak),
            "lambda_max_rad_s2": fin(self.lambda_max),
            "steady_friction_rad": fin(self.steady_friction),
            "worst_q_rad": np.asarray(self.worst_q).tolist(),
            "n_samples": int(self.n_samples),
            "n_corners": int(self.n_corners),
            "margin": self.margin,
            "alpha": self.alpha if np.isfinite(self.alpha) else None,
            "method": self.method,
            "covers": self.covers,
            "checked_max_rad": None if self.checked_max is None else fin(self.checked_max),
        }

    @classmethod
    def from_dict(cls, d: dict) -> LambdaBound:
        """The bound back from the ``lambda_bound`` block of design.json (None → NaN)."""

        def arr(key):
            return np.array([np.nan if x is None else x for x in d.get(key) or []], float)

        n = len(d["per_joint_steady_rad"])
        return cls(
            per_joint_steady=arr("per_joint_steady_rad"),
            per_joint_peak=arr("per_joint_peak_rad") if d.get("per_joint_peak_rad") else
            np.full(n, np.nan),
            lambda_max=arr("lambda_max_rad_s2"),
            n_samples=int(d.get("n_samples", 0)),
            method=str(d.get("method", "")),
            margin=float(d.get("margin", 1.0)),
            steady_friction=arr("steady_friction_rad"),
            worst_q=np.asarray(d.get("worst_q_rad") or np.zeros((n, 0)), float),
            n_corners=int(d.get("n_corners", 0)),
            alpha=np.nan if d.get("alpha") is None else float(d["alpha"]),
            covers=str(d.get("covers", "")),
            checked_max=None if d.get("checked_max_rad") is None else arr("checked_max_rad"),
        )  # fmt: skip


def _box(spec, k_sigma: float):
    """Per-parameter ξ half-width c (normal: min(k_σ, truncate); uniform: 1)."""
    out = []
    for p in spec.parameters:
        if p.distribution == "uniform":
            out.append(1.0)
        else:
            out.append(min(k_sigma, p.truncate) if p.truncate is not None else k_sigma)
    return np.array(out)


def _gravity_draws(spec, k_sigma: float, n_draws: int, seed: int) -> tuple[np.ndarray, int]:
    """ξ at the corners of the gravity parameters' box (others at 0) and LHS draws."""
    c = _box(spec, k_sigma)
    cols = [k for k, p in enumerate(spec.parameters) if p.kind in _GRAVITY_KINDS]
    corners = np.zeros((0, len(c)))
    if cols and 2 ** len(cols) <= MAX_CORNERS:
        signs = np.array(list(itertools.product((-1.0, 1.0), repeat=len(cols))))
        corners = np.zeros((len(signs), len(c)))
        corners[:, cols] = signs * c[cols]
    draws = draw_parameters(spec, n_draws, seed) if len(c) else np.zeros((n_draws, 0))
    draws = np.clip(draws, -c, c)
    return np.vstack([np.zeros((1, len(c))), corners, draws]), len(corners)


def _coulomb_max(robot, spec, k_sigma: float) -> np.ndarray:
    """Largest true Coulomb level per joint over the box [N·m]."""
    out = np.array(robot.coulomb, dtype=float)
    c = _box(spec, k_sigma)
    names = list(robot.joint_names)
    for p, ck in zip(spec.parameters, c):
        if p.kind == "friction" and p.target in names:
            j = names.index(p.target)
            out[j] = max(float(p.value(np.array(-ck))), float(p.value(np.array(ck))), 0.0)
    return out


def _scaled_bound(z, M, dg, delta, k) -> np.ndarray:
    """|k_iᵀa| over the friction rest set with the multiplier D = diag(e^z) (module
    docstring), for each row k_i of ``k`` (the S-norm terms of the rest set are shared)."""
    D = np.exp(z)
    S = 0.5 * (D[:, None] * M + (D[:, None] * M).T)
    k = np.atleast_2d(k)
    try:
        L = np.linalg.cholesky(S)
    except np.linalg.LinAlgError:
        return np.full(len(k), np.inf)
    g = np.linalg.solve(L, (dg * D).T)  # (n, draws)
    Dd = np.linalg.solve(L, np.diag(D * delta))
    rest = np.linalg.norm(g, axis=0).max() + np.linalg.norm(Dd, axis=0).sum()
    # One solve per row, as a single-row call makes it: the local search of steady_bound
    # differentiates this bound numerically, so its rounding is kept row by row.
    return np.array([np.linalg.norm(np.linalg.solve(L, ki)) * rest for ki in k])


def _bodies(robot, spec, xi: np.ndarray) -> np.ndarray:
    """Body parameters at each row of ξ; rows with no physical body (a mass ≤ 0 at ±k_σ of
    a wide σ) are left out, as they are no plant."""
    scale = parameter_factors(robot, spec, xi)[0]
    try:
        return sample_body_parameters(robot, spec, xi, scale)
    except UncertaintyError:
        rows = []
        for k in range(len(xi)):
            try:
                rows.append(sample_body_parameters(robot, spec, xi[k : k + 1], scale[k : k + 1]))
            except UncertaintyError:
                continue
        return np.concatenate(rows) if rows else np.zeros((0, robot.nv, 10))


def _refine(f, i: int, start: np.ndarray, lo, hi, maxiter: int) -> np.ndarray:
    """Local maximum of joint i's bound f(dq)[i] over the box from ``start`` (L-BFGS-B)."""
    res = minimize(
        lambda z: -f(z)[i], start, method="L-BFGS-B", bounds=list(zip(lo, hi)),
        options={"maxiter": maxiter},
    )  # fmt: skip
    return res.x if -res.fun > f(start)[i] else start


def steady_bound(
    robot,
    spec,
    K,
    *,
    k_sigma: float = 3.0,
    n_states: int = DEFAULT_STATES,
    n_draws: int = 64,
    n_starts: int = DEFAULT_STARTS,
    n_check: int = DEFAULT_CHECK,
    seed=0,
):
    """Per-joint steady bound over the box (module docstring).

    The max over q: ``n_states`` random states, a local search from the ``n_starts`` best of
    them per joint, then ``n_check`` fresh random states; a fresh state above the searched
    maximum starts one more local search (so the result is ≥ every state evaluated). The
    bound is that maximum times 1 + :data:`SEARCH_MARGIN`.

    Returns:
        (bound, widening by friction over the friction-free |K_p⁻¹M̂⁻¹Δg|, worst q,
        corners enumerated) [rad], and a dict of the search: ``checked_max`` (largest value
        at the fresh states per joint [rad]), ``n_evaluated`` states.
    """
    n = robot.nv
    Kp = np.asarray(K, dtype=float)[:, :n]
    xi, n_corners = _gravity_draws(spec, k_sigma, n_draws, seed)
    dPi = _bodies(robot, spec, xi).reshape(-1, 10 * robot.nv) - robot.dynamic_parameters()
    coulomb = np.asarray(robot.coulomb, dtype=float)
    has_friction = bool(np.any(coulomb > 0) or np.any(_coulomb_max(robot, spec, k_sigma) > 0))
    delta = np.maximum(_coulomb_max(robot, spec, k_sigma) - coulomb, 0.0)
    zero = np.zeros(n)
    Kp_inv = np.linalg.inv(Kp)
    zn = np.zeros(n)  # D = I (scaled D did not tighten the RR arm's bound)
    count = [0]

    def at(dq) -> tuple[np.ndarray, np.ndarray]:
        count[0] += 1
        q = robot.integrate(robot.neutral(), dq)
        Minv = np.linalg.inv(robot.mass_matrix(q))
        dg = dPi @ robot.regressor(q, zero, zero).T  # (draws, n) [N·m]
        exact = np.abs(dg @ (Kp_inv @ Minv).T).max(axis=0)
        if not has_friction:
            return exact, np.zeros(n)
        M = np.linalg.inv(Minv)
        tot = _scaled_bound(zn, M, dg, delta, Kp_inv)
        return tot, tot - exact

    def value(dq) -> np.ndarray:
        return at(dq)[0]

    lo, hi = spec.q_range[:, 0], spec.q_range[:, 1]
    rng = np.random.default_rng([seed, 21])
    dqs = lo + rng.uniform(size=(int(n_states), n)) * (hi - lo)
    vals = np.array([value(dq) for dq in dqs])
    worst = np.empty((n, n))
    for i in range(n):
        best, best_v = dqs[int(np.argmax(vals[:, i]))], -np.inf
        for k in np.argsort(vals[:, i])[::-1][: max(int(n_starts), 1)]:
            x = _refine(value, i, dqs[k], lo, hi, 100)
            if (v := value(x)[i]) > best_v:
                best, best_v = x, v
        worst[i] = best
    fresh = lo + rng.uniform(size=(int(n_check), n)) * (hi - lo)
    checked = np.array([value(dq) for dq in fresh]).reshape(-1, n)
    bound, fr_share = np.empty(n), np.empty(n)
    for i in range(n):
        if len(checked) and checked[:, i].max() > value(worst[i])[i]:
            worst[i] = _refine(value, i, fresh[int(np.argmax(checked[:, i]))], lo, hi, 100)
        tot, fr = at(worst[i])
        bound[i], fr_share[i] = (1 + SEARCH_MARGIN) * tot[i], fr[i]
    qs = np.array([robot.integrate(robot.neutral(), w) for w in worst])
    info = {
        "checked_max": checked.max(axis=0) if len(checked) else np.zeros(n),
        "n_evaluated": count[0],
    }
    return bound, fr_share, qs, n_corners, info


def lambda_bound(
    robot,
    spec,
    K,
    samples,
    *,
    vertices=(),
    margin: float = DEFAULT_MARGIN,
    k_sigma: float = 3.0,
    n_states: int = DEFAULT_STATES,
    seed: int = 0,
    peak: bool | None = None,
) -> LambdaBound:
    """Steady and peak joint-error bounds of gain K from λ (see the module docstring).

    Args:
        robot, spec: Identified model and its uncertainty (every declared parameter).
        K: Gain (n, 2n), u = −Kx.
        samples: :class:`~rbctrl.uncertainty.sampling.ErrorModelSamples` over the state box
            and the parameters (their λ gives λ̄).
        vertices: Vertices (``A``, ``B``) of the set for the peak bound (none: NaN).
        margin: Factor on the sampled max |λ_i|. k_sigma: Half-width of a normal's ξ box.
        n_states: Random states of the steady search. seed: Of the draws.
        peak: Compute the peak bound (one SDP per α, seconds each at 6–7 joints); None:
            only up to :data:`PEAK_MAX_JOINTS` joints.
    """
    K = np.asarray(K, dtype=float)
    n = robot.nv
    if K.shape != (n, 2 * n) or not np.all(np.isfinite(K)):
        raise InvalidInputError(f"K must be finite, shape ({n}, {2 * n})", value=K)
    if not margin >= 1.0:
        raise InvalidInputError(f"margin must be ≥ 1, got {margin}", value=margin)
    peak_on = n <= PEAK_MAX_JOINTS if peak is None else bool(peak)
    lam_max = margin * np.abs(samples.lam).max(axis=0)
    steady, fr, qs, n_corners, info = steady_bound(
        robot, spec, K, k_sigma=k_sigma, n_states=n_states, seed=seed
    )
    Bl = np.vstack([np.zeros((n, n)), np.eye(n)])
    peak, alpha = np.full(n, np.nan), float("nan")
    if peak_on and len(vertices):
        systems = [(v.A - v.B @ K, Bl) for v in vertices]
        weights = np.maximum(steady, 1e-2 * steady.max()) if steady.max() > 0 else None
        peak, alpha = peak_bound(systems, lam_max, normalise=weights)
        how = (
            f"invariant ellipsoid (Boyd et al. 1994 §6.1.3) over {len(vertices)} vertices, "
            f"|lambda_i| <= {margin:g} x sampled max"
        )
    else:
        how = "not computed" + ("" if len(vertices) else " (no vertices)")
    method = (
        f"steady: K_p^-1 Mhat^-1 (g - ghat) with the friction rest set, at {n_corners} "
        f"parameter-box corners and the draws, max over {n_states} states + a local search "
        f"from the {DEFAULT_STARTS} best per joint, then {DEFAULT_CHECK} fresh states "
        f"({info['n_evaluated']} states evaluated), x (1 + {SEARCH_MARGIN:g}); peak: {how}"
    )
    return LambdaBound(
        steady, peak, lam_max, len(samples.lam), method, float(margin), fr, qs, n_corners,
        alpha, covers_text(robot, spec, k_sigma, n_corners), info["checked_max"],
    )  # fmt: skip


def covers_text(robot, spec, k_sigma: float = 3.0, n_corners: int = 0) -> str:
    """What the steady bound covers, in words: rest poses of the state box, the declared
    parameters that move gravity (masses, COMs: corners of their box) and friction."""
    kinds = sorted({p.kind for p in spec.parameters if p.kind in _GRAVITY_KINDS})
    box = (
        f"{', '.join(kinds)} over their box (normal: +-{k_sigma:g} sigma; {n_corners} corners)"
        if kinds
        else "no gravity parameter declared"
    )
    fr = _coulomb_max(robot, spec, k_sigma)
    friction = (
        "Coulomb friction up to its box maximum (the stiction rest set)"
        if np.any(fr > 0)
        else "no friction in the model or the spec"
    )
    return f"rest poses in the state box (frozen, at rest), {box}, {friction}"


def error_sentence(bound: LambdaBound, gamma: float | None = None, w_peak=None) -> str:
    """ "joint error ≤ X rad from the model mismatch (λ) [over the set covered], ≤ Y from the
    disturbance (w)".

    Y is ``w_peak`` [rad] if given (a joint-error bound of the w channel); else only the
    energy gain γ is certified for w, and the sentence says so.
    """
    x = f"{bound.steady:.3g} rad at rest"
    if np.isfinite(bound.peak):
        x += f" ({bound.peak:.3g} rad peak in motion)"
    head = f"joint error <= {x} from the model mismatch (lambda)"
    if bound.covers:
        head += f" over {bound.covers}"
    if w_peak is not None:
        return f"{head}; <= {float(np.max(w_peak)):.3g} rad from the disturbance (w)"
    if gamma is not None:
        return (
            f"{head}; from the disturbance (w) only the energy gain ||z||_2 <= {gamma:.4g} "
            "||w||_2 is certified (no joint-error bound in rad)"
        )
    return f"{head}; the disturbance (w) is not bounded here"
