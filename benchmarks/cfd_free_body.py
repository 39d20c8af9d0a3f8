"""Free rigid bodies in fluid at rest: the numbers and figure of docs/cfd/free_bodies.rst.

Usage::

    python benchmarks/cfd_free_body.py [--out docs/cfd/_static] [--quick]

A cylinder of radius ``R = 0.5`` (or a flat plate) in a square box
``[-6, 6]^2`` with free-slip walls, uniform cells of ``h = D / n`` in
``[-1, 1]^2`` and cells growing by at most 1.1 outside, starts from rest
under a constant external force ``F = 1`` (or moment ``M = 1``); ``nu = 1e-4``
(the response is inviscid over the times used).  Writes
``cfd_free_body.json`` (every number quoted on the page) and
``cfd_free_body.png``.  About 3 minutes on 2 cores; ``--quick`` runs fewer cases.

Measured:

* stability of each coupling scheme against the density ratio ``m / (rho pi R^2)``
  on the 16-cells-per-diameter grid at ``dt = 0.01`` (200 steps): blow-up,
  or an acceleration leaving ``[-5, 5] F/(m + rho pi R^2)``, counts as unstable;
  sub-iterations per step where stable;
* the discrete added mass: the load on a cylinder (and a plate) prescribed
  to accelerate uniformly from rest, against potential flow, over
  resolutions and smoothing widths;
* the acceleration of the free cylinder under the stable scheme against
  ``F / (m + rho pi R^2)``.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import time
from pathlib import Path

os.environ.setdefault("MPLBACKEND", "Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from nhswim.cfd import BoundaryConditions, Grid, Solver, stretched_axis  # noqa: E402
from nhswim.cfd.errors import CFDBlowUp  # noqa: E402
from nhswim.cfd.immersed.coupling import (  # noqa: E402
    CouplingError,
    ExplicitCoupling,
    ImmersedFlow,
    SubIterations,
)
from nhswim.cfd.immersed.motion import FreeMotion, PrescribedMotion  # noqa: E402
from nhswim.cfd.immersed.shapes import Body, Circle, Plate  # noqa: E402

R = 0.5
MA = math.pi * R**2  # potential-flow added mass of the cylinder, per unit density and depth


def box_grid(per_d: int, half: float = 6.0, fine: float = 1.0) -> Grid:
    """Square box ``[-half, half]^2``, uniform ``h = 1/per_d`` in ``[-fine, fine]^2``."""
    d = 1.0 / per_d
    n = round(2 * fine / d)
    n += 2 * math.ceil(math.log1p((half - fine) * 0.1 / (d * 1.1)) / math.log(1.1))
    ax = stretched_axis(n, -half, half, -fine, fine, d)
    return Grid(ax, ax)


def _flow(per_d, body_shape, motion, dt, coupling=None, interior="fields", width=1.0):
    sv = Solver(box_grid(per_d), BoundaryConditions("slip", "slip", "slip", "slip"), 1e-4, dt=dt)
    fl = ImmersedFlow(
        sv, [Body(body_shape, motion, name="b")], coupling=coupling, interior=interior, width=width
    )
    s = sv.state_from_functions(lambda x, y: 0 * x, lambda x, y: 0 * x)
    return fl, s


def free_cylinder(ratio, coupling, *, per_d=16, dt=0.01, steps=200, interior="fields", width=1.0):
    """Accelerations ``a_k / (F/(m + rho pi R^2))``, iterations per step, and whether it failed."""
    m = ratio * MA
    mot = FreeMotion(mass=m, free=("x",), external_force=(1.0, 0.0))
    fl, s = _flow(per_d, Circle(R), mot, dt, coupling, interior, width)
    ref = 1.0 / (m + MA)
    acc, its, failed = [], [], None
    for _ in range(steps):
        try:
            fl.step(s, dt)
        except (CFDBlowUp, CouplingError) as e:
            failed = type(e).__name__
            break
        acc.append(mot.qddot[0] / ref)
        its.append(fl.iterations)
        if abs(acc[-1]) > 5:
            failed = "diverging"
            break
    return np.array(acc), its, failed


SCHEMES = {
    "explicit, rigid interior": (ExplicitCoupling(), "rigid"),
    "explicit": (ExplicitCoupling(), "fields"),
    "explicit, added mass 1.5 rho pi R^2": (ExplicitCoupling(added_mass=1.5 * MA), "fields"),
    "subiterations, rigid interior": (SubIterations(), "rigid"),
    "subiterations": (SubIterations(), "fields"),
    "subiterations, tol 1e-6": (SubIterations(tol=1e-6), "fields"),
}


def stability_table(ratios, steps=200):
    rows = []
    for ratio in ratios:
        row = {"density_ratio": ratio}
        for name, (cp, interior) in SCHEMES.items():
            acc, its, failed = free_cylinder(ratio, cp, steps=steps, interior=interior)
            row[name] = {
                "stable": failed is None,
                "failure": failed,
                "steps_done": len(acc),
                "iterations_mean": float(np.mean(its)) if its else None,
                "iterations_max": int(max(its)) if its else None,
            }
        rows.append(row)
        print(
            ratio,
            {
                k: (v["stable"], v["iterations_mean"])
                for k, v in row.items()
                if k != "density_ratio"
            },
            flush=True,
        )
    return rows


def prescribed_added_mass(shape, per_d, width, *, axis=0, steps=40, rotate=False):
    """``-load / acceleration`` for a uniformly accelerating (or spinning-up) body, per step."""
    dt = 0.04 / per_d
    if rotate:
        mot = PrescribedMotion(theta=lambda t: 0.5 * t * t, rates=lambda t: (0, 0, t, 0, 0, 1.0))
    elif axis == 0:
        mot = PrescribedMotion(x=lambda t: 0.5 * t * t, rates=lambda t: (t, 0, 0, 1.0, 0, 0))
    else:
        mot = PrescribedMotion(y=lambda t: 0.5 * t * t, rates=lambda t: (0, t, 0, 0, 1.0, 0))
    fl, s = _flow(per_d, shape, mot, dt, width=width)
    out = []
    for _ in range(steps):
        fl.step(s, dt)
        out.append(-fl.loads["b"].vector[2 if rotate else axis])
    return np.array(out)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default="docs/cfd/_static")
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    res: dict = {
        "setup": {
            "domain": [-6, 6, -6, 6],
            "fine_box": [-1, 1, -1, 1],
            "walls": "free-slip",
            "nu": 1e-4,
            "R": R,
            "force": 1.0,
        }
    }
    ratios = (
        [0.05, 0.2, 0.5, 1.0, 2.0]
        if args.quick
        else [0.02, 0.05, 0.1, 0.15, 0.2, 0.25, 0.3, 0.4, 0.5, 0.7, 1.0, 1.2, 1.5, 2.0, 4.0]
    )
    res["stability"] = {"per_d": 16, "dt": 0.01, "steps": 200, "rows": stability_table(ratios)}

    # discrete added mass of a cylinder and a plate (chord c = length + thickness)
    res["added_mass"] = []
    plate = Plate(0.9, 0.1, start=-0.45)
    chord = 1.0
    ja = math.pi * chord**4 / 128  # thin plate rotating about its centre
    pers = (16, 32) if args.quick else (16, 32, 64)
    for per_d in pers:
        for width in (0.5, 1.0):
            cyl = prescribed_added_mass(Circle(R), per_d, width) / MA
            pn = prescribed_added_mass(plate, per_d, width, axis=1) / (math.pi * chord**2 / 4)
            pr = prescribed_added_mass(plate, per_d, width, rotate=True) / ja
            row = {
                "per_d": per_d,
                "width": width,
                "cylinder_step10": float(cyl[9]),
                "cylinder_step40": float(cyl[39]),
                "plate_normal_step40": float(pn[39]),
                "plate_rotation_step40": float(pr[39]),
            }
            res["added_mass"].append(row)
            print(row, flush=True)

    # the free cylinder's acceleration history under two schemes, for the figure
    hist = {}
    for ratio in (0.5, 2.0):
        for name in ("explicit", "subiterations"):
            cp, interior = SCHEMES[name]
            acc, its, failed = free_cylinder(ratio, cp, steps=60, interior=interior)
            hist[f"{name}, ratio {ratio}"] = acc.tolist()
    acc, _, _ = free_cylinder(0.2, ExplicitCoupling(), steps=60)
    hist["explicit, ratio 0.2"] = acc.tolist()
    res["histories"] = hist
    res["wall_s"] = time.perf_counter() - t0
    (out / "cfd_free_body.json").write_text(json.dumps(res, indent=1))

    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(9, 3.4), constrained_layout=True)
    for key, a in hist.items():
        a = np.asarray(a)
        ax1.plot(np.arange(1, len(a) + 1), a, label=key, lw=1.2)
    ax1.set_ylim(-1, 3)
    ax1.set_xlabel("step (dt = 0.01, h = D/16)")
    ax1.set_ylabel("a (m + rho pi R^2) / F")
    ax1.legend(fontsize=7)
    ax1.set_title("free cylinder from rest")
    rows = res["stability"]["rows"]
    x = [r["density_ratio"] for r in rows]
    for k, name in enumerate(SCHEMES):
        st = [r[name]["stable"] for r in rows]
        ax2.scatter(
            [xi for xi, s in zip(x, st, strict=True) if s], [k] * sum(st), marker="o", color="C2"
        )
        ax2.scatter(
            [xi for xi, s in zip(x, st, strict=True) if not s],
            [k] * (len(st) - sum(st)),
            marker="x",
            color="C3",
        )
    ax2.set_xscale("log")
    ax2.set_yticks(range(len(SCHEMES)), list(SCHEMES), fontsize=7)
    ax2.set_xlabel("density ratio m / (rho pi R^2)")
    ax2.set_title("stable (o) / unstable (x), 200 steps")
    fig.savefig(out / "cfd_free_body.png", dpi=90)
    print(f"wrote {out}/cfd_free_body.json and .png in {res['wall_s']:.0f} s")


if __name__ == "__main__":
    main()
