"""``nhswim validate``: the low-order model against CFD run folders."""

from __future__ import annotations

import argparse
import json
import math

from nhswim.cli._types import existing_dir

__all__ = ["register"]


def register(sub) -> None:
    """Add the ``validate`` subcommand to the subparsers ``sub``."""
    p = sub.add_parser(
        "validate",
        help="compare the calibrated model with CFD slot-car runs",
        description=(
            "For each slot-car run folder: calibrate the model's drag to the CFD's steady "
            "speed, solve its periodic orbit and compare theta and F_n over the last "
            "period (amplitude ratio, phase difference, RMS difference over the CFD "
            "amplitude). One row per case."
        ),
    )
    p.add_argument(
        "rundirs", nargs="+", type=existing_dir, metavar="RUNDIR", help="slot-car run folders"
    )
    p.add_argument("--json", action="store_true", help="print the result as JSON on stdout")
    p.add_argument(
        "--sensitivity",
        action="store_true",
        help="also with the knife edge at the CFD's mean L_NH (and F_n at its mean L_cp)",
    )
    p.add_argument(
        "--speed",
        choices=("last", "extrapolated"),
        default="last",
        help="CFD speed to calibrate to: the last period's mean or extrapolated",
    )
    p.set_defaults(func=_run)


def _run(args: argparse.Namespace) -> int:
    from nhswim.validation import read_run, validate

    runs = [read_run(d) for d in args.rundirs]  # every folder checked before any solve
    table = validate(runs, sensitivity=args.sensitivity, speed=args.speed)
    if args.json:
        records = [
            {
                k: (None if isinstance(v, float) and not math.isfinite(v) else v)
                for k, v in r.items()
            }
            for r in table.to_dict(orient="records")
        ]
        from nhswim._provenance import VALIDATION_UNITS, describe

        settings = {"sensitivity": args.sensitivity, "speed": args.speed,
                    "rundirs": [str(d) for d in args.rundirs]}  # fmt: skip
        doc = describe(records, settings=settings, table=VALIDATION_UNITS)
        print(json.dumps(doc, indent=2, default=_plain))
    else:
        cols = [
            "case", "resolution", "steady", "variant", "U_s_cfd", "calibration_error",
            "theta_amplitude_ratio", "theta_phase_difference", "theta_rms",
            "F_n_amplitude_ratio", "F_n_phase_difference", "F_n_rms",
        ]  # fmt: skip
        print(table[cols].to_string(index=False, float_format=lambda x: f"{x:.4g}"))
    return 0


def _plain(value):
    """JSON form of NumPy scalars."""
    return value.item() if hasattr(value, "item") else str(value)
