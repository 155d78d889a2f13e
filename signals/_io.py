"""Signals in and out: a :class:`Record` of channels on one uniform time base, as CSV.

Layout: a header line ``time_s,<name>,<name>,...`` and one row per sample, the time in
seconds in the first column and one column per channel (its unit in its name, e.g.
``strain``, ``velocity_m_s``). Values are written with 17 significant digits, so a round
trip is exact.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from pochhammer.checks import as_real_array

__all__ = ["Record", "read_csv", "TIME_COLUMN", "UNIFORM_RTOL"]

#: The name of the time column (s).
TIME_COLUMN = "time_s"
#: Sample intervals may differ from their mean by this relative amount (rounding in a
#: logger's time stamps) and still count as one uniform time base.
UNIFORM_RTOL = 1e-6


@dataclass(frozen=True, eq=False)
class Record:
    """Channels sampled on one uniform time base.

    Attributes
    ----------
    times : ndarray (n,)
        Sample times, s, uniformly spaced (to :data:`UNIFORM_RTOL`), n >= 2.
    data : ndarray (n_channels, n)
        One row per channel, in the channel's unit.
    names : tuple of str
        One per channel, distinct, none empty, none the time column's.
    """

    times: np.ndarray
    data: np.ndarray
    names: tuple

    def __post_init__(self):
        t = np.asarray(as_real_array("times", self.times), dtype=float)
        if t.ndim != 1 or t.size < 2:
            raise ValueError(f"times must be one-dimensional with at least 2 samples; got shape {t.shape}")
        d = np.diff(t)
        step = (t[-1] - t[0]) / (t.size - 1)
        if not step > 0 or np.max(np.abs(d - step)) > UNIFORM_RTOL * step:
            i = int(np.argmax(np.abs(d - step)))
            raise ValueError(f"times must be uniformly spaced and increasing (to {UNIFORM_RTOL:g}); the "
                             f"interval after sample {i} is {d[i]!r} s against the mean {step!r} s")
        x = np.atleast_2d(np.asarray(as_real_array("data", self.data), dtype=float))
        if x.ndim != 2 or x.shape[1] != t.size:
            raise ValueError(f"data must have shape (n_channels, {t.size}); got {x.shape}")
        names = tuple(self.names)
        if len(names) != x.shape[0]:
            raise ValueError(f"names lists {len(names)} channel(s); data holds {x.shape[0]}")
        for nm in names:
            if not isinstance(nm, str) or not nm.strip() or nm == TIME_COLUMN or "," in nm:
                raise ValueError(f"channel name {nm!r} must be a non-empty string without commas, "
                                 f"other than {TIME_COLUMN!r}")
        if len(set(names)) != len(names):
            raise ValueError(f"names {names!r} lists a channel more than once")
        for name, a in (("times", t), ("data", x)):
            a.setflags(write=False)
            object.__setattr__(self, name, a)
        object.__setattr__(self, "names", names)

    @property
    def dt(self) -> float:
        """The sampling interval, s."""
        return float((self.times[-1] - self.times[0]) / (self.times.size - 1))

    def channel(self, name: str) -> np.ndarray:
        """One channel's samples; KeyError naming the channels there are."""
        if name not in self.names:
            raise KeyError(f"no channel {name!r}; this record holds {list(self.names)}")
        return self.data[self.names.index(name)]

    def to_csv(self, path) -> Path:
        """Write the record in the layout of this module; returns the path."""
        path = Path(path)
        with path.open("w", newline="") as fh:
            w = csv.writer(fh)
            w.writerow((TIME_COLUMN,) + self.names)
            for j in range(self.times.size):
                w.writerow([repr(float(self.times[j]))] + [repr(float(v)) for v in self.data[:, j]])
        return path


def read_csv(path) -> Record:
    """A :class:`Record` from a CSV file in this module's layout.

    Every row must hold a number in every column (a missing or non-numeric value is
    refused with its line, not read as NaN); the time column must come first.
    """
    path = Path(path)
    with path.open(newline="") as fh:
        rows = list(csv.reader(fh))
    if not rows:
        raise ValueError(f"{path}: empty file")
    header = [h.strip() for h in rows[0]]
    if not header or header[0] != TIME_COLUMN:
        raise ValueError(f"{path}: the first column must be {TIME_COLUMN!r} (time in s); "
                         f"the header is {header}")
    if len(header) < 2:
        raise ValueError(f"{path}: no channel columns after {TIME_COLUMN!r}")
    values = np.empty((len(rows) - 1, len(header)))
    for i, row in enumerate(rows[1:], start=2):
        if len(row) != len(header):
            raise ValueError(f"{path}, line {i}: {len(row)} values for {len(header)} columns")
        for j, v in enumerate(row):
            try:
                values[i - 2, j] = float(v)
            except ValueError:
                raise ValueError(f"{path}, line {i}: {v!r} in column {header[j]!r} is not a number") from None
            if not math.isfinite(values[i - 2, j]):
                raise ValueError(f"{path}, line {i}: {v!r} in column {header[j]!r} is not finite")
    return Record(values[:, 0], values[:, 1:].T, tuple(header[1:]))
