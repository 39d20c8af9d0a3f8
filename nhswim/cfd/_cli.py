"""``nhswim cfd`` subcommands: verify, run, resume, status, bench."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from nhswim.cfd.runs.registry import CASES, RANGES
from nhswim.cfd.slotcar.cases import SLOTCAR_CASES
from nhswim.cli._types import (
    MACHINE,
    Number,
    UsageError,
    add_allow_large,
    existing_dir,
    existing_file,
)

__all__ = ["register"]


def _print(obj, as_json: bool, args: argparse.Namespace | None = None) -> None:
    if as_json:
        from nhswim._provenance import CFD_UNITS, describe

        given = (
            {}
            if args is None
            else {
                k: (str(v) if isinstance(v, Path) else v)
                for k, v in vars(args).items()
                if k not in ("func", "json", "command", "cfd_command") and v is not None
            }
        )
        config = obj.get("config") if isinstance(obj.get("config"), dict) else {}
        folder = getattr(args, "folder", None)
        if not config and folder is not None and (Path(folder) / "config.json").is_file():
            config = json.loads((Path(folder) / "config.json").read_text())
        params = {k: v for k, v in config.items() if k in _PHYSICS_KEYS}
        settings = {**{k: v for k, v in config.items() if k not in _PHYSICS_KEYS}, **given}
        doc = describe(obj, parameters=params, settings=settings, table=CFD_UNITS)
        print(json.dumps(doc, indent=2, default=float))
    else:
        for k, v in obj.items():
            print(f"{k}: {v}")


#: Configuration keys that are the physics of a case (the rest are numerical settings).
_PHYSICS_KEYS = (
    "case",
    "re",
    "nu",
    "inflow",
    "kick",
    "kc",
    "amplitude",
    "frequency",
    "bodies",
    "motion",
    "initial_speed",
    "fin_thickness",
    "ib_width",
)


def _json(p) -> None:
    p.add_argument("--json", action="store_true", help="print the result as JSON on stdout")


def _progress(args) -> bool:
    """Progress on stderr if a terminal (whatever ``--json`` does), unless ``--no-progress``."""
    return not getattr(args, "no_progress", False) and sys.stderr.isatty()


def _no_progress(p) -> None:
    p.add_argument(
        "--no-progress",
        action="store_true",
        help="no progress bar on stderr (shown when stderr is a terminal, also with --json)",
    )


def _force_unlock(p) -> None:
    p.add_argument(
        "--force-unlock",
        action="store_true",
        help="take over the folder's lock (run.lock) when its holder is gone but cannot be "
        "shown to be: a process on another host whose heartbeat is recent; a live process "
        "on this host is never overridden",
    )


def _blowup_guard(func):
    def wrapped(args) -> int:
        from nhswim.cfd.errors import CFDError, CheckpointError, RunInterrupted

        try:
            return func(args)
        except RunInterrupted as exc:  # SIGINT / SIGTERM: checkpoint written, exit 130 / 143
            print(f"nhswim cfd {args.cfd_command}: {exc}", file=sys.stderr)
            return exc.exit_code
        except CFDError as exc:
            # a refused resume (CheckpointError) is the folder's fault: exit 2, not 1
            code = 2 if isinstance(exc, CheckpointError) else 1
            print(f"nhswim cfd {args.cfd_command}: {type(exc).__name__}: {exc}", file=sys.stderr)
            return code

    return wrapped


def _resolution(text: str) -> str | int:
    """A cylinder-domain resolution: a name or cells per diameter in [8, 200]."""
    from nhswim.cfd.verification.cylinder import CYLINDER_RESOLUTIONS

    names = ", ".join(CYLINDER_RESOLUTIONS)
    if text in CYLINDER_RESOLUTIONS:
        return text
    try:
        v = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"{text!r} is not one of {names} or an integer number of cells per diameter in [8, 200]"
        ) from None
    if not 8 <= v <= 200:
        raise argparse.ArgumentTypeError(f"{v} cells per diameter is not in [8, 200]")
    return v


#: Reynolds numbers the cylinder verification accepts (those of cylinder_setup).
_CYLINDER_RE = (0.0, 1e4)


def _verify_cylinder(args) -> int:
    for opt in ("n", "nu"):
        if getattr(args, opt) is not None:
            raise ValueError(f"--{opt} does not apply to case cylinder (use --re and --resolution)")
    re = 100.0 if args.re is None else args.re
    lo, hi = _CYLINDER_RE
    if not lo < re <= hi:
        raise ValueError(
            f"--re = {re:g} is not in the allowed range ({lo:g}, {hi:g}] for case cylinder"
        )
    try:
        from nhswim.cfd.verification.immersed import cylinder_flow
    except ImportError as exc:
        from nhswim.cfd.errors import CFDError

        raise CFDError(f"the cylinder verification is not available ({exc})") from None
    out = cylinder_flow(
        re,
        "default" if args.resolution is None else args.resolution,
        cycles=20 if args.cycles is None else args.cycles,
        t_max=args.t_max,
        progress=_progress(args),
        forcing=args.forcing or "diffuse",
    )
    _print(out, args.json, args)
    return 0


@_blowup_guard
def _verify(args) -> int:
    from nhswim.cfd._cli_verify_ib import IB_CASES, IB_OPTIONS
    from nhswim.cfd._cli_verify_ib import run as run_ib
    from nhswim.cfd.verification import flows as verify

    if args.case in IB_CASES:
        _print(run_ib(args), args.json, args)
        return 0
    for opt in IB_OPTIONS:
        if opt == "forcing" and args.case == "cylinder":
            continue
        if getattr(args, opt, None) is not None:
            flag = "--" + opt.replace("_", "-")
            only = "cylinder, foil, taylor-couette" if opt == "forcing" else "foil, taylor-couette"
            raise ValueError(f"{flag} applies only to cases {only}")
    if args.case == "cylinder":
        return _verify_cylinder(args)
    for opt in ("resolution", "cycles", "t_max"):
        if getattr(args, opt) is not None:
            raise ValueError(f"--{opt.replace('_', '-')} applies only to case cylinder")
    ns = args.n
    if args.case in ("taylor-green", "taylor-green-box"):
        box = args.case == "taylor-green-box"
        ns = ns or [16, 32, 64]
        if len(ns) > 1:
            res = verify.taylor_green_space(ns, box=box, nu=args.nu)
            out = {
                "case": res["case"],
                "n": res["n"],
                "errors": [
                    {
                        k: r[k]
                        for k in ("h", "dt", "err_u", "err_v", "err_l2", "err_p", "max_divergence")
                    }
                    for r in res["runs"]
                ],
                "order_u": res["order_u"],
                "order_l2": res["order_l2"],
                "order_p": res["order_p"],
            }
        else:
            out = verify.taylor_green_errors(ns[0], box=box, nu=args.nu)
            out["case"] = args.case
    else:
        ns = ns or [64]
        re = args.re or 100.0
        runs = [verify.cavity_errors(re, n, progress=_progress(args)) for n in ns]
        out = {"case": "cavity", "re": re, "n": ns, "errors": runs}
        if len(ns) > 1:
            # Ghia et al. carry their own error of a few 1e-3, so this is not an order of
            # accuracy of the solver; it shows how the difference from the tables evolves
            out["order_u_rms_vs_ghia"] = verify.observed_orders(
                [1 / n for n in ns], [r["u_rms_error"] for r in runs]
            )
    _print(out, args.json, args)
    return 0


#: ``run`` options passed to the case as they are (``None``: not given).
_RUN_OPTIONS = (
    "n",
    "re",
    "t_end",
    "dt",
    "cfl",
    "resolution",
    "inflow",
    "kick",
    "kc",
    "amplitude",
    "frequency",
    "coupling",
    "checkpoint_every",
    "series_every",
    "snapshot_interval",
    "max_steps",
    "max_periods",
    "initial_speed",
    "forcing",
    "domain_scale",
    "first_checkpoint_s",
)


def _read_options(path: str | None) -> dict:
    if path is None:
        return {}
    try:
        with open(path) as f:
            opts = json.load(f)
    except OSError as exc:
        raise ValueError(f"--options {path!r} cannot be read ({exc.strerror})") from None
    except json.JSONDecodeError as exc:
        raise ValueError(f"--options {path!r} is not valid JSON ({exc})") from None
    if not isinstance(opts, dict):
        raise ValueError(f"--options {path!r} must hold a JSON object of case/run options")
    return opts


def _one_run_hint(res: dict, command: str) -> str | None:
    """The line that says what a one-run steady verdict does and does not bound."""
    swim = res.get("swim") or {}
    if res.get("state") != "steady" or not swim.get("steady"):
        return None
    bound = swim.get("U_s_bound")
    told = "" if bound is None else f" (bound {100 * bound:.2g} %)"
    return (
        f"nhswim cfd {command}: U_s is steady by the one-run fit{told}; a relaxation "
        "slower than the periods fitted is not seen: 'nhswim cfd bracket' bounds U_s "
        "from below and above"
    )


def _print_with_hint(res: dict, args: argparse.Namespace) -> None:
    _print(res, args.json, args)
    hint = _one_run_hint(res, args.cfd_command)
    if hint is not None:
        print(hint, file=sys.stderr)


@_blowup_guard
def _run(args) -> int:
    from nhswim.cfd.runs.run import run_case

    _check_run(args)
    opts = _read_options(args.options)
    opts.update({k: getattr(args, k) for k in _RUN_OPTIONS if getattr(args, k) is not None})
    if args.parquet:
        opts["series_parquet"] = True
    res = run_case(
        args.case,
        args.folder,
        overwrite=args.overwrite,
        force_unlock=args.force_unlock,
        progress=_progress(args),
        warm_start=args.warm_start,
        warm_speed=args.warm_speed,
        **opts,
    )
    _print_with_hint(res, args)
    return 0


@_blowup_guard
def _resume(args) -> int:
    from nhswim.cfd.runs.run import resume

    res = resume(
        args.folder,
        t_end=args.t_end,
        max_steps=args.max_steps,
        force_unlock=args.force_unlock,
        progress=_progress(args),
    )
    _print_with_hint(res, args)
    return 0


@_blowup_guard
def _status(args) -> int:
    from nhswim.cfd.runs.run import run_status

    res = run_status(args.folder)
    if not args.json:
        res = {k: v for k, v in res.items() if k != "config"}
    _print(res, args.json, args)
    return 0


def _bench(args) -> int:
    from nhswim.cfd.backend.bench import bench_ib, bench_step

    _check_bench(args)
    if args.ib:
        if args.baseline:
            raise ValueError("--baseline and --ib cannot be combined")
        _print(
            bench_ib(args.nx, args.ny, stretched=args.stretched, steps=args.steps), args.json, args
        )
        return 0
    res = bench_step(
        args.nx, args.ny, stretched=args.stretched, steps=args.steps, baseline=args.baseline
    )
    _print(res, args.json, args)
    return 0


#: Size caps for a 2-core, 24 GiB machine (``--allow-large`` lifts them): cells
#: per direction of a grid case (memory about 240 B per cell, time about 150 ns
#: per cell and step on one core), benchmark cells, stroke periods of a
#: slot-car case, snapshots of a run.
MAX_N = 1024
MAX_BENCH_CELLS = 20_000_000
MAX_PERIODS = 2000
MAX_SNAPSHOTS = 10_000
#: The benchmark grid's stretched x axis cannot be built beyond 2007 cells.
# the benchmark grid's bounds, as nhswim.cfd.backend.bench states them (that module is
# not imported here, to keep the parser light; a test checks they agree)
MIN_BENCH_NX = 51
MIN_BENCH_NY_STRETCHED = 36
MAX_BENCH_NX = 2000

#: Times (in the case's units) and time steps: anything beyond is a typo, not a run.
_TIME = Number(float, 0.0, 1e6, lo_open=True)
_COUNT = Number(int, 1, 10**9)
_STEPS = Number(int, 1, cap=10**8, cost="about 0.2 s per step on a million cells")


def _case_range(key: str) -> Number:
    """The checked type of a body-case option, from the case's own ranges."""
    lo, hi, open_lo = RANGES[key]
    return Number(float, lo, hi, lo_open=open_lo)


def _check_bench(args) -> None:
    cells = args.nx * args.ny
    if cells > MAX_BENCH_CELLS and not args.allow_large:
        raise UsageError(
            f"--nx x --ny = {cells} cells is above {MAX_BENCH_CELLS}, the size "
            f"bound for a {MACHINE} machine (about {cells * 240 / 2**30:.0f} GiB); "
            "add --allow-large to go past it deliberately"
        )


def _check_run(args) -> None:
    """What parsing cannot check of ``cfd run``, before the case is built."""
    if args.parquet:
        import importlib.util

        if importlib.util.find_spec("pyarrow") is None:
            raise UsageError(
                "--parquet: writing series.parquet needs pyarrow (pip install pyarrow)"
            )
    if args.snapshot_interval is not None and args.t_end is not None:
        count = args.t_end / args.snapshot_interval
        if count > MAX_SNAPSHOTS and not args.allow_large:
            raise UsageError(
                f"--t-end / --snapshot-interval = {count:.3g} snapshots is above "
                f"{MAX_SNAPSHOTS}, the size bound for a {MACHINE} machine (a "
                "NetCDF file each); add --allow-large to go past it deliberately"
            )


def register(subparsers) -> None:
    """Add the ``cfd`` command and its subcommands to an argparse subparsers object."""
    cfd = subparsers.add_parser(
        "cfd",
        help="2-D Navier-Stokes reference solver",
        description="2-D incompressible Navier-Stokes reference solver.",
    )
    sub = cfd.add_subparsers(
        dest="cfd_command", metavar="SUBCOMMAND", parser_class=type(cfd), help="what to run"
    )
    sub.required = True

    p = sub.add_parser(
        "verify",
        help="run a verification case and print its errors",
        description="Run a verification case and print its errors; for "
        "cylinder, the Strouhal number, mean drag, lift amplitude and grid.",
    )
    p.add_argument(
        "case",
        choices=[
            "taylor-green",
            "taylor-green-box",
            "cavity",
            "cylinder",
            "foil",
            "taylor-couette",
        ],
        help="verification case",
    )
    p.add_argument(
        "--n",
        type=Number(int, 4, 4096, cap=MAX_N, cost="n^2 cells, about 240 B each"),
        nargs="+",
        help="cells per direction (a list gives observed "
        "orders); Taylor-Green and cavity (default: 16 32 64; cavity 64)",
    )
    p.add_argument(
        "--re",
        type=Number(float, 0.0, 1e4, lo_open=True),
        help="Reynolds number: cavity 100 or 1000; cylinder U D / nu in (0, 10000] (default: 100)",
    )
    p.add_argument(
        "--nu",
        type=Number(float, 0.0, 100.0, lo_open=True),
        help="Taylor-Green viscosity, in (0, 100] (default: the case's, 0.1)",
    )
    p.add_argument(
        "--resolution",
        type=_resolution,
        help="cylinder only: coarse, default, "
        "fine, finer (16, 24, 32, 48 cells per diameter) or a number in [8, 200] "
        "(default: default)",
    )
    p.add_argument(
        "--cycles",
        type=Number(int, 2, 1000),
        help="cylinder: shedding cycles to run (statistics over the last half), in "
        "[2, 1000] (default 20); foil with --heave: motion periods (default 8)",
    )
    p.add_argument(
        "--t-max",
        type=_TIME,
        help="cylinder only: stop at this time "
        "(D/U) even if fewer cycles were reached, in (0, 1e6]",
    )
    from nhswim.cfd._cli_verify_ib import add_options as add_ib_options

    add_ib_options(p)
    _no_progress(p)
    _json(p)
    add_allow_large(p)
    p.set_defaults(func=_verify)

    slotcar_names = (*SLOTCAR_CASES, "case1", "case2", "case3", "case4")
    p = sub.add_parser(
        "run",
        help="run a case into a run folder",
        description="Run a named case from its initial condition into a run "
        "folder (series.csv, snapshots, checkpoints).  Options not given keep "
        "the case's defaults (nhswim.cfd.runs.cases).  The Table 2 slot-car cases "
        "(case1_t10_a02_re3 ... case4_t40_a02_re3, or case1 ... case4 for the "
        "baselines) run until steady swimming or --max-periods.  One process "
        "at a time runs a folder (a second one exits 2 naming the holder of its "
        "lock, run.lock); SIGINT or SIGTERM finish the step, write a checkpoint "
        "and exit 130 or 143 (continue with resume).",
    )
    p.add_argument(
        "case",
        choices=(*CASES, *slotcar_names),
        metavar="case",
        help=f"case name: one of {', '.join(CASES)}, or a Table 2 slot-car case "
        f"({', '.join(slotcar_names)})",
    )
    p.add_argument("folder", help="run folder to create (or, with --overwrite, to replace)")
    p.add_argument(
        "--options",
        metavar="FILE",
        type=existing_file,
        help="JSON file with case "
        "and run options (e.g. bodies, motion); the options below override it",
    )
    p.add_argument(
        "--n",
        type=Number(int, 4, 4096, cap=MAX_N, cost="about n^2 cells, 240 B each"),
        help="cells per unit length (grid cases), in [4, 4096]",
    )
    p.add_argument(
        "--re",
        type=Number(float, 0.0, 1e6, lo_open=True),
        help="Reynolds number, sets nu = 1/re, in (0, 1e6]",
    )
    p.add_argument(
        "--resolution",
        help="body cases: coarse, default, fine, finer or cells per "
        "diameter in [8, 200]; slot-car cases and channel: a slot-car resolution "
        "(C0, coarse, medium, fine, reference, R1, R2, R3; default coarse)",
    )
    p.add_argument(
        "--domain-scale",
        type=Number(float, 1.0, 8.0),
        help="slot-car cases: the far field's size over the resolution's, in [1, 8], "
        "with the same fine box and no larger growth ratio (default 1)",
    )
    p.add_argument(
        "--max-periods",
        type=Number(int, 1, cap=MAX_PERIODS, cost="hours per 100 periods at the finer resolutions"),
        help="slot-car cases: stop after this many stroke periods if not steady (default 100)",
    )
    p.add_argument(
        "--initial-speed",
        type=Number(float, 0.0, 10.0, lo_open=True),
        help="slot-car cases: initial swimming speed U(0) in L/T, in (0, 10] "
        "(default 1, the paper's)",
    )
    p.add_argument(
        "--inflow",
        type=_case_range("inflow"),
        help="inflow speed U (L/T), in [-10, 10]; 0 for fluid at rest",
    )
    p.add_argument(
        "--kick",
        type=_case_range("kick"),
        help="cylinder: peak surface speed of the start-up spin over U, in [0, 2] (0: none)",
    )
    p.add_argument(
        "--kc",
        type=_case_range("kc"),
        help="oscillating-cylinder: Keulegan-Carpenter number U_max T / D, in (0, 50]",
    )
    p.add_argument(
        "--amplitude",
        type=_case_range("amplitude"),
        help="pitching-plate: pitch amplitude (rad), in [0, pi/2]",
    )
    p.add_argument(
        "--frequency",
        type=_case_range("frequency"),
        help="pitching-plate: pitch frequency (U/D), in (0, 10]",
    )
    p.add_argument(
        "--coupling",
        choices=["explicit", "subiterations"],
        help="coupling of free bodies to the flow (default explicit)",
    )
    p.add_argument(
        "--forcing",
        choices=["diffuse", "sharp"],
        help="slot-car cases: the fin's immersed-boundary forcing (default diffuse)",
    )
    p.add_argument("--t-end", type=_TIME, help="end time, in (0, 1e6] (default: the case's)")
    p.add_argument("--dt", type=_TIME, help="fixed time step, in (0, 1e6] (default: adaptive)")
    p.add_argument(
        "--cfl",
        type=Number(float, 0.0, 1.0, lo_open=True),
        help="Courant number target, in (0, 1] (default: the case's)",
    )
    p.add_argument(
        "--checkpoint-every", type=_COUNT, help="steps between checkpoints (default: the case's)"
    )
    p.add_argument(
        "--series-every", type=_COUNT, help="steps between rows of series.csv (default: the case's)"
    )
    p.add_argument(
        "--snapshot-interval",
        type=_TIME,
        help="time between snapshots (default: only the final one)",
    )
    p.add_argument(
        "--max-steps",
        type=_STEPS,
        help="stop (with a checkpoint) after this many steps (default: no limit)",
    )
    p.add_argument(
        "--first-checkpoint",
        type=Number(float, 0.0, 1e6),
        dest="first_checkpoint_s",
        metavar="SECONDS",
        help="write a first checkpoint after this many seconds of wall time, whatever "
        "--checkpoint-every says (default 60)",
    )
    p.add_argument(
        "--parquet", action="store_true", help="also write series.parquet (needs pyarrow)"
    )
    p.add_argument("--overwrite", action="store_true", help="replace a run in the folder")
    p.add_argument(
        "--from",
        dest="warm_start",
        metavar="RUNDIR",
        type=existing_dir,
        help="slot-car cases: start from the flow and body state of the newest checkpoint "
        "of the slot-car run folder RUNDIR (same resolution, checkpoint at the end of a "
        "stroke period) instead of from rest, with this run's own clock from t = 0 and "
        "configuration",
    )
    p.add_argument(
        "--warm-speed",
        type=Number(float, 0.0, 10.0, lo_open=True),
        metavar="U",
        help="with --from: start at swimming speed U (L/T, in (0, 10]) instead of the "
        "source's, its flow shifted by the difference",
    )
    _force_unlock(p)
    _no_progress(p)
    _json(p)
    add_allow_large(p)
    p.set_defaults(func=_run)

    from nhswim.cfd import _cli_bracket

    def _common(q) -> None:
        _no_progress(q)
        _json(q)

    _cli_bracket.add_parser(sub, _common)
    sub.choices["bracket"].set_defaults(
        func=_blowup_guard(lambda args: _cli_bracket.run(args, _print))
    )

    p = sub.add_parser(
        "resume",
        help="continue a run from its newest valid checkpoint",
        description="Continue a run bit-identically from its newest checkpoint "
        "whose SHA-256 verifies (saying so when newer ones are corrupt or "
        "missing).  An edited config.json or a run that is still alive is "
        "refused (exit 2), and so is a folder that another process runs (its lock "
        "run.lock names it).  SIGINT or SIGTERM finish the step, write a checkpoint and "
        "exit 130 or 143.",
    )
    p.add_argument("folder", type=existing_dir, help="run folder (an existing one)")
    p.add_argument("--t-end", type=_TIME, help="new end time, in (0, 1e6] (default: the run's)")
    p.add_argument(
        "--max-steps",
        type=_STEPS,
        help="stop (with a checkpoint) after this many steps (default: no limit)",
    )
    _force_unlock(p)
    _no_progress(p)
    _json(p)
    add_allow_large(p)
    p.set_defaults(func=_resume)

    p = sub.add_parser(
        "status",
        help="print the status of a run folder",
        description="Print the status of a run folder: a run recorded as "
        "running whose process is gone (or whose heartbeat is stale) is "
        "reported as interrupted, with the checkpoint a resume would use.",
    )
    p.add_argument("folder", type=existing_dir, help="run folder (an existing one)")
    p.add_argument(
        "--json",
        action="store_true",
        help="print the result as JSON on stdout (with the configuration)",
    )
    p.set_defaults(func=_status)

    p = sub.add_parser(
        "bench",
        help="time the step on a benchmark grid",
        description="Time the solver step on a benchmark grid (and, with --ib, "
        "the immersed boundary with one moving foil).",
    )
    p.add_argument(
        "--nx",
        type=Number(int, MIN_BENCH_NX, MAX_BENCH_NX),
        required=True,
        help=f"cells along x (always stretched), in [{MIN_BENCH_NX}, {MAX_BENCH_NX}]",
    )
    p.add_argument(
        "--ny",
        type=Number(int, 16, 100_000),
        required=True,
        help=f"cells along y, in [16, 100000] (with --stretched in "
        f"[{MIN_BENCH_NY_STRETCHED}, {MAX_BENCH_NX}]); --nx x --ny at most 2e7 "
        "without --allow-large",
    )
    p.add_argument("--stretched", action="store_true", help="stretch both directions")
    p.add_argument(
        "--steps",
        type=Number(int, 1, cap=1000, cost="three timed rounds"),
        default=10,
        help="steps per timed round",
    )
    p.add_argument("--baseline", action="store_true", help="also time the spsolve baseline (slow)")
    p.add_argument(
        "--ib",
        action="store_true",
        help="time the immersed boundary with one "
        "pitching and heaving foil instead (side by side with the bare step)",
    )
    _json(p)
    add_allow_large(p)
    p.set_defaults(func=_bench)
