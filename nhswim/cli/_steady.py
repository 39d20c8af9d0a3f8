"""``nhswim periodic``, ``nhswim sweep`` and ``nhswim calibrate``."""

from __future__ import annotations

import inspect
import json
import math
import os
import sys
from pathlib import Path
from typing import TYPE_CHECKING

from nhswim._bounds import MAX_COLLOCATION_POINTS
from nhswim._provenance import describe
from nhswim.cli import _swimmer
from nhswim.cli._options import (
    PARAM_MAX,
    add_json_option,
    add_model_options,
    add_swimmer_option,
    model_from,
    orbit_settings,
    param_type,
)
from nhswim.cli._types import (
    MACHINE,
    GridRange,
    Number,
    UsageError,
    add_allow_large,
    check_output_file,
    check_parquet,
    write_atomic,
)

if TYPE_CHECKING:
    import numpy as np

__all__ = ["register"]


#: Size caps (a 2-core, 24 GiB machine): collocation points per stroke (IPOPT's
#: memory grows about 0.4 MB per point: 8000 points took 3.3 GB and 23 s; the
#: bound ``periodic_orbit`` itself applies), the
#: harmonics of the harmonic balance (memory ~1.9 MB H^2: H = 50 took 4.7 GB
#: and 100 s), and the points of a sweep.
MAX_ELEMENTS = 2_000
MAX_HARMONICS = 50
MAX_GRID_N = 1_000
MAX_SWEEP_POINTS = 20_000


def _mesh_options(p) -> None:
    g = p.add_argument_group("collocation")
    g.add_argument(
        "--elements",
        type=Number(int, 4, cap=MAX_ELEMENTS, cost="about 1.6 MB and 10 ms per element"),
        default=None,
        help="finite elements per stroke (default: the fewest that meet --tol; 40 for a --swimmer)",
    )
    g.add_argument(
        "--tol",
        type=Number(float, 1e-14, 1e-2),
        default=1e-10,
        help="tolerance of the default mesh: relative error of the orbit's states at the "
        "mesh points (default 1e-10)",
    )
    g.add_argument(
        "--degree", type=Number(int, 1, 9), default=4, help="collocation points per element"
    )
    g.add_argument(
        "--scheme", choices=("legendre", "radau"), default="legendre", help="collocation nodes"
    )


def _check_mesh(args) -> None:
    if args.elements is None:
        return
    points = args.elements * args.degree
    if points > MAX_COLLOCATION_POINTS and not args.allow_large:
        raise UsageError(
            f"--elements x --degree = {points} collocation points is above "
            f"{MAX_COLLOCATION_POINTS}, the size bound for a {MACHINE} machine (about "
            f"{points * 0.4e-3:.0f} GB of IPOPT memory); add --allow-large to go past it "
            "deliberately"
        )


def register(subparsers) -> None:
    """Add the steady-state subcommands to the ``nhswim`` parser."""
    _add_periodic(subparsers)
    _add_hb(subparsers)
    _add_sweep(subparsers)
    _add_calibrate(subparsers)


def _add_periodic(subparsers) -> None:
    p = subparsers.add_parser(
        "periodic",
        help="periodic steady state by collocation",
        description="Solve one stroke of steady swimming directly: collocation with "
        "periodicity, solved by Newton's method (IPOPT where it fails) on the fewest elements "
        "that meet --tol; reports U_s, head-angle harmonics, fin force, Floquet multipliers "
        "and stability.",
    )
    add_model_options(p)
    add_swimmer_option(p)
    _mesh_options(p)
    p.add_argument(
        "--solver",
        choices=("auto", "newton", "ipopt"),
        default="auto",
        help="Newton's method, then IPOPT where it fails (auto), or either alone",
    )
    p.add_argument(
        "--out",
        type=Path,
        default=None,
        metavar="CSV",
        help="write the orbit sampled at 256 points to this CSV file",
    )
    add_json_option(p)
    add_allow_large(p)
    p.set_defaults(func=run_periodic)


def _add_hb(subparsers) -> None:
    h = subparsers.add_parser(
        "hb",
        help="harmonic balance (Fourier series in v and theta)",
        description="Solve the steady state by harmonic balance: v and theta as truncated "
        "Fourier series, residuals by trigonometric collocation, solved with IPOPT. With "
        "--harmonics 1 (the default) the speed is held constant, as in the paper. With "
        "--swimmer, a chain swimmer's reduced state (heading, passive joints, velocities) "
        "as Fourier series, solved by Newton's method (IPOPT where it fails); its states all "
        "carry the harmonics.",
    )
    add_model_options(h)
    add_swimmer_option(h)
    h.add_argument(
        "--harmonics",
        type=Number(int, 1, cap=MAX_HARMONICS, cost="memory grows as H^2: 4.7 GB at H = 50"),
        default=1,
        help="number of harmonics H",
    )
    h.add_argument(
        "--free-speed", action="store_true", help="give v its own harmonics also when H = 1"
    )
    add_json_option(h)
    add_allow_large(h)
    h.set_defaults(func=run_hb)


def _add_sweep(subparsers) -> None:
    s = subparsers.add_parser(
        "sweep",
        help="steady states on an a x omega grid (continuation in omega per a)",
        description="Map the steady state over amplitudes and frequencies: one continuation "
        "branch in omega per amplitude, every grid point solved (not interpolated).",
    )
    add_model_options(s, skip=("a", "omega"))
    add_swimmer_option(s)
    _mesh_options(s)
    count = Number(int, 1, cap=MAX_GRID_N, cost="a solve per point")
    s.add_argument(
        "--a-range",
        action=GridRange,
        value=param_type("a"),
        count=count,
        default=(0.1, 0.5, 5),
        help="amplitudes: N values from START to STOP [rad]",
    )
    s.add_argument(
        "--omega-range",
        action=GridRange,
        value=param_type("omega"),
        count=count,
        default=(math.pi, 4 * math.pi, 40),
        help="frequencies: N values from START to STOP [rad/s]",
    )
    s.add_argument(
        "--jobs",
        type=Number(int, 1, cap=max(1, os.cpu_count() or 1), cost="one process per core"),
        default=1,
        help="branches run in this many processes (1: serially here)",
    )
    s.add_argument(
        "--out",
        type=Path,
        default=None,
        metavar="FILE",
        help="write the table to FILE (.csv, or .parquet with pyarrow installed)",
    )
    add_json_option(s)
    s.add_argument("--quiet", action="store_true", help="no progress bar")
    add_allow_large(s)
    s.set_defaults(func=run_sweep)


def _add_calibrate(subparsers) -> None:
    c = subparsers.add_parser(
        "calibrate",
        help="drag coefficient that gives a target steady speed",
        description="Find the drag coefficient whose periodic orbit swims at a target speed "
        "(e.g. a CFD steady-swim speed); with --swimmer, the factor on every drag law of a "
        "chain swimmer (the first law's coefficient reported).",
    )
    add_model_options(c, skip=("drag",))
    add_swimmer_option(c)
    c.add_argument(
        "--target-speed",
        type=Number(float, 0.0, 1e3, lo_open=True),
        required=True,
        help="steady speed [m/s]",
    )
    c.add_argument(
        "--drag-range",
        type=Number(float, 0.0, PARAM_MAX, lo_open=True),
        nargs=2,
        default=(1e-6, 1e4),
        metavar=("LO", "HI"),
        help="search interval of the drag coefficient [N (m/s)^-1.5], LO < HI",
    )
    add_json_option(c)
    c.set_defaults(func=run_calibrate)


def _grid(spec) -> np.ndarray:
    import numpy as np

    start, stop, n = spec  # checked by GridRange
    return np.linspace(start, stop, int(n))


def run_periodic(args) -> int:
    from nhswim.steady import periodic_orbit

    _check_mesh(args)
    check_output_file(args.out, "--out", (".csv",))
    if args.swimmer is not None:  # chain swimmers
        return _swimmer.run_periodic(args)
    model = model_from(args)
    orbit = periodic_orbit(
        model,
        elements=args.elements,
        degree=args.degree,
        scheme=args.scheme,
        tol=args.tol,
        solver=args.solver,
        verify=True,
        allow_large=bool(getattr(args, "allow_large", False)),
    )
    if args.out is not None:
        frame = orbit.evaluate(np.linspace(0, orbit.period, 257))
        write_atomic(args.out, lambda tmp: frame.to_csv(tmp, index=False))
    summary = describe(
        orbit.summary(),
        parameters=orbit.params.as_dict(),
        settings=orbit_settings(args, elements=orbit.problem.elements),
    )
    if args.json:
        json.dump(summary, sys.stdout, indent=2)
        sys.stdout.write("\n")
        return 0
    mult = ", ".join(f"{abs(m):.6g}" for m in orbit.floquet_multipliers)
    print(
        f"nhswim periodic: {orbit.model_kind} model, a = {orbit.params.a:g}, "
        f"omega = {orbit.params.omega:.6g}, drag = {orbit.params.drag:g}"
    )
    print(f"  U_s          = {orbit.U_s:.10g} m/s")
    print(f"  theta        = {orbit.theta_c:.8g} cos + {orbit.theta_s:.8g} sin (rad)")
    print(f"  lambda_max   = {orbit.lambda_max:.8g} N,  mean thrust {orbit.mean_thrust:.8g} N")
    print(f"  Floquet |mu| = {mult}  ({'stable' if orbit.stable else 'UNSTABLE'})")
    print(
        f"  {orbit.status} ({orbit.solver}) in {orbit.iterations} iterations, "
        f"defect {orbit.defect:.1e} "
        f"(residual {orbit.residual:.1e}), "
        f"IDAS periodicity check {orbit.periodicity_error:.1e}"
    )
    return 0


def run_hb(args) -> int:
    from nhswim.steady import harmonic_balance

    if args.swimmer is not None:  # chain swimmers
        return _swimmer.run_hb(args)
    model = model_from(args)
    res = harmonic_balance(
        model,
        harmonics=args.harmonics,
        hold_speed=False if args.free_speed else None,
        allow_large=bool(getattr(args, "allow_large", False)),
    )
    if args.json:
        settings = {
            "method": "harmonic balance, trigonometric collocation",
            "harmonics": res.harmonics,
            "hold_speed": res.hold_speed,
            "samples": res.samples,
            "solver": res.solver,
            # the tolerance harmonic_balance was called with (its default)
            "tol": inspect.signature(harmonic_balance).parameters["tol"].default,
            "model": args.model,
        }
        doc = describe(res.summary(), parameters=res.params.as_dict(), settings=settings)
        json.dump(doc, sys.stdout, indent=2, default=float)
        sys.stdout.write("\n")
        return 0
    print(
        f"nhswim hb: {res.model_kind} model, H = {res.harmonics}, a = {res.params.a:g}, "
        f"omega = {res.params.omega:.6g}, drag = {res.params.drag:g}"
    )
    print(f"  U_s          = {res.U_s:.10g} m/s")
    print(f"  theta        = {res.theta_c:.8g} cos + {res.theta_s:.8g} sin (rad)")
    print(f"  lambda_max   = {res.lambda_max:.8g} N,  mean thrust {res.mean_thrust:.8g} N")
    print(
        f"  {res.status} ({res.solver}) in {res.iterations} iterations, "
        f"residual {res.max_residual:.1e}"
    )
    return 0


def _progress(total: int, quiet: bool):
    if quiet or not sys.stderr.isatty():
        return None
    try:
        from tqdm import tqdm
    except ImportError:  # pragma: no cover - tqdm is a dependency
        return None
    return tqdm(total=total, unit="point", file=sys.stderr)


def run_sweep(args) -> int:
    from concurrent.futures import ProcessPoolExecutor

    from nhswim.steady import sweep

    a = _grid(args.a_range)
    omega = _grid(args.omega_range)
    points = len(a) * len(omega)
    if points > MAX_SWEEP_POINTS and not args.allow_large:
        raise UsageError(
            f"--a-range N x --omega-range N = {points} points is above {MAX_SWEEP_POINTS}, "
            f"the size bound for a {MACHINE} machine (an orbit solve each); add "
            "--allow-large to go past it deliberately"
        )
    _check_mesh(args)
    if args.swimmer is not None and args.out is not None and args.out.suffix == ".parquet":
        raise UsageError(f"--out {args.out}: a --swimmer sweep writes .csv only")
    check_output_file(args.out, "--out", (".csv", ".parquet"))
    check_parquet(args.out, "--out")
    if args.swimmer is not None:  # chain swimmers
        return _swimmer.run_sweep(args, a, omega)
    args.a, args.omega = float(a[0]), float(omega[0])
    model = model_from(args)
    bar = _progress(len(a) * len(omega), args.quiet)
    mesh = dict(elements=args.elements, degree=args.degree, scheme=args.scheme, tol=args.tol)
    try:
        if args.jobs == 1:
            table = sweep(model, a=a, omega=omega, progress=bar, **mesh)
        else:
            with ProcessPoolExecutor(max_workers=args.jobs) as pool:
                table = sweep(model, a=a, omega=omega, executor=pool, progress=bar, **mesh)
    finally:
        if bar is not None:
            bar.close()
    if args.out is not None:
        if args.out.suffix.lower() == ".parquet":
            write_atomic(args.out, lambda tmp: table.to_parquet(tmp, index=False))
        else:
            write_atomic(args.out, lambda tmp: table.to_csv(tmp, index=False))
    if args.json:
        from nhswim.steady._continuation import _PREDICTOR_DEGREE

        settings = orbit_settings(
            args,
            elements=table.attrs.get("elements", args.elements),
            solver="newton",
            predictor_degree=_PREDICTOR_DEGREE,
            continuation="grid in omega per amplitude",
            jobs=args.jobs,
            a_range=list(args.a_range),
            omega_range=list(args.omega_range),
        )
        params = {k: v for k, v in model.params.as_dict().items() if k not in ("a", "omega")}
        records = json.loads(table.to_json(orient="records"))
        json.dump(describe(records, parameters=params, settings=settings), sys.stdout, indent=1)
        sys.stdout.write("\n")
    elif args.out is None:
        print(
            table[["a", "omega", "U_s", "theta_amplitude", "lambda_max", "stable"]].to_string(
                index=False
            )
        )
    else:
        print(f"nhswim sweep: {len(table)} points written to {args.out}")
    return 0


def run_calibrate(args) -> int:
    from nhswim.model import Params
    from nhswim.steady import calibrate_drag

    lo, hi = args.drag_range
    if not lo < hi:
        raise UsageError(f"--drag-range LO HI = {lo:g} {hi:g}: LO must be < HI")
    args.drag = None  # the preset's drag is only the starting point
    if args.swimmer is not None:
        return _swimmer.run_calibrate(args)
    params = model_from(args).params
    cal = calibrate_drag(
        params, args.target_speed, drag_range=tuple(args.drag_range), model=args.model
    )
    calibrated = cal.params
    assert isinstance(calibrated, Params)  # a slot car's calibration
    out = {
        "drag": cal.drag,
        "target_speed": cal.target_speed,
        "U_s": cal.orbit.U_s,
        "relative_error": cal.relative_error,
        "evaluations": cal.evaluations,
        "params": calibrated.as_dict(),
    }
    if args.json:
        settings = {
            "method": "root of U_s(drag) - target, periodic orbit per evaluation",
            "drag_range": list(args.drag_range),
            "model": args.model,
        }
        doc = describe(out, parameters=calibrated.as_dict(), settings=settings)
        json.dump(doc, sys.stdout, indent=2)
        sys.stdout.write("\n")
    else:
        print(
            f"nhswim calibrate: drag = {cal.drag:.10g} N (m/s)^-1.5 gives U_s = "
            f"{cal.orbit.U_s:.10g} m/s (target {cal.target_speed:g}, relative error "
            f"{cal.relative_error:.1e}, {cal.evaluations} orbit solves)"
        )
    return 0
