"""``nhswim simulate``: the low-order model from the command line."""

from __future__ import annotations

import argparse
import json
import math
import sys
from pathlib import Path

from nhswim._bounds import MAX_PERIODS, MAX_SAMPLES
from nhswim.cli import _swimmer
from nhswim.cli._options import (
    add_json_option,
    add_model_options,
    add_swimmer_option,
    model_from,
    simulate_document,
    write_json,
)
from nhswim.cli._types import (
    MACHINE,
    Number,
    UsageError,
    add_allow_large,
    check_output_dir,
    check_output_file,
    write_atomic,
)

__all__ = ["check_simulate_args", "initial_item", "register", "run_simulate"]

#: Size caps of ``simulate`` (a 2-core, 24 GiB machine): strokes, samples per
#: stroke and their product (output rows; ~8 float64 columns and copies). The
#: strokes and the product are the bounds ``simulate`` itself applies.
MAX_SAMPLES_PER_PERIOD = 10_000

#: IDAS tolerances below these are under round-off and make IDAS crawl.
RTOL = Number(float, 1e-14, 0.1)
ATOL = Number(float, 1e-16, 1.0)


def register(subparsers) -> None:
    """Add the ``simulate`` subcommand to the ``nhswim`` parser."""
    p = subparsers.add_parser(
        "simulate",
        help="integrate the slot-car model from rest with IDAS",
        description=(
            "Integrate the two-body slot-car swimmer from rest (or a given state) with "
            "SUNDIALS IDAS, report the steady swimming state and write the time series. "
            "Parameter defaults are the chosen preset's (Table 1 of the paper by default)."
        ),
    )
    add_model_options(p)
    add_swimmer_option(p)
    p.add_argument(
        "--initial",
        action="append",
        type=initial_item,
        metavar="NAME=VALUE",
        help="with --swimmer: initial value of a state entry (repeatable), e.g. y_dot=0.45",
    )
    p.add_argument(
        "--periods",
        type=Number(int, 1, cap=MAX_PERIODS, cost="about 2 ms and 4 kB per stroke at 64 samples"),
        default=150,
        help="number of strokes to integrate",
    )
    p.add_argument(
        "--samples-per-period",
        type=Number(int, 8, cap=MAX_SAMPLES_PER_PERIOD, cost="the output's rows"),
        default=64,
        help="output samples per stroke (steady-state analysis uses them)",
    )
    p.add_argument("--rtol", type=RTOL, default=1e-10, help="IDAS relative tolerance")
    p.add_argument("--atol", type=ATOL, default=1e-12, help="IDAS absolute tolerance")
    p.add_argument(
        "--steady-tol",
        type=Number(float, 0.0, 1.0, lo_open=True, hi_open=True),
        default=1e-7,
        help="relative stroke-to-stroke change below which the run is steady",
    )
    p.add_argument(
        "--v0",
        type=Number(float, -1e3, 1e3),
        default=0.0,
        help="initial forward speed [m/s] (the slot car; with --swimmer: x_dot)",
    )
    p.add_argument(
        "--theta0",
        type=Number(float, -math.pi, math.pi),
        default=0.0,
        help="initial head angle [rad]",
    )
    _output_options(p)
    add_allow_large(p)
    p.set_defaults(func=run_simulate)


def initial_item(text: str) -> tuple[str, float]:
    """An argparse ``type``: ``NAME=VALUE`` with a finite VALUE (the name is checked later)."""
    key, sep, value = text.partition("=")
    if not sep or not key.strip():
        raise argparse.ArgumentTypeError(f"{text!r} is not NAME=VALUE")
    try:
        v = float(value)
    except ValueError:
        raise argparse.ArgumentTypeError(f"{text!r}: {value!r} is not a number") from None
    if not math.isfinite(v):
        raise argparse.ArgumentTypeError(f"{text!r}: the value must be a finite number")
    return key.strip(), v


def _output_options(p) -> None:
    """The files and the summary format of ``simulate``."""
    p.add_argument(
        "--out",
        type=Path,
        default=None,
        metavar="CSV",
        help="write the time series to this CSV file (a new file or a regular one)",
    )
    p.add_argument(
        "--plot",
        type=Path,
        default=None,
        metavar="PNG",
        help="write an overview figure to this PNG file",
    )
    p.add_argument(
        "--out-dir",
        type=Path,
        default=None,
        metavar="DIR",
        help="write simulation.csv, summary.json and overview.png into DIR",
    )
    add_json_option(p)


_FOLDER_FILES = ("simulation.csv", "summary.json", "overview.png")


def check_simulate_args(args) -> None:
    """Everything about ``simulate``'s options that parsing alone cannot check.

    Raises
    ------
    UsageError
        For a size above its cap, an unwritable output or ``--initial``
        without ``--swimmer``; before any computation.
    """
    rows = args.periods * args.samples_per_period
    if rows > MAX_SAMPLES and not args.allow_large:
        raise UsageError(
            f"--periods x --samples-per-period = {rows} output samples is above "
            f"{MAX_SAMPLES}, the size bound for a {MACHINE} machine (about "
            f"{rows * 8 * 8 * 4 / 2**30:.0f} GiB); add --allow-large to go past it deliberately"
        )
    if args.plot is not None and args.swimmer is not None:
        raise UsageError("--plot applies to the slot car only (not with --swimmer)")
    if args.initial and args.swimmer is None:
        raise UsageError(
            "--initial applies with --swimmer only (the slot car takes --v0, --theta0)"
        )
    check_output_file(args.out, "--out", (".csv",))
    check_output_file(args.plot, "--plot", (".png", ".pdf", ".svg"))
    names = _FOLDER_FILES if args.swimmer is None else _FOLDER_FILES[:2]
    check_output_dir(args.out_dir, "--out-dir", names)


def run_simulate(args) -> int:
    """Run ``nhswim simulate`` with parsed arguments; returns the exit status."""
    from nhswim.integrate import simulate

    check_simulate_args(args)
    if args.swimmer is not None:  # chain swimmers
        return _swimmer.run_simulate(args)
    model = model_from(args)
    res = simulate(
        model,
        periods=args.periods,
        samples_per_period=args.samples_per_period,
        rtol=args.rtol,
        atol=args.atol,
        steady_tol=args.steady_tol,
        initial={"v": args.v0, "theta": args.theta0},
        allow_large=bool(getattr(args, "allow_large", False)),
    )
    summary = simulate_document(res.summary(), args, model.params.as_dict())
    if args.out_dir is not None:
        _write_csv(res, args.out_dir / "simulation.csv")
        write_json(summary, args.out_dir / "summary.json")
        _plot(res, args.out_dir / "overview.png")
    if args.out is not None:
        _write_csv(res, args.out)
    if args.plot is not None:
        _plot(res, args.plot)
    if args.json:
        json.dump(summary, sys.stdout, indent=2)
        sys.stdout.write("\n")
    else:
        _print_summary(res, args)
    return 0


def _write_csv(res, path: Path) -> None:
    write_atomic(path, lambda tmp: res.frame.to_csv(tmp, index=False, float_format="%.17g"))


def _plot(res, path: Path) -> None:
    from nhswim.plotting import plot_overview

    write_atomic(path, lambda tmp: plot_overview(res, tmp))


def _print_summary(res, args) -> None:
    p = res.params
    print(
        f"nhswim simulate: {res.model_kind} model, a = {p.a:g} rad, omega = {p.omega:.6g} rad/s, "
        f"drag = {p.drag:g}, {len(res.cycle)} strokes"
    )
    if res.steady:
        s = res.steady_state
        print(f"  steady after {res.periods_to_steady} strokes (tolerance {res.steady_tol:g})")
        print(f"  U_s          = {s.U_s:.8g} m/s")
        print(
            f"  theta        = {math.degrees(s.theta_amplitude):.6g} deg first-harmonic amplitude, "
            f"phase {math.degrees(s.theta_phase):.5g} deg"
        )
        print(f"  lambda_max   = {s.lambda_max:.6g} N")
        print(f"  mean thrust  = {s.mean_thrust:.6g} N (mean drag {s.mean_drag:.6g} N)")
    else:
        last = res.cycle["change"].iloc[-1]
        print(
            f"  NOT steady: last stroke-to-stroke change {last:.3g} > {res.steady_tol:g}; "
            "no steady-state values reported (increase --periods)"
        )
    for label, path in (("CSV", args.out), ("figure", args.plot), ("folder", args.out_dir)):
        if path is not None:
            print(f"  {label}: {path}")
