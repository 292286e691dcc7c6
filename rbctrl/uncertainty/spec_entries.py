"""One ``[parameters]`` entry of an uncertainty TOML → its :class:`UncertainParameter` s.

Accepted entries (units: the parameter's own, see :mod:`rbctrl.uncertainty.spec`)::

    "link1.mass"      = 0.5                                 # σ [%], normal (Eq. 15)
    "link1.mass"      = { sigma_percent = 0.5, mean = 0.25 } # mean checked against the URDF
    "link1.mass"      = { range_percent = [-5, 5] }         # uniform, relative to the mean
    "link1.mass"      = { range = [0.24, 0.26] }            # uniform [kg]
    "joint1.damping"  = { range = [0.0, 0.5] }              # uniform [N·m·s/rad]
    "link1.com"       = { range = [-0.01, 0.01] }           # offset on each axis [m]
    "link1.com"       = { range = [[-0.01, 0.01], [0, 0], [-0.02, 0.02]] }
    "link1.com"       = { sigma = 0.005 }                   # normal offset [m] (or 3 values)
    "link1.inertia"   = { sigma_percent = 5 }               # principal second moments
    "link1.inertia"   = { range_percent = [-10, 10] }

A ``<link>.com`` entry expands to ``com_x``, ``com_y``, ``com_z`` (axes with no spread are
left out), a ``<link>.inertia`` entry to ``inertia_1`` … ``inertia_3`` (moments that are
zero, as for a point mass, are left out). Masses and moments stay positive: a uniform
range must have lo > 0, and a relative normal of a mass or moment must have
σ < :data:`MAX_POSITIVE_SIGMA_PERCENT` (ξ < −100/σ would be needed for a sign change).
"""

from __future__ import annotations

import math

import numpy as np

from rbctrl.errors import UncertaintyError
from rbctrl.uncertainty.parameter import UncertainParameter, _check_sigma

__all__ = ["MAX_POSITIVE_SIGMA_PERCENT", "parse_parameter", "plausible_reach"]

#: Largest relative normal σ [%] accepted for a mass or a principal moment (ξ = −5 keeps
#: the value positive; a Latin Hypercube of 10⁶ draws reaches ξ ≈ −4.9).
MAX_POSITIVE_SIGMA_PERCENT = 20.0
_SCALAR_KEYS = {"mean", "sigma_percent", "range", "range_percent"}
_COM_KEYS = {"range", "sigma"}
_INERTIA_KEYS = {"sigma_percent", "range_percent"}


def plausible_reach(robot) -> float:
    """Σ of the joint offsets and of the tip frame's offset: the arm's total reach [m]."""
    model = robot.model
    total = sum(
        float(np.linalg.norm(model.jointPlacements[j].translation)) for j in range(1, model.njoints)
    )
    return total + float(np.linalg.norm(model.frames[robot.tip_id].placement.translation))


def _keys(name: str, entry: dict, allowed: set[str], source: str) -> None:
    bad = sorted(set(entry) - allowed)
    if bad:
        raise UncertaintyError(
            f"{source}: {name}: unknown key {bad[0]!r}; valid keys: {', '.join(sorted(allowed))}",
            element=name,
            value=bad[0],
        )


def _pair(name: str, value, source: str) -> tuple[float, float]:
    try:
        lo, hi = (float(x) for x in value)
    except (TypeError, ValueError) as exc:
        raise UncertaintyError(
            f"{source}: {name}: a range must be [lo, hi], got {value!r}", element=name, value=value
        ) from exc
    if not (math.isfinite(lo) and math.isfinite(hi)) or lo > hi:
        raise UncertaintyError(
            f"{source}: {name}: range must be finite with lo <= hi, got [{lo}, {hi}]",
            element=name,
            value=[lo, hi],
        )
    return lo, hi


def _one_of(name: str, entry: dict, keys: tuple[str, ...], source: str) -> str:
    given = [k for k in keys if k in entry]
    if len(given) != 1:
        raise UncertaintyError(
            f"{source}: {name}: give exactly one of {', '.join(keys)}", element=name, value=given
        )
    return given[0]


def _scalar(name: str, kind: str, mean: float, entry, source: str) -> UncertainParameter:
    entry = entry if isinstance(entry, dict) else {"sigma_percent": entry}
    _keys(name, entry, _SCALAR_KEYS, source)
    if "mean" in entry and not np.isclose(float(entry["mean"]), mean, rtol=1e-6):
        raise UncertaintyError(
            f"{name}: mean {entry['mean']} in {source} differs from the URDF's {mean}",
            element=name,
            value=entry["mean"],
        )
    how = _one_of(name, entry, ("sigma_percent", "range", "range_percent"), source)
    positive = kind == "mass"
    if how == "sigma_percent":
        sigma = _check_sigma(name, entry["sigma_percent"])
        return UncertainParameter(name, mean, sigma)
    lo, hi = _pair(name, entry[how], source)
    if how == "range_percent":
        if mean == 0.0:
            raise UncertaintyError(
                f"{source}: {name}: the URDF value is 0, give an absolute range = [lo, hi]",
                element=name,
                value=entry[how],
            )
        lo, hi = mean * (1 + lo / 100), mean * (1 + hi / 100)
    if (positive and lo <= 0.0) or lo < 0.0:
        raise UncertaintyError(
            f"{source}: {name}: the range must stay {'positive' if positive else 'non-negative'}"
            f", got [{lo:.6g}, {hi:.6g}]",
            element=name,
            value=[lo, hi],
        )
    return UncertainParameter(name, mean, math.nan, "uniform", (lo, hi))


def _com(robot, name: str, entry, source: str) -> list[UncertainParameter]:
    if not isinstance(entry, dict):
        raise UncertaintyError(
            f"{source}: {name}: give {{ range = … }} or {{ sigma = … }}", element=name
        )
    _keys(name, entry, _COM_KEYS, source)
    how = _one_of(name, entry, ("range", "sigma"), source)
    out = []
    if how == "range":
        rng = np.asarray(entry["range"], dtype=object)
        rows = [entry["range"]] * 3 if rng.ndim == 1 else list(entry["range"])
        if len(rows) != 3:
            raise UncertaintyError(f"{source}: {name}: range needs 3 [lo, hi] rows", element=name)
        pairs = [_pair(f"{name}[{i}]", r, source) for i, r in enumerate(rows)]
        far = float(np.linalg.norm([max(abs(lo), abs(hi)) for lo, hi in pairs]))
        for axis, (lo, hi) in zip("xyz", pairs):
            if hi > lo:
                out.append(UncertainParameter(f"{name}_{axis}", 0.0, math.nan, "uniform", (lo, hi)))
    else:
        sig = np.broadcast_to(np.asarray(entry["sigma"], dtype=float), (3,))
        if not np.all(np.isfinite(sig)) or np.any(sig < 0):
            raise UncertaintyError(
                f"{source}: {name}: sigma must be ≥ 0 [m]", element=name, value=sig.tolist()
            )
        far = 3.0 * float(np.linalg.norm(sig))
        for axis, s in zip("xyz", sig):
            if s > 0:
                out.append(UncertainParameter(f"{name}_{axis}", 0.0, math.nan, sigma=float(s)))
    reach = plausible_reach(robot)
    if far > reach:
        raise UncertaintyError(
            f"{source}: {name}: COM offset up to {far:.3g} m exceeds the arm's reach {reach:.3g} m",
            element=name,
            value=far,
        )
    return out


def _inertia(robot, link: str, name: str, entry, source: str) -> list[UncertainParameter]:
    from rbctrl.uncertainty.inertia_sampling import principal_moments

    entry = entry if isinstance(entry, dict) else {"sigma_percent": entry}
    _keys(name, entry, _INERTIA_KEYS, source)
    how = _one_of(name, entry, ("sigma_percent", "range_percent"), source)
    lp = next(lp for lp in robot.links if lp.link == link)
    moments, _ = principal_moments(lp.pi)
    out = []
    if how == "sigma_percent":
        sigma = _check_sigma(name, entry["sigma_percent"])
        if sigma >= MAX_POSITIVE_SIGMA_PERCENT:
            raise UncertaintyError(
                f"{source}: {name}: a normal σ of {sigma} % may give a negative moment; use "
                f"σ < {MAX_POSITIVE_SIGMA_PERCENT} % or range_percent",
                element=name,
                value=sigma,
            )
        for k, w in enumerate(moments, 1):
            if w > 0:
                out.append(UncertainParameter(f"{name}_{k}", float(w), sigma))
        return out
    lo, hi = _pair(name, entry["range_percent"], source)
    if lo <= -100.0:
        raise UncertaintyError(
            f"{source}: {name}: range_percent must stay above -100, got [{lo}, {hi}]",
            element=name,
            value=[lo, hi],
        )
    for k, w in enumerate(moments, 1):
        if w > 0:
            b = (float(w) * (1 + lo / 100), float(w) * (1 + hi / 100))
            out.append(UncertainParameter(f"{name}_{k}", float(w), math.nan, "uniform", b))
    return out


def parse_parameter(robot, valid: dict[str, float], name: str, entry, source: str):
    """The parameters of one ``[parameters]`` entry ``name = entry`` (list, ≥ 0 items).

    Args:
        robot: The identified model.
        valid: Scalar parameter names → URDF means (:func:`valid_parameter_names`).
        name: ``"<link>.mass"``, ``"<joint>.damping"``, ``"<link>.com"`` ….
        entry: The TOML value (a number is σ [%]).
        source: File name for the messages.

    Raises:
        UncertaintyError: Unknown name or key, bad σ or range, a COM offset beyond the
            arm's reach, a mass or moment that could become non-positive.
    """
    links = [lp.link for lp in robot.links]
    target, _, kind = name.rpartition(".")
    if kind == "com" and target in links:
        return _com(robot, name, entry, source)
    if kind == "inertia" and target in links:
        return _inertia(robot, target, name, entry, source)
    if name not in valid:
        names = list(valid) + [f"{link}.{k}" for link in links for k in ("com", "inertia")]
        raise UncertaintyError(
            f"unknown uncertain parameter {name!r}; valid names: {', '.join(names)}",
            element=name,
            value=name,
        )
    return [_scalar(name, kind, valid[name], entry, source)]
