"""A minimal terminal progress bar (stderr, only when it is a terminal).

Library functions draw it only when their caller asks (``progress=True``); the command
line asks for it, so long work shows progress on a terminal and nothing in a log.
"""

from __future__ import annotations

import sys
import time

__all__ = ["Progress"]


class Progress:
    """``with Progress(total, "label") as p: p.advance()`` draws a bar on a terminal.

    ``enabled``: True draws, False does not, None (default) draws only when ``stream``
    (default stderr) is a terminal, so pipes, CI logs and tests stay clean.
    """

    def __init__(self, total: int, label: str = "", *, stream=None, enabled: bool | None = None):
        self.total = max(int(total), 1)
        self.label = label
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = self.stream.isatty() if enabled is None else enabled
        self.done = 0
        self._t0 = time.perf_counter()
        self._last = 0.0

    def __enter__(self):
        return self

    def advance(self, n: int = 1) -> None:
        self.done += n
        now = time.perf_counter()
        if self.enabled and (now - self._last > 0.1 or self.done >= self.total):
            self._last = now
            frac = min(self.done / self.total, 1.0)
            bar = "#" * int(30 * frac)
            self.stream.write(f"\r{self.label} [{bar:<30}] {self.done}/{self.total} "
                              f"{now - self._t0:6.1f} s")
            self.stream.flush()

    def __exit__(self, *exc):
        if self.enabled:
            self.stream.write("\n")
            self.stream.flush()
        return False
