"""λ inside the guarantee: a certified joint-error bound from the model mismatch.

Error dynamics. The plant M θ̈ + h + τ_d = τ (Eq. 1) under the computed-torque law
τ = M̂(θ̈ᵈ − u) + ĥ (Eq. 10, :mod:`rbctrl.control.controller`), with e = θᵈ − θ and
u = −K x, gives Eqs. (11)–(13) of the paper,

.. math:: \\ddot e = η u + λ + (I - η)\\ddot θ^d - φ τ_d, \\qquad
          η = M^{-1}\\hat M,\\; λ = M^{-1}(h - \\hat h),\\; φ = M^{-1},

so λ enters like a matched acceleration: ẋ = (A − B(η)K) x + [0; I] λ + …, the exogenous
input Λ = [0; λ] of Eq. (14). Two bounds follow.

Steady state (hold: θ̈ᵈ = θ̇ᵈ = 0, at rest): e_ss = (ηK_p)⁻¹λ = K_p⁻¹M̂(q)⁻¹(g − ĝ + f), its
maximum over the rest poses of the state box, the parameter box and friction by
:mod:`rbctrl.certify.lambda_steady`.

Peak (any motion): the invariant-ellipsoid bound of
:mod:`rbctrl.certify.invariant_ellipsoid` for |λ_i(t)| ≤ λ̄_i, λ̄ the sampled range over the
state box and every declared parameter, times a margin.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rbctrl.certify.invariant_ellipsoid import peak_bound
from rbctrl.certify.lambda_steady import (
    DEFAULT_CHECK,
    DEFAULT_STARTS,
    DEFAULT_STATES,
    MAX_CORNERS,
    SEARCH_MARGIN,
    covers_text,
    steady_bound,
)
from rbctrl.errors import InvalidInputError

__all__ = [
    "DEFAULT_MARGIN",
    "MAX_CORNERS",
    "PEAK_MAX_JOINTS",
    "SEARCH_MARGIN",
    "LambdaBound",
    "covers_text",
    "error_sentence",
    "lambda_bound",
    "steady_bound",
]

#: Factor on the sampled max |λ_i| (the samples are a finite draw of the set).
DEFAULT_MARGIN = 1.1
#: Joints up to which :func:`lambda_bound` computes the peak bound by default.
PEAK_MAX_JOINTS = 3


@dataclass(frozen=True)
class LambdaBound:
    """Certified joint-error bounds from λ = M⁻¹(h − ĥ).

    Attributes:
        per_joint_steady: max over the set of |e_ss,i| holding still [rad].
        per_joint_peak: max_t |e_i(t)| for any |λ_i| ≤ λ̄_i from x(0) = 0 [rad] (NaN: no
            vertices given or the LMI had no solution).
        lambda_max: λ̄, the sampled max |λ_i| times ``margin`` [rad/s²].
        n_samples: Samples behind λ̄ (parameter draws × states).
        method: How each bound was computed.
        margin: The factor on the sampled λ range.
        steady_friction: How much Coulomb friction widens ``per_joint_steady`` over the
            friction-free |K_p⁻¹M̂⁻¹Δg| at the same pose [rad].
        worst_q: Configuration where each joint's steady bound is reached, (n, nq) [rad].
        n_corners: Parameter-box corners enumerated per state.
        alpha: α of the invariant ellipsoid [1/s] (NaN without one).
        covers: The set the steady bound covers (rest poses, parameters, friction).
        checked_max: Largest per-joint value at the fresh check states [rad] (≤ the bound).
    """

    per_joint_steady: np.ndarray
    per_joint_peak: np.ndarray
    lambda_max: np.ndarray
    n_samples: int
    method: str
    margin: float
    steady_friction: np.ndarray
    worst_q: np.ndarray
    n_corners: int
    alpha: float = float("nan")
    covers: str = ""
    checked_max: np.ndarray | None = None

    @property
    def steady(self) -> float:
        """Largest per-joint steady bound [rad]."""
        return float(np.max(self.per_joint_steady))

    @property
    def peak(self) -> float:
        """Largest per-joint peak bound [rad]."""
        return float(np.max(self.per_joint_peak))

    def to_dict(self) -> dict:
        """The ``lambda_bound`` block of design.json."""

        def fin(a):
            return [float(x) if np.isfinite(x) else None for x in np.ravel(a)]

        return {
            "per_joint_steady_rad": fin(self.per_joint_steady),
            "per_joint_peak_rad": fin(self.per_joint_peak),
            "lambda_max_rad_s2": fin(self.lambda_max),
            "steady_friction_rad": fin(self.steady_friction),
            "worst_q_rad": np.asarray(self.worst_q).tolist(),
            "n_samples": int(self.n_samples),
            "n_corners": int(self.n_corners),
            "margin": self.margin,
            "alpha": self.alpha if np.isfinite(self.alpha) else None,
            "method": self.method,
            "covers": self.covers,
            "checked_max_rad": None if self.checked_max is None else fin(self.checked_max),
        }

    @classmethod
    def from_dict(cls, d: dict) -> LambdaBound:
        """The bound back from the ``lambda_bound`` block of design.json (None → NaN)."""

        def arr(key):
            return np.array([np.nan if x is None else x for x in d.get(key) or []], float)

        n = len(d["per_joint_steady_rad"])
        return cls(
            per_joint_steady=arr("per_joint_steady_rad"),
            per_joint_peak=arr("per_joint_peak_rad") if d.get("per_joint_peak_rad") else
            np.full(n, np.nan),
            lambda_max=arr("lambda_max_rad_s2"),
            n_samples=int(d.get("n_samples", 0)),
            method=str(d.get("method", "")),
            margin=float(d.get("margin", 1.0)),
            steady_friction=arr("steady_friction_rad"),
            worst_q=np.asarray(d.get("worst_q_rad") or np.zeros((n, 0)), float),
            n_corners=int(d.get("n_corners", 0)),
            alpha=np.nan if d.get("alpha") is None else float(d["alpha"]),
            covers=str(d.get("covers", "")),
            checked_max=None if d.get("checked_max_rad") is None else arr("checked_max_rad"),
        )  # fmt: skip


def lambda_bound(
    robot,
    spec,
    K,
    samples,
    *,
    vertices=(),
    margin: float = DEFAULT_MARGIN,
    k_sigma: float = 3.0,
    n_states: int = DEFAULT_STATES,
    seed: int = 0,
    peak: bool | None = None,
) -> LambdaBound:
    """Steady and peak joint-error bounds of gain K from λ (see the module docstring).

    Args:
        robot, spec: Identified model and its uncertainty (every declared parameter).
        K: Gain (n, 2n), u = −Kx.
        samples: :class:`~rbctrl.uncertainty.sampling.ErrorModelSamples` over the state box
            and the parameters (their λ gives λ̄).
        vertices: Vertices (``A``, ``B``) of the set for the peak bound (none: NaN).
        margin: Factor on the sampled max |λ_i|. k_sigma: Half-width of a normal's ξ box.
        n_states: Random states of the steady search. seed: Of the draws.
        peak: Compute the peak bound (one SDP per α, seconds each at 6–7 joints); None:
            only up to :data:`PEAK_MAX_JOINTS` joints.
    """
    K = np.asarray(K, dtype=float)
    n = robot.nv
    if K.shape != (n, 2 * n) or not np.all(np.isfinite(K)):
        raise InvalidInputError(f"K must be finite, shape ({n}, {2 * n})", value=K)
    if not margin >= 1.0:
        raise InvalidInputError(f"margin must be ≥ 1, got {margin}", value=margin)
    peak_on = n <= PEAK_MAX_JOINTS if peak is None else bool(peak)
    lam_max = margin * np.abs(samples.lam).max(axis=0)
    steady, fr, qs, n_corners, info = steady_bound(
        robot, spec, K, k_sigma=k_sigma, n_states=n_states, seed=seed
    )
    Bl = np.vstack([np.zeros((n, n)), np.eye(n)])
    peak, alpha = np.full(n, np.nan), float("nan")
    if peak_on and len(vertices):
        systems = [(v.A - v.B @ K, Bl) for v in vertices]
        weights = np.maximum(steady, 1e-2 * steady.max()) if steady.max() > 0 else None
        peak, alpha = peak_bound(systems, lam_max, normalise=weights)
        how = (
            f"invariant ellipsoid (Boyd et al. 1994 §6.1.3) over {len(vertices)} vertices, "
            f"|lambda_i| <= {margin:g} x sampled max"
        )
    else:
        how = "not computed" + ("" if len(vertices) else " (no vertices)")
    method = (
        f"steady: K_p^-1 Mhat^-1 (g - ghat) with the friction rest set, at {n_corners} "
        f"parameter-box corners and the draws, max over {n_states} states + a local search "
        f"from the {DEFAULT_STARTS} best per joint, then {DEFAULT_CHECK} fresh states "
        f"({info['n_evaluated']} states evaluated), x (1 + {SEARCH_MARGIN:g}); peak: {how}"
    )
    return LambdaBound(
        steady, peak, lam_max, len(samples.lam), method, float(margin), fr, qs, n_corners,
        alpha, covers_text(robot, spec, k_sigma, n_corners), info["checked_max"],
    )  # fmt: skip


def error_sentence(bound: LambdaBound, gamma: float | None = None, w_peak=None) -> str:
    """ "joint error ≤ X rad from the model mismatch (λ) [over the set covered], ≤ Y from the
    disturbance (w)".

    Y is ``w_peak`` [rad] if given (a joint-error bound of the w channel); else only the
    energy gain γ bounds w's effect, and the sentence says so. The steady value is the
    largest a search found over the set it names, times 1 + ``SEARCH_MARGIN``
    (:func:`~rbctrl.certify.lambda_steady.steady_bound`), and the sentence says that too.
    """
    x = f"{bound.steady:.3g} rad at rest"
    if np.isfinite(bound.peak):
        x += f" ({bound.peak:.3g} rad peak in motion)"
    head = f"joint error <= {x} from the model mismatch (lambda)"
    if bound.covers:
        head += (
            f" (the largest found by a search, with a {100 * SEARCH_MARGIN:g} % margin, over "
            f"{bound.covers})"
        )
    if w_peak is not None:
        return f"{head}; <= {float(np.max(w_peak)):.3g} rad from the disturbance (w)"
    if gamma is not None:
        return (
            f"{head}; from the disturbance (w) only the energy gain ||z||_2 <= {gamma:.4g} "
            "||w||_2 (no joint-error bound in rad)"
        )
    return f"{head}; the disturbance (w) is not bounded here"
