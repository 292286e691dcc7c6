"""The steady joint error from the model mismatch λ, bounded over the state box.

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
taken over random states of the box, a local search from the best few per joint and a
fresh check of more random states (:func:`steady_bound`), times 1 + :data:`SEARCH_MARGIN`.
"""

from __future__ import annotations

import itertools

import numpy as np
import pinocchio as pin
from scipy.optimize import minimize

from rbctrl.errors import UncertaintyError
from rbctrl.uncertainty.inertia_sampling import sample_body_parameters
from rbctrl.uncertainty.sampling import draw_parameters, parameter_factors

__all__ = [
    "DEFAULT_CHECK",
    "DEFAULT_STARTS",
    "DEFAULT_STATES",
    "MAX_CORNERS",
    "SEARCH_MARGIN",
    "covers_text",
    "steady_bound",
]

#: Corners of the parameter box enumerated for the steady bound (beyond: draws only).
MAX_CORNERS = 1024
#: Random states, local-search starts per joint and fresh check states of the steady search.
DEFAULT_STATES, DEFAULT_STARTS, DEFAULT_CHECK = 1024, 6, 1024
#: Relative margin on the searched maximum over q: the local search stops within its
#: tolerance of a maximum (1e-6 relative on the RR arm, a maximum on the box's face), so
#: the bound is (1 + SEARCH_MARGIN) × the largest value found.
SEARCH_MARGIN = 1e-3
_GRAVITY_KINDS = ("mass", "com_x", "com_y", "com_z")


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


def _refine(fg, f, i: int, start: np.ndarray, lo, hi, maxiter: int) -> np.ndarray:
    """Local maximum of joint i's bound f(dq)[i] over the box from ``start`` (L-BFGS-B on
    ``fg``: −f_i and its gradient)."""
    res = minimize(
        fg, start, jac=True, method="L-BFGS-B", bounds=list(zip(lo, hi)),
        options={"maxiter": maxiter},
    )  # fmt: skip
    return res.x if -res.fun > f(start)[i] else start


def _gravity_terms(robot, dqs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """M(q) (m, n, n) [kg·m²] and the gravity regressor Y(q, 0, 0) (m, n, 10·n) at the
    states q = neutral ⊕ dq of each row of ``dqs`` (checked once, here)."""
    qs = robot.integrate_many(robot.neutral(), dqs)
    model, data = robot.model, robot.data
    zero = np.zeros(robot.nv)
    M = np.empty((len(qs), robot.nv, robot.nv))
    Y = np.empty((len(qs), robot.nv, 10 * robot.nv))
    for k, q in enumerate(qs):
        Mk = pin.crba(model, data, q)
        M[k] = np.triu(Mk) + np.triu(Mk, 1).T
        Y[k] = pin.computeJointTorqueRegressor(model, data, q, zero, zero)
    return M, Y


def _rest_set_bound(M, dg, delta, k) -> np.ndarray:
    """|k_iᵀa| over the friction rest set with D = I (module docstring) at each state:
    M (m, n, n), Δg (m, n, draws), δ (n,), rows k_i of ``k`` (n, n); shape (m, n)."""
    m, n, nd = dg.shape
    try:
        L = np.linalg.cholesky(M)
    except np.linalg.LinAlgError:
        return np.full((m, n), np.inf)
    # ‖x‖_{S⁻¹} = ‖L⁻¹x‖: one solve for Δg's draws, the δ_j e_j and the rows k_i.
    rhs = np.concatenate(
        [dg, np.broadcast_to(np.diag(delta), (m, n, n)), np.broadcast_to(k.T, (m, n, n))],
        axis=2,
    )
    norms = np.linalg.norm(np.linalg.solve(L, rhs), axis=1)
    rest = norms[:, :nd].max(axis=1, initial=0.0) + norms[:, nd : nd + n].sum(axis=1)
    return norms[:, nd + n :] * rest[:, None]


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
    Kp_inv = np.linalg.inv(Kp)
    count = [0]

    def values(dqs) -> tuple[np.ndarray, np.ndarray]:
        """Bound and friction widening at each row of ``dqs`` (m, n), as one batch."""
        dqs = np.atleast_2d(dqs)
        count[0] += len(dqs)
        M, Yg = _gravity_terms(robot, dqs)
        dg = np.einsum("dp,mnp->mnd", dPi, Yg)  # (m, n, draws) [N·m]
        exact = np.abs(np.einsum("in,mnd->mid", Kp_inv, np.linalg.solve(M, dg))).max(axis=2)
        if not has_friction:
            return exact, np.zeros_like(exact)
        tot = _rest_set_bound(M, dg, delta, Kp_inv)  # D = I (scaled D did not tighten RR)
        return tot, tot - exact

    def value(dq) -> np.ndarray:
        return values(dq)[0][0]

    def negative_and_gradient(i: int):
        """−bound_i and its forward-difference gradient, the n + 1 states as one batch
        (steps as scipy's default: √ε·max(1, |z|), reversed at an upper bound)."""

        def f(z):
            h = 1.4901161193847656e-08 * np.maximum(1.0, np.abs(z))
            h = np.where(z + h > hi, -h, h)
            pts = np.vstack([z, z + np.diag(h)])
            v = values(pts)[0][:, i]
            return -v[0], -(v[1:] - v[0]) / h

        return f

    lo, hi = spec.q_range[:, 0], spec.q_range[:, 1]
    rng = np.random.default_rng([seed, 21])
    dqs = lo + rng.uniform(size=(int(n_states), n)) * (hi - lo)
    vals = np.concatenate([values(c)[0] for c in np.array_split(dqs, max(len(dqs) // 256, 1))])
    worst = np.empty((n, n))
    for i in range(n):
        best, best_v = dqs[int(np.argmax(vals[:, i]))], -np.inf
        for k in np.argsort(vals[:, i])[::-1][: max(int(n_starts), 1)]:
            x = _refine(negative_and_gradient(i), value, i, dqs[k], lo, hi, 100)
            if (v := value(x)[i]) > best_v:
                best, best_v = x, v
        worst[i] = best
    fresh = lo + rng.uniform(size=(int(n_check), n)) * (hi - lo)
    checked = (
        np.concatenate([values(c)[0] for c in np.array_split(fresh, max(len(fresh) // 256, 1))])
        if len(fresh)
        else np.zeros((0, n))
    )
    bound, fr_share = np.empty(n), np.empty(n)
    for i in range(n):
        if len(checked) and checked[:, i].max() > value(worst[i])[i]:
            start = fresh[int(np.argmax(checked[:, i]))]
            worst[i] = _refine(negative_and_gradient(i), value, i, start, lo, hi, 100)
        tot, fr = values(worst[i])
        bound[i], fr_share[i] = (1 + SEARCH_MARGIN) * tot[0, i], fr[0, i]
    qs = np.array([robot.integrate(robot.neutral(), w) for w in worst])
    info = {
        "checked_max": checked.max(axis=0) if len(checked) else np.zeros(n),
        "n_evaluated": count[0],
    }
    return bound, fr_share, qs, n_corners, info


def covers_text(robot, spec, k_sigma: float = 3.0, n_corners: int = 0) -> str:
    """What the steady bound covers, in words: rest poses of the state box, the declared
    parameters that move gravity (masses, COMs: corners of their box) and friction."""
    kinds = sorted({p.kind for p in spec.parameters if p.kind in _GRAVITY_KINDS})
    box = (
        f"the declared {', '.join(kinds)} parameters over their box (normal: +-{k_sigma:g} sigma; "
        f"{n_corners} corners)"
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
