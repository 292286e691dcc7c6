"""Performance-output weights of the H∞ synthesis: :math:`z = [\\mathrm{diag}(q)\\,x;\\ ρu]`.

The paper's Eq. (35) uses C = I, D = 0 (``Weights(rho=0.0)``); the default adds the control
penalty ρ = 0.01 that gives Eq. (35) a finite optimum (see :mod:`rbctrl.synthesis.lmi`).
Sign convention: x = [e; ė], u = −Kx.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rbctrl.errors import InvalidInputError

__all__ = ["DEFAULT_WEIGHTS", "Weights"]


@dataclass(frozen=True)
class Weights:
    """Performance output :math:`z = [\\mathrm{diag}(q)\\,x;\\ ρu]` (so D1 = 0).

    Attributes:
        rho: Control penalty ρ ≥ 0 [rad/(rad/s²)]; 0 gives the paper's C = I, D = 0.
        state_weight: q, a scalar or 2n entries (position then velocity weights).
    """

    rho: float = 0.01
    state_weight: float | tuple[float, ...] = 1.0

    def __post_init__(self) -> None:
        if not np.isfinite(self.rho) or self.rho < 0:
            raise InvalidInputError(f"rho must be finite and >= 0, got {self.rho}", value=self.rho)
        q = np.atleast_1d(np.asarray(self.state_weight, dtype=float))
        if not np.all(np.isfinite(q)) or np.any(q < 0):
            raise InvalidInputError(f"state_weight must be >= 0, got {self.state_weight}", value=q)

    def matrices(self, n: int) -> tuple[np.ndarray, np.ndarray]:
        """(C, D) with shapes (3n, 2n) and (3n, n) — or (2n, ·) when ρ = 0."""
        q = np.broadcast_to(np.asarray(self.state_weight, dtype=float), (2 * n,))
        C = np.diag(q)
        D = np.zeros((2 * n, n))
        if self.rho > 0:
            C = np.vstack([C, np.zeros((n, 2 * n))])
            D = np.vstack([D, self.rho * np.eye(n)])
        return C, D

    def to_dict(self) -> dict:
        """JSON-able form."""
        q = self.state_weight
        return {"rho": self.rho, "state_weight": q if np.isscalar(q) else list(q)}


#: ρ = 0.01, q = 1: 100 rad/s² of commanded acceleration cost as much as 1 rad of error.
DEFAULT_WEIGHTS = Weights()
