"""Worst-case search: the plant in the stated uncertainty that maximises ‖T_zw‖∞.

What MATLAB's ``wcgain`` does for a designed gain, by global optimisation: maximise the
closed-loop H∞ norm (:func:`rbctrl.synthesis.norms.hinf_norm`, u = −Kx) of the error model
(A, B = [0; η], B1 = [0; φ]) of Eq. (13),

.. math:: η = M(q, ξ)^{-1}\\hat M(q), \\qquad φ = M(q, ξ)^{-1},

over every declared parameter that enters M — link masses, COMs and inertias, the payload's
mass and COM — and the joint positions of the state box. M(q, ξ) is linear in the sampled
body parameters Π(ξ) (:func:`rbctrl.uncertainty.inertia_sampling.sample_body_parameters`,
the same map as the Monte Carlo), vec M = Πᵀ A(q) with the regressor of
:func:`rbctrl.uncertainty.body_sampling.body_regressors`. The search box is ξ ∈ [−c, c] for
a normal parameter, c = min(k_σ, its own truncation), k_σ = 3 by default (99.73 % of each
parameter's mass; N = 1000 Latin-Hypercube draws reach |ξ| ≈ 3.1), ξ ∈ [−1, 1] for a
uniform one (its whole range), and q over ``spec.q_range``. Damping and Coulomb friction act
through λ only, velocities only through the Coriolis terms in λ, so neither changes the
norm: they are listed as held, with that reason (λ has its own bound,
:mod:`rbctrl.certify.lambda_bound`).

The optimiser is :func:`scipy.optimize.differential_evolution` (Storn & Price 1997),
seeded, whose initial population is the worst of ``n_start`` seeded uniform draws of the
box (every other one with each bounded range at its nearer end, where a payload's worst
mass typically lies), so the result is never below the worst sampled plant; the best
member is then also tried with each bounded range at either end; L-BFGS-B then polishes
it (objective scaled by the best norm) until :data:`POLISH_WINDOW` iterations no longer
raise the norm by more than :data:`POLISH_RTOL` relative.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy.optimize import differential_evolution, minimize

from rbctrl.errors import InvalidInputError, UncertaintyError
from rbctrl.polytope.vertex import error_model
from rbctrl.synthesis.norms import closed_loop, hinf_norm
from rbctrl.synthesis.weights import DEFAULT_WEIGHTS
from rbctrl.uncertainty.body_sampling import body_regressors
from rbctrl.uncertainty.inertia_sampling import sample_body_parameters
from rbctrl.uncertainty.sampling import parameter_factors

__all__ = [
    "DEFAULT_K_SIGMA",
    "POLISH_RTOL",
    "POLISH_WINDOW",
    "WorstCase",
    "plant_bodies",
    "plant_model",
    "searched_columns",
    "worst_case",
]

#: Half-width of the searched ξ box, in standard deviations.
DEFAULT_K_SIGMA = 3.0
#: The polish stops once POLISH_WINDOW iterations raise the norm by no more than this,
#: relative (one iteration alone can stall while curvature builds up).
POLISH_RTOL = 1e-4
POLISH_WINDOW = 10
#: Why a held parameter is not searched.
HELD_REASON = "enters only lambda (not eta, phi), so it cannot change the H-inf norm"


@dataclass(frozen=True)
class WorstCase:
    """The worst plant found and how it compares with γ.

    Attributes:
        parameters: Searched parameter names (every one that enters M).
        xi: Their worst ξ (standard deviations for a normal, [−1, 1] over a uniform range).
        values: The worst parameter values, each in its unit ([kg], [m], [kg·m²] …).
        q: Worst joint position, tangent coordinates [rad].
        eta, phi: Its η and φ = M⁻¹ [1/(kg·m²)].
        norm: Its closed-loop H∞ norm.
        gamma: The design's γ; ``ratio`` = norm/γ.
        start_norm: Worst norm among the random starting plants.
        evaluations: Norm evaluations in all.
        k_sigma: Half-width of the ξ box.
        inside: Whether (η, φ) lies in the design's polytope (None if not given).
        held: Parameters of the spec not searched (damping, friction), at nominal.
        held_reason: Why they are held ("" when none is).
        polish_evaluations: Norm evaluations of the L-BFGS-B polish.
    """

    parameters: tuple[str, ...]
    xi: np.ndarray
    values: np.ndarray
    q: np.ndarray
    eta: np.ndarray
    phi: np.ndarray
    norm: float
    gamma: float
    start_norm: float
    evaluations: int
    k_sigma: float
    inside: bool | None = None
    held: tuple[str, ...] = ()
    held_reason: str = ""
    polish_evaluations: int = 0

    @property
    def ratio(self) -> float:
        """norm / γ (≤ 1: the worst plant found is within the certified bound)."""
        return self.norm / self.gamma

    def describe(self) -> str:
        """One line of plain text."""
        where = ""
        if self.inside is not None:
            where = "; plant " + ("inside" if self.inside else "OUTSIDE") + " the polytope"
        return (
            f"worst case over {len(self.parameters)} parameters (normal: xi in "
            f"[-{self.k_sigma:g}, {self.k_sigma:g}] sigma; ranges: whole) and the state box: "
            f"||T_zw||_inf = {self.norm:.4g} = {100 * self.ratio:.4g} % of gamma "
            f"({self.evaluations} evaluations{where})"
            + (
                f"; held at nominal: {', '.join(self.held)} ({self.held_reason})"
                if self.held
                else ""
            )
        )

    def to_dict(self) -> dict:
        """JSON-able form."""
        return {
            "parameters": list(self.parameters),
            "xi": self.xi.tolist(),
            "values": self.values.tolist(),
            "q": self.q.tolist(),
            "eta": self.eta.tolist(),
            "phi": self.phi.tolist(),
            "norm": self.norm if np.isfinite(self.norm) else "inf",
            "gamma": self.gamma,
            "ratio": self.ratio if np.isfinite(self.ratio) else "inf",
            "start_norm": self.start_norm if np.isfinite(self.start_norm) else "inf",
            "evaluations": self.evaluations,
            "k_sigma": self.k_sigma,
            "inside": self.inside,
            "held": list(self.held),
            "held_reason": self.held_reason,
            "polish_evaluations": self.polish_evaluations,
            "text": self.describe(),
        }


def _searched(p) -> bool:
    return p.kind not in ("damping", "friction")


def _held(spec) -> tuple[str, ...]:
    return tuple(p.name for p in spec.parameters if not _searched(p))


def _half_width(p, k_sigma: float) -> float:
    if p.distribution == "uniform":
        return 1.0
    return min(k_sigma, p.truncate) if p.truncate is not None else k_sigma


def searched_columns(spec) -> list[int]:
    """Columns of a full draw ξ (one per parameter of ``spec``) that :func:`plant_model`
    takes: every parameter but damping and friction, which enter λ only."""
    return [k for k, p in enumerate(spec.parameters) if _searched(p)]


def _full_xi(spec, xi: np.ndarray) -> np.ndarray:
    cols = searched_columns(spec)
    full = np.zeros((1, len(spec.parameters)))
    full[0, cols] = xi
    return full


def plant_bodies(robot, spec, xi) -> np.ndarray:
    """Body parameters Π(ξ) of every moving joint, shape (nv, 10), at draws ξ (one per
    searched parameter of ``spec``, in order: every one but damping and friction)."""
    pars = [p for p in spec.parameters if _searched(p)]
    xi = np.asarray(xi, dtype=float)
    if xi.shape != (len(pars),):
        raise InvalidInputError(f"xi must have {len(pars)} entries, got {xi.shape}", value=xi)
    full = _full_xi(spec, xi)
    return sample_body_parameters(robot, spec, full, parameter_factors(robot, spec, full)[0])[0]


def plant_model(robot, spec, xi, dq) -> tuple[np.ndarray, np.ndarray]:
    """(η, φ) of Eq. (13) at draws ξ (one per searched parameter of ``spec``, in order:
    every one but damping and friction) and joint position q = integrate(q₀, dq) [rad]:
    vec M = Π(ξ)ᵀ A(q), M̂ = Π̂ᵀ A(q)."""
    body = plant_bodies(robot, spec, xi)
    q = robot.integrate(robot.neutral(), np.asarray(dq, dtype=float))
    A, _ = body_regressors(robot, q, np.zeros(robot.nv))
    n = robot.nv
    M = (body.reshape(-1) @ A).reshape(n, n)
    M_hat = (robot.dynamic_parameters() @ A).reshape(n, n)
    phi = np.linalg.inv(0.5 * (M + M.T))
    return phi @ (0.5 * (M_hat + M_hat.T)), 0.5 * (phi + phi.T)


def worst_case(
    robot,
    spec,
    K,
    gamma: float,
    *,
    weights=DEFAULT_WEIGHTS,
    k_sigma: float = DEFAULT_K_SIGMA,
    n_start: int = 200,
    seed: int = 0,
    maxiter: int = 30,
    popsize: int = 10,
    polytope=None,
    progress=None,
    polish: bool = True,
) -> WorstCase:
    """Maximise ‖T_zw‖∞ of u = −Kx over every parameter entering M and q in the box.

    Args:
        robot, spec: The identified model and its :class:`~rbctrl.uncertainty.spec.UncertaintySpec`.
        K: Gain, shape (n, 2n); ``gamma`` its certified bound.
        weights: Performance output (``matrices(n) -> (C, D)``).
        k_sigma: Half-width of a normal parameter's ξ box [standard deviations].
        n_start: Seeded uniform draws of the box; the worst start the evolution.
        seed: Seed of the draws and of the evolution.
        maxiter, popsize: Of :func:`scipy.optimize.differential_evolution` (population
            popsize × dimensions, at least 5).
        polytope: Optional :class:`~rbctrl.polytope.build.Polytope` with a ``frame``: reports
            whether the worst plant lies inside it.
        progress: Called as ``progress(done, total)`` after the starts (done = 1) and after
            each generation of the evolution (total = maxiter + 1).
        polish: Polish the best member by L-BFGS-B (finite-difference gradients), until
            :data:`POLISH_WINDOW` iterations raise the norm by ≤ :data:`POLISH_RTOL` relative.
    """
    K = np.asarray(K, dtype=float)
    if K.shape != (robot.nv, 2 * robot.nv) or not np.all(np.isfinite(K)):
        raise InvalidInputError(f"K must be finite, shape ({robot.nv}, {2 * robot.nv})", value=K)
    if not (np.isfinite(k_sigma) and k_sigma >= 0) or int(n_start) < 1:
        raise InvalidInputError(
            f"need k_sigma >= 0 and n_start >= 1, got {k_sigma}, {n_start}", value=k_sigma
        )
    pars = [q for q in spec.parameters if _searched(q)]
    p = len(pars)
    width = np.array([_half_width(q, k_sigma) for q in pars])
    lo = np.concatenate([-width, spec.q_range[:, 0]])
    hi = np.concatenate([width, spec.q_range[:, 1]])
    C, D = weights.matrices(robot.nv)
    count = [0]

    def norm(z: np.ndarray) -> float:
        count[0] += 1
        try:
            eta, phi = plant_model(robot, spec, z[:p], z[p:])
        except UncertaintyError:  # a box corner with no physical body (e.g. a mass ≤ 0)
            return 0.0
        return hinf_norm(*closed_loop(error_model(eta, phi), K, C, D))

    rng = np.random.default_rng([seed, 11])
    starts = lo + rng.uniform(size=(int(n_start), len(lo))) * (hi - lo)
    # Every other start puts each bounded range (uniform parameter) at its nearer end:
    # a payload's worst mass is typically an end of its range.
    ends = [k for k, q in enumerate(pars) if q.distribution == "uniform"]
    if ends:
        sub = starts[1::2]
        sub[:, ends] = np.where(sub[:, ends] >= 0.0, hi[ends], lo[ends])
        starts[1::2] = sub
    vals = np.array([norm(z) for z in starts])
    total = int(maxiter) + 1
    gen = [1]
    if progress is not None:
        progress(1, total)

    def generation(xk, convergence=None) -> bool:
        gen[0] = min(gen[0] + 1, total)
        if progress is not None:
            progress(gen[0], total)
        return False

    n_pop = max(5, popsize * len(lo))
    order = np.argsort(-vals)
    init = starts[order[:n_pop]]
    if len(init) < n_pop:
        init = np.vstack([init, lo + rng.uniform(size=(n_pop - len(init), len(lo))) * (hi - lo)])
    best_z, best = starts[order[0]], float(vals[order[0]])
    n_polish = 0
    span = hi > lo
    if np.isfinite(best) and span.any():
        fixed = np.where(span, 0.0, lo)

        def negative(zs: np.ndarray) -> float:
            z = fixed.copy()
            z[span] = zs
            v = norm(z)
            return -v if np.isfinite(v) else -1e300

        res = differential_evolution(
            negative,
            list(zip(lo[span], hi[span])),
            init=init[:, span],
            maxiter=int(maxiter),
            seed=np.random.default_rng([seed, 12]),
            polish=False,
            tol=1e-8,
            callback=generation,
        )
        if -res.fun > best:
            best_z = fixed.copy()
            best_z[span] = res.x
            best = float(-res.fun)
        for k in ends:  # the best plant with each bounded range at either end
            for end in (lo[k], hi[k]):
                z = best_z.copy()
                z[k] = end
                v = norm(z)
                if v > best:
                    best_z, best = z, float(v)
        if polish and np.isfinite(best) and best > 0:
            before = count[0]
            trail = [1.0]

            def stalled(intermediate_result) -> None:
                # every POLISH_WINDOW iterations: stop unless the norm rose by > POLISH_RTOL
                trail.append(-float(intermediate_result.fun))
                if len(trail) > POLISH_WINDOW:
                    if trail[-1] <= trail[-1 - POLISH_WINDOW] * (1.0 + POLISH_RTOL):
                        raise StopIteration
                    del trail[: -POLISH_WINDOW - 1]

            pol = minimize(
                lambda zs: negative(zs) / best,
                best_z[span],
                method="L-BFGS-B",
                bounds=list(zip(lo[span], hi[span])),
                callback=stalled,
                options={"maxiter": 100},
            )
            n_polish = count[0] - before
            if -pol.fun * best > best:
                best_z = fixed.copy()
                best_z[span] = np.clip(pol.x, lo[span], hi[span])
                best = float(norm(best_z))
                n_polish += 1
    if progress is not None and gen[0] < total:  # the evolution converged early
        progress(total, total)
    eta, phi = plant_model(robot, spec, best_z[:p], best_z[p:])
    inside = None
    if polytope is not None and getattr(polytope, "frame", None) is not None:
        pt = np.concatenate([eta.ravel(), phi.ravel()])[None]
        inside = bool(polytope.frame.contains(pt)[0])
    held = _held(spec)
    return WorstCase(
        parameters=tuple(q.name for q in pars),
        xi=best_z[:p].copy(),
        values=np.array([float(q.value(np.array(x))) for q, x in zip(pars, best_z[:p])]),
        q=best_z[p:].copy(),
        eta=eta,
        phi=phi,
        norm=best,
        gamma=float(gamma),
        start_norm=float(vals.max()),
        evaluations=count[0],
        k_sigma=float(k_sigma),
        inside=inside,
        held=held,
        held_reason=HELD_REASON if held else "",
        polish_evaluations=n_polish,
    )
