"""Helpers shared by the benchmarks: warm timing and error-against-time plots."""

from __future__ import annotations

import statistics
import time


def median_warm(fn, repeats: int):
    """Median wall time (s) of ``repeats`` calls after one untimed warm-up call, and the
    last call's result."""
    fn()
    times, out = [], None
    for _ in range(repeats):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
    return statistics.median(times), out


def finish_loglog(fig, ax, *, xlabel: str, ylabel: str, title: str, path) -> None:
    """Label a log-log error-against-time plot, save it to ``path`` and close it."""
    import matplotlib.pyplot as plt

    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    plt.close(fig)


def write_outputs(result: dict, plot, *, json_path=None, plot_path=None, stream=None) -> None:
    """Write a benchmark's result as JSON and its plot (``plot(result, path)``), saying so."""
    import json

    if json_path:
        with open(json_path, "w") as fh:
            json.dump(result, fh, indent=1)
        print(f"wrote {json_path}", file=stream)
    if plot_path:
        plot(result, plot_path)
        print(f"wrote {plot_path}", file=stream)
