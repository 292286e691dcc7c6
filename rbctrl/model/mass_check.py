"""M(q) must be positive definite: every moving joint of the chain must move some mass.

A zero diagonal entry :math:`M_{jj}(q) = 0` means that nothing beyond joint j has inertia
about its axis (its row of M vanishes); :func:`check_mass_matrix` then names the links that
joint moves without an ``<inertial>`` and says what to do (add one, or lock the joint).
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from rbctrl.errors import ModelError

__all__ = ["check_mass_matrix"]


def check_mass_matrix(robot, samples: int = 8) -> None:
    """M(q) must be positive definite: every moving joint must move some mass.

    A zero diagonal entry :math:`M_{jj}(q) = 0` means nothing beyond joint j has
    inertia about its axis; the refusal names the links it moves without an inertial.
    """
    rng = np.random.default_rng(0)
    for k in range(samples):
        q = robot.neutral() if k == 0 else robot.random_configuration(rng)
        M = robot.mass_matrix(q)
        eig = np.linalg.eigvalsh(M)
        if not np.all(np.isfinite(eig)) or eig[0] <= 1e-12 * max(1.0, eig[-1]):
            raise ModelError(_massless_message(robot, M, eig[0]), value=float(eig[0]))


def _massless_message(robot, M: np.ndarray, low: float) -> str:
    model = robot.model
    bodies = [f.name for f in model.frames if f.type == pin.FrameType.BODY and f.parentJoint > 0]
    massive = {lp.link for lp in robot.links}
    if not massive:
        return (
            f"no moving link has an <inertial> (every moving body has zero mass; links: "
            f"{', '.join(bodies[:8])}{', ...' if len(bodies) > 8 else ''}): add "
            "<inertial> elements to the URDF"
        )
    scale = max(1.0, float(np.max(np.abs(np.diag(M)))))
    for j in range(model.njoints - 1, 0, -1):
        v = model.idx_vs[j]
        if M[v, v] > 1e-12 * scale:
            continue
        subtree = set(model.subtrees[j])
        moved = [f.name for f in model.frames
                 if f.type == pin.FrameType.BODY and f.parentJoint in subtree]  # fmt: skip
        bare = [n for n in moved if n not in massive] or moved
        name = model.names[j]
        return (
            f"link {bare[0]!r} moved by joint {name!r} has no <inertial> (nothing beyond "
            f"{name!r} has mass or inertia about its axis, so M(q) is singular): add an "
            f"<inertial> or lock {name!r}"
        )
    return (
        f"mass matrix is not positive definite (min eigenvalue {low:.3g}): the moving "
        "bodies' inertias are degenerate (e.g. point masses on joint axes)"
    )
