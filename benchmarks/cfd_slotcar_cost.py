"""Cost of the self-propelled slot car per stroke period, and memory, by resolution.

For each resolution a fresh process builds ``case4_t10_a02_re3``, takes
``warm`` steps (start-up, factorisations) and then times ``steps`` steps;
the cost per period is the time per step times the steps a period takes at
that resolution's time step (measured over the timed steps), the memory
the process's peak resident set.  ``--threads 1 2`` measures each
resolution on one and on two threads (compiled backend), ``--forcing
sharp`` with the wall on the fin.  The projected wall time of a full case
multiplies the cost per period by the periods a run needs to reach steady
swimming (``--periods``, from the coarse runs).

Writes ``docs/cfd/_static/slotcar_cost.json`` (or ``--out``).  The backend is
the environment's (``NHSWIM_CFD_BACKEND``), the threads ``--threads`` (one
by default); both are recorded in the output.

Run: ``python benchmarks/cfd_slotcar_cost.py [--resolutions coarse medium R1 R2] [--steps 40]
[--out FILE]``
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import subprocess
import sys
import time
from pathlib import Path

OUT = Path(__file__).resolve().parent.parent / "docs" / "cfd" / "_static" / "slotcar_cost.json"


def measure(resolution: str, steps: int, warm: int, forcing: str = "diffuse") -> dict:
    """Time ``steps`` coupled steps of Case 4 at ``resolution`` (in this process)."""
    from nhswim.cfd.backend import get_threads
    from nhswim.cfd.slotcar.case import build_slotcar, slotcar_config

    cfg = slotcar_config(
        "case4_t10_a02_re3", resolution=resolution, initial_speed=0.3, forcing=forcing
    )
    t0 = time.perf_counter()
    case, s = build_slotcar(cfg)
    setup = time.perf_counter() - t0
    for _ in range(warm):
        case.step(s)
    ib = case.flow.ib
    ib.reset_timers()
    t_start, t0, c0 = s.t, time.perf_counter(), time.process_time()
    for _ in range(steps):
        case.step(s)
    wall = time.perf_counter() - t0
    cpu = time.process_time() - c0
    per_step = wall / steps
    dt_mean = (s.t - t_start) / steps
    steps_per_period = case.period / dt_mean
    ib_time = sum(v for k, v in ib.timers.items() if k != "calls")
    return {
        "resolution": resolution,
        "forcing": forcing,
        "threads": get_threads(),
        "cells": case.solver.grid.ncells,
        "d_min": case.solver.grid.min_spacing,
        "setup_s": setup,
        "s_per_step": per_step,
        "cpu_s_per_step": cpu / steps,
        "ns_per_cell_step": 1e9 * per_step / case.solver.grid.ncells,
        "ib_fraction": ib_time / wall,
        "dt": dt_mean,
        "steps_per_period": steps_per_period,
        "s_per_period": per_step * steps_per_period,
        "peak_rss_MiB": resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024,
    }


def main(argv=None) -> int:
    """Measure each resolution in its own process and write the JSON."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--resolutions", nargs="+", default=["coarse", "medium", "R1"])
    ap.add_argument("--steps", type=int, default=40, help="timed steps per resolution")
    ap.add_argument("--warm", type=int, default=5, help="untimed steps first")
    ap.add_argument(
        "--periods",
        type=float,
        default=None,
        help="periods to steady swimming for the projection (default: from the "
        "committed coarse Table 2 summary, else 100)",
    )
    ap.add_argument(
        "--forcing", choices=("diffuse", "sharp"), default="diffuse", help="the fin's forcing"
    )
    ap.add_argument(
        "--threads",
        type=int,
        nargs="+",
        default=[1],
        help="thread counts, each resolution measured with each (a fresh process each)",
    )
    ap.add_argument("--out", type=Path, default=OUT, help="JSON file to write")
    ap.add_argument("--one", help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.one:
        print(json.dumps(measure(args.one, args.steps, args.warm, args.forcing)))
        return 0
    periods = args.periods
    summary = OUT.parent / "slotcar" / "table2_coarse.csv"
    if periods is None and summary.exists():
        import pandas as pd

        tab = pd.read_csv(summary)
        periods = float(tab.loc[tab["case"] == "case4_t10_a02_re3", "periods_run"].iloc[0])
    periods = periods or 100.0
    rows = []
    for res, threads in ((r, t) for r in args.resolutions for t in args.threads):
        out = subprocess.run(
            [
                sys.executable,
                __file__,
                "--one",
                res,
                "--steps",
                str(args.steps),
                "--warm",
                str(args.warm),
                "--forcing",
                args.forcing,
            ],
            capture_output=True,
            text=True,
            check=True,
            env={
                **os.environ,
                "OMP_NUM_THREADS": "1",
                "NHSWIM_CFD_THREADS": str(threads),
                "NUMBA_NUM_THREADS": str(threads),
            },
        )
        row = json.loads(out.stdout.strip().splitlines()[-1])
        row["projected_case_h"] = row["s_per_period"] * periods / 3600
        rows.append(row)
        print(
            f"{res:>9} x{threads}: {row['cells']:>8} cells, "
            f"{row['s_per_step'] * 1e3:8.1f} ms/step, "
            f"{row['steps_per_period']:7.0f} steps/T, {row['s_per_period']:8.1f} s/T, "
            f"{row['peak_rss_MiB']:7.0f} MiB, IB {100 * row['ib_fraction']:4.1f} %, "
            f"full case {row['projected_case_h']:6.2f} h",
            flush=True,
        )
    load = os.getloadavg()
    from nhswim.cfd.backend import get_backend

    args.out.write_text(
        json.dumps(
            {
                "periods_to_steady": periods,
                "load_average": load,
                "backend": get_backend(),
                "runs": rows,
            },
            indent=2,
        )
        + "\n"
    )
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
