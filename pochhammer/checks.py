"""Argument checks shared by ``pochhammer``, ``signals`` and ``dem`` (public).

Every check raises :class:`ValueError` whose message names the parameter, the value it
got and what is allowed, so that a caller (the CLI among them) can show it as one line.
The libraries above the tracer use these checks rather than private ones of their own,
so that one rule is written once.

Examples
--------
>>> from pochhammer.checks import require_positive
>>> require_positive("radius", 5.1e-3)
0.0051
>>> require_positive("radius", -1.0)
Traceback (most recent call last):
...
ValueError: radius=-1.0 must be > 0
"""

from __future__ import annotations

import math

import numpy as np

__all__ = ["require_positive", "require_finite", "require_in_open_interval", "as_float_array"]


def require_finite(name: str, value) -> float:
    """Return ``value`` as a float, or raise if it is not a finite real number."""
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"{name}={value!r} must be a finite real number") from None
    if not math.isfinite(v):
        raise ValueError(f"{name}={value!r} must be a finite real number")
    return v


def require_positive(name: str, value) -> float:
    """Return ``value`` as a float, or raise unless it is finite and > 0."""
    v = require_finite(name, value)
    if v <= 0.0:
        raise ValueError(f"{name}={value!r} must be > 0")
    return v


def require_in_open_interval(name: str, value, low: float, high: float) -> float:
    """Return ``value`` as a float, or raise unless ``low < value < high``."""
    v = require_finite(name, value)
    if not (low < v < high):
        raise ValueError(f"{name}={value!r} must satisfy {low} < {name} < {high}")
    return v


def as_float_array(name: str, values, *, minimum: float | None = None,
                   allow_equal: bool = True) -> np.ndarray:
    """Return ``values`` as a 1-D float array, checked to be finite (and >= minimum)."""
    try:
        arr = np.atleast_1d(np.asarray(values, dtype=float))
    except (TypeError, ValueError):
        raise ValueError(f"{name}={values!r} must be an array of real numbers") from None
    if arr.ndim != 1:
        raise ValueError(f"{name} must be one-dimensional, got shape {arr.shape}")
    if arr.size == 0:
        raise ValueError(f"{name} must not be empty")
    bad = ~np.isfinite(arr)
    if bad.any():
        raise ValueError(f"{name} contains a non-finite value {arr[bad][0]!r}; all must be finite")
    if minimum is not None:
        low = arr < minimum if allow_equal else arr <= minimum
        if low.any():
            rel = ">=" if allow_equal else ">"
            raise ValueError(f"{name} contains {arr[low][0]!r}; every value must be {rel} {minimum}")
    return arr
