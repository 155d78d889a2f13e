"""Command line: ``pochhammer curves``, ``simulate``, ``reproduce``, ``design``,
``bench tracer|dem``.

``curves --family longitudinal|torsional|flexural --order m`` chooses the mode family.

Bad input, and any error the package itself raises (:class:`ValueError`,
:class:`pochhammer.TracerError`, :class:`dem.DEMError`, :class:`pochhammer.study.StudyError`,
an unwritable file), prints one line and exits with status 2. Ctrl-C prints one line and
exits with 130. Anything else is a bug: one line saying so and status 1 (set
``POCHHAMMER_TRACEBACK=1`` to see the traceback).
"""

from __future__ import annotations

import argparse
import os
import sys
from pathlib import Path

import numpy as np

__all__ = ["main"]


#: simulate --integrator modal: the fewest force samples per burst period accepted (the
#: propagator is exact for a force linear between samples; below this the burst itself is
#: not represented).
MIN_SAMPLES_PER_PERIOD = 8


class _Parser(argparse.ArgumentParser):
    def error(self, message):  # one line, status 2, no usage dump
        self.exit(2, f"{self.prog}: error: {message}\n")


def _float_list(text: str) -> list[float]:
    """A comma-separated list of finite numbers, none empty and none twice."""
    items = [t.strip() for t in text.split(",")]
    if not items or any(not t for t in items):
        raise argparse.ArgumentTypeError(f"'{text}' has an empty item; give numbers separated "
                                         "by single commas")
    try:
        values = [float(t) for t in items]
    except ValueError:
        raise argparse.ArgumentTypeError(f"'{text}' is not a comma-separated list of numbers") from None
    if not all(np.isfinite(values)):
        raise argparse.ArgumentTypeError(f"'{text}' holds a value that is not finite")
    if len(set(values)) != len(values):
        raise argparse.ArgumentTypeError(f"'{text}' lists a value more than once")
    return values


def _writable_file(option: str, path) -> None:
    """Refuse, before any work, an output file that cannot be written."""
    if path is None:
        return
    folder = Path(path).resolve().parent
    if not folder.is_dir():
        raise ValueError(f"{option}={path}: folder {folder} does not exist")
    if not os.access(folder, os.W_OK):
        raise ValueError(f"{option}={path}: folder {folder} is not writable")
    if Path(path).is_dir():
        raise ValueError(f"{option}={path} is a folder; give a file name")


def _add_rod_options(p: argparse.ArgumentParser, *, pipe: bool = False) -> None:
    """The rod's options; ``pipe``: the command also takes --inner-radius (so --radius is
    then the outer radius)."""
    from .knak2022 import ROD as PAPER_ROD
    g = p.add_argument_group("rod (SI units; defaults: the study's steel rod)")
    outer = "; with --inner-radius the outer radius" if pipe else ""
    g.add_argument("--radius", type=float, default=PAPER_ROD.radius,
                   help=f"radius a, m{outer} (default %(default)s)")
    g.add_argument("--density", type=float, default=PAPER_ROD.density, help="density, kg/m^3 (default %(default)s)")
    g.add_argument("--youngs-modulus", type=float, default=PAPER_ROD.youngs_modulus,
                   help="Young's modulus, Pa (default %(default)s)")
    g.add_argument("--poisson-ratio", type=float, default=PAPER_ROD.poisson_ratio,
                   help="Poisson ratio, -1 < nu < 0.5 (default %(default)s)")


def _add_simulation_options(p: argparse.ArgumentParser) -> None:
    from . import knak2022
    q = p.add_argument_group("simulation (SI; defaults: the paper's)")
    q.add_argument("--frequencies", type=_float_list, default=None, metavar="F1,F2,...",
                   help="burst centre frequencies, Hz (default 50e3..150e3 in 10e3 steps)")
    q.add_argument("--length", type=float, default=knak2022.LENGTH,
                   help="rod length, m (default %(default)s)")
    q.add_argument("--dt", type=float, default=knak2022.DT, help="DEM time step, s (default %(default)s)")
    q.add_argument("--duration", type=float, default=knak2022.DURATION,
                   help="simulated time, s (default %(default)s)")
    q.add_argument("--cycles", type=int, default=knak2022.CYCLES,
                   help="cycles of each tone burst (default %(default)s)")


def _simulation_config(args, **kw):
    """A StudyConfig from the rod and simulation options (and ``kw``)."""
    from .study import THEORY_DT, StudyConfig

    if args.frequencies is not None:
        kw["frequencies"] = tuple(args.frequencies)
    if args.dt > 0:  # the theory grid: the whole multiple of dt nearest below the default
        kw["theory_dt"] = args.dt * max(1, int(THEORY_DT / args.dt + 1e-9))
    return StudyConfig(rod=_rod(args), length=args.length, dt=args.dt, duration=args.duration,
                       cycles=args.cycles, **kw)


def _rod(args):
    from . import Rod
    return Rod(radius=args.radius, density=args.density, youngs_modulus=args.youngs_modulus,
               poisson_ratio=args.poisson_ratio)


def _build_parser() -> argparse.ArgumentParser:
    from . import knak2022

    parser = _Parser(prog="pochhammer", description="Guided elastic waves in rods and pipes.")
    sub = parser.add_subparsers(dest="command", required=True, parser_class=_Parser)

    c = sub.add_parser("curves", help="dispersion curves of a rod or pipe: L(0,n), T(0,n) or F(m,n)",
                       description="Trace every branch of one mode family (longitudinal L(0,n), "
                                   "torsional T(0,n) or flexural F(m,n)) of a rod, or of a pipe with "
                                   "--inner-radius, at the given frequencies and print a summary; write CSV, JSON and a plot on request.")
    _add_rod_options(c, pipe=True)
    m = c.add_argument_group("modes")
    m.add_argument("--family", choices=("longitudinal", "torsional", "flexural"),
                   default="longitudinal", help="mode family (default %(default)s)")
    m.add_argument("--order", type=int, default=None,
                   help="circumferential order m: 0 for longitudinal and torsional, >= 1 for "
                        "flexural (default 0, or 1 for flexural)")
    m.add_argument("--inner-radius", type=float, default=None,
                   help="inner radius, m: a pipe with outer radius --radius (every family)")
    g = c.add_argument_group("frequencies (Hz)")
    g.add_argument("--fmin", type=float, default=0.0, help="lowest frequency, Hz (default %(default)s)")
    g.add_argument("--fmax", type=float, default=300e3, help="highest frequency, Hz (default %(default)s)")
    g.add_argument("--points", type=int, default=301, help="number of frequencies from fmin to fmax (default %(default)s)")
    g.add_argument("--frequencies", type=_float_list, default=None, metavar="F1,F2,...",
                   help="explicit frequencies, Hz (overrides fmin/fmax/points)")
    n = c.add_argument_group("numerics")
    n.add_argument("--rtol", type=float, default=None, help="relative tolerance on k (default 1e-12)")
    n.add_argument("--precision", choices=("double", "mpmath"), default="double",
                   help="polish every root with mpmath (slow) or not (default %(default)s)")
    n.add_argument("--dps", type=int, default=30, help="mpmath decimal digits (default %(default)s)")
    o = c.add_argument_group("output")
    o.add_argument("--csv", metavar="FILE", help="write one row per root")
    o.add_argument("--json", metavar="FILE", help="write the curves as JSON")
    o.add_argument("--plot", metavar="FILE.png", help="save phase and group velocity plots")
    c.set_defaults(func=_cmd_curves)

    s = sub.add_parser("simulate", help="one DEM run of the study's particle row",
                       description="Simulate the study's row (tone burst on the first particle, "
                                   "sensor on the last) and write the far-end signals.")
    _add_rod_options(s)
    s.add_argument("--length", type=float, default=knak2022.LENGTH,
                   help="rod length, m (default %(default)s, the study's)")
    s.add_argument("--spacing", type=float, default=1.03,
                   help="centre spacing as a multiple of R (default %(default)s)")
    s.add_argument("--frequency", type=float, default=100e3, help="burst centre frequency, Hz (default %(default)s)")
    s.add_argument("--stiffness", choices=("published", "calibrated"), default="calibrated",
                   help="contact stiffness: the study's published E_c, or K_n calibrated by a "
                        "tensile test to E (default %(default)s)")
    s.add_argument("--integrator", choices=("modal", "verlet"), default="modal",
                   help="modal: the exact modal propagator of the linear chain (no stability "
                        "limit, no phase error); verlet: velocity Verlet, the study's "
                        "(default %(default)s)")
    s.add_argument("--dt", type=float, default=None,
                   help="time step, s (default: chosen for 1 %% accuracy against the exact chain "
                        "solution: 1/(40 f) for modal; Verlet's phase-error step, at most half "
                        "the stability limit, for verlet)")
    s.add_argument("--contact-stiffness", type=float, default=None, metavar="K_N",
                   help="contact stiffness K_n, N/m (overrides --stiffness)")
    s.add_argument("--contact-modulus", type=float, default=None, metavar="E_C",
                   help="contact modulus E_c = K_n / R, Pa (overrides --stiffness)")
    s.add_argument("--duration", type=float, default=knak2022.DURATION, help="simulated time, s (default %(default)s)")
    s.add_argument("--amplitude", type=float, default=1.0, help="burst force amplitude, N (default %(default)s)")
    s.add_argument("--csv", metavar="FILE", help="far-end time_s,displacement_m,velocity_m_s")
    s.add_argument("--plot", metavar="FILE.png", help="plot of the far-end velocity")
    s.set_defaults(func=_cmd_simulate)

    r = sub.add_parser("reproduce", help="the study: DEM velocities, RSS against theory, best spacing",
                       description="Reproduce Knak et al. (2022): for each spacing and stiffness "
                                   "source, DEM peak-to-peak velocities at each frequency and their "
                                   "RSS against the Pochhammer-Chree L(0,1) group velocity and against "
                                   "the extractor on the theoretical signal; then a search over the "
                                   "spacing (particle count by count), the stiffness sensitivity and "
                                   "the two-parameter design (K_n free).")
    r.add_argument("--out", metavar="DIR", default="study",
                   help="output folder (default %(default)s); a rerun replaces an earlier run's "
                        "outputs there as a whole")
    r.add_argument("--overwrite", action="store_true",
                   help="replace --out even if it holds files pochhammer did not write")
    r.add_argument("--spacings", type=_float_list, default=None, metavar="S1,S2,...",
                   help="spacings as multiples of R (default 0.95,1.03,1.05,1.15)")
    r.add_argument("--stiffness", choices=("published", "calibrated", "both"), default=None,
                   help="contact stiffness source (default: both for the paper's rod, calibrated "
                        "for any other: the published contact parameters are the paper's rod's)")
    _add_rod_options(r)
    _add_simulation_options(r)
    r.add_argument("--no-search", action="store_true", help="skip the spacing search and sensitivity")
    r.add_argument("--no-design", action="store_true",
                   help="skip the two-parameter design (K_n free as well as d)")
    r.add_argument("--scheduler", metavar="ADDRESS", default=None,
                   help="run the models on a Dask cluster (needs pochhammer[distributed])")
    r.set_defaults(func=_cmd_reproduce)

    g = sub.add_parser("design", help="the DEM chain to build for a rod and band (spacing and K_n)",
                       description="The one-row DEM chain whose waves best match the rod's L(0,1) "
                                   "over the band: particle count, spacing and contact stiffness, "
                                   "K_n free as well as d, by RSS of its peak-to-peak velocities "
                                   "against the same extractor on the rod's theoretical signal "
                                   "(rss_signal). Prints the chain; --json and --plot write the "
                                   "design and its RSS landscape.")
    g.add_argument("--bracket", type=_float_list, default=None, metavar="LOW,HIGH",
                   help="spacings searched, as multiples of R (default 0.6,1.1)")
    _add_rod_options(g)
    _add_simulation_options(g)
    g.add_argument("--json", metavar="FILE", default=None, help="write the design and every point")
    g.add_argument("--plot", metavar="FILE.png", default=None, help="plot the RSS landscape")
    g.set_defaults(func=_cmd_design)

    b = sub.add_parser("bench", help="benchmarks (tables printed to the terminal)",
                       description="What accuracy costs: error against a high-precision "
                                   "reference versus warm time.")
    b.add_argument("target", choices=("tracer", "dem"), help="what to benchmark")
    b.add_argument("--json", metavar="FILE", help="write the table as JSON")
    b.add_argument("--plot", metavar="FILE.png", default=None,
                   help="save the error-versus-time plot (none unless asked)")
    b.add_argument("--repeats", type=int, default=5,
                   help="timed runs per row, the median quoted (default %(default)s; the DEM "
                        "study sweep, 20 ms, gets five times as many; the tracer's target rows, "
                        "W2-W6 at rtol 1e-12, are timed in max(9, N) interleaved rounds)")
    b.add_argument("--quick", action="store_true", help="fewer rows and a cheaper reference (smoke test)")
    b.set_defaults(func=_cmd_bench)
    return parser


def _frequencies(args) -> np.ndarray:
    if args.frequencies is not None:
        if not args.frequencies:
            raise ValueError("--frequencies must list at least one frequency")
        return np.asarray(args.frequencies, dtype=float)
    if args.points < 2:
        raise ValueError(f"--points={args.points} must be >= 2 (it spans --fmin..--fmax; for one "
                         "frequency use --frequencies F)")
    if not (0.0 <= args.fmin <= args.fmax):
        raise ValueError(f"--fmin={args.fmin} and --fmax={args.fmax} must satisfy 0 <= fmin <= fmax")
    return np.linspace(args.fmin, args.fmax, args.points)


def _cmd_curves(args) -> int:
    from . import RTOL, Pipe, dispersion, zgv_points

    if args.inner_radius is None:
        rod, kind = _rod(args), "rod"
    else:
        rod, kind = Pipe(inner_radius=args.inner_radius, outer_radius=args.radius,
                         density=args.density, youngs_modulus=args.youngs_modulus,
                         poisson_ratio=args.poisson_ratio), "pipe"
    f = _frequencies(args)
    if args.dps < 16:
        raise ValueError(f"--dps={args.dps} must be >= 16 (decimal digits for mpmath)")
    for option in ("csv", "json", "plot"):
        _writable_file(f"--{option}", getattr(args, option))
    order = args.order if args.order is not None else int(args.family == "flexural")
    curves = dispersion(rod, f, family=args.family, order=order,
                        rtol=RTOL if args.rtol is None else args.rtol,
                        precision=args.precision, dps=args.dps, progress=None)
    shape = (f"a = {rod.inner_radius:g} m, b = {rod.outer_radius:g} m" if kind == "pipe"
             else f"a = {rod.radius:g} m")
    print(f"{kind}: {shape}, rho = {rod.density:g} kg/m^3, E = {rod.youngs_modulus:g} Pa, "
          f"nu = {rod.poisson_ratio:g}")
    print(f"speeds (m/s): c_p = {rod.c_p:.2f}, c_s = {rod.c_s:.2f}, c_0 = {rod.c_bar:.2f}, "
          f"c_R = {rod.c_rayleigh:.2f}")
    print(f"{f.size} frequencies from {f.min() / 1e3:g} to {f.max() / 1e3:g} kHz")
    print(f"{'mode':8} {'cutoff_khz':>11} {'roots':>6} {'v_phase_min':>12} {'v_group_min':>12} {'v_group_max':>12}")
    for br in curves.branches:
        vp = br.phase_velocity[np.isfinite(br.phase_velocity)]
        print(f"{br.label:8} {br.cutoff_hz / 1e3:11.3f} {br.wavenumber.size:6d} "
              f"{vp.min() if vp.size else float('nan'):12.2f} {br.group_velocity.min():12.2f} "
              f"{br.group_velocity.max():12.2f}")
    if args.family != "torsional" and f.max() > 0:
        z = zgv_points(rod, fmax=float(f.max()), family=args.family, order=order)
        print("zero-group-velocity points: " + (", ".join(
            f"{lab} at {fz / 1e3:.3f} kHz (k = {k:.4g} rad/m)"
            for lab, fz, k in zip(z.label, z.frequency, z.wavenumber)) or "none below fmax"))
    if args.csv:
        print(f"wrote {curves.to_csv(args.csv)}")
    if args.json:
        print(f"wrote {curves.to_json(args.json)}")
    if args.plot:
        _save_plot(args.plot, lambda fig: curves.plot(ax=fig.subplots(2, 1, sharex=True)),
                   f"{curves.family_label} of a {kind}, "
                   + (f"a = {rod.inner_radius * 1e3:g} mm, b = {rod.outer_radius * 1e3:g} mm, "
                      if kind == "pipe" else f"a = {rod.radius * 1e3:g} mm, ")
                   + f"nu = {rod.poisson_ratio:g}",
                   size=(7, 6.4))
    return 0


def _save_plot(path, draw, title, *, size=(7, 3.4)):
    """Draw with ``draw(fig)`` on a new matplotlib Figure (no pyplot, no screen, no backend
    chosen), title it and save it to ``path``."""
    from matplotlib.figure import Figure

    fig = Figure(figsize=size)
    draw(fig)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path, dpi=120)
    print(f"wrote {path}")


def _cmd_simulate(args) -> int:
    import dem

    from . import knak2022
    from .checks import require_finite, require_positive
    from .study import model_stiffness

    rod = _rod(args)
    require_positive("--frequency", args.frequency)
    require_finite("--amplitude", args.amplitude)
    for option in ("csv", "plot"):
        _writable_file(f"--{option}", getattr(args, option))
    if args.contact_stiffness is not None and args.contact_modulus is not None:
        raise ValueError("give --contact-stiffness or --contact-modulus, not both")
    if args.contact_stiffness is not None:
        kn, source = require_positive("--contact-stiffness", args.contact_stiffness), "given"
    elif args.contact_modulus is not None:
        g = dem.row_geometry(rod, args.spacing, length=args.length)
        kn, source = require_positive("--contact-modulus", args.contact_modulus) * g.radius, "given"
    else:
        if args.stiffness == "published":
            knak2022.published_contact_modulus(args.spacing, rod=rod, name="--spacing")
        kn, _ = model_stiffness(rod, args.spacing, args.stiffness, length=args.length, modulus=False)
        source = args.stiffness
    scene = dem.study_row(rod, args.spacing, contact_stiffness=kn, length=args.length)
    duration = require_positive("--duration", args.duration)
    if args.dt is None:
        dt = dem.accurate_dt(scene, args.frequency, duration, integrator=args.integrator)
    elif args.integrator == "verlet":
        dt = dem.resolve_dt(scene, args.dt)
    else:
        dt = require_positive("--dt", args.dt)
        if dt > 1.0 / (MIN_SAMPLES_PER_PERIOD * args.frequency):
            raise ValueError(f"--dt={dt!r} s samples the {args.frequency:g} Hz burst fewer than "
                             f"{MIN_SAMPLES_PER_PERIOD} times a period (modal has no stability "
                             f"limit, but the force must be resolved): use dt <= "
                             f"{1.0 / (MIN_SAMPLES_PER_PERIOD * args.frequency):.4g} s")
    scene = scene.with_(excitations=(dem.tone_burst_force(0, args.frequency, dt,
                                                          amplitude=args.amplitude),))
    if args.integrator == "verlet":
        res = dem.simulate(scene, duration=duration, dt=dt)
    else:
        res = dem.simulate_modal(scene, duration=duration, dt=dt)
    print(scene.describe())
    print(f"{args.integrator}: dt = {res.dt:.4g} s ({res.steps} steps; Verlet's stability limit "
          f"{dem.critical_timestep(scene):.4g} s), K_n = {kn:.6g} N/m ({source}), "
          f"kernel time {res.elapsed_s * 1e3:.1f} ms")
    v = res.signal(1)
    print(f"far-end velocity: peak |v| = {np.abs(v).max():.4g} m/s at t = {res.times[np.argmax(np.abs(v))] * 1e3:.4f} ms")
    if args.csv:
        res.to_csv(args.csv, header=["time_s", "displacement_m", "velocity_m_s"])
        print(f"wrote {args.csv}")
    if args.plot:
        _save_plot(args.plot, lambda fig: res.plot(fig.subplots(), index=1),
                   f"far end, d = {args.spacing}R, f = {args.frequency / 1e3:g} kHz, {source} K_n, "
                   f"{args.integrator}")
    return 0


def _cmd_reproduce(args) -> int:
    from . import knak2022
    from .study import check_out_dir, make_executor, run_study

    kw = {}
    if args.spacings is not None:
        kw["spacings"] = tuple(args.spacings)
    stiffness = args.stiffness
    if stiffness is None:
        stiffness = "both" if _rod(args) == knak2022.ROD else "calibrated"
        if stiffness == "calibrated":
            print("another rod than the paper's: only the calibrated stiffness applies (the "
                  "published contact parameters are the paper's steel rod's)")
    cfg = _simulation_config(args, stiffness=stiffness, search=not args.no_search,
                             design=not args.no_design, **kw)
    check_out_dir(args.out, overwrite=args.overwrite)  # before any work
    ex = make_executor(args.scheduler) if args.scheduler else None
    try:
        run_study(cfg, args.out, executor=ex, progress=None, stream=sys.stdout,
                  overwrite=args.overwrite)
    finally:
        if ex is not None:
            ex.shutdown()
    print(f"wrote {args.out}/study.json, properties.csv, rss.csv and plots")
    return 0


def _cmd_design(args) -> int:
    import json

    from .study import run_design
    from .study.plots import design_landscape
    from .study.report import design_line
    from .study.results import json_safe, rod_dict

    for option in ("json", "plot"):
        _writable_file(f"--{option}", getattr(args, option))
    kw = {}
    if args.bracket is not None:
        if len(args.bracket) != 2:
            raise ValueError(f"--bracket={','.join(map(str, args.bracket))} must be two spacings LOW,HIGH")
        kw["design_bracket"] = tuple(args.bracket)
    cfg = _simulation_config(args, stiffness="calibrated", search=False, **kw)
    design, points = run_design(cfg, progress=None)
    if design is None:
        raise ValueError("no chain in the bracket could be measured at every frequency: every "
                         "point has a velocity flagged (check --duration and --frequencies)")
    print(design_line(design, cfg))
    import signals as sg

    from .study import signal_frequencies

    mask = signal_frequencies(cfg, sg.l01_wavenumber_table(cfg.rod, cfg.theory_times))
    used = [f / 1e3 for f, m in zip(cfg.frequencies, mask) if m]
    print(f"RSS_signal over {len(used)} of {len(cfg.frequencies)} frequencies (where the extractor can "
          f"measure the rod's theoretical signal): {', '.join(f'{f:g}' for f in used)} kHz; "
          f"{len(points)} chains evaluated")
    if args.json:
        from dataclasses import asdict

        data = dict(design=asdict(design), points=[asdict(p) for p in points],
                    frequencies_hz=list(cfg.frequencies), length_m=cfg.length, rod=rod_dict(cfg.rod))
        Path(args.json).write_text(json.dumps(json_safe(data), indent=1))
        print(f"wrote {args.json}")
    if args.plot:
        design_landscape(points, design, args.plot)
        print(f"wrote {args.plot}")
    return 0


def _cmd_bench(args) -> int:
    if args.repeats < 1:
        raise ValueError(f"--repeats={args.repeats} must be >= 1")
    for option in ("json", "plot"):
        _writable_file(f"--{option}", getattr(args, option))
    from . import bench

    run = bench.run_dem_benchmark if args.target == "dem" else bench.run_tracer_benchmark
    run(json_path=args.json, plot_path=args.plot, repeats=args.repeats, quick=args.quick)
    return 0


def _package_errors() -> tuple:
    """The exceptions the package raises on purpose: the user's input or an outcome the
    package refuses to return (a root it cannot guarantee, a failed kernel or calibration,
    a study with nothing to report), and files that cannot be written."""
    from dem import DEMError

    from ._tracer import TracerError
    from .study import StudyError

    return (ValueError, OSError, TracerError, DEMError, StudyError)


def _first_line(exc: BaseException) -> str:
    return str(exc).splitlines()[0] if str(exc) else type(exc).__name__


def main(argv=None) -> int:
    """Entry point of the ``pochhammer`` command."""
    command = "pochhammer"
    try:
        parser = _build_parser()
        args = parser.parse_args(argv)
        command = f"pochhammer {args.command}"
        return args.func(args)
    except KeyboardInterrupt:
        print(f"{command}: interrupted", file=sys.stderr)
        return 130
    except BrokenPipeError:
        # the reader stopped early (`pochhammer curves | head`): no message, and stdout
        # pointed at /dev/null so that the interpreter's final flush does not fail again;
        # the status a Unix tool killed by SIGPIPE gives
        os.dup2(os.open(os.devnull, os.O_WRONLY), sys.stdout.fileno())
        return 141
    except _package_errors() as exc:
        print(f"{command}: error: {_first_line(exc)}", file=sys.stderr)
        return 2
    except Exception as exc:  # a bug, not the user's error: say so, never as status 2
        if os.environ.get("POCHHAMMER_TRACEBACK"):
            raise
        print(f"{command}: internal error ({type(exc).__name__}: {_first_line(exc)});"
              " this is a bug, please report it (POCHHAMMER_TRACEBACK=1 shows the traceback)",
              file=sys.stderr)
        return 1


def console() -> int:
    """The ``pochhammer`` script and ``python -m pochhammer``: :func:`main`, then the
    garbage collector frozen (``gc.freeze``) so that the interpreter's exit does not
    collect every object NumPy, SciPy, Numba and matplotlib made once more: that took
    0.3-0.4 s of a ``reproduce`` run (measured). Every output is written and closed by
    then, and the process ends at once. Not in :func:`main`, which tests call in-process."""
    import gc

    status = main()
    gc.freeze()
    return status


if __name__ == "__main__":  # pragma: no cover
    sys.exit(console())
