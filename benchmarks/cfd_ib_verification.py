"""Immersed-boundary verification on cylinders: numbers and figures of docs/cfd/ib_verification.rst.

Usage::

    python benchmarks/cfd_ib_verification.py [--parts tc re40 re100 shift cv] [--figures]

Each part runs its cases and merges its results into
``docs/cfd/_static/ib_verification.json`` (parts not run are kept, so parts
can run in separate processes); ``--figures`` redraws the PNG files
``ib_*.png`` from that file without running anything.  Parts:

``tc``
    Taylor-Couette, 32-256 cells per side, adaptive (CFL 0.5) and fixed
    viscous Fourier number steps (about 2 minutes).
``re40``
    Steady cylinder at Re 40 on the four named resolutions (about 30 minutes).
``re100``
    Shedding cylinder at Re 100, 20 lift cycles, four resolutions (about 40
    minutes); the ``default`` run gives the wall time.
``shift``
    Re 40 coarse with the cylinder shifted by k/10 of a cell diagonally, each
    run to t = 60 D/U, where the drag is within 2e-4 of its steady value
    (about 15 minutes).
``dt``
    Dependence on the time step: Re 40 coarse at three fixed steps, and the
    jumps of the drag where the adaptive step changes (Re 100 coarse).
``fo``
    Re 40 on default at ``nu dt / h^2 = 0.1``, the coarse grid's value in ``re40``.
``blockage``
    Re 40 and Re 100 coarse in domains 60 D and 120 D wide.
``upstream``
    Re 100 coarse in the domain [-20, 30] x [-60, 60] D.
``timing``
    Wall and CPU time per step of the default Re 100 case (960 steps).
``cv``
    Forcing load against the control-volume load over a shedding cycle
    (needs ``nhswim.cfd.immersed.loads``).

Run with ``OMP_NUM_THREADS=1`` (the cases are small; threads only add overhead).
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import time
from pathlib import Path

os.environ.setdefault("MPLBACKEND", "Agg")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from matplotlib.ticker import NullFormatter  # noqa: E402

from nhswim.cfd.immersed.loads import ControlVolume  # noqa: E402
from nhswim.cfd.verification.cylinder import CYLINDER_RESOLUTIONS  # noqa: E402
from nhswim.cfd.verification.immersed import (  # noqa: E402
    CYLINDER_REFERENCES,
    run_cylinder,
    taylor_couette,
    taylor_couette_convergence,
    taylor_couette_exact,
)

STATIC = Path(__file__).resolve().parents[1] / "docs" / "cfd" / "_static"
JSON = STATIC / "ib_verification.json"
RESOLUTIONS = list(CYLINDER_RESOLUTIONS)


def _load() -> dict:
    return json.loads(JSON.read_text()) if JSON.exists() else {}


def _merge(key: str, value) -> None:
    """Write one part into the JSON file (re-read first: other parts may have written)."""
    data = _load()
    data[key] = value
    JSON.write_text(json.dumps(data, indent=1, default=float))


def _load_average() -> str:
    try:
        return subprocess.run(["uptime"], capture_output=True, text=True).stdout.strip()
    except OSError:
        return "unknown"


def _clean(r: dict) -> dict:
    return {k: v for k, v in r.items() if k not in ("history", "solver", "flow", "state")}


# ---- parts -------------------------------------------------------------------------
def part_tc() -> None:
    out = {
        "set_up": {
            "r1": 0.5,
            "r2": 1.0,
            "ring_outer": 1.3,
            "box": [-1.5, 1.5],
            "omega": 1.0,
            "nu": 0.05,
            "t_end": 10.0,
        }
    }
    ns = (32, 64, 128, 256)
    out["cfl"] = taylor_couette_convergence(ns, cfl=0.5)
    out["fourier_1"] = taylor_couette_convergence(ns, fourier=1.0)
    out["fourier_0.25"] = taylor_couette_convergence(ns[:3], fourier=0.25)
    out["dt_sweep_n64"] = [taylor_couette(64, fourier=f) for f in (0.0625, 0.125, 0.25, 0.5, 1.0)]
    prof = taylor_couette(64, return_profile=True)
    order = np.argsort(prof["r"])
    out["profile_n64"] = {
        "r": prof["r"][order][::3].tolist(),
        "u_theta": prof["u_theta"][order][::3].tolist(),
    }
    _merge("taylor_couette", out)


def part_re40() -> None:
    runs = []
    for res in RESOLUTIONS:
        r = run_cylinder(40.0, res, progress=True)
        runs.append(_clean(r))
        _merge("re40", {"runs": runs})


def part_re100() -> None:
    runs, hist = [], {}
    for res in RESOLUTIONS:
        load_before = _load_average()
        r = run_cylinder(100.0, res, cycles=20, progress=True, history=True)
        h = r.pop("history")
        rr = _clean(r)
        rr["load_before"], rr["load_after"] = load_before, _load_average()
        rr["wall_per_step_ms"] = 1e3 * r["wall_time_s"] / r["steps"]
        runs.append(rr)
        keep = np.searchsorted(h["t"], np.arange(0.0, h["t"][-1], 0.1))
        hist[res] = {k: np.asarray(v)[keep].round(5).tolist() for k, v in h.items()}
        _merge("re100", {"runs": runs, "history": hist})


def shift_study(
    re: float = 40.0,
    resolution: str | int = "coarse",
    shifts=None,
    *,
    t_end: float | None = None,
    **options,
) -> dict:
    """Drag of the cylinder displaced by fractions of a cell.

    One ``run_cylinder`` per offset; a method insensitive to where the
    body sits on the grid gives the same drag for every one.

    Parameters
    ----------
    re : float
        Reynolds number, as ``run_cylinder``.
    resolution : str or int
        Named resolution or cells per diameter, as ``run_cylinder``.
    shifts : sequence of (float, float), optional
        Offsets in cells; default ``(k/10, k/10)`` for ``k = 0..9`` (diagonal).
    t_end : float, optional
        Run every shift to this fixed time instead of to a steady state (the
        drag at one time is compared across positions).

    **options
        Further arguments of ``run_cylinder``.

    Returns
    -------
    dict
        ``shifts``, ``cd``, ``recirculation_length``, ``cd_range`` (max - min),
        ``cd_mean``.

    See Also
    --------
    nhswim.cfd.verification.immersed.run_cylinder : One position.
    nhswim.cfd.verification.immersed.recirculation_length : The bubble length of each run.
    """
    if shifts is None:
        shifts = [(k / 10, k / 10) for k in range(10)]
    runs = []
    for sh in shifts:
        opts = dict(options)
        if t_end is not None:
            opts.update(t_max=t_end, steady_tol=0.0)
        runs.append(run_cylinder(re, resolution, shift=tuple(sh), **opts))
    cd = np.array([r["cd_mean"] for r in runs])
    return {
        "re": float(re),
        "resolution": resolution,
        "shifts": [list(map(float, s)) for s in shifts],
        "cd": cd.tolist(),
        "recirculation_length": [r["recirculation_length"] for r in runs],
        "cd_range": float(cd.max() - cd.min()),
        "cd_mean": float(cd.mean()),
        "t_end": [r["t_end"] for r in runs],
    }


def cv_comparison(
    re: float = 100.0,
    resolution: str | int = "default",
    *,
    develop_cycles: int = 10,
    boxes=((-1.0, 1.5, -1.25, 1.25), (-0.75, 2.5, -1.0, 1.0)),
) -> dict:
    """Forcing (Uhlmann) load against control-volume loads over one shedding period.

    The flow is developed for ``develop_cycles`` lift periods by
    ``run_cylinder``, then stepped over one more period with a
    :class:`~nhswim.cfd.ControlVolume` on each box of ``boxes``
    (grid-frame ``(x0, x1, y0, y1)``, inside the uniform fine region).

    Parameters
    ----------
    re : float
        Reynolds number ``U D / nu`` (a shedding flow, ``>= 47``).
    resolution : str or int
        Named resolution or cells per diameter, as ``run_cylinder``.
    develop_cycles : int
        Lift periods run before the compared one, ``>= 2``.
    boxes : sequence of tuple of float
        Control-volume boxes ``(x0, x1, y0, y1)`` in diameters.

    Returns
    -------
    dict
        ``t``, ``cd_ib``, ``cl_ib`` and, per box, ``cd_cv``/``cl_cv`` series
        (first box) and ``rms_cd``/``rms_cl``/``max_cd``/``max_cl``
        differences (``boxes_rms``), with ``cd_rms_signal`` and
        ``cl_rms_signal`` (the RMS of the coefficients' fluctuations) for scale.

    See Also
    --------
    nhswim.cfd.ControlVolume : The momentum balance on a box.
    nhswim.cfd.ImmersedBoundary : The forcing and its load.
    nhswim.cfd.verification.immersed.run_cylinder : The run that develops the shedding.
    """
    r = run_cylinder(re, resolution, cycles=develop_cycles, keep_flow=True)
    flow, s = r["flow"], r["state"]
    cvs = [ControlVolume(flow, b, about=(0.0, 0.0)) for b in boxes]
    period = 1.0 / r["strouhal"]
    t_end = s.t + period
    tt: list[float] = []
    ib: list[tuple[float, float]] = []
    cv: list[list[tuple[float, float]]] = [[] for _ in boxes]
    while s.t < t_end - 1e-9:
        for c in cvs:
            c.begin(s)
        flow.step(s)
        tt.append(s.t)
        ld = flow.loads["cylinder"]
        ib.append((2.0 * ld.fx, 2.0 * ld.fy))
        for k, c in enumerate(cvs):
            lc = c.end(s)
            cv[k].append((2.0 * lc.fx, 2.0 * lc.fy))
    ib_a = np.array(ib)
    per_box = []
    for c, series in zip(cvs, cv, strict=True):
        d = np.array(series) - ib_a
        per_box.append(
            {
                "box": list(c.box),
                "rms_cd": float(np.sqrt(np.mean(d[:, 0] ** 2))),
                "rms_cl": float(np.sqrt(np.mean(d[:, 1] ** 2))),
                "max_cd": float(np.abs(d[:, 0]).max()),
                "max_cl": float(np.abs(d[:, 1]).max()),
            }
        )
    cv0 = np.array(cv[0])
    return {
        "re": float(re),
        "resolution": resolution,
        "period": period,
        "t": np.round(tt, 6).tolist(),
        "cd_ib": ib_a[:, 0].tolist(),
        "cl_ib": ib_a[:, 1].tolist(),
        "cd_cv": cv0[:, 0].tolist(),
        "cl_cv": cv0[:, 1].tolist(),
        "boxes_rms": per_box,
        "cd_rms_signal": float(np.std(ib_a[:, 0])),
        "cl_rms_signal": float(np.std(ib_a[:, 1])),
    }


def part_shift() -> None:
    res = shift_study(40.0, "coarse", t_end=60.0)
    _merge("shift", res)


def part_cv() -> None:
    _merge("cv", cv_comparison())


def part_dt() -> None:
    out = {"re40_coarse": []}
    for c in (0.125, 0.25, 0.5):
        out["re40_coarse"].append(_clean(run_cylinder(40.0, "coarse", courant=c)))
    r = run_cylinder(100.0, "coarse", courant=None, t_max=60.0, history=True)
    h = r.pop("history")
    t, cd = np.asarray(h["t"]), np.asarray(h["cd"])
    dt = np.diff(t)
    switch = np.nonzero(np.abs(np.diff(dt)) > 1e-9)[0] + 1  # step index where dt changes
    jumps = np.abs(cd[switch + 1] - cd[switch])
    late = t[switch + 1] > 30.0
    out["re100_adaptive"] = {
        **_clean(r),
        "dt_levels": sorted({round(x, 6) for x in dt[-2000:]}),
        "switches_after_t30": int(late.sum()),
        "cd_jump_max": float(jumps[late].max()) if late.any() else 0.0,
        "cd_jump_median": float(np.median(jumps[late])) if late.any() else 0.0,
        "cd_step_change_median": float(np.median(np.abs(np.diff(cd[t > 30])))),
    }
    _merge("dt", out)


def part_fo() -> None:
    # Re 40 on default at nu dt / h^2 = 0.1 (courant = 0.1 Re h), the coarse
    # grid's value at courant 0.25 (that run is in part re40)
    r = run_cylinder(40.0, "default", courant=0.1 * 40.0 / CYLINDER_RESOLUTIONS["default"])
    _merge("fixed_fourier", [_clean(r)])


def part_blockage() -> None:
    out = []
    for re, dom in (
        (40.0, (-10.0, 30.0, -30.0, 30.0)),
        (40.0, (-20.0, 30.0, -60.0, 60.0)),
        (100.0, (-10.0, 30.0, -30.0, 30.0)),
    ):
        out.append(_clean(run_cylinder(re, "coarse", domain=dom)))
        _merge("blockage", out)


def part_timing() -> None:
    # wall and CPU time per step of the default Re 100 case (the CPU time does
    # not count waiting for a core on a shared machine)
    load = _load_average()
    r = run_cylinder(100.0, "default", t_max=10.0)
    _merge(
        "timing",
        {
            **_clean(r),
            "load_before": load,
            "load_after": _load_average(),
            "wall_per_step_ms": 1e3 * r["wall_time_s"] / r["steps"],
            "cpu_per_step_ms": 1e3 * r["cpu_time_s"] / r["steps"],
        },
    )


def part_upstream() -> None:
    r = run_cylinder(100.0, "coarse", domain=(-20.0, 30.0, -60.0, 60.0))
    _merge("upstream", [_clean(r)])


PARTS = {
    "tc": part_tc,
    "dt": part_dt,
    "fo": part_fo,
    "blockage": part_blockage,
    "upstream": part_upstream,
    "re40": part_re40,
    "re100": part_re100,
    "shift": part_shift,
    "cv": part_cv,
    "timing": part_timing,
}


# ---- figures -----------------------------------------------------------------------
def fig_tc(d: dict) -> None:
    tc = d["taylor_couette"]
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 4))
    p = tc["profile_n64"]
    su = tc["set_up"]
    r = np.linspace(su["r1"], su["r2"], 200)
    a.plot(r, taylor_couette_exact(r, su["r1"], su["r2"], su["omega"]), "k-", label="exact")
    a.plot(p["r"], p["u_theta"], ".", ms=3, label="64 cells per side (CFL 0.5)")
    a.set_xlabel("r")
    a.set_ylabel(r"$u_\theta$")
    a.legend()
    a.set_title("azimuthal velocity, every cell centre in the gap")
    for key, mark, lab in (
        ("cfl", "o", "CFL 0.5"),
        ("fourier_1", "s", r"$\nu\Delta t/h^2 = 1$"),
        ("fourier_0.25", "^", r"$\nu\Delta t/h^2 = 0.25$"),
    ):
        runs = tc[key]["runs"]
        h = np.array([x["h"] for x in runs])
        b.loglog(h, [abs(x["torque_error"]) for x in runs], mark + "-", label=f"torque, {lab}")
        b.loglog(
            h,
            [x["profile_rms_error"] for x in runs],
            mark + "--",
            mfc="none",
            label=f"profile RMS, {lab}",
        )
    h = np.array([x["h"] for x in tc["fourier_1"]["runs"]])
    b.loglog(h, 2.0 * h, "k:", label="slope 1")
    b.xaxis.set_minor_formatter(NullFormatter())
    b.set_xlabel("cell width h")
    b.set_ylabel("relative error")
    b.legend(fontsize=7)
    b.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(STATIC / "ib_taylor_couette.png", dpi=110)
    plt.close(fig)


def fig_re40(d: dict) -> None:
    runs = d["re40"]["runs"]
    n = [x["cells_per_diameter"] for x in runs]
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.8))
    a.plot(n, [x["cd_mean"] for x in runs], "o-", label="this solver")
    b.plot(n, [x["recirculation_length"] for x in runs], "o-", label="this solver")
    styles = iter(["--", "-.", ":", (0, (5, 1))])
    for ref in CYLINDER_REFERENCES[40]:
        ls = next(styles)
        name = ref["source"].split(",")[0]
        if "cd" in ref:
            a.axhline(ref["cd"], color="k", ls=ls, lw=0.8, label=name)
        if "recirculation_length" in ref:
            b.axhline(ref["recirculation_length"], color="k", ls=ls, lw=0.8, label=name)
    a.set_ylabel("$C_D$")
    b.set_ylabel("$L/D$ (from the rear)")
    for ax in (a, b):
        ax.set_xlabel("cells per diameter")
        ax.legend(fontsize=7)
        ax.grid(True, alpha=0.3)
    fig.suptitle("steady cylinder, Re = 40")
    fig.tight_layout()
    fig.savefig(STATIC / "ib_cylinder_re40.png", dpi=110)
    plt.close(fig)


def fig_re100(d: dict) -> None:
    rr = d["re100"]
    fig, (a, b) = plt.subplots(2, 1, figsize=(9, 5.5), sharex=True)
    for res in RESOLUTIONS:
        if res not in rr["history"]:
            continue
        h = rr["history"][res]
        a.plot(h["t"], h["cl"], lw=0.7, label=res)
        b.plot(h["t"], h["cd"], lw=0.7, label=res)
    run = next(x for x in rr["runs"] if x["resolution"] == "default")
    for ax in (a, b):
        ax.axvspan(*run["window"], color="0.9", zorder=0)
        ax.grid(True, alpha=0.3)
    a.axvspan(2.0, 4.0, color="r", alpha=0.2, zorder=0)
    a.set_ylabel("$C_L$")
    b.set_ylabel("$C_D$")
    b.set_ylim(1.2, 1.6)
    b.set_xlabel("t U/D")
    a.legend(fontsize=7, ncol=4)
    a.set_title("Re = 100: spin pulse (red), averaging window of the default grid (grey)")
    fig.tight_layout()
    fig.savefig(STATIC / "ib_cylinder_re100.png", dpi=110)
    plt.close(fig)


def fig_shift(d: dict) -> None:
    s = d["shift"]
    k = [x[0] for x in s["shifts"]]
    fig, (a, b) = plt.subplots(1, 2, figsize=(10, 3.6))
    a.plot(k, s["cd"], "o-", label="coarse (16 cells per D), shifted")
    b.plot(k, s["recirculation_length"], "o-", label="coarse (16 cells per D), shifted")
    if "re40" in d:
        runs = {x["resolution"]: x for x in d["re40"]["runs"]}
        if "default" in runs:
            a.axhline(
                runs["default"]["cd_mean"],
                color="k",
                ls="--",
                lw=0.8,
                label="default (24), unshifted",
            )
            b.axhline(
                runs["default"]["recirculation_length"],
                color="k",
                ls="--",
                lw=0.8,
                label="default (24), unshifted",
            )
    a.set_ylabel("$C_D$")
    b.set_ylabel("$L/D$")
    for ax in (a, b):
        ax.set_xlabel("shift of the centre in x and y (cells)")
        ax.legend(fontsize=8)
        ax.grid(True, alpha=0.3)
    fig.suptitle("Re = 40, cylinder moved by tenths of a cell (t = 60 D/U)")
    fig.tight_layout()
    fig.savefig(STATIC / "ib_shift.png", dpi=110)
    plt.close(fig)


def fig_cv(d: dict) -> None:
    c = d["cv"]
    fig, (a, b) = plt.subplots(2, 1, figsize=(8, 5), sharex=True)
    a.plot(c["t"], c["cd_ib"], label="forcing (Uhlmann)")
    a.plot(c["t"], c["cd_cv"], "--", label="control volume")
    b.plot(c["t"], c["cl_ib"], label="forcing (Uhlmann)")
    b.plot(c["t"], c["cl_cv"], "--", label="control volume")
    a.set_ylabel("$C_D$")
    b.set_ylabel("$C_L$")
    b.set_xlabel("t U/D")
    a.legend(fontsize=8)
    for ax in (a, b):
        ax.grid(True, alpha=0.3)
    fig.tight_layout()
    fig.savefig(STATIC / "ib_cv.png", dpi=110)
    plt.close(fig)


FIGURES = {
    "taylor_couette": fig_tc,
    "re40": fig_re40,
    "re100": fig_re100,
    "shift": fig_shift,
    "cv": fig_cv,
}


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument("--parts", nargs="*", choices=sorted(PARTS), default=[])
    ap.add_argument("--figures", action="store_true", help="redraw the figures from the JSON")
    args = ap.parse_args()
    STATIC.mkdir(parents=True, exist_ok=True)
    for p in args.parts:
        t0 = time.perf_counter()
        PARTS[p]()
        print(f"part {p}: {time.perf_counter() - t0:.0f} s", flush=True)
    if args.figures or args.parts:
        d = _load()
        for key, fig in FIGURES.items():
            if key in d:
                fig(d)


if __name__ == "__main__":
    main()
