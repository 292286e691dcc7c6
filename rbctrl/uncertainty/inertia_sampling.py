"""Physically consistent inertial parameters: pseudo-inertia, and the sampled bodies.

A body's dynamic parameters, in Pinocchio's order and about the frame origin,

.. math:: π = [m, m c_x, m c_y, m c_z, I_{xx}, I_{xy}, I_{yy}, I_{xz}, I_{yz}, I_{zz}],

are those of a real mass distribution iff its pseudo-inertia is positive semidefinite
(Wensing, Kim & Slotine (2017), "Linear matrix inequalities for physically consistent
inertial parameter identification", IEEE RA-L 3(1), Thm. 1):

.. math:: J(π) = \\begin{bmatrix} Σ & m c \\\\ m c^T & m \\end{bmatrix} \\succeq 0,
   \\qquad Σ = \\tfrac12 \\operatorname{tr}(I)\\,1 - I = \\int r r^T dm,

with J ≻ 0 for a body that is not degenerate (not a point, rod or lamina). Since
Σ = Σ_c + m c cᵀ, the Schur complement on m gives J ≻ 0 ⟺ m > 0 and Σ_c ≻ 0: moving the
COM never breaks consistency, and Σ_c ⪰ 0 is the triangle inequalities of the rotational
inertia about the COM (I_c = tr(Σ_c) 1 − Σ_c).

Sampling (:func:`sample_body_parameters`) therefore perturbs each link in the coordinates
(m, c, eigenvalues of Σ_c): the mass factor s scales the whole link (Eq. 15, fixed COM), the
COM moves by δ (given in the link frame), and each principal second moment w_k of Σ_c is
scaled by its factor f_k > 0, Σ_c' = s R diag(w f) Rᵀ. Every sample is consistent by
construction and :func:`sample_body_parameters` still checks J ⪰ 0 on every body.
"""

from __future__ import annotations

import numpy as np
import pinocchio as pin

from rbctrl.errors import UncertaintyError
from rbctrl.model.chain import frame_index

__all__ = [
    "compose_parameters",
    "is_physically_consistent",
    "principal_moments",
    "pseudo_inertia",
    "pseudo_inertia_eigenvalues",
    "robot_with_body_parameters",
    "sample_body_parameters",
    "split_parameters",
]

_ROWS = np.array([[4, 5, 7], [5, 6, 8], [7, 8, 9]])


def _inertia(pi: np.ndarray) -> np.ndarray:
    return pi[..., _ROWS]


def split_parameters(pi) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(m [kg], c [m], I_c [kg·m²]) of π, batched over leading axes (I_c about the COM).

    Uses :math:`I_o = I_c + m(|c|^2 1 - c c^T)` (Steiner); c = 0 where m = 0.
    """
    pi = np.asarray(pi, dtype=float)
    m = pi[..., 0]
    safe = np.where(m > 0, m, 1.0)
    c = np.where((m > 0)[..., None], pi[..., 1:4] / safe[..., None], 0.0)
    cc = np.einsum("...i,...j->...ij", c, c)
    sq = np.einsum("...i,...i->...", c, c)
    Ic = _inertia(pi) - m[..., None, None] * (sq[..., None, None] * np.eye(3) - cc)
    return m, c, Ic


def compose_parameters(m, c, Ic) -> np.ndarray:
    """π from mass m [kg], COM c [m] and inertia about the COM I_c [kg·m²] (batched)."""
    m, c, Ic = (np.asarray(x, dtype=float) for x in (m, c, Ic))
    cc = np.einsum("...i,...j->...ij", c, c)
    sq = np.einsum("...i,...i->...", c, c)
    Io = Ic + m[..., None, None] * (sq[..., None, None] * np.eye(3) - cc)
    out = np.empty(m.shape + (10,))
    out[..., 0] = m
    out[..., 1:4] = m[..., None] * c
    out[..., 4], out[..., 5], out[..., 6] = Io[..., 0, 0], Io[..., 0, 1], Io[..., 1, 1]
    out[..., 7], out[..., 8], out[..., 9] = Io[..., 0, 2], Io[..., 1, 2], Io[..., 2, 2]
    return out


def pseudo_inertia(pi) -> np.ndarray:
    """J(π), shape (..., 4, 4) [kg·m², kg·m, kg] (Wensing et al. 2017, Eq. 5)."""
    pi = np.asarray(pi, dtype=float)
    inertia = _inertia(pi)
    tr = np.trace(inertia, axis1=-2, axis2=-1)
    J = np.zeros(pi.shape[:-1] + (4, 4))
    J[..., :3, :3] = 0.5 * tr[..., None, None] * np.eye(3) - inertia
    J[..., :3, 3] = J[..., 3, :3] = pi[..., 1:4]
    J[..., 3, 3] = pi[..., 0]
    return J


def pseudo_inertia_eigenvalues(pi) -> np.ndarray:
    """Eigenvalues of J(π), ascending, shape (..., 4)."""
    return np.linalg.eigvalsh(pseudo_inertia(pi))


def is_physically_consistent(pi, *, strict: bool = False, rtol: float = 1e-12) -> np.ndarray:
    """J(π) ⪰ 0 and m > 0 (``strict``: J ≻ 0), to ``rtol`` of J's largest eigenvalue."""
    lam = pseudo_inertia_eigenvalues(pi)
    tol = rtol * np.maximum(np.abs(lam).max(axis=-1), 1e-300)
    low = lam[..., 0]
    ok = low > tol if strict else low >= -tol
    return ok & (np.asarray(pi)[..., 0] > 0)


def principal_moments(pi) -> tuple[np.ndarray, np.ndarray]:
    """Eigenvalues w (ascending, ≥ 0) [kg·m²] and eigenvectors R of Σ_c = ½tr(I_c)1 − I_c."""
    _, _, Ic = split_parameters(pi)
    sig = 0.5 * np.trace(Ic) * np.eye(3) - Ic
    w, R = np.linalg.eigh(0.5 * (sig + sig.T))
    scale = max(float(np.abs(w).max()), 1e-300)
    return np.where(np.abs(w) <= 1e-12 * scale, 0.0, w), R


def _columns(spec, xi) -> dict[str, tuple[np.ndarray, np.ndarray]]:
    """Parameter name → (values, factors) at the draws, each of shape (N,)."""
    return {p.name: (p.value(xi[:, k]), p.factor(xi[:, k])) for k, p in enumerate(spec.parameters)}


def sample_body_parameters(robot, spec, xi: np.ndarray, scale: np.ndarray) -> np.ndarray:
    """Body parameters π of every moving joint for each parameter sample, (N, nv, 10).

    Args:
        robot: The identified model.
        spec: :class:`~rbctrl.uncertainty.spec.UncertaintySpec` (``<link>.com_*``,
            ``<link>.inertia_*``, ``payload.*`` are read here).
        xi: The draws, shape (N, p), columns in ``spec.parameters`` order.
        scale: Link mass factors s, shape (N, L) in ``robot.links`` order.

    Raises:
        UncertaintyError: Some sampled body is not physically consistent (J(π) ⪰ 0 fails),
            e.g. a relative normal σ so large that a mass becomes non-positive.
    """
    n = xi.shape[0]
    vals = _columns(spec, xi)
    body = np.tile(robot.dynamic_parameters().reshape(robot.nv, 10), (n, 1, 1))
    for i, lp in enumerate(robot.links):
        j = lp.joint - 1
        keys = [f"{lp.link}.com_{a}" for a in "xyz"] + [f"{lp.link}.inertia_{k}" for k in (1, 2, 3)]
        s = scale[:, i]
        if not any(k in vals for k in keys):
            body[:, j] += (s - 1.0)[:, None] * lp.pi
            continue
        m, c, _ = split_parameters(lp.pi)
        w, R = principal_moments(lp.pi)
        rot = robot.model.frames[frame_index(robot.model, lp.link)].placement.rotation
        delta = np.zeros((n, 3))
        for a, axis in enumerate("xyz"):
            if f"{lp.link}.com_{axis}" in vals:
                delta[:, a] = vals[f"{lp.link}.com_{axis}"][0]
        f = np.ones((n, 3))
        for k in range(3):
            if f"{lp.link}.inertia_{k + 1}" in vals:
                f[:, k] = vals[f"{lp.link}.inertia_{k + 1}"][1]
        sig = np.einsum("ik,nk,jk->nij", R, s[:, None] * w * f, R)
        Ic = np.trace(sig, axis1=1, axis2=2)[:, None, None] * np.eye(3) - sig
        new = compose_parameters(s * m, c + delta @ rot.T, Ic)
        body[:, j] += new - lp.pi
    payload = spec.payload
    if payload is not None:
        mass = vals["payload.mass"][0] if "payload.mass" in vals else np.full(n, payload.mass)
        com = np.tile(payload.com, (n, 1))
        for a, axis in enumerate("xyz"):
            if f"payload.com_{axis}" in vals:
                com[:, a] = vals[f"payload.com_{axis}"][0]
        body[:, payload.joint - 1] += payload.dynamic_parameters(mass, com)
    ok = is_physically_consistent(body)
    if not ok.all():
        k, j = np.argwhere(~ok)[0]
        low = pseudo_inertia_eigenvalues(body[k, j])[0]
        raise UncertaintyError(
            f"sample {k}: body of joint {robot.joint_names[j]!r} is not physically consistent "
            f"(mass {body[k, j, 0]:.4g} kg, min eigenvalue of J {low:.3g}); reduce σ or use "
            "a bounded range",
            element=robot.joint_names[j],
            value=float(low),
        )
    return body


def robot_with_body_parameters(robot, body_pi, *, viscous=None, coulomb=None, extra_links=()):
    """A copy of ``robot`` whose joint bodies carry ``body_pi`` (nv, 10), same friction.

    Args:
        extra_links: :class:`~rbctrl.model.inertials.LinkParameters` appended to the copy's links
            (e.g. a payload), so that the links of each body still sum to its inertia.
    """
    from rbctrl.model.robot import Robot

    model = pin.Model(robot.model)
    for j in range(robot.nv):
        model.inertias[j + 1] = pin.Inertia.FromDynamicParameters(np.asarray(body_pi[j], float))
    return Robot(
        model,
        name=robot.name,
        urdf_path=robot.urdf_path,
        package_dirs=robot.package_dirs,
        tip=robot.tip,
        links=tuple(robot.links) + tuple(extra_links),
        viscous=np.array(robot.viscous if viscous is None else viscous, dtype=float),
        coulomb=np.array(robot.coulomb if coulomb is None else coulomb, dtype=float),
        visual_loader=robot._visual_loader,
        mesh_files=robot.mesh_files,
    )
