"""One uncertain parameter of Eq. (15): k̂(1 + σξ), or a bounded uniform range."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rbctrl.errors import UncertaintyError

__all__ = ["UncertainParameter"]


@dataclass(frozen=True)
class UncertainParameter:
    """One uncertain parameter: k̂(1 + σ ξ) of Eq. (15), or uniform on [lo, hi].

    Attributes:
        name: ``"<link>.mass"``, ``"<joint>.damping"``, ``"<joint>.friction"``,
            ``"<link>.com_x"`` …, ``"<link>.inertia_1"`` …, ``"payload.mass"``,
            ``"payload.com_x"`` … (see the module docstring for the units).
        mean: Identified value k̂ (from the URDF); 0 for a COM offset; for the payload,
            which the model does not know, the centre of its range.
        sigma_percent: Standard deviation σ [% of k̂] of a relative normal (NaN otherwise).
        distribution: ``"normal"`` or ``"uniform"``.
        bounds: (lo, hi) of a uniform parameter, in its unit.
        sigma: Standard deviation in the parameter's unit (normal with an absolute σ).
        truncate: The normal's ξ is truncated to [−c, c] (None: not truncated).
    """

    name: str
    mean: float
    sigma_percent: float
    distribution: str = "normal"
    bounds: tuple[float, float] | None = None
    sigma: float | None = None
    truncate: float | None = None

    def value(self, xi: np.ndarray) -> np.ndarray:
        """The parameter's value at the draws ξ (normal ξ ~ N(0, 1), uniform ξ ~ U[−1, 1])."""
        xi = np.asarray(xi, dtype=float)
        if self.distribution == "uniform":
            lo, hi = self.bounds
            return lo + (hi - lo) * 0.5 * (xi + 1.0)
        std = self.sigma if self.sigma is not None else abs(self.mean) * self.sigma_percent / 100
        return self.mean + std * xi

    def factor(self, xi: np.ndarray) -> np.ndarray:
        """value / mean: 1 + σξ/100 for a relative normal (Eq. 15), 1 where the mean is 0."""
        xi = np.asarray(xi, dtype=float)
        if self.distribution == "normal" and self.sigma is None:
            return 1.0 + self.sigma_percent / 100.0 * xi
        if self.mean == 0.0:
            return np.ones_like(xi)
        return self.value(xi) / self.mean

    @property
    def target(self) -> str:
        """Link or joint name."""
        return self.name.rsplit(".", 1)[0]

    @property
    def kind(self) -> str:
        """``"mass"``, ``"damping"``, ``"friction"``, ``"com_x"`` …, ``"inertia_1"`` …."""
        return self.name.rsplit(".", 1)[1]

    def to_dict(self) -> dict:
        """JSON-ready description (NaN σ as None; bounds and σ only where they apply)."""
        out = {
            "name": self.name,
            "mean": self.mean,
            "sigma_percent": None if np.isnan(self.sigma_percent) else self.sigma_percent,
        }
        if self.distribution != "normal":
            out["distribution"] = self.distribution
        if self.bounds is not None:
            out["bounds"] = [float(b) for b in self.bounds]
        if self.sigma is not None:
            out["sigma"] = self.sigma
        if self.truncate is not None:
            out["truncate"] = self.truncate
        return out


def _check_sigma(name: str, sigma) -> float:
    if isinstance(sigma, bool) or not isinstance(sigma, (int, float)):  # not "1" or true
        raise UncertaintyError(f"{name}: sigma_percent must be a number, got {sigma!r}",
                               element=name, value=sigma)  # fmt: skip
    try:
        s = float(sigma)
    except (TypeError, ValueError) as exc:
        raise UncertaintyError(f"{name}: sigma_percent must be a number", value=sigma) from exc
    if not np.isfinite(s) or s < 0.0 or s >= 100.0:
        raise UncertaintyError(
            f"{name}: sigma_percent must be finite and in [0, 100), got {s}",
            element=name,
            value=s,
        )
    return s
