"""Per-step cost of the CFD solver on both backends side by side (NumPy and Numba).

Usage::

    python benchmarks/cfd_bench.py                    # full table, both backends
    python benchmarks/cfd_bench.py --quick            # 1e5-cell grids only
    python benchmarks/cfd_bench.py --threads 1 2      # numba with 1 and with 2 threads
    python benchmarks/cfd_bench.py --baseline         # also the spsolve baseline (slow)
    python benchmarks/cfd_bench.py --json out.json
    python benchmarks/cfd_bench.py --ib-only --ib-json ib.json   # immersed boundary only

For grids of about 1e5, 4e5 and 1.6e6 cells, with y uniform (DCT along y)
and with both directions stretched, it steps the benchmark flow
(:func:`nhswim.cfd.backend.bench.bench_step`) on each backend in the same process and
reports per step: CPU time of the process and wall-clock time (the fastest
round of ``--rounds`` rounds of ``--steps`` steps on the CPU clock; on a
shared machine the wall clock also counts waiting for a core), ns per
cell-step and million cell-updates per second (CPU clock), peak traced memory
per cell, and the ratio to the bandwidth bound (``MIN_BYTES_PER_CELL_STEP``
bytes per cell at the copy bandwidth measured in the same run).  With the
moving fin (:func:`nhswim.cfd.backend.bench.bench_ib`, both directions stretched)
at 1e5, 4e5 and 1.6e6 cells it reports the step with and without the foil.
The load average is printed before and after.  The first numba step of the
process also reports the compile (or cache-load) time of the kernels.
"""

from __future__ import annotations

import argparse
import json
import os
import time

from nhswim.cfd import backend as be
from nhswim.cfd.backend.bench import MIN_BYTES_PER_CELL_STEP, bench_ib, bench_step, memory_bandwidth

GRIDS = [(400, 250), (640, 625), (1280, 1250)]
IB_GRIDS = [(400, 250), (640, 625), (1280, 1250)]


def first_call_seconds() -> float:
    """Wall time of the first numba step of this process (compile or load the kernels)."""
    from nhswim.cfd.backend.bench import _solver, bench_grid

    be.set_backend("numba")
    sv, s = _solver(bench_grid(96, 64, True), "auto")
    t0 = time.perf_counter()
    sv.step(s)
    return time.perf_counter() - t0


def variants(threads: list[int]) -> list[tuple[str, int | None]]:
    """``(backend, threads)`` pairs to run: NumPy, and numba per thread count."""
    out: list[tuple[str, int | None]] = [("numpy", None)]
    if be.numba_available():
        out += [("numba", n) for n in threads]
    return out


def ib_table(steps: int, rounds: int, threads: list[int], grids) -> dict:
    """Steps with and without the moving foil, per backend."""
    load_before = os.getloadavg()
    rows = []
    for nx, ny in grids:
        for name, n in variants(threads):
            be.set_threads(n or 1)
            r = bench_ib(nx, ny, stretched=True, steps=steps, rounds=rounds, backend=name)
            r["threads"] = n
            rows.append(r)
    be.set_threads(None)
    load_after = os.getloadavg()
    hdr = (
        "| cells | backend | threads | clock | step without fin ms | step with fin ms |"
        " ns/cell-step with fin | IB ms | with/without |"
    )
    print(hdr)
    print("|" + "---|" * (hdr.count("|") - 1))
    for r in rows:
        for clock in ("cpu", "wall"):
            t = r[clock]
            print(
                f"| {r['cells']:.2e} | {r['backend']} | {r['threads'] or ''} | {clock} | "
                f"{1e3 * t['step_without_body']:.1f} | {1e3 * t['step_with_body']:.1f} | "
                f"{1e9 * t['step_with_body'] / r['cells']:.0f} | {1e3 * t['ib']:.2f} | "
                f"{t['step_with_body'] / t['step_without_body']:.2f} |"
            )
    print(f"load average (1, 5, 15 min) before {load_before}, after {load_after}")
    return {
        "rows": rows,
        "steps": steps,
        "rounds": rounds,
        "loadavg_before": list(load_before),
        "loadavg_after": list(load_after),
        "cpu_count": os.cpu_count(),
    }


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--quick", action="store_true", help="only the 1e5-cell grids")
    ap.add_argument("--steps", type=int, default=5)
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument(
        "--threads",
        type=int,
        nargs="+",
        default=[1],
        help="thread counts of the numba backend to run",
    )
    ap.add_argument("--baseline", action="store_true", help="also the spsolve baseline")
    ap.add_argument("--json", help="also write the results to this JSON file")
    ap.add_argument("--no-ib", action="store_true", help="skip the moving-fin rows")
    ap.add_argument("--ib-only", action="store_true", help="only the moving-fin rows")
    ap.add_argument("--ib-json", help="write the moving-fin results to this JSON file")
    args = ap.parse_args()
    grids = GRIDS[:1] if args.quick else GRIDS
    first = first_call_seconds() if be.numba_available() else None
    if first is not None:
        print(
            f"first numba step of the process (96 x 64 cells, kernels compiled or loaded "
            f"from the cache): {first:.2f} s"
        )
    if not args.ib_only:
        bw = memory_bandwidth()
        bound_ns = MIN_BYTES_PER_CELL_STEP / bw * 1e9
        print(
            f"copy bandwidth: {bw / 1e9:.1f} GB/s -> bandwidth bound "
            f"{bound_ns:.1f} ns per cell-step ({MIN_BYTES_PER_CELL_STEP} B/cell)"
        )
        load_before = os.getloadavg()
        rows = []
        for nx, ny in grids:
            for stretched in (False, True):
                for name, n in variants(args.threads):
                    be.set_threads(n or 1)
                    r = bench_step(
                        nx,
                        ny,
                        stretched=stretched,
                        steps=args.steps,
                        rounds=args.rounds,
                        backend=name,
                        baseline=args.baseline and name == "numpy" and nx * ny <= 500_000,
                        baseline_steps=1,
                    )
                    r["threads"], r["bandwidth_bound_ns"] = n, bound_ns
                    rows.append(r)
        be.set_threads(None)
        load_after = os.getloadavg()
        hdr = (
            "| cells | y | backend | threads | Poisson | conv+diff ms | Poisson ms | rest ms |"
            " step CPU ms | step wall ms | ns/cell-step | Mcell-upd/s | B/cell |"
            " x bw bound | speed-up |"
        )
        print(hdr)
        print("|" + "---|" * (hdr.count("|") - 1))
        ref = {}
        for r in rows:
            key = (r["cells"], r["stretched_y"])
            if r["backend"] == "numpy":
                ref[key] = r["total"]
            print(
                f"| {r['cells']:.2e} | {'stretched' if r['stretched_y'] else 'uniform'} | "
                f"{r['backend']} | {r['threads'] or ''} | {r['pressure_solver']} | "
                f"{1e3 * r['convection_diffusion']:.1f} | {1e3 * r['poisson']:.1f} | "
                f"{1e3 * r['rest']:.1f} | {1e3 * r['total']:.1f} | {1e3 * r['wall']:.1f} | "
                f"{r['ns_per_cell_step']:.0f} | {r['cell_updates_per_s'] / 1e6:.2f} | "
                f"{r['peak_bytes_per_cell']:.0f} | {r['ns_per_cell_step'] / bound_ns:.1f} | "
                f"{ref[key] / r['total']:.2f} |"
            )
            if "baseline" in r:
                print(
                    f"|   | spsolve baseline | | | | | | | {1e3 * r['baseline']['total']:.0f} |"
                    f" | | | | | {r['speedup']:.0f} x slower |"
                )
        print(
            f"load average (1, 5, 15 min) before {load_before}, after {load_after}; "
            f"{os.cpu_count()} CPUs"
        )
        if args.json:
            with open(args.json, "w") as f:
                json.dump(
                    {
                        "bandwidth_bytes_per_s": bw,
                        "rows": rows,
                        "first_numba_step_s": first,
                        "loadavg_before": load_before,
                        "loadavg_after": load_after,
                    },
                    f,
                    indent=2,
                )
    if not args.no_ib:
        res = ib_table(
            args.steps, args.rounds, args.threads, IB_GRIDS[:1] if args.quick else IB_GRIDS
        )
        if args.ib_json:
            with open(args.ib_json, "w") as f:
                json.dump(res, f, indent=2)


if __name__ == "__main__":
    main()
