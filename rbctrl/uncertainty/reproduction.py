"""Which assumptions reproduce the paper's Tables 2 and 3.

Measured with Table 1 and Eq. (15) read literally (ξ standard normal, N = 1000 Latin-Hypercube
draws, so |ξ| reaches ≈ 3.3), η spreads about three times wider than Table 2 and
λ = M⁻¹(h − ĥ) is three to four orders of magnitude above Table 3 — the Coulomb friction
spread (σ ≈ 0.26 % of ≈ 0.98 N·m) times φ up to 320 alone gives |λ| ≈ 1–3 rad/s².

Two readings reproduce the tables:

* **Table 2** follows from σ taken as a *bound* ("maximum percentual standard deviation",
  Section 4.1): ξ truncated to [−1, 1].
* **Table 3** follows from the torque difference of gravity alone, h − ĥ = g(θ; m) − g(θ; m̂)
  at ξ ∈ [−1, 1], *without* the M⁻¹ of Eq. (12) and without friction: its bounds
  (measured 7.05e-4 and 1.78e-4 N·m with 400 × 200 samples; 7.58e-4 at the exact
  +1σ corner) are within 2–5 % and 1 % of Table 3 (7.216e-4, 1.768e-4).

rbctrl keeps Eq. (15) and Eq. (12) as written by default (they are what the design needs);
these functions compute the paper's readings for comparison.
"""

from __future__ import annotations

import numpy as np

from rbctrl.uncertainty.sampling import sample_error_models
from rbctrl.uncertainty.spec import UncertaintySpec

__all__ = ["paper_reading_tables"]


def paper_reading_tables(
    robot, spec: UncertaintySpec, *, n_parameters: int = 400, n_states: int = 200, seed: int = 0
) -> dict[str, dict[str, np.ndarray]]:
    """η bounds with ξ ∈ [−1, 1] (Table 2) and gravity-only torque bounds (Table 3).

    Returns:
        ``{"eta": {"min", "max"}, "lambda_torque": {"min", "max"}}``; the second is
        h − ĥ [N·m] with only the masses uncertain, at rest (q̇ = 0).
    """
    masses = tuple(p for p in spec.parameters if p.kind == "mass")
    at_rest = np.zeros_like(spec.v_range)
    sub = UncertaintySpec(parameters=masses, q_range=spec.q_range, v_range=at_rest)
    s = sample_error_models(robot, sub, n_parameters, n_states, seed=seed, truncate=1.0)
    torque = np.linalg.solve(s.phi, s.lam[..., None])[..., 0]  # h − ĥ = M λ
    return {
        "eta": s.bounds()["eta"],
        "lambda_torque": {"min": torque.min(axis=0), "max": torque.max(axis=0)},
    }
