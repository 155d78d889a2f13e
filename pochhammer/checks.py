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

__all__ = ["require_positive", "require_finite", "require_in_open_interval", "require_integer",
           "as_float_array", "as_real_array"]

# One rule for types, everywhere: a number is an int or a float (Python's or NumPy's).
# Strings, bools, complex values and None are refused with the parameter's name, never
# coerced (float("1e5") or float(True) would silently accept a typo or a flag).
_REAL_KINDS = "iuf"


def _is_real(value) -> bool:
    if isinstance(value, (bool, np.bool_)):
        return False
    if isinstance(value, (int, float, np.integer, np.floating)):
        return True
    return isinstance(value, np.ndarray) and value.ndim == 0 and value.dtype.kind in _REAL_KINDS


def _kind(value) -> str:
    return "a bool" if isinstance(value, (bool, np.bool_)) else f"a {type(value).__name__}"


def require_finite(name: str, value) -> float:
    """Return ``value`` as a float, or raise unless it is a finite real number (an int or a
    float, Python's or NumPy's; not a string, bool, complex or None)."""
    if not _is_real(value):
        raise ValueError(f"{name}={value!r} must be a finite real number (int or float), not {_kind(value)}")
    v = float(value)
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


def require_integer(name: str, value, *, minimum: int | None = None) -> int:
    """Return ``value`` as an int, or raise unless it is an integer (Python's or NumPy's,
    not a bool or a float) and, if given, >= ``minimum``."""
    if isinstance(value, (bool, np.bool_)) or not isinstance(value, (int, np.integer)):
        bound = f" >= {minimum}" if minimum is not None else ""
        raise ValueError(f"{name}={value!r} must be an integer{bound}, not {_kind(value)}")
    v = int(value)
    if minimum is not None and v < minimum:
        raise ValueError(f"{name}={value!r} must be an integer >= {minimum}")
    return v


def as_real_array(name: str, values, *, copy: bool = True) -> np.ndarray:
    """``values`` (any shape) as a float array, checked to hold real finite numbers only.

    ``copy=False``: ``values`` itself where it already is a float array (for callers that
    only read it; a copy of a long record costs as much as the check)."""
    try:
        arr = np.asarray(values)
    except (TypeError, ValueError):
        raise ValueError(f"{name}={values!r} must be an array of real numbers") from None
    if arr.dtype.kind not in _REAL_KINDS:
        what = {"b": "bools", "c": "complex numbers", "U": "strings", "S": "bytes",
                "O": "objects"}.get(arr.dtype.kind, f"{arr.dtype} values")
        raise ValueError(f"{name} must hold real numbers (ints or floats), not {what}")
    arr = arr.astype(float, copy=copy)
    # a finite sum means every value is finite (an inf or NaN makes the sum non-finite);
    # only a non-finite sum, which overflow can also give, needs the elementwise test: a
    # quarter of the time on a long record
    with np.errstate(over="ignore", invalid="ignore"):
        total = np.sum(arr)
    if np.isfinite(total):
        return arr
    bad = ~np.isfinite(arr)
    if bad.any():
        raise ValueError(f"{name} contains a non-finite value {arr[bad][0]!r}; all must be finite")
    return arr


def as_float_array(name: str, values, *, minimum: float | None = None,
                   allow_equal: bool = True, copy: bool = True) -> np.ndarray:
    """Return ``values`` as a 1-D float array, checked to be real, finite (and >= minimum);
    ``copy``: see :func:`as_real_array`."""
    arr = np.atleast_1d(as_real_array(name, values, copy=copy))
    if arr.ndim != 1:
        raise ValueError(f"{name} must be one-dimensional, got shape {arr.shape}")
    if arr.size == 0:
        raise ValueError(f"{name} must not be empty")
    if minimum is not None:
        low = arr < minimum if allow_equal else arr <= minimum
        if low.any():
            rel = ">=" if allow_equal else ">"
            raise ValueError(f"{name} contains {arr[low][0]!r}; every value must be {rel} {minimum}")
    return arr
