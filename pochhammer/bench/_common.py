"""Helpers shared by the benchmarks: warm timing, error-against-time plots, output files."""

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


def interleaved_medians(calls: dict, rounds: int) -> dict:
    """name -> median wall time (s) over ``rounds`` rounds; in each, every function of
    ``calls`` in order is called twice in a row and the second call timed (warm, as a
    repeated call is: timed right after another workload, W2 took 4.8 ms where its
    repeated calls took 3.4-3.6, as the other one's data had left the caches)."""
    times = {name: [] for name in calls}
    for _ in range(rounds):
        for name, fn in calls.items():
            fn()
            t = time.perf_counter()
            fn()
            times[name].append(time.perf_counter() - t)
    return {name: statistics.median(v) for name, v in times.items()}


def loglog_axes(size=(6.5, 4.2)):
    """A new matplotlib ``Figure`` and its axes (no pyplot: no backend is chosen)."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=size)
    return fig, fig.subplots()


def finish_loglog(fig, ax, *, xlabel: str, ylabel: str, title: str, path) -> None:
    """Label a log-log error-against-time plot and save it to ``path``."""
    ax.set_xlabel(xlabel)
    ax.set_ylabel(ylabel)
    ax.set_title(title)
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(path, dpi=120)


def check_output_paths(**paths) -> None:
    """Refuse, before any work, an output file whose folder does not exist."""
    from pathlib import Path

    for name, path in paths.items():
        if path is not None and not Path(path).resolve().parent.is_dir():
            raise ValueError(f"{name}={str(path)!r}: folder {str(Path(path).resolve().parent)!r} "
                             "does not exist")


def write_outputs(result: dict, plot, *, json_path=None, plot_path=None, stream=None) -> None:
    """Write a benchmark's result as JSON and its plot (``plot(result, path)``), each only
    if its path is given, saying so."""
    import json

    if json_path:
        with open(json_path, "w") as fh:
            json.dump(result, fh, indent=1)
        print(f"wrote {json_path}", file=stream)
    if plot_path:
        plot(result, plot_path)
        print(f"wrote {plot_path}", file=stream)
