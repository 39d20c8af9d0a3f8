"""Full verification of the CFD solver: the figures and numbers of docs/cfd/verification.rst.

Usage::

    python benchmarks/cfd_verification_figures.py [--out docs/cfd/_static] [--quick]

Writes ``cfd_tg_space.png``, ``cfd_tg_time.png``, ``cfd_cavity.png`` and
``cfd_verification.json`` (all errors and observed orders).  The full run
takes about 15 minutes on 2 cores (most of it the Re = 1000 cavity on the
128^2 grid); ``--quick`` uses coarser grids.
"""

from __future__ import annotations

import argparse
import json
import os
from pathlib import Path

os.environ.setdefault("MPLBACKEND", "Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.ticker import NullFormatter  # noqa: E402

from nhswim.cfd.verification.flows import (  # noqa: E402
    cavity_errors,
    ghia_profiles,
    taylor_green_space,
    taylor_green_time,
)


def _strip(res: dict) -> dict:
    out = dict(res)
    if "runs" in out:
        out["runs"] = [
            {k: v for k, v in r.items() if k not in ("state", "solver")} for r in out["runs"]
        ]
    for k in ("profile_u", "profile_v"):
        out.pop(k, None)
    return out


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument(
        "--out", default=str(Path(__file__).resolve().parents[1] / "docs" / "cfd" / "_static")
    )
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--only", choices=["tg", "cavity"], help="redo one part, keep the other")
    args = ap.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    data: dict = {}
    if args.only and (out / "cfd_verification.json").exists():
        data = json.loads((out / "cfd_verification.json").read_text())
    if args.only != "cavity":
        taylor_green_figures(out, data, args.quick)
    if args.only != "tg":
        cavity_figure(out, data, args.quick)
    with open(out / "cfd_verification.json", "w") as f:
        json.dump(data, f, indent=1, default=float)


def _log_axes(ax) -> None:
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.grid(True, which="major", alpha=0.3)


def taylor_green_figures(out: Path, data: dict, quick: bool) -> None:
    """Space and time convergence of the two Taylor-Green set-ups."""
    ns = (16, 32, 64) if quick else (16, 32, 64, 128)

    # Taylor-Green, space
    fig, ax = plt.subplots(figsize=(5.2, 4))
    for box, mark in ((False, "o"), (True, "s")):
        r = taylor_green_space(ns, box=box)
        data[r["case"] + "_space"] = _strip(r)
        h = np.array([x["h"] for x in r["runs"]])
        ax.loglog(
            h, [x["err_u"] for x in r["runs"]], mark + "-", label=f"{r['case']}: max |u error|"
        )
        ax.loglog(
            h, [x["err_p"] for x in r["runs"]], mark + "--", label=f"{r['case']}: max |p error|"
        )
        print(
            r["case"],
            "space orders u",
            np.round(r["order_u"], 3),
            "p",
            np.round(r["order_p"], 3),
            "l2",
            np.round(r["order_l2"], 3),
        )
    ax.loglog(
        h,
        0.5 * h**2 * (data["taylor-green_space"]["runs"][-1]["err_u"] / h[-1] ** 2 / 0.5),
        "k:",
        label="slope 2",
    )
    _log_axes(ax)
    ax.set_xlabel("largest cell width h")
    ax.set_ylabel("error at t = 1")
    ax.set_title("Taylor-Green vortex, fixed CFL 0.4")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "cfd_tg_space.png", dpi=120)
    plt.close(fig)

    # Taylor-Green, time
    fig, ax = plt.subplots(figsize=(5.2, 4))
    dts = (0.2, 0.1, 0.05, 0.025)
    for box, mark in ((False, "o"), (True, "s")):
        r = taylor_green_time(dts, n=64, box=box)
        data[r["case"] + "_time"] = r
        ax.loglog(r["dt"], r["errors"], mark + "-", label=f"{r['case']} ({r['reference']})")
        print(r["case"], "time orders", np.round(r["order"], 3))
    d = np.array(dts)
    ax.loglog(d, data["taylor-green_time"]["errors"][0] * (d / d[0]) ** 2, "k:", label="slope 2")
    _log_axes(ax)
    ax.set_xlabel("time step")
    ax.set_ylabel("max |u error| at t = 1")
    ax.set_title("Taylor-Green vortex, 64 x 64 cells")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "cfd_tg_time.png", dpi=120)
    plt.close(fig)


def cavity_figure(out: Path, data: dict, quick: bool) -> None:
    """Centreline profiles of the cavity at Re 100 and 1000 against Ghia et al."""
    gu, gv = ghia_profiles()
    runs = [(100, 32), (100, 64), (1000, 64), (1000, 128)]
    if quick:
        runs = [(100, 32), (1000, 48)]
    fig, axes = plt.subplots(1, 2, figsize=(10, 4.4))
    for re in (100, 1000):
        col = f"Re{re}"
        shift = 0.0 if re == 100 else 0.5
        axes[0].plot(
            gu[col] + shift,
            gu["y"],
            "ko",
            mfc="none",
            ms=5,
            label="Ghia et al. (1982)" if re == 100 else None,
        )
        axes[1].plot(gv["x"], gv[col] + shift, "ko", mfc="none", ms=5)
    for re, n in runs:
        r = cavity_errors(re, n, steady_tol=1e-5, return_profiles=True)
        data[f"cavity_re{re}_n{n}"] = _strip(r)
        print(
            f"cavity Re {re} n {n}: u max err {r['u_max_error']:.4f}, rms "
            f"{r['u_rms_error']:.4f}; v max err {r['v_max_error']:.4f}, rms "
            f"{r['v_rms_error']:.4f}; u_min {r['u_min']:.4f} at y {r['y_at_u_min']:.4f}; "
            f"t {r['t']:.1f}"
        )
        shift = 0.0 if re == 100 else 0.5
        y, u = r["profile_u"]
        x, v = r["profile_v"]
        axes[0].plot(u + shift, y, "-", lw=1.2, label=f"Re {re}, {n}$^2$")
        axes[1].plot(x, v + shift, "-", lw=1.2, label=f"Re {re}, {n}$^2$")
    axes[0].set_xlabel("u on x = 0.5 (Re 1000 shifted by +0.5)")
    axes[0].set_ylabel("y")
    axes[1].set_xlabel("x")
    axes[1].set_ylabel("v on y = 0.5 (Re 1000 shifted by +0.5)")
    axes[0].legend(fontsize=7)
    axes[1].legend(fontsize=7)
    fig.suptitle("Lid-driven cavity, centreline velocities")
    fig.tight_layout()
    fig.savefig(out / "cfd_cavity.png", dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    main()
