"""Validation of arrays at the public boundary, before they reach Pinocchio's C++ code."""

from __future__ import annotations

import numpy as np

from rbctrl.errors import InvalidInputError

__all__ = ["as_matrix", "as_vector", "finite_scalar"]


def as_vector(value, size: int, name: str) -> np.ndarray:
    """``value`` as a finite float64 vector of shape (size,).

    Raises:
        InvalidInputError: Wrong shape, non-numeric, NaN or infinite entries.
    """
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"{name} must be numeric, got {value!r}", name=name) from exc
    if arr.ndim == 0 and size == 1:
        arr = arr.reshape(1)
    if arr.shape != (size,):
        raise InvalidInputError(
            f"{name} must have shape ({size},), got {arr.shape}", name=name, value=arr.shape
        )
    if not np.all(np.isfinite(arr)):
        raise InvalidInputError(f"{name} has non-finite entries: {arr}", name=name, value=arr)
    return arr


def as_matrix(value, shape: tuple[int, ...], name: str) -> np.ndarray:
    """``value`` as a finite float64 array of the given shape (-1 = any length)."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"{name} must be numeric", name=name) from exc
    ok = arr.ndim == len(shape) and all(s in (-1, a) for s, a in zip(shape, arr.shape))
    if not ok:
        raise InvalidInputError(
            f"{name} must have shape {shape}, got {arr.shape}", name=name, value=arr.shape
        )
    if not np.all(np.isfinite(arr)):
        raise InvalidInputError(f"{name} has non-finite entries", name=name)
    return arr


def finite_scalar(value, name: str, *, low=None, high=None, strict_low: bool = False) -> float:
    """``value`` as a finite float, optionally within [low, high] (or (low, high])."""
    try:
        x = float(value)
    except (TypeError, ValueError) as exc:
        raise InvalidInputError(f"{name} must be a number, got {value!r}", name=name) from exc
    if not np.isfinite(x):
        raise InvalidInputError(f"{name} must be finite, got {x}", name=name, value=x)
    if low is not None and (x <= low if strict_low else x < low):
        op = ">" if strict_low else "≥"
        raise InvalidInputError(f"{name} must be {op} {low}, got {x}", name=name, value=x)
    if high is not None and x > high:
        raise InvalidInputError(f"{name} must be ≤ {high}, got {x}", name=name, value=x)
    return x
