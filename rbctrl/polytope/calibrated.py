"""The hybrid set a design uses, shaped and scaled on independent draws (issue 19).

Three batches of independent (parameter draw, state) pairs, each with its own seed, apart
from the build, fresh-plant and coverage draws: :data:`SHAPE_DRAWS` give the set's box
directions and residual (:func:`shaped_hybrid`; the build samples cross N draws with S
shared states, which skews the box and swells the residual), :data:`CALIBRATION_DRAWS`
scale it to hold :data:`CALIBRATION_SHARE` of them (:func:`calibrate`), and the coverage is
then measured on further draws (:func:`rbctrl.certify.checks.set_coverage`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from rbctrl.errors import PolytopeError
from rbctrl.polytope.hybrid import BOX_PART, HybridFrame, HybridSet, assemble, hybrid_set
from rbctrl.uncertainty.paired import paired_error_models

__all__ = [
    "CALIBRATION_DRAWS",
    "CALIBRATION_SHARE",
    "SHAPE_DRAWS",
    "PairedModels",
    "calibrate",
    "calibrated_from",
    "calibrated_hybrid",
    "calibration_points",
    "shaped_hybrid",
]

#: Independent draws that calibrate the scale of a ``"hybrid"`` set (full, quick: the same,
#: 5 000 left 2–3 draws outside and quick coverages of 99.81–99.89 % on 6 joints), and the
#: share of them it must hold (its coverage is then measured on further draws).
CALIBRATION_DRAWS = {"full": 20_000, "quick": 20_000}
CALIBRATION_SHARE = 0.9995
#: Independent draws whose principal directions and residual shape the set (shaped on the
#: build samples instead, γ / worst plant was 1.80–2.39 on the corpus arms that missed 1.5;
#: benchmarks/certset.py measures it).
SHAPE_DRAWS = 20_000
#: Seed offsets of the calibration and shape draws.
_CALIBRATION_SEED = 4_000_037
_SHAPE_SEED = 5_000_011


def calibration_points(robot, spec, *, seed: int = 0, count: int = 20_000) -> np.ndarray:
    """``count`` independent (parameter draw, state) pairs as points p = [vec η; vec φ]
    (those of :func:`rbctrl.certify.samples.independent_models`, seed apart from every other
    draw, computed pair by pair by :func:`rbctrl.uncertainty.paired.paired_error_models`)."""
    eta, phi = paired_error_models(robot, spec, int(count), int(seed) + _CALIBRATION_SEED)
    return np.concatenate([eta.reshape(len(eta), -1), phi.reshape(len(phi), -1)], axis=1)


@dataclass(frozen=True)
class PairedModels:
    """η, φ of independent (draw, state) pairs, shape (P, n, n) each: what
    :func:`rbctrl.polytope.hybrid.hybrid_set` shapes a set on."""

    eta: np.ndarray
    phi: np.ndarray


def shaped_hybrid(robot, spec, *, seed: int = 0, count: int = SHAPE_DRAWS) -> HybridSet:
    """The uncalibrated hybrid set shaped on ``count`` independent pairs (seed apart from
    every other draw): its box directions and residual come from draws that share no state,
    not from the build samples' N × S grid."""
    eta, phi = paired_error_models(robot, spec, int(count), int(seed) + _SHAPE_SEED)
    return hybrid_set(PairedModels(eta, phi))


def calibrated_hybrid(robot, spec, *, seed: int = 0, quick: bool = False) -> HybridSet:
    """:func:`shaped_hybrid` scaled by :func:`calibrate` to hold :data:`CALIBRATION_SHARE` of
    :data:`CALIBRATION_DRAWS` further independent pairs; its description says both.

    This is the set ``"auto"`` gives from three joints, and ``"hybrid"`` always."""
    uset = shaped_hybrid(robot, spec, seed=seed)
    count = CALIBRATION_DRAWS["quick" if quick else "full"]
    return calibrated_from(uset, calibration_points(robot, spec, seed=seed, count=count))


def calibrated_from(uset: HybridSet, points: np.ndarray) -> HybridSet:
    """The shaped set ``uset`` calibrated on ``points`` (:func:`calibration_points`), its
    description naming both batches: the last step of :func:`calibrated_hybrid`, for a
    caller that drew the two batches itself (e.g. beside other work)."""
    out = calibrate(uset, points)
    desc = f"{out.description}; shaped on {SHAPE_DRAWS} further ones"
    return HybridSet(**{**out.__dict__, "description": desc, "calibrated": True})


def calibrate(
    uset: HybridSet,
    points: np.ndarray,
    share: float = CALIBRATION_SHARE,
    *,
    box_part: float = BOX_PART,
) -> HybridSet:
    """``uset`` with its box and its residual scaled apart so that ``share`` of ``points``
    lie inside.

    ``points`` (shape (P, 2n²)) must be independent of the build samples and of the draws
    on which the coverage is then measured. The box is scaled to the
    1 − ``box_part``·(1 − share) quantile of the points' box gauge, then the residual radius
    to the smallest value at which ``share`` of the points lie inside both (off-subspace
    points count as outside). Either may shrink below the build samples' extent (the build
    samples cross S shared states with N draws, so their box is both too small in the
    state-driven directions and too large in the residual): what the set holds is then the
    calibrated share, and the coverage is measured on further independent draws.
    """
    if not 0.0 < share < 1.0:
        raise PolytopeError(f"share must be in (0, 1), got {share}", value=share)
    f = uset.frame
    z = (np.asarray(points, dtype=float)[:, f.idx] - f.mean) / f.scale
    t = z @ f.basis
    g_res, off = f.residual_gauge(z - t @ f.basis.T - f.res_center)
    ok = off <= 1e-9 * (1.0 + len(f.half) + f.res_basis.shape[1])
    gb = np.where(ok, np.max(np.abs(t - f.t0) / f.half, axis=1) / f.sigma, np.inf)
    gr = np.where(ok, g_res / f.sigma, np.inf)
    P = len(gb)
    need = int(np.ceil(share * P))
    if not 0.0 < box_part < 1.0:
        raise PolytopeError(f"box_part must be in (0, 1), got {box_part}", value=box_part)
    k = min(P - 1, int(np.ceil((1 - box_part * (1 - share)) * P)) - 1)
    sb = float(np.sort(gb)[k])
    inner = np.sort(gr[gb <= sb])
    if len(inner) < need or not np.isfinite(inner[need - 1]):
        raise PolytopeError("the calibration points leave the set's subspace", value=share)
    sr = float(inner[need - 1])
    frame = HybridFrame(
        **{
            **f.__dict__,
            "half": f.half * sb * (1.0 + 1e-9),
            "res_basis": f.res_basis * sr * (1.0 + 1e-9),
            "block": None if f.block is None else f.block * sr * (1.0 + 1e-9),
        }
    )
    out = assemble(frame, uset.n, uset.residual_method, uset.explained)
    desc = (
        f"{out.description}, calibrated (box x{sb:.4g}, residual x{sr:.4g}) to hold "
        f"{100 * share:g} % of {P} independent draws"
    )
    return HybridSet(**{**out.__dict__, "description": desc, "calibrated": True})
