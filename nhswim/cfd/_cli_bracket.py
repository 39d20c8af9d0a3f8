"""``nhswim cfd bracket``: a slot car's steady speed between a run from below and one from above."""

from __future__ import annotations

import argparse
from collections.abc import Callable
from pathlib import Path

from nhswim.cfd.slotcar.cases import SLOTCAR_CASES
from nhswim.cli._types import Number, existing_dir

__all__ = ["add_parser"]


def add_parser(sub, common) -> None:
    """Add ``bracket`` to the ``cfd`` subparsers; ``common(p)`` adds --no-progress and --json."""
    p = sub.add_parser(
        "bracket",
        help="a slot car's steady speed between a run from below and one from above",
        description="Run a slot-car case twice, from a speed below its limit and from one "
        "above, a few periods at a time (side by side with --jobs 2), until their period "
        "means agree within --tol: the limit lies between them, so half the gap bounds the "
        "mid-point's distance to it.  The two runs are ROOT/below and ROOT/above; calling "
        "it again continues them.",
    )
    names = (*SLOTCAR_CASES, "case1", "case2", "case3", "case4")
    p.add_argument(
        "case",
        choices=names,
        metavar="case",
        help=f"a Table 2 slot-car case ({', '.join(names)})",
    )
    p.add_argument("root", type=Path, help="folder of the two runs (created)")
    speed = Number(float, 0.0, 10.0, lo_open=True)
    p.add_argument("--below", type=speed, required=True, help="initial speed below the limit [L/T]")
    p.add_argument("--above", type=speed, required=True, help="initial speed above the limit [L/T]")
    p.add_argument(
        "--tol",
        type=Number(float, 0.0, 0.5, lo_open=True),
        default=5e-3,
        help="largest relative gap of the two runs' last period means (default 0.005)",
    )
    p.add_argument(
        "--chunk", type=Number(int, 1, 1000), default=10, help="periods between comparisons"
    )
    p.add_argument(
        "--max-periods",
        type=Number(int, 1, 100000),
        default=300,
        help="most periods of each run (default 300)",
    )
    p.add_argument("--resolution", help="a slot-car resolution (default coarse)")
    p.add_argument("--forcing", choices=["diffuse", "sharp"], help="the fin's forcing")
    p.add_argument(
        "--domain-scale",
        type=Number(float, 1.0, 8.0),
        help="the far field's size over the resolution's, in [1, 8]",
    )
    p.add_argument(
        "--from",
        dest="warm_start",
        metavar="RUNDIR",
        type=existing_dir,
        help="start both runs from this slot-car run folder, at --below and --above",
    )
    p.add_argument(
        "--jobs",
        type=Number(int, 1, 2),
        default=1,
        help="2: the two runs side by side in two processes",
    )
    common(p)
    p.set_defaults(func=run)


def run(args: argparse.Namespace, printer: Callable[..., None]) -> int:
    """Run the bracket and print its result with ``printer(result, as_json, args)``."""
    from concurrent.futures import ProcessPoolExecutor

    from nhswim.cfd.runs.bracket import bracket_speed

    opts = {
        k: getattr(args, k)
        for k in ("resolution", "forcing", "domain_scale")
        if getattr(args, k) is not None
    }
    kw = dict(
        below=args.below,
        above=args.above,
        tol=args.tol,
        chunk=args.chunk,
        max_periods=args.max_periods,
        warm_start=args.warm_start,
        **opts,
    )
    if args.jobs > 1:
        with ProcessPoolExecutor(2) as pool:
            res = bracket_speed(args.case, args.root, executor=pool, **kw)
    else:
        res = bracket_speed(args.case, args.root, **kw)
    printer(res, args.json, args)
    return 0
