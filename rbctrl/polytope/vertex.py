"""One vertex of the polytope of error models: (A_i, B_i, B1_i) of Eq. (21).

A = [[0, I], [0, 0]], B = [0; η], B1 = [0; φ] (w = τ_d); sign convention of the README:
x = [e; ė], e = θᵈ − θ, u = −K x.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Vertex", "error_model"]


def error_model(eta: np.ndarray, phi: np.ndarray) -> Vertex:
    """Error-dynamics model of Eq. (13) for one frozen (η, φ).

    :math:`A = [[0, I], [0, 0]]`, :math:`B = [0; η]`, :math:`B_1 = [0; φ]`.

    Args:
        eta: η = M⁻¹M̂, shape (n, n).
        phi: φ = M⁻¹, shape (n, n) [1/(kg·m²)].
    """
    eta = np.asarray(eta, dtype=float)
    phi = np.asarray(phi, dtype=float)
    n = eta.shape[0]
    A = np.zeros((2 * n, 2 * n))
    A[:n, n:] = np.eye(n)
    B = np.vstack([np.zeros((n, n)), eta])
    B1 = np.vstack([np.zeros((n, n)), phi])
    return Vertex(A=A, B=B, B1=B1)


@dataclass(frozen=True)
class Vertex:
    """One vertex (A_i, B_i, B1_i) of the polytope of Eq. (21).

    Attributes:
        A: State matrix, shape (2n, 2n).
        B: Control input matrix [0; η], shape (2n, n).
        B1: Disturbance input matrix [0; φ], shape (2n, n).
    """

    A: np.ndarray
    B: np.ndarray
    B1: np.ndarray

    @property
    def n(self) -> int:
        """Number of joints n."""
        return self.B.shape[1]

    @property
    def eta(self) -> np.ndarray:
        """Lower block η of B, shape (n, n)."""
        return self.B[self.n :]

    @property
    def phi(self) -> np.ndarray:
        """Lower block φ of B1, shape (n, n)."""
        return self.B1[self.n :]
