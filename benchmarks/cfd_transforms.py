"""Cost of each way of solving the three elliptic problems of a step, per grid and axis.

Usage::

    python benchmarks/cfd_transforms.py [--json out.json]

For the benchmark grids (1e5, 4e5, 1.6e6 cells, y uniform or stretched) and
the slot-car grids (coarse, medium, R1) it builds the Poisson problem and the
two Crank-Nicolson Helmholtz problems at the solver's first time step, and
for each candidate of :class:`nhswim.cfd.backend.fast_poisson.FastSeparableSolver`
(a fast DCT/DST along a uniform axis, dense eigenvectors along either axis,
split into even and odd halves where that axis is mirror-symmetric, or
Jacobi sweeps for a Helmholtz problem) prints the estimated cost per unknown
(:data:`~nhswim.cfd.backend.fast_poisson.COST_NS`) next to the measured CPU time
per unknown and solve, and marks the one the estimate picks.  It also
re-measures the constants of ``COST_NS`` (``--costs``).  Needs ``nhswim[fast]``.
"""

from __future__ import annotations

import argparse
import json
import os


def problems(name: str):
    """``(label, opx, opy, shift)`` of the three elliptic problems of a grid."""
    from nhswim.cfd import backend
    from nhswim.cfd.backend.bench import _solver, bench_grid

    backend.set_backend("numpy")  # only to build the solver and its first step size
    if name.startswith("bench"):
        _, dims, y = name.split(":")
        nx, ny = (int(v) for v in dims.split("x"))
        sv, s = _solver(bench_grid(nx, ny, y == "s"), "auto")
        dt = sv.choose_dt(s)
    else:
        from nhswim.cfd.slotcar.case import build_slotcar, slotcar_config

        case, s = build_slotcar(slotcar_config("case4_t10_a02_re3", resolution=name))
        sv, dt = case.solver, case.choose_dt(s)
    shift = -2.0 / (sv.nu * dt)
    return (
        [
            ("poisson", *sv.opp, 0.0),
            ("helmholtz u", *sv.opu, shift),
            ("helmholtz v", *sv.opv, shift),
        ],
        sv.grid.ncells,
        dt,
    )


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument(
        "--grids",
        nargs="+",
        default=[
            "bench:400x250:u",
            "bench:400x250:s",
            "bench:640x625:u",
            "bench:640x625:s",
            "bench:1280x1250:u",
            "bench:1280x1250:s",
            "coarse",
            "medium",
            "R1",
        ],
    )
    ap.add_argument("--costs", action="store_true", help="re-measure COST_NS first")
    ap.add_argument("--json", help="also write the results to this JSON file")
    args = ap.parse_args(argv)
    from nhswim.cfd.backend.fast_poisson import COST_NS, measure_costs, transform_costs

    out = {"cost_ns": COST_NS, "loadavg_before": os.getloadavg()}
    if args.costs:
        out["measured_cost_ns"] = {
            f"{n}x{m}": measure_costs(n, m) for n, m in ((256, 176), (640, 625), (1280, 1250))
        }
        for k, v in out["measured_cost_ns"].items():
            print(f"measured {k}: " + ", ".join(f"{a} {b:.3f}" for a, b in v.items()))
    print("| grid | cells | problem | candidate | estimated ns | measured ns | chosen |")
    print("|---|---|---|---|---|---|---|")
    rows = []
    for g in args.grids:
        probs, cells, dt = problems(g)
        for label, opx, opy, shift in probs:
            for r in transform_costs(opx, opy, shift):
                r.update(grid=g, cells=cells, problem=label, dt=dt)
                rows.append(r)
                print(
                    f"| {g} | {cells} | {label} | {r['choice']} | {r['estimated_ns']:.1f} | "
                    f"{r['measured_ns']:.1f} | {'yes' if r['chosen'] else ''} |",
                    flush=True,
                )
    out["rows"] = rows
    out["loadavg_after"] = os.getloadavg()
    print(f"load average before {out['loadavg_before']}, after {out['loadavg_after']}")
    if args.json:
        with open(args.json, "w") as f:
            json.dump(out, f, indent=2)
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
