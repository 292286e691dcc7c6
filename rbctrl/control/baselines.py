"""Baseline gains of Section 6.1 of the paper and their γ on a polytope.

Sign convention: u = −Kx with x = [e; ė].
"""

from __future__ import annotations

import os
from collections.abc import Sequence

import numpy as np
from numpy.typing import ArrayLike

from rbctrl.control.paper import PAPER_K
from rbctrl.errors import InvalidInputError, ModelError
from rbctrl.model.catalogue import bundled_dir
from rbctrl.model.robot import Robot
from rbctrl.polytope.build import Vertex
from rbctrl.synthesis.norms import closed_loop, hinf_norm
from rbctrl.synthesis.weights import Weights

__all__ = [
    "PAPER_K",
    "baseline_gains",
    "baseline_ks",
    "closed_loop_gamma",
    "is_paper_arm",
    "pd_gain",
]


def pd_gain(n: int, omega_n: float = 1.8, zeta: float = 1.0) -> np.ndarray:
    """PD computed-torque gain K = [k_p I, k_d I] with k_p = ω_n², k_d = 2ζω_n (Section 6.1).

    Args:
        n: Number of joints.
        omega_n: Natural frequency ω_n [rad/s] (paper: 1.8 → k_p = 3.24, k_d = 3.60).
        zeta: Damping ratio ζ (paper: 1).
    """
    if n < 1 or not np.isfinite(omega_n) or omega_n <= 0 or not np.isfinite(zeta) or zeta <= 0:
        raise InvalidInputError(
            f"need n >= 1, omega_n > 0, zeta > 0; got n={n}, omega_n={omega_n}, zeta={zeta}",
            value=(n, omega_n, zeta),
        )
    eye = np.eye(n)
    return np.hstack([omega_n**2 * eye, 2.0 * zeta * omega_n * eye])


def closed_loop_gamma(K: ArrayLike, vertices: Sequence[Vertex], weights: Weights) -> float:
    """Max over vertices of the independent H∞ norm from w to z (inf if one is unstable).

    Args:
        K: Gain, shape (n, 2n).
        vertices: Polytope vertices.
        weights: Object with ``matrices(n) -> (C, D)``, e.g.
            :class:`rbctrl.synthesis.weights.Weights`.
    """
    K = np.asarray(K, dtype=float)
    vs = list(vertices)
    if not vs or K.shape != (vs[0].n, 2 * vs[0].n):
        raise InvalidInputError(
            f"K must have shape (n, 2n) matching the vertices, got {K.shape}", value=K.shape
        )
    C, D = weights.matrices(vs[0].n)
    return max(hinf_norm(*closed_loop(v, K, C, D)) for v in vs)


def is_paper_arm(robot: Robot) -> bool:
    """True for the paper's two-link arm: the bundled ``rr_planar`` model, all joints free.

    The paper's K of Eq. (39) is a baseline only there; another two-joint arm is not the
    arm it was designed for.
    """
    try:
        bundled = bundled_dir() / "rr_planar.urdf"
    except ModelError:
        return False
    path = getattr(robot, "urdf_path", None)
    if path is None or robot.nv != 2 or robot.locked_joints:
        return False
    return os.path.realpath(path) == os.path.realpath(bundled)


def baseline_gains(
    robot: Robot, vertices: Sequence[Vertex], weights: Weights
) -> dict[str, dict[str, np.ndarray | float]]:
    """The baselines a design is compared with, each with its γ on the same vertices.

    ``"pd"`` is :func:`pd_gain` for the arm's joints; for the paper's arm
    (:func:`is_paper_arm`) also ``"paper"``, the paper's K
    (:data:`~rbctrl.control.paper.PAPER_K`). Each entry is ``{"K": (n, 2n) array, "gamma":
    closed_loop_gamma(K, vertices, weights)}``.
    """
    return {
        name: {"K": K, "gamma": closed_loop_gamma(K, vertices, weights)}
        for name, K in baseline_ks(robot).items()
    }


def baseline_ks(robot: Robot) -> dict[str, np.ndarray]:
    """The gains of :func:`baseline_gains` alone (they do not depend on the design):
    ``"pd"``, :func:`pd_gain` of the arm's joints, and on the paper's arm ``"paper"``."""
    gains = {"pd": pd_gain(robot.nv)}
    if is_paper_arm(robot):
        gains["paper"] = np.array(PAPER_K)
    return gains
