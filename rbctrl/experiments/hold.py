"""Holding still with an unknown payload: the simulated steady error against a λ bound.

The arm starts at rest at θᵈ with the payload on, holds θᵈ still (no sensor noise by
default) and runs until it is at rest again; the steady error is the mean |e_i| over the
last :data:`TAIL` s. At rest the computed-torque law (Eq. 10) gives
M̂(q) K_p (θᵈ − q) = g(q) − ĝ(q) (+ friction), the steady equation that
:mod:`rbctrl.certify.lambda_steady` bounds over the state box, so each run checks that bound.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rbctrl.experiments.setup import build_controllers, jsonable
from rbctrl.simulation.simulator import simulate
from rbctrl.simulation.trajectories import JointStep
from rbctrl.uncertainty.payload import attach_payload, make_payload

__all__ = ["HOLD_DURATION", "HoldCheck", "rest_reference", "run_hold_check"]

#: Seconds of the hold run behind a steady error (the UR5 0–3 kg design's slowest closed-loop
#: pole is −1.2 /s: 20 s leaves it at e^{−24}).
HOLD_DURATION = 20.0
#: Seconds at the end of a hold over which the steady error is averaged.
TAIL = 0.2


@dataclass(frozen=True)
class HoldCheck:
    """Pick-up while holding still, at several masses and poses, against a λ bound.

    Attributes:
        masses: Payload masses [kg], (m,). poses: The poses given [rad], (p, nq): θᵈ, or
            with ``aim`` the configurations the arm is aimed to rest at.
        steady: Steady |e_i| at the end of each run [rad], (m, p, n).
        bound: Per-joint steady bound [rad], (n,).
        drift: max_i |mean e_i over the last 0.2 s − over the 0.2 s ending 1 s earlier| per
            run [rad], (m, p): how far from rest the run still is.
        rest: The configuration each run came to rest at [rad], (m, p, nq).
    """

    masses: np.ndarray
    poses: np.ndarray
    steady: np.ndarray
    bound: np.ndarray
    drift: np.ndarray | None = None
    rest: np.ndarray | None = None

    @property
    def largest(self) -> float:
        """Largest simulated steady error over runs and joints [rad]."""
        return float(self.steady.max())

    @property
    def holds(self) -> bool:
        """Every simulated steady error is within its joint's bound."""
        return bool(np.all(self.steady <= self.bound))

    @property
    def ratio(self) -> float:
        """Largest bound over the largest simulated steady error."""
        return float(self.bound.max() / self.largest)

    def per_joint_ratio(self) -> np.ndarray:
        """Bound_i over the largest simulated |e_i|."""
        return self.bound / self.steady.max(axis=(0, 1))

    def to_dict(self) -> dict:
        """JSON-ready form."""
        return jsonable(
            {
                "masses_kg": self.masses,
                "poses_rad": self.poses,
                "steady_error_rad": self.steady,
                "steady_bound_rad": self.bound,
                "largest_error_rad": self.largest,
                "ratio_bound_over_largest": self.ratio,
                "per_joint_ratio": self.per_joint_ratio(),
                "holds": self.holds,
                "drift_rad": self.drift,
                "rest_q_rad": self.rest,
            }
        )


def rest_reference(robot, loaded, K, q) -> np.ndarray:
    """θᵈ at which the plant ``loaded`` under the computed-torque law of ``robot`` and gain K
    rests at q: at rest M̂(q) K_p (θᵈ − q) = g(q) − ĝ(q) (Eq. 10 with θ̈ = θ̇ = 0, no
    friction force needed), so θᵈ = q + K_p⁻¹M̂(q)⁻¹(g(q) − ĝ(q)) [rad]."""
    q = np.asarray(q, dtype=float)
    n = robot.nv
    dg = loaded.gravity(q) - robot.gravity(q)
    e = np.linalg.solve(np.asarray(K, float)[:, :n], np.linalg.solve(robot.mass_matrix(q), dg))
    return robot.integrate(q, e)


def run_hold_check(
    robot,
    K,
    bound,
    masses,
    poses,
    *,
    payload=None,
    duration: float = HOLD_DURATION,
    aim: bool = False,
    dt: float = 1e-3,
    noise=None,
    friction: str = "stick_slip",
    saturate: bool = False,
    seed: int = 0,
    plant=None,
) -> HoldCheck:
    """Hold each pose (θᵈ constant) from rest with the payload on from t = 0, the controller
    on the identified model, for ``duration`` [s], and compare the steady error with
    ``bound`` (a LambdaBound); no sensor noise by default.

    ``aim``: hold θᵈ = :func:`rest_reference` of each pose and mass instead, so that the arm
    comes to rest at the pose itself (e.g. at the bound's worst configurations).
    ``plant``: the arm that carries the payload (default ``robot``; e.g. one with its link
    masses at a corner of the declared box), the controller keeping ``robot``'s model.
    """
    ctrl = build_controllers(robot, {"k": K}, saturate)["k"]
    poses = np.atleast_2d(np.asarray(poses, dtype=float))
    payload = make_payload(robot, 0.0) if payload is None else payload
    steady = np.empty((len(masses), len(poses), robot.nv))
    drift = np.empty((len(masses), len(poses)))
    rest = np.empty((len(masses), len(poses), robot.nq))
    for a, m in enumerate(masses):
        loaded = attach_payload(robot if plant is None else plant, payload, float(m))
        for b, q in enumerate(poses):
            qd = rest_reference(robot, loaded, K, q) if aim else q
            run = simulate(
                loaded, ctrl, JointStep(qd, qd), duration=duration, dt=dt, q0=qd, noise=noise,
                seed=np.random.SeedSequence([seed, a, b]), friction=friction,
            )  # fmt: skip
            last = run.t >= run.t[-1] - TAIL
            earlier = (run.t >= run.t[-1] - 1.0 - TAIL) & (run.t < run.t[-1] - 1.0)
            steady[a, b] = np.abs(run.e[last]).mean(axis=0)
            drift[a, b] = np.abs(steady[a, b] - np.abs(run.e[earlier]).mean(axis=0)).max()
            rest[a, b] = run.q[-1]
    return HoldCheck(
        np.asarray(masses, float), poses, steady, np.asarray(bound.per_joint_steady), drift, rest
    )
