"""Computed-torque control, Eq. (10) of the paper; PD and H∞ share this code.

Sign convention (stated once for rbctrl): e = θᵈ − θ, x = [e; ė], u = −K x, so that the
closed loop of the linear error model Eq. (7), ẋ = A x + B u with A = [[0, I], [0, 0]],
B = [0; I], is ẋ = (A − B K) x = A_cl x.

Derivation. The paper's Eq. (5) defines u = θ̈ᵈ + M̂⁻¹(ĥ − τ), i.e. τ = M̂(θ̈ᵈ − u) + ĥ,
and Eq. (10) is the same law with θ̈ᵈ replaced by M̂⁻¹M θ̈ᵈ (identical when M̂ = M, which is
all a controller can compute). Substituting the convention u = −K x with K = [K_p, K_d]
(K_p, K_d of shape (n, n)) gives the law implemented here,

.. math:: τ = \\hat M(θ)\\,(\\ddot θ^d + K_p e + K_d \\dot e) + \\hat h(θ, \\dot θ).

For a perfect model (M̂ = M, ĥ = h, no disturbance) the plant M θ̈ + h = τ gives
θ̈ = θ̈ᵈ + K_p e + K_d ė, hence ë = θ̈ᵈ − θ̈ = −(K_p e + K_d ė) and A_cl = A − B K.
The paper's u = K e of Eq. (18) is therefore the same gain matrix with the opposite sign
of u; with Eq. (39) as printed A − B K has the poles −98.5, −54.7, −2.560 ± 0.025j.

The identified friction inside ĥ is f̂ = F_v θ̇ + F_c sgn(θ̇), where for |θ̇_i| below the
stiction band ``v_eps`` sgn uses the sign of the commanded acceleration instead (a joint at
rest must break away from static friction in the direction it is told to move: the inverse
of the plant's stick-slip model in :mod:`rbctrl.simulation.simulator`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np
import pinocchio as pin

from rbctrl.core.checks import as_matrix, finite_scalar

__all__ = [
    "ComputedTorque",
    "check_gains",
    "closed_loop_matrix",
    "closed_loop_poles",
]

#: Default stiction velocity band [rad/s] shared with the plant model.
V_EPS = 1e-4


def check_gains(K, n: int) -> np.ndarray:
    """``K`` as a finite float array of shape (n, 2n), else :class:`InvalidInputError`."""
    return np.array(as_matrix(K, (n, 2 * n), "K"), dtype=float)


def closed_loop_matrix(K) -> np.ndarray:
    """A_cl = A − B K of the nominal error model Eq. (7), shape (2n, 2n)."""
    K = np.asarray(K, dtype=float)
    n = K.shape[0]
    K = check_gains(K, n)
    A = np.zeros((2 * n, 2 * n))
    A[:n, n:] = np.eye(n)
    A[n:, :] -= K
    return A


def closed_loop_poles(K) -> np.ndarray:
    """Eigenvalues of A − B K, sorted by real part [1/s]."""
    lam = np.linalg.eigvals(closed_loop_matrix(K))
    return lam[np.argsort(lam.real)]


@dataclass(frozen=True)
class ComputedTorque:
    """The computed-torque law of Eq. (10) with the identified (nominal) model.

    Attributes:
        robot: The identified model M̂, ĥ (a :class:`~rbctrl.model.robot.Robot`).
        K: Gain [K_p, K_d], shape (n, 2n), convention u = −K x.
        saturate: Clip τ to ± the URDF effort limits [N·m].
        v_eps: Stiction band of the friction compensation [rad/s].
        name: Label used in results and plots.
    """

    robot: object
    K: np.ndarray
    saturate: bool = False
    v_eps: float = V_EPS
    name: str = "controller"
    _data: object = field(default=None, init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        K = check_gains(self.K, self.robot.nv)
        K.setflags(write=False)
        object.__setattr__(self, "K", K)
        object.__setattr__(self, "v_eps", finite_scalar(self.v_eps, "v_eps", low=0.0))
        object.__setattr__(self, "_data", self.robot.model.createData())

    @property
    def Kp(self) -> np.ndarray:
        """Proportional block K_p, shape (n, n) [1/s²]."""
        return self.K[:, : self.robot.nv]

    @property
    def Kd(self) -> np.ndarray:
        """Derivative block K_d, shape (n, n) [1/s]."""
        return self.K[:, self.robot.nv :]

    def error(self, q, v, q_d, v_d) -> tuple[np.ndarray, np.ndarray]:
        """(e, ė) = (θᵈ ⊖ θ, θ̇ᵈ − θ̇); ⊖ is ``robot.difference`` (continuous joints)."""
        e = self.robot.difference(q, q_d)
        ed = self.robot._v(v_d, "v_d") - self.robot._v(v)
        return e, ed

    def torque(self, q, v, q_d, v_d, a_d) -> np.ndarray:
        """Joint torque τ of Eq. (10), shape (nv,) [N·m] (inputs validated).

        Args:
            q, v: Measured position (nq,) [rad] and velocity (nv,) [rad/s].
            q_d, v_d, a_d: Reference θᵈ (nq,), θ̇ᵈ (nv,) [rad/s], θ̈ᵈ (nv,) [rad/s²].
        """
        e, ed = self.error(q, v, q_d, v_d)
        a_d = self.robot._v(a_d, "a_d")
        a_cmd = a_d + self.Kp @ e + self.Kd @ ed
        return self.torque_from_command(np.asarray(q, float), np.asarray(v, float), a_cmd)

    def torque_from_command(self, q: np.ndarray, v: np.ndarray, a_cmd: np.ndarray) -> np.ndarray:
        """τ = M̂(q) a_cmd + ĥ(q, q̇) for a commanded acceleration (no validation) [N·m]."""
        r = self.robot
        tau = pin.rnea(r.model, self._data, q, v, a_cmd)
        sgn = np.where(np.abs(v) > self.v_eps, np.sign(v), np.sign(a_cmd))
        tau += r.viscous * v + r.coulomb * sgn
        if self.saturate:
            lim = r.effort_limit
            np.clip(tau, -lim, lim, out=tau)
        return tau
