"""Reference trajectories: value objects sampled at times t → (θᵈ, θ̇ᵈ, θ̈ᵈ).

Every trajectory has ``sample(t)`` taking an array of times [s] of shape (N,) and returning
(q_d (N, nq) [rad], qd_d (N, nv) [rad/s], qdd_d (N, nv) [rad/s²]). Provided:

* :class:`Hold` and :class:`JointStep` (Fig. 3 of the paper: [0, 0] → [π/60, π/36]);
* :class:`Quintic`, a smooth point-to-point motion with zero boundary velocity/acceleration;
* :class:`Circle`, an end-effector circle in the workspace (Fig. 4), mapped to joint space
  by :func:`circle_trajectory` — closed-form inverse kinematics for a planar RR arm
  (:class:`PlanarRRCircle`), damped least-squares CLIK otherwise (:func:`clik`), with
  θ̇ᵈ = J⁺ṗ and θ̈ᵈ = J⁺(p̈ − J̇θ̇ᵈ).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pinocchio as pin

from rbctrl.core.checks import as_matrix, as_vector, finite_scalar
from rbctrl.errors import InvalidInputError, ModelError

__all__ = [
    "Circle",
    "Hold",
    "JointStep",
    "PlanarRR",
    "PlanarRRCircle",
    "Quintic",
    "Tabulated",
    "circle_trajectory",
    "clik",
    "planar_rr",
]


def _times(t) -> np.ndarray:
    t = np.atleast_1d(np.asarray(t, dtype=float))
    if t.ndim != 1 or not np.all(np.isfinite(t)):
        raise InvalidInputError("sample times must be a finite 1-D array [s]", value=t.shape)
    return t


def _vec(x, name: str) -> np.ndarray:
    x = np.atleast_1d(np.asarray(x, dtype=float))
    return as_vector(x, x.size, name)


@dataclass(frozen=True)
class Hold:
    """Stay at rest at ``q`` [rad]."""

    q: np.ndarray

    def __post_init__(self) -> None:
        object.__setattr__(self, "q", _vec(self.q, "q"))

    def sample(self, t):
        t = _times(t)
        z = np.zeros((t.size, self.q.size))
        return np.tile(self.q, (t.size, 1)), z, z.copy()


@dataclass(frozen=True)
class JointStep:
    """Step from ``q0`` to ``q1`` [rad] at time ``t_step`` [s] (θᵈ = q1 for t ≥ t_step)."""

    q0: np.ndarray
    q1: np.ndarray
    t_step: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "q0", _vec(self.q0, "q0"))
        object.__setattr__(self, "q1", as_vector(self.q1, self.q0.size, "q1"))
        object.__setattr__(self, "t_step", finite_scalar(self.t_step, "t_step"))

    def sample(self, t):
        t = _times(t)
        q = np.where((t >= self.t_step)[:, None], self.q1, self.q0)
        z = np.zeros_like(q)
        return q, z, z.copy()


@dataclass(frozen=True)
class Quintic:
    """Minimum-jerk motion q0 → q1 over [t0, t0 + duration]: s(τ) = 10τ³ − 15τ⁴ + 6τ⁵."""

    q0: np.ndarray
    q1: np.ndarray
    duration: float
    t0: float = 0.0

    def __post_init__(self) -> None:
        object.__setattr__(self, "q0", _vec(self.q0, "q0"))
        object.__setattr__(self, "q1", as_vector(self.q1, self.q0.size, "q1"))
        d = finite_scalar(self.duration, "duration [s]", low=0.0, strict_low=True)
        object.__setattr__(self, "duration", d)
        object.__setattr__(self, "t0", finite_scalar(self.t0, "t0"))

    def sample(self, t):
        T = self.duration
        s = np.clip((_times(t) - self.t0) / T, 0.0, 1.0)[:, None]
        pos = s**3 * (10 - 15 * s + 6 * s * s)
        vel = 30 * s**2 * (1 - s) ** 2 / T
        acc = 60 * s * (1 - s) * (1 - 2 * s) / T**2
        dq = self.q1 - self.q0
        return self.q0 + pos * dq, vel * dq, acc * dq


@dataclass(frozen=True)
class Tabulated:
    """Samples on a time grid, linearly interpolated (exact at the grid times)."""

    t: np.ndarray
    q: np.ndarray
    qd: np.ndarray
    qdd: np.ndarray

    def __post_init__(self) -> None:
        t = _times(self.t)
        if t.size < 2 or np.any(np.diff(t) <= 0):
            raise InvalidInputError("tabulated times must increase strictly", value=t.size)
        object.__setattr__(self, "t", t)
        for name in ("q", "qd", "qdd"):
            arr = as_matrix(getattr(self, name), (t.size, -1), name)
            object.__setattr__(self, name, arr)

    def sample(self, t):
        t = _times(t)

        def interp(arr):
            return np.column_stack([np.interp(t, self.t, col) for col in arr.T])

        return interp(self.q), interp(self.qd), interp(self.qdd)


@dataclass(frozen=True)
class Circle:
    """Workspace circle p(t) = c + r (cos φ a₁ + sin φ a₂), φ = φ₀ + 2πt/T [m].

    Attributes:
        center: c, shape (3,) [m]; axis1, axis2: orthonormal in-plane directions;
        radius: r [m]; period: T [s]; phase: φ₀ [rad].
    """

    center: np.ndarray
    axis1: np.ndarray
    axis2: np.ndarray
    radius: float
    period: float
    phase: float = 0.0

    def __post_init__(self) -> None:
        a1 = as_vector(self.axis1, 3, "axis1")
        a2 = as_vector(self.axis2, 3, "axis2")
        a1 = a1 / np.linalg.norm(a1)
        a2 = a2 - (a2 @ a1) * a1
        if np.linalg.norm(a2) < 1e-9:
            raise InvalidInputError("circle axes must not be parallel", value=a2)
        object.__setattr__(self, "center", as_vector(self.center, 3, "center"))
        object.__setattr__(self, "axis1", a1)
        object.__setattr__(self, "axis2", a2 / np.linalg.norm(a2))
        r = finite_scalar(self.radius, "radius [m]", low=0.0, strict_low=True)
        object.__setattr__(self, "radius", r)
        T = finite_scalar(self.period, "period [s]", low=0.0, strict_low=True)
        object.__setattr__(self, "period", T)
        object.__setattr__(self, "phase", finite_scalar(self.phase, "phase"))

    def kinematics(self, t):
        """(p, ṗ, p̈) at times t, each shape (N, 3) [m], [m/s], [m/s²]."""
        w = 2 * np.pi / self.period
        phi = self.phase + w * _times(t)
        c, s = np.cos(phi)[:, None], np.sin(phi)[:, None]
        rad = c * self.axis1 + s * self.axis2
        tan = -s * self.axis1 + c * self.axis2
        p = self.center + self.radius * rad
        return p, self.radius * w * tan, -self.radius * w * w * rad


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
        x, y = rel @ self.axis1, rel @ self.axis2
        c2 = (x * x + y * y - self.l1**2 - self.l2**2) / (2 * self.l1 * self.l2)
        if np.any(np.abs(c2) > 1 - 1e-12):
            raise InvalidInputError("the path leaves the reachable annulus of the RR arm")
        phi = self.elbow * np.arccos(c2)
        t1 = np.arctan2(y, x) - np.arctan2(self.l2 * np.sin(phi), self.l1 + self.l2 * np.cos(phi))
        t12 = t1 + phi
        s1, c1, s12, c12 = np.sin(t1), np.cos(t1), np.sin(t12), np.cos(t12)
        J = np.empty((p.shape[0], 2, 2))
        J[:, 0, 0], J[:, 0, 1] = -self.l1 * s1 - self.l2 * s12, -self.l2 * s12
        J[:, 1, 0], J[:, 1, 1] = self.l1 * c1 + self.l2 * c12, self.l2 * c12
        v2 = np.column_stack([pd @ self.axis1, pd @ self.axis2])
        a2 = np.column_stack([pdd @ self.axis1, pdd @ self.axis2])
        qd = np.linalg.solve(J, v2[..., None])[..., 0]
        w1, w12 = qd[:, 0], qd[:, 0] + qd[:, 1]
        jdqd = np.column_stack(
            [
                -self.l1 * c1 * w1**2 - self.l2 * c12 * w12**2,
                -self.l1 * s1 * w1**2 - self.l2 * s12 * w12**2,
            ]
        )
        qdd = np.linalg.solve(J, (a2 - jdqd)[..., None])[..., 0]
        q = np.column_stack([t1, phi - self.delta])
        return q, qd, qdd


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
        return self.arm.inverse(*self.circle.kinematics(t))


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
