"""Workspace paths mapped to joint space: the end-effector circle of Fig. 4 → (θᵈ, θ̇ᵈ, θ̈ᵈ).

:func:`circle_trajectory` uses closed-form inverse kinematics for a planar RR arm
(:class:`PlanarRRCircle`) and damped least-squares CLIK otherwise (:func:`clik`), with
θ̇ᵈ = J⁺ṗ and θ̈ᵈ = J⁺(p̈ − J̇θ̇ᵈ).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from rbctrl.core.checks import as_vector
from rbctrl.errors import InvalidInputError, ModelError
from rbctrl.simulation.trajectories import Circle, Tabulated, _times

__all__ = ["PlanarRR", "PlanarRRCircle", "circle_trajectory", "clik", "planar_rr"]


@dataclass(frozen=True)
class PlanarRR:
    """Geometry of a planar two-revolute arm: p = p₀ + X a₁ + Y a₂ with
    X = l₁ cos θ₁ + l₂ cos(θ₁ + θ₂ + δ), Y = l₁ sin θ₁ + l₂ sin(θ₁ + θ₂ + δ) [m]."""

    origin: np.ndarray
    axis1: np.ndarray
    axis2: np.ndarray
    l1: float
    l2: float
    delta: float = 0.0
    elbow: float = 1.0

    def forward(self, q):
        """Planar tip coordinates (X, Y), shape (N, 2) [m], for q of shape (N, 2)."""
        q = np.atleast_2d(q)
        t1, t12 = q[:, 0], q[:, 0] + q[:, 1] + self.delta
        x = self.l1 * np.cos(t1) + self.l2 * np.cos(t12)
        y = self.l1 * np.sin(t1) + self.l2 * np.sin(t12)
        return np.column_stack([x, y])

    def inverse(self, p, pd, pdd):
        """Closed-form (q, q̇, q̈) for world (p, ṗ, p̈) of shape (N, 3) in the arm plane."""
        rel = p - self.origin
        normal = np.cross(self.axis1, self.axis2)
        if np.max(np.abs(rel @ normal)) > 1e-9 or np.max(np.abs(pd @ normal)) > 1e-9:
            raise InvalidInputError("the path leaves the plane of the RR arm", value=normal)
        basis = np.column_stack([self.axis1, self.axis2])  # (3, 2): planar coordinates
        return self.planar_inverse(rel @ basis, pd @ basis, pdd @ basis)

    def planar_inverse(self, xy, v, a):
        """Closed-form (q, q̇, q̈) for planar tip (X, Y), (Ẋ, Ẏ), (Ẍ, Ÿ), each (N, 2).

        With s₁ = sin θ₁, c₁₂ = cos(θ₁ + θ₂ + δ), ... the planar Jacobian is
        J = [[−l₁s₁ − l₂s₁₂, −l₂s₁₂], [l₁c₁ + l₂c₁₂, l₂c₁₂]], det J = l₁l₂ sin(θ₂ + δ), and
        q̇ = J⁻¹ṗ, q̈ = J⁻¹(p̈ − J̇q̇) are solved by the adjugate in one vectorised pass (the
        reachable annulus, |cos(θ₂ + δ)| ≤ 1 − 1e-12, keeps |det J| ≥ 1.4e-6 l₁l₂).

        Raises:
            InvalidInputError: A point outside the reachable annulus.
        """
        x, y = xy[:, 0], xy[:, 1]
        l1, l2 = self.l1, self.l2
        rho2 = x * x + y * y
        c2 = (rho2 - l1**2 - l2**2) / (2 * l1 * l2)
        if np.any(np.abs(c2) > 1 - 1e-12):
            raise InvalidInputError("the path leaves the reachable annulus of the RR arm")
        phi = self.elbow * np.arccos(c2)
        s2 = self.elbow * np.sqrt((1.0 - c2) * (1.0 + c2))  # sin φ without cancellation
        A, B = l1 + l2 * c2, l2 * s2  # the tip in the frame of link 1: ρ² = A² + B²
        t1 = np.arctan2(y, x) - np.arctan2(B, A)
        # cos θ₁, sin θ₁ by the angle difference, then θ₁ + φ by the angle sum (no more trig)
        c1, s1 = (x * A + y * B) / rho2, (y * A - x * B) / rho2
        c12, s12 = c1 * c2 - s1 * s2, s1 * c2 + c1 * s2
        j01, j11 = -l2 * s12, l2 * c12
        j00, j10 = -l1 * s1 + j01, l1 * c1 + j11
        det = j00 * j11 - j01 * j10
        out = np.empty((3, x.size, 2))
        vx, vy = v[:, 0], v[:, 1]
        w1 = (j11 * vx - j01 * vy) / det
        w2 = (j00 * vy - j10 * vx) / det
        out[1, :, 0], out[1, :, 1] = w1, w2
        w12 = w1 + w2
        w1, w12 = w1 * w1, w12 * w12
        bx = a[:, 0] + (l1 * c1 * w1 + l2 * c12 * w12)  # p̈ − J̇q̇
        by = a[:, 1] + (l1 * s1 * w1 + l2 * s12 * w12)
        out[2, :, 0] = (j11 * bx - j01 * by) / det
        out[2, :, 1] = (j00 * by - j10 * bx) / det
        out[0, :, 0], out[0, :, 1] = t1, phi - self.delta
        return out[0], out[1], out[2]


def planar_rr(robot) -> PlanarRR | None:
    """The :class:`PlanarRR` geometry of ``robot`` if it is a planar 2R arm, else None."""
    m = robot.model
    if (
        m.nq != 2
        or m.nv != 2
        or any(not j.shortname().startswith("JointModelR") for j in m.joints[1:])
    ):
        return None
    q0 = robot.neutral()
    J6 = pin.computeFrameJacobian(
        m, robot.data, q0, robot.tip_id, pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    )
    a, b = J6[3:, 0], J6[3:, 1]
    if np.linalg.norm(np.cross(a, b)) > 1e-9 or a @ b < 0:
        return None
    a = a / np.linalg.norm(a)
    pin.framesForwardKinematics(m, robot.data, q0)
    p0, p1 = robot.data.oMi[1].translation.copy(), robot.data.oMi[2].translation.copy()
    p2 = robot.data.oMf[robot.tip_id].translation.copy()
    if abs((p1 - p0) @ a) > 1e-12 or abs((p2 - p0) @ a) > 1e-12:
        return None
    l1, l2 = np.linalg.norm(p1 - p0), np.linalg.norm(p2 - p1)
    if l1 < 1e-9 or l2 < 1e-9:
        return None
    u = (p1 - p0) / l1
    w = np.cross(a, u)
    d = (p2 - p1) / l2
    delta = float(np.arctan2(d @ w, d @ u))
    return PlanarRR(origin=p0, axis1=u, axis2=w, l1=float(l1), l2=float(l2), delta=delta)


@dataclass(frozen=True)
class PlanarRRCircle:
    """A :class:`Circle` tracked by a planar RR arm, in closed form at any time."""

    circle: Circle
    arm: PlanarRR

    def sample(self, t):
        """(θᵈ, θ̇ᵈ, θ̈ᵈ) at times ``t`` [s]: :meth:`PlanarRR.planar_inverse` of the circle in
        the arm's plane coordinates, X + iY = C + r(cos φ A₁ + sin φ A₂) with C, A₁, A₂ the
        centre (relative to the arm's origin) and the axes projected on the arm's axes (the
        path of ``arm.inverse(*circle.kinematics(t))`` without its (N, 3) world samples).

        Raises:
            InvalidInputError: The circle leaves the arm's plane or its reachable annulus.
        """
        c, arm = self.circle, self.arm
        w = 2 * np.pi / c.period
        phi = c.phase + w * _times(t)
        cos, sin = np.cos(phi), np.sin(phi)
        basis = np.column_stack([arm.axis1, arm.axis2, np.cross(arm.axis1, arm.axis2)])
        (cx, cy, cn), (a1x, a1y, a1n), (a2x, a2y, a2n) = (
            (c.center - arm.origin) @ basis,
            c.axis1 @ basis,
            c.axis2 @ basis,
        )
        r, rw = c.radius, c.radius * w
        if (
            np.max(np.abs(cn + r * (cos * a1n + sin * a2n))) > 1e-9
            or np.max(np.abs(rw * (cos * a2n - sin * a1n))) > 1e-9
        ):
            raise InvalidInputError("the path leaves the plane of the RR arm", value=basis[:, 2])
        xy, v, a = np.empty((3, phi.size, 2))
        radx, rady = cos * a1x + sin * a2x, cos * a1y + sin * a2y
        xy[:, 0], xy[:, 1] = cx + r * radx, cy + r * rady
        v[:, 0], v[:, 1] = rw * (cos * a2x - sin * a1x), rw * (cos * a2y - sin * a1y)
        a[:, 0], a[:, 1] = (-rw * w) * radx, (-rw * w) * rady
        return arm.planar_inverse(xy, v, a)


def _dls(J: np.ndarray, damping: float) -> np.ndarray:
    """Damped pseudo-inverse Jᵀ(J Jᵀ + λ² I)⁻¹."""
    return J.T @ np.linalg.inv(J @ J.T + damping**2 * np.eye(J.shape[0]))


def clik(robot, path, t_grid, q0, *, damping: float = 1e-6, tol: float = 1e-11, max_iter=50):
    """Closed-loop inverse kinematics of a position path on a time grid (DLS Newton).

    At each grid time the configuration is corrected by Δq = J⁺_λ (p(t) − FK(q)) until
    ‖p − FK(q)‖ < ``tol`` [m]; then θ̇ᵈ = J⁺_λ ṗ, and the next guess is the second-order
    Taylor step. J⁺_λ = Jᵀ(JJᵀ + λ²I)⁻¹ with λ = ``damping``, and θ̈ᵈ is the
    exact time derivative of θ̇ᵈ, θ̈ᵈ = J⁺_λ p̈ + (d J⁺_λ/dt) ṗ with
    dJ⁺_λ/dt = J̇ᵀG⁻¹ − J⁺_λ(J̇Jᵀ + JJ̇ᵀ)G⁻¹, G = JJᵀ + λ²I (for a redundant arm this
    differs from J⁺(p̈ − J̇θ̇ᵈ) by a null-space term).

    Args:
        robot: A :class:`~rbctrl.model.robot.Robot` (position of its tip frame).
        path: Callable t → (p, ṗ, p̈), each (N, 3), e.g. :meth:`Circle.kinematics`.
        t_grid: Increasing times [s].
        q0: Initial guess (nq,).

    Raises:
        ModelError: The path is not reachable to 1e-7 m (singular or out of reach).
    """
    t = _times(t_grid)
    m, d, fid = robot.model, robot.model.createData(), robot.tip_id
    p, pd, pdd = path(t)
    q = as_vector(q0, robot.nq, "q0").copy()
    Q = np.empty((t.size, robot.nq))
    QD, QDD = np.empty((t.size, robot.nv)), np.empty((t.size, robot.nv))
    frame = pin.ReferenceFrame.LOCAL_WORLD_ALIGNED
    for k in range(t.size):
        for _ in range(max_iter):
            pin.framesForwardKinematics(m, d, q)
            err = p[k] - d.oMf[fid].translation
            if np.linalg.norm(err) < tol:
                break
            J = pin.computeFrameJacobian(m, d, q, fid, frame)[:3]
            q = pin.integrate(m, q, _dls(J, damping) @ err)
        if np.linalg.norm(err) > 1e-7:
            raise ModelError(
                f"CLIK: workspace point {p[k]} at t = {t[k]:.4g} s is not reachable "
                f"(residual {np.linalg.norm(err):.3g} m)",
                value=float(t[k]),
            )
        J = pin.computeFrameJacobian(m, d, q, fid, frame)[:3]
        Gi = np.linalg.inv(J @ J.T + damping**2 * np.eye(3))
        Jp = J.T @ Gi
        qd = Jp @ pd[k]
        pin.computeJointJacobiansTimeVariation(m, d, q, qd)
        Jdot = pin.getFrameJacobianTimeVariation(m, d, fid, frame)[:3]
        dJp = Jdot.T @ Gi - Jp @ (Jdot @ J.T + J @ Jdot.T) @ Gi
        qdd = dJp @ pd[k] + Jp @ pdd[k]
        Q[k], QD[k], QDD[k] = q, qd, qdd
        if k + 1 < t.size:
            h = t[k + 1] - t[k]
            q = pin.integrate(m, q, qd * h + 0.5 * qdd * h * h)
    return Tabulated(t, Q, QD, QDD)


def circle_trajectory(robot, circle: Circle, *, t_grid=None, q0=None, method: str = "auto"):
    """Joint-space trajectory tracking ``circle`` with the robot's tip.

    Args:
        method: ``"closed_form"`` (planar RR arms), ``"clik"`` or ``"auto"``.
        t_grid: Times [s] for CLIK (required unless closed form is used).
        q0: CLIK initial guess (default: neutral).
    """
    arm = planar_rr(robot) if method in ("auto", "closed_form") else None
    if method == "closed_form" and arm is None:
        raise InvalidInputError("closed-form IK needs a planar RR arm", value=robot.name)
    if method not in ("auto", "closed_form", "clik"):
        raise InvalidInputError(f"unknown IK method {method!r}", value=method)
    if arm is not None:
        return PlanarRRCircle(circle, arm)
    if t_grid is None:
        raise InvalidInputError("CLIK needs a time grid t_grid [s]")
    return clik(robot, circle.kinematics, t_grid, robot.neutral() if q0 is None else q0)
