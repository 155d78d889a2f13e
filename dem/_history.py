"""Time histories given as samples: checked once, sampled at the integration steps."""

from __future__ import annotations

import numpy as np

from pochhammer.checks import as_float_array

__all__ = ["checked_history", "sample_history"]


def checked_history(times, values, *, values_name: str):
    """``(times, values)`` as float arrays: one length, times >= 0 strictly increasing."""
    t = as_float_array("times", times, minimum=0.0)
    v = as_float_array(values_name, values)
    if t.size != v.size:
        raise ValueError(f"times and {values_name} must have one length; got {t.size}, {v.size}")
    if np.any(np.diff(t) <= 0):
        raise ValueError("times must be strictly increasing")
    return t, v


def sample_history(times, values, dt: float, steps: int) -> np.ndarray:
    """The history at t_n = n dt, n = 0..steps: linear between samples, the first value
    before the first sample, zero after the last (exact at the samples themselves)."""
    tn = np.arange(steps + 1) * dt
    out = np.interp(tn, times, values, left=values[0], right=0.0)
    out[tn > times[-1]] = 0.0
    return out
