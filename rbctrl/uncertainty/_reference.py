"""Reference sampler for tests and benchmarks only: the error models by a naive loop.

One perturbed copy of the robot per parameter sample, CRBA and RNEA per state, then
η = M⁻¹M̂, λ = M⁻¹(h − ĥ), φ = M⁻¹ (Eqs. 12–13). It draws the same samples as
:func:`rbctrl.uncertainty.sampling.sample_error_models` (same seed → same draws), so the two
must agree; it is slow and not part of the public API.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from rbctrl.uncertainty.inertia_sampling import robot_with_body_parameters, sample_body_parameters
from rbctrl.uncertainty.sampling import ErrorModelSamples, _draws, _pack, needs_body_parameters
from rbctrl.uncertainty.spec import UncertaintySpec

__all__ = ["sample_error_models_naive"]


def sample_error_models_naive(
    robot, spec: UncertaintySpec, n_parameters: int, n_states: int, *, seed: int = 0
) -> ErrorModelSamples:
    """Reference loop: a perturbed copy per sample, CRBA and RNEA per state (slow).

    The copy scales the link masses (:meth:`~rbctrl.model.robot.Robot.perturbed`) or, for a
    spec with a payload, COM or inertia entries, carries the sampled body parameters
    (:func:`rbctrl.uncertainty.inertia_sampling.robot_with_body_parameters`).
    """
    xi, q, v, (scale, viscous, coulomb), (eta, lam, phi) = _draws(
        robot, spec, n_parameters, n_states, seed
    )
    if needs_body_parameters(spec):
        bodies = sample_body_parameters(robot, spec, xi, scale)

        def plant_of(k: int):
            return robot_with_body_parameters(
                robot, bodies[k], viscous=viscous[k], coulomb=coulomb[k]
            )
    else:
        links = [lp.link for lp in robot.links]

        def plant_of(k: int):
            return robot.perturbed(
                mass_scale=dict(zip(links, scale[k])),
                damping=dict(zip(robot.joint_names, viscous[k])),
                friction=dict(zip(robot.joint_names, coulomb[k])),
            )

    nominal = [(robot.mass_matrix(qs), robot.nonlinear_effects(qs, vs)) for qs, vs in zip(q, v)]
    for k in range(n_parameters):
        plant = plant_of(k)
        model, data = plant.model, plant.data
        for s in range(n_states):
            M_hat, h_hat = nominal[s]
            M = pin.crba(model, data, q[s])
            M = np.triu(M) + np.triu(M, 1).T
            h = pin.nonLinearEffects(model, data, q[s], v[s])
            h = h + plant.viscous * v[s] + plant.coulomb * np.sign(v[s])
            inv = np.linalg.inv(M)
            phi[s, k] = inv
            eta[s, k] = inv @ M_hat
            lam[s, k] = inv @ (h - h_hat)
    return _pack(eta, lam, phi, q, v, xi, seed)
