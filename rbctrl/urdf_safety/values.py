"""Numeric and physical values of an untrusted URDF: finite numbers, inertias, axes, limits.

Every number is read from its attribute text with a strict decimal grammar, so ``nan``,
``inf`` and overflowing literals are refused before :func:`float` could accept them; each
refusal is a :class:`~rbctrl.errors.UrdfValueError` naming the element and the value.

Inertia. For a given ``<inertial>`` with mass :math:`m > 0` the rotational inertia
:math:`J` (about the COM) must be physically realisable by a mass density: :math:`J` is
positive semi-definite and its principal moments satisfy the triangle inequality
:math:`\\lambda_i + \\lambda_j \\ge \\lambda_k`, equivalently
:math:`\\Sigma = \\tfrac12 \\operatorname{tr}(J) I - J \\succeq 0` (Wensing, Kim & Slotine
(2017), "Linear matrix inequalities for physically consistent inertial parameter
identification"). Both tests allow a violation of :data:`INERTIA_RTOL` ·
:math:`\\operatorname{tr}(J)`, which absorbs the rounding of URDF decimals printed with
6-7 significant digits. Measured margins (smallest :math:`\\min_k(\\lambda_i+\\lambda_j-
\\lambda_k)/\\operatorname{tr}J`): panda ``panda_link2`` 2.8e-5, ur5 6.6e-3, z1 1.3e-2,
kinova 3.6e-2, so100 3.7e-2, xarm7 6.8e-2, so no required arm comes near the tolerance.
A point mass (:math:`J = 0`) is valid. ``mass = 0`` with :math:`J = 0` is the xacro idiom
for "no inertia" (ur5 ``tool0``, panda ``panda_link8``) and is accepted like a missing
``<inertial>``; ``mass = 0`` with :math:`J \\ne 0` is refused.
"""

from __future__ import annotations

import math
import re
import xml.etree.ElementTree as ET

import numpy as np

from rbctrl.errors import UrdfValueError

__all__ = [
    "AXIS_MIN_NORM",
    "INERTIA_RTOL",
    "check_axis",
    "check_inertia",
    "dynamics_values",
    "inertia_verdict",
    "limit_values",
    "number_attr",
    "parse_number",
    "require_ascii",
    "require_nonneg",
    "vector_attr",
]

#: Relative tolerance on the PSD and triangle tests of the inertia, times tr(J).
INERTIA_RTOL = 1e-6
#: Joint axes with a Euclidean norm below this are "zero" [-].
AXIS_MIN_NORM = 1e-12

_FLOAT = re.compile(r"[+-]?(?:[0-9]+\.?[0-9]*|\.[0-9]+)(?:[eE][+-]?[0-9]+)?")
#: What urdfdom's ``strToDouble`` and its vector split (on ``" "`` only) read the same way:
#: printable ASCII; anything else (NBSP, full-width digits, tab, newline) is refused.
_PRINTABLE_ASCII = re.compile(r"[\x20-\x7e]*")
_NONFINITE = re.compile(r"[+-]?(?:nan|inf|infinity)", re.IGNORECASE)


def parse_number(text: str, where: str, attr: str) -> float:
    """Finite float of the decimal literal ``text`` of attribute ``attr`` of ``where``.

    Leading ASCII spaces are skipped (as urdfdom's stream read does); a trailing space makes
    urdfdom drop the element, so it is refused, like every non-ASCII or control character.
    """
    require_ascii(text, where, attr)
    if text != text.rstrip():
        raise UrdfValueError(
            f"{where}: {attr}={text!r} ends with a space (urdfdom would not read it)",
            element=where,
            value=text,
        )
    s = text.lstrip(" ")
    if _NONFINITE.fullmatch(s):
        raise UrdfValueError(f"{where}: {attr}={text!r} is not finite", element=where, value=s)
    if not _FLOAT.fullmatch(s):
        raise UrdfValueError(f"{where}: {attr}={text!r} is not a number", element=where, value=s)
    value = float(s)
    if not math.isfinite(value):
        raise UrdfValueError(f"{where}: {attr}={text!r} overflows", element=where, value=s)
    return value


def number_attr(elem: ET.Element | None, attr: str, where: str, default: float | None = None):
    """Finite float of ``elem[attr]``; ``default`` if absent (absent and no default raises).

    A missing element (``elem is None``) always gives ``default``, even when it is None.
    """
    text = None if elem is None else elem.get(attr)
    if text is None:
        if default is None and elem is not None:
            raise UrdfValueError(f"{where}: missing attribute {attr!r}", element=where)
        return default
    return parse_number(text, where, attr)


def vector_attr(elem: ET.Element | None, attr: str, where: str, n: int = 3, default=None) -> tuple:
    """``n`` finite floats of the space-separated ``elem[attr]``; ``default`` if absent."""
    text = None if elem is None else elem.get(attr)
    if text is None:
        if default is None:
            raise UrdfValueError(f"{where}: missing attribute {attr!r}", element=where)
        return tuple(default)
    require_ascii(text, where, attr)
    parts = [p for p in text.split(" ") if p]  # urdfdom splits on " " only
    if len(parts) != n:
        raise UrdfValueError(
            f"{where}: {attr}={text!r} must have {n} numbers", element=where, value=text
        )
    return tuple(parse_number(p, where, attr) for p in parts)


def require_ascii(text: str, where: str, attr: str) -> None:
    """Refuse an attribute value with a character outside printable ASCII (urdfdom's view)."""
    if not _PRINTABLE_ASCII.fullmatch(text):
        bad = next(c for c in text if not _PRINTABLE_ASCII.fullmatch(c))
        raise UrdfValueError(
            f"{where}: {attr}={text!r} contains the character U+{ord(bad):04X} "
            f"(only printable ASCII is read the same way by urdfdom)",
            element=where,
            value=text,
        )


def require_nonneg(value: float | None, where: str, attr: str) -> None:
    """Refuse a negative ``value`` (None, for an absent attribute, passes)."""
    if value is not None and value < 0:
        raise UrdfValueError(f"{where}: {attr}={value} must be >= 0", element=where, value=value)


def check_axis(axis: tuple[float, float, float], kind: str, where: str) -> None:
    """Refuse a movable joint whose axis has norm :math:`\\|a\\|_2 <` :data:`AXIS_MIN_NORM`."""
    if kind != "fixed" and math.hypot(*axis) < AXIS_MIN_NORM:
        raise UrdfValueError(f"{where}: axis {axis} is zero", element=where, value=axis)


def limit_values(
    limit: ET.Element | None, kind: str, where: str
) -> tuple[float | None, float | None, float | None, float | None]:
    """``(lower, upper, effort, velocity)`` of a joint's ``<limit>`` (or None when absent).

    ``effort`` [N·m] or [N] and ``velocity`` [rad/s] or [m/s] must be >= 0. For revolute and
    prismatic joints a missing bound defaults to 0 as in urdfdom and ``lower < upper`` is
    required; the bounds are None for other joints and when neither is given.
    """
    lwhere = f"{where} <limit>"
    lower = number_attr(limit, "lower", lwhere, math.nan)
    upper = number_attr(limit, "upper", lwhere, math.nan)
    effort, velocity = number_attr(limit, "effort", lwhere), number_attr(limit, "velocity", lwhere)
    require_nonneg(effort, lwhere, "effort")
    require_nonneg(velocity, lwhere, "velocity")
    if kind in ("revolute", "prismatic") and not (math.isnan(lower) and math.isnan(upper)):
        # urdfdom defaults a missing bound to 0
        lower, upper = np.nan_to_num([lower, upper]).tolist()
        if not lower < upper:
            raise UrdfValueError(
                f"{lwhere}: lower={lower} must be < upper={upper}",
                element=lwhere,
                value=(lower, upper),
            )
    else:
        lower = upper = None
    return lower, upper, effort, velocity


def dynamics_values(dynamics: ET.Element | None, where: str) -> tuple[float, float]:
    """``(damping, friction)`` of a joint's ``<dynamics>``, each >= 0 and 0 when absent.

    Damping in [N·m·s/rad] or [N·s/m], Coulomb friction in [N·m] or [N].
    """
    dwhere = f"{where} <dynamics>"
    damping = number_attr(dynamics, "damping", dwhere, 0.0)
    friction = number_attr(dynamics, "friction", dwhere, 0.0)
    require_nonneg(damping, dwhere, "damping")
    require_nonneg(friction, dwhere, "friction")
    return damping, friction


def check_inertia(where: str, mass: float, six: tuple) -> None:
    """Mass > 0 and J PSD with the triangle inequality (module doc), or m = 0 with J = 0.

    Args:
        where: element named in the error, e.g. ``"link 'l1' <inertial>"``.
        mass: [kg].
        six: (ixx, ixy, ixz, iyy, iyz, izz) about the COM [kg·m²].
    """
    if mass <= 0 and not (mass == 0 and not any(six)):
        raise UrdfValueError(
            f"{where}: mass={mass} [kg] must be > 0 (or 0 with zero inertia)",
            element=where,
            value=mass,
        )
    ixx, ixy, ixz, iyy, iyz, izz = six
    if min(ixx, iyy, izz) < 0:  # Pinocchio refuses a negative diagonal at any size
        raise UrdfValueError(
            f"{where}: inertia is not positive semi-definite: a diagonal moment is negative "
            f"(ixx={ixx}, iyy={iyy}, izz={izz}) [kg·m²]",
            element=where,
            value=six,
        )
    J = np.array([[ixx, ixy, ixz], [ixy, iyy, iyz], [ixz, iyz, izz]])
    lam = np.linalg.eigvalsh(J)
    trace = float(lam.sum())
    tol = INERTIA_RTOL * abs(trace)
    if lam[0] < -tol:
        raise UrdfValueError(
            f"{where}: inertia is not positive semi-definite, eigenvalues {lam.tolist()} [kg·m²]",
            element=where,
            value=six,
        )
    if 0.5 * trace - lam[2] < -tol:  # Σ = tr(J)/2·I − J ⪰ 0
        raise UrdfValueError(
            f"{where}: principal moments {lam.tolist()} [kg·m²] violate the triangle "
            f"inequality λ1 + λ2 >= λ3",
            element=where,
            value=six,
        )


def inertia_verdict(
    where: str, mass: float, six: tuple, *, welded: bool, defer: bool
) -> tuple[str | None, str | None]:
    """:func:`check_inertia`, except where the inertia need not enter the dynamics.

    Returns ``(problem, warning)``: both None when the inertia passes. A link ``welded`` to
    the world (never part of the dynamics) gets a ``warning``; with ``defer`` a failing link
    gets a ``problem`` for the loader to judge on its composite body. A negative mass, and
    any failure otherwise, raises.
    """
    try:
        check_inertia(where, mass, six)
    except UrdfValueError as exc:
        if mass < 0 or not (welded or defer):
            raise
        if welded:
            link = where.split(" <", 1)[0]
            return None, (
                f"{exc}; accepted: {link} is welded to the world, so its inertia plays no part "
                "in the dynamics"
            )
        return str(exc), None
    return None, None
