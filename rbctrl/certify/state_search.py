"""A fresh plant's worst state: a local search over the joint positions from its grid.

A fresh plant is one independent parameter draw ξ_k. Its error model (η, φ)(q, ξ_k) of
Eq. (13) varies with the joint position q, and the plant is *within γ* when

.. math:: \\max_{q \\in Q} \\|T_{zw}(η(q, ξ_k), φ(q, ξ_k))\\|_\\infty \\le γ,

Q the state box (``spec.q_range``). :func:`rbctrl.certify.samples.check_plants` judges that
maximum on a Latin Hypercube grid of :data:`~rbctrl.certify.samples.GRID_STATES` states,
which can only under-estimate it, then hands the plants close to γ to the search built
here: L-BFGS-B over q ∈ Q (Byrd et al. 1995) from the plant's worst grid state, on the
exact norm of :func:`rbctrl.synthesis.norms.hinf_norm`, with an analytic gradient.
At the peak frequency ω* of the norm, with σ̄ = uᴴG(jω*)v, R = (jω*I − A_cl)⁻¹,
A_cl = [[0, I], [−ηK]], B1 = [0; φ] and a = (uᴴC_cl R)ᴴ split as [a_u; a_l],
the derivative of the peak (Danskin; Boyd & Balakrishnan 1990) is

.. math:: dσ̄ = \\mathrm{Re}\\,\\big(a_l^H (dφ\\,v - dη\\,K R B_1 v)\\big),
          \\quad dφ = -φ\\,dM\\,φ, \\quad dη = dφ\\,\\hat M + φ\\,d\\hat M,

with ∂M/∂q from central differences of the CRBA (Featherstone 2008) on the plant's bodies
(the regressor map of the sampling gives the same M to rounding). One norm and one
gradient per L-BFGS-B evaluation instead of 1 + nv norms of a finite-difference gradient,
and the gradient is no longer the difference of two norms each accurate to 1e-8 only.
The start and the end of the search are evaluated on the plant's (η, φ) recomputed from
its draw by :func:`rbctrl.certify.worstcase.plant_model` (the map of the sampling), and the
returned norm is theirs. Velocities do not enter (η, φ), only λ, so Q is the position box
alone.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pinocchio as pin
from scipy.optimize import minimize

from rbctrl.certify.worstcase import plant_bodies, plant_model, searched_columns
from rbctrl.errors import UncertaintyError
from rbctrl.polytope.vertex import error_model
from rbctrl.synthesis.norms import closed_loop, hinf_norm, hinf_peak

__all__ = ["SEARCH_ITER", "norm_gradient", "state_search"]

#: L-BFGS-B iterations per searched plant.
SEARCH_ITER = 15
#: Step of the central differences of M(q) [rad].
_DQ = 1e-6


def _mass(model, data, q: np.ndarray) -> np.ndarray:
    M = pin.crba(model, data, q)
    return np.triu(M) + np.triu(M, 1).T


def norm_gradient(K, C, D, M, M_hat, dM, dM_hat) -> tuple[float, np.ndarray]:
    """‖T_zw‖∞ of the error model of (M, M̂) under u = −Kx and its derivative along each
    direction k of (dM[k], dM_hat[k]) (shape (p, n, n) each): (norm, gradient (p,)).

    η = M⁻¹M̂, φ = M⁻¹ as in :func:`rbctrl.certify.worstcase.plant_model`; the gradient is
    that of the peak σ̄(G(jω*)) (module docstring); zero where the peak is undefined.
    """
    n = M.shape[0]
    phi = np.linalg.inv(M)
    phi = 0.5 * (phi + phi.T)
    eta = phi @ M_hat
    A, B1, Ccl, D1 = closed_loop(error_model(eta, phi), K, C, D)
    value, w = hinf_peak(A, B1, Ccl, D1)
    grad = np.zeros(len(dM))
    if not (np.isfinite(value) and np.isfinite(w)):
        return value, grad
    R = np.linalg.inv(1j * w * np.eye(2 * n) - A)
    Y = R @ B1
    U, _, Vh = np.linalg.svd(Ccl @ Y)
    u, v = U[:, 0], Vh[0].conj()
    a_l = (u.conj() @ Ccl @ R)[n:]  # a_lᴴ as a row
    y = K @ (Y @ v)
    dphi = -np.einsum("ij,kjl,lm->kim", phi, dM, phi)
    deta = dphi @ M_hat + phi @ dM_hat
    grad = np.real(np.einsum("i,kij,j->k", a_l, dphi, v) - np.einsum("i,kij,j->k", a_l, deta, y))
    return value, grad


def state_search(
    robot, spec, K, weights, samples, *, maxiter: int = SEARCH_ITER
) -> Callable[[int, int], tuple[float, int]]:
    """``search(k, s) -> (norm, evaluations)``: plant k of ``samples`` searched from state s.

    Args:
        robot, spec: The model and its uncertainty (``samples`` drawn from them).
        K: Gain, shape (n, 2n), u = −Kx.
        weights: Performance output (``matrices(n) -> (C, D)``).
        samples: :class:`~rbctrl.uncertainty.sampling.ErrorModelSamples`, N draws × S states.
        maxiter: L-BFGS-B iterations per plant.

    The returned norm is the largest found, never below the norm at the start state.
    """
    K = np.asarray(K, dtype=float)
    n = robot.nv
    C, D = weights.matrices(n)
    cols = searched_columns(spec)
    lo, hi = spec.q_range[:, 0], spec.q_range[:, 1]
    neutral = robot.neutral()
    nominal, nominal_data = robot.model, robot.model.createData()

    def exact(xi, dq: np.ndarray) -> float:
        try:
            e, f = plant_model(robot, spec, xi, dq)
        except UncertaintyError:  # outside the physical bodies: not a plant
            return 0.0
        return hinf_norm(*closed_loop(error_model(e, f), K, C, D))

    def search(k: int, s: int) -> tuple[float, int]:
        xi = samples.xi[k, cols]
        start = np.clip(robot.difference(neutral, samples.q[s]), lo, hi)
        at_start, count = exact(xi, start), [1]
        if not np.isfinite(at_start) or at_start <= 0.0:
            return at_start, count[0]
        model = pin.Model(nominal)
        for j, pi in enumerate(plant_bodies(robot, spec, xi)):
            model.inertias[j + 1] = pin.Inertia.FromDynamicParameters(np.asarray(pi, float))
        data = model.createData()

        def objective(dq: np.ndarray) -> tuple[float, np.ndarray]:
            count[0] += 1
            q = pin.integrate(nominal, neutral, dq)
            dM, dMh = np.empty((2, n, n, n))
            for i in range(n):
                step = np.zeros(n)
                step[i] = _DQ
                qp = pin.integrate(nominal, neutral, dq + step)
                qm = pin.integrate(nominal, neutral, dq - step)
                dM[i] = (_mass(model, data, qp) - _mass(model, data, qm)) / (2 * _DQ)
                dMh[i] = (_mass(nominal, nominal_data, qp) - _mass(nominal, nominal_data, qm)) / (
                    2 * _DQ
                )
            value, grad = norm_gradient(
                K, C, D, _mass(model, data, q), _mass(nominal, nominal_data, q), dM, dMh
            )
            if not np.isfinite(value):
                return 1e300, np.zeros(n)
            return -value / at_start, -grad / at_start

        res = minimize(
            objective,
            start,
            jac=True,
            method="L-BFGS-B",
            bounds=list(zip(lo, hi)),
            options={"maxiter": int(maxiter)},
        )
        end = np.clip(res.x, lo, hi)
        count[0] += 1
        return max(at_start, exact(xi, end)), count[0]

    return search
