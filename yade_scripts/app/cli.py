"""``hidem``: the command line.

    hidem check CONFIG [--set k=v ...]            validate only (--engines: the scene's engine list)
    hidem run CONFIG --out DIR [--set k=v ...]    the two-phase run into a run folder
    hidem run --resume DIR [--set run.duration=T] continue from the newest checkpoint (or extend a finished run)
    hidem run CONFIG --from DIR --out NEW         start from another run's checkpoint (a branch)
    hidem post DIR [DIR ...] [--compare OUT]      figures, VTK, summary.json
    hidem sweep SWEEP --out DIR [--jobs N]        a parameter sweep (Dask)
    hidem export CONFIG --out FILE                the geometry as HiDEM's text grid
    hidem export CONFIG --hidem DIR               a HiDEM v2.1.1 case (geometry and inp.dat in HiDEM's frame)
    hidem import-hidem INP.DAT --out CONFIG.toml  a HiDEM input file as a configuration
    hidem compare-hidem RUN CASE --out DIR        this run next to HiDEM's run of the same input

Bad input prints one line per problem (no traceback) and exits with code 2;
a run that stopped itself (numerically unstable, ...) exits with code 3; an
interrupted run with 128 + the signal number; an error of the program itself
prints one line and exits with code 1. ``hidem --debug ...`` (or HIDEM_DEBUG=1
in the environment) re-raises instead, with the traceback.
"""
from __future__ import annotations

import argparse
import math
import os
import sys
from pathlib import Path

# One BLAS thread unless the environment asks for more, set before numpy loads OpenBLAS: the LAPACK calls of
# the post-processing are small batched ones (6 x 6 per particle), and with the cores busy stepping runs,
# OpenBLAS's spinning threads made the seed study's report 20 x slower (13.6 min against 42 s).
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

EXIT_INPUT = 2
EXIT_INTERNAL = 1


def _input_errors():
    from glacier_setup.config import ConfigError
    from glacier_setup.costs import MemoryLimitError
    from glacier_setup.geometry import GeometryError
    from glacier_setup.gridio import GridError
    from glacier_setup.hidem import CompareError, HidemError
    from postprocess.runfolder import FolderError

    from ..model.checkpoint import CheckpointError
    from .runner import RunError

    return (ConfigError, GeometryError, GridError, RunError, FolderError, CheckpointError, HidemError, CompareError,
            MemoryLimitError)


def _fail(exc) -> int:
    lines = getattr(exc, "errors", None) or str(exc).splitlines() or [repr(exc)]
    for line in lines:
        print(f"hidem: error: {line}", file=sys.stderr)
    return EXIT_INPUT


def _internal(exc: BaseException) -> int:
    """One line for an error of the program itself (not of the input); exit code 1."""
    print(f"hidem: error: internal error: {type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else ''} "
          "(a bug: rerun with hidem --debug or HIDEM_DEBUG=1 for the traceback and report it)", file=sys.stderr)
    return EXIT_INTERNAL


def _os_error(exc: OSError) -> int:
    """One line for a file or folder the command could not read or write (exit code 2)."""
    where = exc.filename if exc.filename is not None else ""
    what = exc.strerror or str(exc)
    print(f"hidem: error: {where}{': ' if where else ''}{what}; check the path, its permissions and the free disk "
          "space", file=sys.stderr)
    return EXIT_INPUT


def debug_requested() -> bool:
    """True when tracebacks are wanted (hidem --debug, or HIDEM_DEBUG=1 in the environment)."""
    return os.environ.get("HIDEM_DEBUG") == "1"


def _number(value: float | None, option: str, lo: float, hi: float, unit: str, what: str, lo_open: bool = True):
    """Check a numeric option (None passes): finite and within (lo, hi] (or [lo, hi]); raises RunError."""
    from .runner import RunError

    if value is None:
        return None
    if not math.isfinite(value) or (value <= lo if lo_open else value < lo) or value > hi:
        raise RunError(f"{option} {value:g}: {what} must be a finite number {'>' if lo_open else '>='} {lo:g}"
                       f"{unit} and <= {hi:g}{unit}")
    return value


def _estimate_text(est, purpose: str = "run") -> str:
    """One line: the size estimate from the geometry (glacier_setup.costs.SizeEstimate) and the memory."""
    from glacier_setup.costs import available_memory, format_bytes

    avail = available_memory()
    return (f"estimate (from the ice volume, before any lattice): about {est.n_particles:.3g} particles and "
            f"{est.n_bonds:.3g} bonds, {format_bytes(est.needed(purpose))} of memory for the "
            f"{'run' if purpose == 'run' else 'packing'}"
            + (f" ({format_bytes(avail[0])} available)" if avail else ""))


def cmd_check(args) -> int:
    """Validate a configuration and estimate its size and memory from the geometry (refused if it would not fit);
    unless --fast also build the scene and check it (its sanity, the step)."""
    from glacier_setup.config import load_config
    from glacier_setup import sanity

    cfg = load_config(args.config, args.set)
    msg = f"{args.config}: ok ({cfg.scene.kind}, {_size_text(cfg)}, {cfg.particles.lattice})"
    from glacier_setup import presets

    for line in presets.describe(args.config, args.set):   # what model.preset chose (nothing without a preset)
        print(line)
    if args.fast:
        from .runner import estimate_scene

        for w in sanity.plausibility(cfg):
            print(f"hidem: warning: {w}", file=sys.stderr)
        _, est = estimate_scene(cfg)
        print(msg + "; scene not built (--fast)")
        print(_estimate_text(est))
        return 0
    from .runner import prepare

    packing, info = prepare(cfg)
    for w in info["warnings"]:
        print(f"hidem: warning: {w}", file=sys.stderr)
    tp = info["plan"]
    msg += (f"; {packing.n_particles} particles, {packing.n_bonds} bonds, critical dt {tp.dt_critical:.4g} s, "
            f"run dt {tp.dt_fracture:.4g} s")
    print(msg)
    for line in tp.describe():
        print(f"time steps: {line}")
    print(_cost_text(cfg, packing.n_particles, tp))
    if args.engines:
        from ..model.scene import ModelPlan

        print_engines(ModelPlan(cfg, packing, plan=tp).engine_plan())
    return 0


def _cost_text(cfg, n: int, plan) -> str:
    """One line: the run's expected steps, wall time and memory (glacier_setup.costs, from the step benchmark)."""
    from glacier_setup.costs import available_memory, estimate, format_bytes

    from ..model.scene import engines_choice
    from .runner import format_duration

    compiled, note = engines_choice(cfg)
    if note:
        print(f"hidem: warning: {note}", file=sys.stderr)
    e = estimate(cfg, n, plan, variant="default" if compiled else "python")
    if e is None:
        return ("estimate: no step benchmark (glacier_setup/data/step_cost.csv; make bench) to estimate the wall "
                "time and memory from")
    avail = available_memory()
    return (f"estimate: {e.steps:.3g} steps, about {format_duration(e.wall_s)} of wall time at "
            f"{e.us_per_particle_step:.2f} us per particle-step and {e.memory_bytes / 2 ** 30:.2f} GB of memory "
            + (f"of {format_bytes(avail[0])} available " if avail else "")
            + f"(from {e.source}; run.threads = {cfg.run.threads})")


def _size_text(cfg) -> str:
    if cfg.particles.size_convention == "hidem_scale":
        return f"HiDEM Scale {cfg.particles.diameter} m (sphere diameter {cfg.sphere_diameter:.4g} m)"
    return f"d = {cfg.particles.diameter} m (HiDEM Scale {cfg.hidem_scale:.4g} m)"


def print_engines(rows) -> None:
    """The labelled engine list in the scheme's order: group, label, YADE class, period in steps ("time": planned
    from simulated time), what it does."""
    print(f"{'group':<10} {'label':<16} {'YADE class':<22} {'every':>6}  what it does")
    for e in rows:
        print(f"{e.group:<10} {e.label:<16} {e.cls:<22} {e.period or 'time':>6}  {e.what}")


def cmd_run(args) -> int:
    from .runner import RunError, run_new, run_resume

    if args.resume:
        if args.config or args.out or args.from_dir:
            raise RunError("--resume DIR takes no CONFIG, --out or --from (the run folder has its config; "
                           "--set run.duration=T extends it)")
        return run_resume(Path(args.resume), progress=not args.no_progress, quiet=args.quiet, overrides=args.set)
    if not args.config or not args.out:
        raise RunError("hidem run needs CONFIG and --out DIR (or --resume DIR)")
    from glacier_setup.config import load_config

    cfg = load_config(args.config, args.set)
    return run_new(cfg, Path(args.out), force=args.force, progress=not args.no_progress, quiet=args.quiet,
                   config_file=str(args.config), overrides=args.set,
                   from_dir=Path(args.from_dir) if args.from_dir else None)


def cmd_post(args) -> int:
    from glacier_setup.config import TIME_MAX
    from postprocess.post import COMPARE_ENTRIES, compare_runs, post_run
    from postprocess.runfolder import RunFolder, check_replaceable, check_writable

    # every input is checked before anything is written
    _number(args.threshold, "--threshold", 0.0, 1.0, "", "the crevasse strain threshold (the seed's 0.01)")
    _number(args.window, "--window", 0.0, TIME_MAX, " s", "the averaging window of the velocity map")
    if args.compare:   # refuse a target that is not a comparison folder before writing anything
        check_replaceable(Path(args.compare), "comparison folder", COMPARE_ENTRIES)
        check_writable(Path(args.compare), "comparison folder")
    for d in args.dirs:
        RunFolder(d).require(results=True)
        check_writable(Path(d) / "post", "post-processing folder")
    for d in args.dirs:
        out = post_run(Path(d), window=args.window, threshold=args.threshold, vtk=not args.no_vtk,
                       gis=True if args.gis else None)
        print(f"{d}: wrote {out}")
    if args.compare:
        out = compare_runs([Path(d) for d in args.dirs], Path(args.compare))
        print(f"comparison: {out}")
    return 0


def cmd_sweep(args) -> int:
    from .sweep import SweepError, run_sweep

    if args.jobs < 1:
        raise SweepError(f"--jobs {args.jobs}: the number of runs at once must be >= 1")

    return run_sweep(Path(args.sweep), Path(args.out), jobs=args.jobs, scheduler=args.scheduler,
                     batch_table=args.yade_batch_table, dry_run=args.dry_run)


def cmd_export(args) -> int:
    from glacier_setup.config import load_config
    from glacier_setup.geometry import build_geometry
    from glacier_setup.gridio import write_hidem

    from .runner import RunError

    from glacier_setup.costs import check_raster
    from postprocess.runfolder import check_writable

    cfg = load_config(args.config, args.set)
    if bool(args.out) == bool(args.hidem):
        raise RunError("hidem export needs exactly one of --out FILE (the geometry grid) or --hidem DIR (a case)")
    if args.out:
        if args.buffer is not None or args.front_buffer is not None:
            raise RunError("--buffer and --front-buffer shape a HiDEM case: give them with --hidem DIR, not with "
                           "--out FILE (the geometry grid is written as it is)")
        check_writable(Path(args.out), "geometry file", folder=False)
        check_raster(cfg)
        n = write_hidem(args.out, build_geometry(cfg).grid())
        print(f"wrote {args.out} ({n} rows after HiDEM's count line; the model's frame: flow along x)")
        return 0
    from glacier_setup.hidem import CASE_ENTRIES, BUFFER_MAX, write_case
    from postprocess.runfolder import check_replaceable

    from .runner import prepare

    why = "the case's ice-free margin"
    _number(args.buffer, "--buffer", 0.0, BUFFER_MAX, " m", why, lo_open=False)
    _number(args.front_buffer, "--front-buffer", 0.0, BUFFER_MAX, " m", why, lo_open=False)
    out = Path(args.hidem)
    check_replaceable(out, "HiDEM case folder", CASE_ENTRIES)
    check_writable(out, "HiDEM case folder")
    packing, info = prepare(cfg, purpose="packing")
    dt = info["dt"]
    created = not out.exists()
    try:
        notes = write_case(cfg, packing, args.hidem, dt, buffer=args.buffer, front_buffer=args.front_buffer,
                           run_name=out.name or "case")
    except BaseException:
        if created and out.is_dir():   # remove the case folder this command made, and only what it wrote there
            for name in CASE_ENTRIES:
                if (out / name).is_file():
                    (out / name).unlink()
            try:
                out.rmdir()
            except OSError:
                pass
        raise
    print(f"wrote the HiDEM case {args.hidem} (geom.dat, inp.dat, README.txt); {packing.n_particles} particles "
          f"here at Scale {cfg.hidem_scale:.4g} m")
    for n in notes:
        print(f"  - {n}")
    return 0


def cmd_import_hidem(args) -> int:
    from glacier_setup.config import load_config
    from glacier_setup.hidem import HidemError, config_from_inp, write_config

    if args.keys:
        from glacier_setup.hidem import hidem_keys_markdown

        print(hidem_keys_markdown())
        return 0
    if not (args.inp and args.out):
        raise HidemError("hidem import-hidem needs INP.DAT and --out CONFIG.toml (or --keys)")
    from postprocess.runfolder import check_writable

    check_writable(Path(args.out), "configuration file", folder=False)
    warnings: list[str] = []
    over, notes = config_from_inp(args.inp, warnings, hidem_limits=args.hidem_limits)
    if args.quiet_start:
        over["bed.spring_start"] = "quiet"
        notes.append("bed.spring_start = \"quiet\" (--quiet-start): no particle is pushed by the bed at t = 0; HiDEM "
                     "pushes out every centre closer than Scale/2 to its bed")
    for w in warnings:
        print(f"hidem: warning: {w}", file=sys.stderr)
    if args.initial:
        over, notes = _weak_pattern_from_hidem(over, notes, args.initial, Path(args.out))
    out = write_config(over, warnings + notes, args.out, str(args.inp))
    load_config(out)  # the converted file must validate
    print(f"wrote {out} from {args.inp}; check it with: hidem check {out}")
    for n in notes:
        print(f"  - {n}")
    return 0


def _weak_pattern_from_hidem(over: dict, notes: list, initial: str, out: Path):
    """HiDEM's own weak bonds (its 0-step run ``initial``) as bonds.weak_file next to the configuration."""

    from glacier_setup.packing import write_weak_file
    from glacier_setup.hidem import CompareError, read_case_run, to_model_frame

    try:
        h = read_case_run(initial)
    except CompareError as exc:
        raise CompareError(f"--initial: {exc}") from None
    x0 = to_model_frame(h.x0)
    mids = 0.5 * (x0[h.bonds[h.weak, 0]] + x0[h.bonds[h.weak, 1]])
    path = out.with_name(out.stem + "_weak.txt")
    write_weak_file(path, mids, f"the HiDEM run {initial}")
    over = dict(over, **{"bonds.weak_file": str(path.resolve()), "bonds.porosity": 0.0})
    notes = notes + [f"the weak bonds are HiDEM's own ({int(h.weak.sum())} of {h.n_bonds}, "
                     f"{100 * h.weak.mean():.2f} %, from {initial}): bonds.weak_file = {path.name}"]
    return over, notes


def cmd_compare_hidem(args) -> int:
    from glacier_setup.hidem import write
    from postprocess.runfolder import RunFolder

    from postprocess.runfolder import check_writable

    out = Path(args.out)
    check_writable(out, "comparison folder")
    write(RunFolder(args.run).require(results=True), args.case, out, initial=args.initial)
    print((out / "hidem_compare.md").read_text(), end="")
    print(f"wrote {out / 'hidem_compare.md'}, {out / 'hidem_compare.json'} and {out / 'hidem_compare.png'}")
    return 0


def build_parser() -> argparse.ArgumentParser:
    p = argparse.ArgumentParser(prog="hidem", description="HiDEM glacier fracture on YADE")
    from glacier_setup import __version__

    p.add_argument("--version", action="version", version=f"hidem {__version__}")
    debug = "show the traceback of an error instead of its one line (also HIDEM_DEBUG=1)"
    p.add_argument("--debug", action="store_true", help=debug)
    sub = p.add_subparsers(dest="command", required=True)
    common = argparse.ArgumentParser(add_help=False)   # --debug after the command too (kept if given before it)
    common.add_argument("--debug", action="store_true", default=argparse.SUPPRESS, help=debug)

    c = sub.add_parser("check", parents=[common], help="validate a configuration (no simulation)")
    c.add_argument("config")
    c.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE")
    c.add_argument("--geometry", action="store_true", help=argparse.SUPPRESS)  # the default now; kept for scripts
    c.add_argument("--fast", action="store_true", help="validate the configuration and estimate the scene's size and "
                                                      "memory from its geometry: do not build the particles")
    c.add_argument("--engines", action="store_true",
                   help="print the labelled YADE engines of the scene it would build (label, class, period, what)")
    c.set_defaults(func=cmd_check)

    r = sub.add_parser("run", parents=[common], help="run a configuration into a run folder")
    r.add_argument("config", nargs="?")
    r.add_argument("--out", help="run folder to create")
    r.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE")
    r.add_argument("--force", action="store_true", help="overwrite an existing run folder")
    r.add_argument("--resume", metavar="DIR", help="continue an interrupted run from its newest checkpoint "
                                                   "(with --set run.duration=T: extend a finished one)")
    r.add_argument("--from", dest="from_dir", metavar="DIR",
                   help="start from the newest checkpoint of another run (same scene; fracture, run, output, "
                        "damping, settle and drag settings may differ)")
    r.add_argument("--quiet", action="store_true", help="log only to DIR/log.txt")
    r.add_argument("--no-progress", action="store_true", help="no progress bar")
    r.set_defaults(func=cmd_run)

    q = sub.add_parser("post", parents=[common], help="figures, VTK files and summary.json of run folders")
    q.add_argument("dirs", nargs="+")
    q.add_argument("--compare", metavar="OUT", help="also write comparison figures of all runs into OUT")
    q.add_argument("--window", type=float, default=1.0, help="s, averaging window of the velocity map (last W s)")
    q.add_argument("--threshold", type=float, default=0.01, help="crevasse strain threshold (seed: 0.01)")
    q.add_argument("--no-vtk", action="store_true", help="skip the ParaView files")
    q.add_argument("--gis", action="store_true", help="also write GeoTIFF rasters (crevasse density, largest strain, "
                                                      "surface speed) into post/gis/; always done for grid scenes")
    q.set_defaults(func=cmd_post)

    s = sub.add_parser("sweep", parents=[common], help="run a parameter sweep (one process per run, Dask)")
    s.add_argument("sweep")
    s.add_argument("--out", required=True)
    s.add_argument("--jobs", type=int, default=1, help="runs at once on a local cluster")
    s.add_argument("--scheduler", help="address of a running Dask scheduler (tcp://host:port)")
    s.add_argument("--yade-batch-table", metavar="FILE", help="only write the equivalent yade-batch table")
    s.add_argument("--dry-run", action="store_true", help="list the runs without running them")
    s.set_defaults(func=cmd_sweep)

    e = sub.add_parser("export", parents=[common],
                       help="the configured geometry as HiDEM's text grid, or a whole HiDEM case")
    e.add_argument("config")
    e.add_argument("--out", help="geometry file (count line, then x y surf base bed friction mask; this frame)")
    e.add_argument("--hidem", metavar="DIR", help="a HiDEM v2.1.1 case: geom.dat and inp.dat in HiDEM's frame")
    e.add_argument("--buffer", type=float, help="m, ice-free margin at the sides/upstream (default 4 cells or 4 s)")
    e.add_argument("--front-buffer", type=float, help="m, ice-free water beyond the front (default half the "
                                                      "thickest ice)")
    e.add_argument("--set", action="append", default=[], metavar="SECTION.KEY=VALUE")
    e.set_defaults(func=cmd_export)

    m = sub.add_parser("import-hidem", parents=[common],
                       help="translate a HiDEM v2.1.1 input file into a configuration")
    m.add_argument("inp", nargs="?", help="HiDEM's input file (inp.dat)")
    m.add_argument("--out", help="the TOML configuration to write")
    m.add_argument("--keys", action="store_true", help="print the table of every HiDEM v2.1.1 key and what it "
                                                        "becomes here (Markdown), and stop")
    m.add_argument("--initial", help="a 0-step HiDEM run of the same input: take its weak bonds (porosity) as "
                                     "they are, written to <out>_weak.txt")
    m.add_argument("--hidem-limits", action="store_true",
                   help="cut the lattice where HiDEM's ends (no centre below -3 b or above (Size - 1/2) b, "
                        "b = 2^(2/3) Scale; particles.hidem_limits) so that both codes run the same particles; "
                        "without it the ice is filled from its base to its surface and the import says how many "
                        "particles HiDEM would not place")
    m.add_argument("--quiet-start", action="store_true",
                   help="start the bed spring quiet (bed.spring_start = \"quiet\": each particle's bed at its "
                        "spring's rest level where it is placed) instead of HiDEM's start, which pushes out the "
                        "centres closer than Scale/2 to the bed")
    m.set_defaults(func=cmd_import_hidem)

    c = sub.add_parser("compare-hidem", parents=[common],
                       help="a run of an imported HiDEM case next to HiDEM's own run of it")
    c.add_argument("run", help="this model's run folder (of the configuration `hidem import-hidem` wrote)")
    c.add_argument("case", help="the HiDEM case folder after HiDEM ran (its input, res/ and work/ folders)")
    c.add_argument("--initial", help="a 0-step HiDEM run of the same input (its initial weak-bond pattern)")
    c.add_argument("--out", required=True, help="folder for hidem_compare.{md,json,png}")
    c.set_defaults(func=cmd_compare_hidem)
    return p


def main(argv: list[str] | None = None) -> int:
    args = build_parser().parse_args(argv)
    if getattr(args, "debug", False):
        os.environ["HIDEM_DEBUG"] = "1"   # also for the processes it starts (sweep points)
    errors = _input_errors()
    try:
        return int(args.func(args) or 0)
    except KeyboardInterrupt:
        print("hidem: interrupted", file=sys.stderr)
        return 130
    except Exception as exc:
        if debug_requested():
            raise
        if isinstance(exc, errors):
            return _fail(exc)
        if isinstance(exc, MemoryError):
            print("hidem: error: out of memory (the estimate of hidem check said it would fit: the scene is larger "
                  "than estimated or other programs took the memory); use larger particles or a smaller domain",
                  file=sys.stderr)
            return EXIT_INPUT
        if isinstance(exc, OSError):
            return _os_error(exc)
        return _internal(exc)


if __name__ == "__main__":
    sys.exit(main())
