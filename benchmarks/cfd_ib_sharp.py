"""The sharp and the diffuse immersed boundary side by side: the verification study.

Runs, for both forcings,

- ``tc``: Taylor-Couette flow on 32, 64 and 128 cells at ``nu dt/h^2 = 1``,
  and on 64 cells at ``nu dt/h^2 = 0.06, 0.25, 1``;
- ``plate``: a plate across a unit stream, 0.5, 1 and 2 cells thick: the
  largest velocity left through it;
- ``foil``: the fixed NACA 0012 at ``Re_c = 500, 1000, 2000`` on 33, 67
  and 133 cells per chord (mean drag over ``t = 9..12``);
- ``heave``: the NACA 0012 heaving by half a chord and pitching by 20
  degrees about its quarter chord at ``St = 0.3``, ``Re_c = 1000``, on 33 and
  67 cells per chord, and 133 with the sharp forcing (mean thrust over the
  last 3 of 6 periods);
- ``moving``: the towed cylinder against the fixed one and the cylinder
  accelerated from rest (the moving-body checks of the moving-body page);
- ``cost``: the step with the benchmark's moving foil on 4e5 cells (one
  thread; best of alternating rounds);
- ``ripple``: where the towed cylinder's force ripple comes from: the
  sharp forcing as it is, and with every cell kept in the continuity
  constraint (the cells of solid faces too), against the diffuse forcing,
  on 16 and 32 cells per diameter (Re 100, a tow of 3 D at Courant 0.2);
- ``dt``: the time-step dependence on cylinders, both forcings: Re 40
  ``coarse`` at Courant numbers 0.125, 0.25 and 0.5 (fixed steps), and the
  jumps of the Re 100 ``coarse`` drag where the adaptive step changes;
- ``cylinder``: the cylinder suite with the sharp forcing, beside the
  diffuse forcing's committed values (``ib_verification.json``,
  ``moving_verification.json``): Re 40 and Re 100 on ``coarse`` and
  ``default``, and Dütsch's in-line oscillating cylinder (KC 5, Re 100) on
  16 and 32 cells per diameter;

and writes every number to ``docs/cfd/_static/ib_sharp.json`` (merged with
what is there, so parts can be run one at a time) and the figure
``ib_sharp_foil.png``.  The foil part takes about an hour on one core.

Usage::

    python benchmarks/cfd_ib_sharp.py --parts tc plate [--out FILE]
    python benchmarks/cfd_ib_sharp.py --figures   # redraw from the JSON
"""

from __future__ import annotations

import argparse
import contextlib
import json
import math
import sys
import time
from pathlib import Path

import numpy as np

STATIC = Path(__file__).resolve().parent.parent / "docs" / "cfd" / "_static"
FORCINGS = ("diffuse", "sharp")
PARTS = ("tc", "plate", "foil", "heave", "moving", "cost", "cylinder", "ripple", "dt")
#: Published mean drag of the NACA 0012 at zero incidence (2-D): Re 500 from
#: Lockard et al. as tabulated by Cui et al. (2019); Re 1000 and 2000 from Di
#: Ilio et al. (2018, Comput. Fluids 166), their lattice-Boltzmann value.
FOIL_REFERENCE = {500.0: 0.1762, 1000.0: 0.119, 2000.0: 0.084}


def _tc() -> dict:
    from nhswim.cfd.verification.immersed import taylor_couette

    keep = ("n", "fourier", "steps", "torque", "torque_error", "profile_rms_error")
    out: dict = {}
    for f in FORCINGS:
        grids = [taylor_couette(n, fourier=1.0, forcing=f) for n in (32, 64, 128)]
        steps = [taylor_couette(64, fourier=fo, forcing=f) for fo in (0.06, 0.25, 1.0)]
        errs = [abs(r["torque_error"]) for r in grids]
        out[f] = {
            "grids": [{k: r[k] for k in keep} for r in grids],
            "order_32_128": math.log(errs[0] / errs[2]) / math.log(4.0),
            "fourier_64": [{k: r[k] for k in keep} for r in steps],
            "fourier_change": max(abs(r["torque"] / steps[-1]["torque"] - 1) for r in steps),
        }
        print(f"tc {f}: errors {errs}", file=sys.stderr)
    return out


def _plate_leak(forcing: str, cells: float) -> float:
    from nhswim.cfd import (
        Body,
        BoundaryConditions,
        Grid,
        ImmersedFlow,
        Plate,
        PrescribedMotion,
        Solver,
        uniform_axis,
    )

    n = 64
    h = 4.0 / n
    grid = Grid(uniform_axis(n, -2.0, 2.0), uniform_axis(n, -2.0, 2.0))
    solver = Solver(grid, BoundaryConditions(), nu=0.01, inflow=1.0, cfl=0.4)
    motion = PrescribedMotion(x=0.3 * h, theta=math.pi / 2)
    body = Body(Plate(1.0, cells * h, start=-0.5), motion, name="plate")
    flow = ImmersedFlow(solver, [body], forcing=forcing)
    s = solver.state_from_functions(lambda x, y: 1.0 + 0 * x, lambda x, y: 0 * x)
    s = flow.advance(s, 3.0)
    i = int(np.argmin(abs(grid.x.faces - 0.3 * h)))
    band = abs(grid.y.centres) < 0.4
    return float(np.abs(s.u[i - 1 : i + 2][:, band]).max(axis=1).min())


def _plate() -> dict:
    return {f: {str(c): _plate_leak(f, c) for c in (0.5, 1.0, 2.0)} for f in FORCINGS}


def _foil() -> dict:
    from nhswim.cfd.verification.foil import foil_flow

    out: dict = {f: {} for f in FORCINGS}
    for f in FORCINGS:
        for re in FOIL_REFERENCE:
            rows = []
            for n in (33, 67, 133):
                t0 = time.perf_counter()
                r = foil_flow(re, n, forcing=f, t_end=12.0, average=3.0)
                rows.append(
                    {
                        "cells_per_chord": n,
                        "cd_mean": r["cd_mean"],
                        "ncells": r["ncells"],
                        "steps": r["steps"],
                        "wall_time_s": time.perf_counter() - t0,
                    }
                )
                print(f"foil {f} Re {re:g} {n}: {r['cd_mean']:.5f}", file=sys.stderr)
            out[f][str(re)] = rows
    return out


def _heave() -> dict:
    """Mean thrust of the heaving and pitching NACA 0012 on 33 and 67 cells per chord."""
    from nhswim.cfd.verification.foil import foil_flow

    motion = {"heave": 0.5, "pitch": 20.0, "strouhal": 0.3, "phase": 90.0, "pivot": 0.25}
    out: dict = {"re": 1000.0, "cycles": 6, **motion}
    for f in FORCINGS:
        rows = []
        for n in (33, 67, 133) if f == "sharp" else (33, 67):
            r = foil_flow(1000.0, n, forcing=f, cycles=6, **motion)
            rows.append(
                {
                    "cells_per_chord": n,
                    "ct_mean": r["ct_mean"],
                    "cl_amplitude": r["cl_amplitude"],
                    "ncells": r["ncells"],
                    "steps": r["steps"],
                }
            )
            print(f"heave {f} {n}: C_T {r['ct_mean']:.4f}", file=sys.stderr)
        out[f] = rows
    return out


def _moving() -> dict:
    from nhswim.cfd.verification.moving import accelerating_cylinder, galilean_check

    out: dict = {}
    for f in FORCINGS:
        g = galilean_check(100.0, 16, 4.0, forcing=f)
        a = [accelerating_cylinder(n, forcing=f) for n in (16, 32)]
        out[f] = {
            "towed_noise": g["noise_towed"],
            "towed_minus_fixed_late": g["max_diff_late"],
            "accelerated_jump_over_added_mass": [r["jump_over_added_ib"] for r in a],
        }
    return out


@contextlib.contextmanager
def _all_cells_constrained():
    """Keep every cell in the projection's continuity constraint (an experiment)."""
    from nhswim.cfd.immersed import ibm

    original = ibm.ImmersedBoundary.correct

    def correct(self, dt, u_star, v_star):
        out = original(self, dt, u_star, v_star)
        return None if out is None else (out[0][:0], out[1][:0])

    ibm.ImmersedBoundary.correct = correct  # type: ignore[method-assign]
    try:
        yield
    finally:
        ibm.ImmersedBoundary.correct = original  # type: ignore[method-assign]


def _ripple() -> dict:
    """Ripple of the towed cylinder's drag: forcing load and control volume, three variants."""
    from nhswim.cfd.verification import moving as vm

    t_end, re = 3.0, 100.0
    out: dict = {}
    variants = {
        "diffuse": ("diffuse", contextlib.nullcontext),
        "sharp": ("sharp", contextlib.nullcontext),
        "sharp, every cell constrained": ("sharp", _all_cells_constrained),
    }
    for name, (forcing, ctx) in variants.items():
        rows = []
        for per_d in (16, 32):
            n, dt = vm._fixed_steps(t_end, 0.2 / per_d)
            with ctx():
                _, flow, s = vm.towed_cylinder_setup(re, per_d, t_end, dt, forcing=forcing)
                box = (-(t_end + 1.5), 2.0, -2.0, 2.0)
                t, cd, _, cd_cv = vm._drag_history(flow, s, n, dt, box=box)
            late = t > 1.5
            row: dict = {"per_d": per_d}
            for key, q in (("load", cd), ("control_volume", cd_cv)):
                avg = vm.cell_average(q, per_d, dt)
                ok = late & np.isfinite(avg)
                row[f"cd_{key}"] = float(np.mean(q[ok]))
                row[f"ripple_{key}"] = float(np.max(np.abs(q[ok] - avg[ok])))
            rows.append(row)
            print(f"ripple {name} {per_d}/D: {row}", file=sys.stderr)
        out[name] = rows
    return out


def _dt() -> dict:
    """Drag against the time step, and its jumps at the adaptive step's switches."""
    from nhswim.cfd.verification.immersed import run_cylinder

    out: dict = {}
    for f in FORCINGS:
        fixed = [
            {"courant": c, "cd_mean": run_cylinder(40.0, "coarse", courant=c, forcing=f)["cd_mean"]}
            for c in (0.125, 0.25, 0.5)
        ]
        r = run_cylinder(100.0, "coarse", courant=None, t_max=60.0, history=True, forcing=f)
        t, cd = np.asarray(r["history"]["t"]), np.asarray(r["history"]["cd"])
        switch = np.nonzero(np.abs(np.diff(np.diff(t))) > 1e-9)[0] + 1
        late = switch[t[switch + 1] > 30.0]
        jumps = np.abs(cd[late + 1] - cd[late])
        out[f] = {
            "re40_coarse_fixed_steps": fixed,
            "re100_adaptive_switches_after_t30": int(late.size),
            "re100_adaptive_cd_jump_max": float(jumps.max()) if late.size else 0.0,
            "re100_adaptive_cd_step_change_median": float(np.median(np.abs(np.diff(cd[t > 30])))),
        }
        print(f"dt {f}: {out[f]}", file=sys.stderr)
    return out


def _cylinder() -> dict:
    """The cylinder suite with the sharp forcing (the diffuse one's values are committed)."""
    from nhswim.cfd.verification.immersed import run_cylinder
    from nhswim.cfd.verification.moving import oscillating_cylinder

    keep = ("cells_per_diameter", "ncells", "steps", "cpu_time_s", "cd_mean", "cl_amplitude")
    keep_re = {40.0: ("recirculation_length",), 100.0: ("strouhal", "cd_amplitude")}
    out: dict = {}
    for re in (40.0, 100.0):
        for res in ("coarse", "default"):
            r = run_cylinder(re, res, forcing="sharp")
            out[f"re{re:g}_{res}"] = {k: r[k] for k in (*keep, *keep_re[re], "converged")}
            print(f"cylinder Re {re:g} {res}: C_D {r['cd_mean']:.4f}", file=sys.stderr)
    for per_d in (16, 32):
        r = oscillating_cylinder(per_d, 6, forcing="sharp")
        out[f"kc5_{per_d}"] = {
            k: r[k] for k in ("per_d", "cells", "cd_last", "ci_last", "morison_rms")
        }
        print(f"oscillating cylinder {per_d}/D: C_d {r['cd_last']:.4f}", file=sys.stderr)
    return out


def _cost() -> dict:
    """Step time with the bench's moving foil at 4e5 cells, both forcings side by side."""
    from nhswim.cfd import bench_ib

    best: dict = {}
    for _ in range(2):  # alternate, keep each forcing's fastest
        for f in FORCINGS:
            r = bench_ib(896, 448, steps=5, rounds=2, forcing=f)
            c = dict(r["cpu"], cells=r["cells"], forced_faces=r["forced_faces"])
            if f not in best or c["step_with_body"] < best[f]["step_with_body"]:
                best[f] = c
    best["step_ratio_sharp_over_diffuse"] = (
        best["sharp"]["step_with_body"] / best["diffuse"]["step_with_body"]
    )
    return best


def _figure(data: dict, path: Path) -> None:
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    foil = data.get("foil")
    if not foil:
        return
    fig, axes = plt.subplots(1, 3, figsize=(11, 3.6), sharex=True)
    for ax, (re, ref) in zip(axes, FOIL_REFERENCE.items(), strict=True):
        for f, style in (("diffuse", "s--"), ("sharp", "o-")):
            rows = foil.get(f, {}).get(str(re), [])
            if rows:
                n = [r["cells_per_chord"] for r in rows]
                ax.plot(n, [r["cd_mean"] for r in rows], style, label=f"{f} forcing")
        ax.axhline(ref, color="k", lw=0.8, label="published")
        ax.set_xscale("log")
        ax.set_xticks([33, 67, 133], ["33", "67", "133"])
        ax.minorticks_off()
        ax.set_title(f"$Re_c = {re:g}$")
        ax.set_xlabel("cells per chord")
    axes[0].set_ylabel("mean drag coefficient $C_D$")
    axes[0].legend()
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main(argv: list[str] | None = None) -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--parts", nargs="+", choices=PARTS, default=[])
    p.add_argument("--figures", action="store_true", help="only redraw the figure")
    p.add_argument("--out", type=Path, default=STATIC / "ib_sharp.json")
    try:
        args = p.parse_args(argv)
    except SystemExit as exc:
        return int(exc.code or 0)
    data = json.loads(args.out.read_text()) if args.out.is_file() else {}
    if not args.figures:
        run = {
            "tc": _tc,
            "plate": _plate,
            "foil": _foil,
            "heave": _heave,
            "moving": _moving,
            "cost": _cost,
            "cylinder": _cylinder,
            "ripple": _ripple,
            "dt": _dt,
        }
        for part in args.parts:
            data[part] = run[part]()
            args.out.write_text(json.dumps(data, indent=1))
    _figure(data, args.out.with_name("ib_sharp_foil.png"))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
