"""Where the study's independent model runs go: a process pool, this process, or Dask."""

from __future__ import annotations

import os
import signal
from concurrent.futures import ProcessPoolExecutor

__all__ = ["SerialExecutor", "DaskExecutor", "make_executor"]


class SerialExecutor:
    """The executor interface run in this process (for debugging and determinism tests)."""

    def map(self, fn, *iterables):
        return map(fn, *iterables)

    def shutdown(self, wait=True):
        pass


class DaskExecutor:
    """map/shutdown over a Dask cluster; shutdown closes the client it opened."""

    def __init__(self, address: str):
        try:
            from distributed import Client
        except ImportError:
            raise ValueError(f"scheduler={address!r} needs Dask: pip install 'pochhammer[distributed]'") from None
        self.client = Client(address)

    def map(self, fn, *iterables):
        return self.client.gather(self.client.map(fn, *iterables, pure=False))

    def shutdown(self, wait=True):
        self.client.close()


def _worker_ignores_ctrl_c():
    # Ctrl-C reaches the whole process group: the parent stops the run and shuts the pool
    # down; a worker that took the signal too would print a traceback of its own
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def make_executor(scheduler: str | None = None, *, workers: int | None = None):
    """An executor (``map``, ``shutdown``): a process pool (whose workers leave Ctrl-C to
    the parent), or a Dask cluster when a scheduler address is given (needs the optional
    extra ``pochhammer[distributed]``). The caller shuts it down."""
    if scheduler:
        return DaskExecutor(scheduler)
    return ProcessPoolExecutor(max_workers=workers or os.cpu_count() or 1,
                               initializer=_worker_ignores_ctrl_c)
