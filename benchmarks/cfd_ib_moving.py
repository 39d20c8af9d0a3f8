"""Moving-body verification of the immersed boundary (docs/cfd/ib_moving.rst).

Usage::

    python benchmarks/cfd_ib_moving.py [--out docs/cfd/_static] [--quick]
        [--only galilean|dutsch|accel|pitching]

Writes ``moving_galilean.png``, ``moving_dutsch.png``, ``moving_accel.png``,
``moving_pitching.png`` and ``moving_verification.json`` (every number of the
page, with down-sampled histories).  The full run takes about 20 minutes on
2 cores; ``--quick`` uses coarser grids and shorter runs.  ``--only`` redoes
one part and keeps the others from the existing JSON.
"""

from __future__ import annotations

import argparse
import json
import os
import time
from pathlib import Path

os.environ.setdefault("MPLBACKEND", "Agg")
os.environ.setdefault("OMP_NUM_THREADS", "1")
os.environ.setdefault("OPENBLAS_NUM_THREADS", "1")

import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from nhswim.cfd.verification import moving as vm  # noqa: E402

PARTS = ("galilean", "dutsch", "accel", "pitching")


def _thin(res: dict, keys: tuple[str, ...], every: int) -> dict:
    """Copy of ``res`` with the history lists ``keys`` kept every ``every`` samples."""
    out = {}
    for k, v in res.items():
        if isinstance(v, list) and len(v) > 50:
            if k in keys:
                out[k] = [round(float(x), 6) for x in v[::every]]
        elif k != "cycle" or not isinstance(v, dict):
            out[k] = v
        else:
            out[k] = v
    return out


def galilean(out: Path, quick: bool) -> dict:
    res = {}
    levels = (16, 24) if quick else (16, 24, 32)
    t_end = 3.0 if quick else 6.0
    fig, ax = plt.subplots(figsize=(7.5, 4.2))
    for k, per_d in enumerate(levels):
        refined = levels[k + 1] if k + 1 < len(levels) else (None if quick else 48)
        t0 = time.perf_counter()
        r = vm.galilean_check(100.0, per_d, t_end, refined=refined, control_volume=True)
        r["wall_s"] = time.perf_counter() - t0
        t = np.array(r["t"])
        avg_t = vm.cell_average(np.array(r["cd_towed"]), per_d, r["dt"])
        (line,) = ax.plot(t, r["cd_fixed"], lw=1.2, label=f"fixed, {per_d}/D")
        ax.plot(t, r["cd_towed"], lw=0.5, color=line.get_color(), alpha=0.6)
        ax.plot(
            t,
            avg_t,
            "--",
            lw=1.2,
            color=line.get_color(),
            label=f"towed, {per_d}/D (thin: per step; dashed: cell average)",
        )
        if per_d == levels[0]:
            ax.plot(
                t,
                r["cd_towed_reported"],
                ":",
                color="0.4",
                lw=1.0,
                label=f"towed, {per_d}/D, field-form interior load",
            )
        res[str(per_d)] = _thin(
            r, ("t", "cd_fixed", "cd_towed", "cd_towed_cv", "cd_towed_reported"), 4
        )
        print(
            f"galilean {per_d}/D: max diff {r['max_diff']:.4f}, averaged "
            f"{r['max_diff_averaged']:.4f}, refinement {r.get('max_diff_refinement')}, "
            f"{r['wall_s']:.0f} s",
            flush=True,
        )
    ax.set_xlim(0, t_end)
    ax.set_ylim(1.2, 2.2)
    ax.set_xlabel("t U / D")
    ax.set_ylabel("C_D")
    ax.set_title("Re = 100, impulsive start: towed cylinder vs fixed cylinder in a stream")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "moving_galilean.png", dpi=110)
    plt.close(fig)
    return res


def dutsch(out: Path, quick: bool) -> dict:
    res = {}
    levels = (16, 24) if quick else (16, 24, 32, 48)
    periods = 3 if quick else 6
    fig, (ax1, ax2) = plt.subplots(1, 2, figsize=(10, 4.0))
    for per_d in levels:
        t0 = time.perf_counter()
        r = vm.oscillating_cylinder(per_d, periods, control_volume=True)
        r["wall_s"] = time.perf_counter() - t0
        n = r["steps_per_period"]
        t = np.array(r["t"])[-(n + 1) :]
        phase = (t - t[0]) / r["kc"]
        fx = np.array(r["fx"])[-(n + 1) :]
        ax1.plot(phase, 2 * fx, lw=1.0, label=f"{per_d}/D")
        res[str(per_d)] = _thin(r, (), 1)
        res[str(per_d)]["last_period"] = {
            "phase": phase[::4].round(5).tolist(),
            "cx": (2 * fx[::4]).round(5).tolist(),
        }
        print(
            f"dutsch {per_d}/D: cd {r['cd_last']:.4f} ci {r['ci_last']:.4f} "
            f"cv {r['cd_cv']:.4f} {r['ci_cv']:.4f} cvdiff {r['cv_diff']:.4f} "
            f"rep {r['cd_reported']:.4f} {r['ci_reported']:.4f} rms {r['morison_rms']:.3f} "
            f"{r['wall_s']:.0f} s",
            flush=True,
        )
    omega = 2 * np.pi / 5.0
    ph = np.linspace(0, 1, 400)
    tt = ph * 5.0 + (periods - 1) * 5.0
    u = -np.cos(omega * tt)
    a = omega * np.sin(omega * tt)
    morison = -0.5 * vm.DUTSCH_1998["cd"] * np.abs(u) * u - vm.DUTSCH_1998["ci"] * np.pi / 4 * a
    ax1.plot(ph, 2 * morison, "k--", lw=1.0, label="Morison, Dütsch et al. C_d, C_i")
    ax1.set_xlabel("t / T (last period)")
    ax1.set_ylabel("C_x = 2 F_x / (rho U_m^2 D)")
    ax1.legend(fontsize=7)
    h = [1.0 / p for p in levels]
    ax2.plot(h, [res[str(p)]["cd_last"] for p in levels], "o-", label="C_d (IB)")
    ax2.plot(h, [res[str(p)]["ci_last"] for p in levels], "s-", label="C_i (IB)")
    ax2.axhline(vm.DUTSCH_1998["cd"], color="C0", ls=":", label="Dütsch et al. C_d")
    ax2.axhline(vm.DUTSCH_1998["ci"], color="C1", ls=":", label="Dütsch et al. C_i")
    ax2.set_xlabel("h / D")
    ax2.set_xlim(0, None)
    ax2.legend(fontsize=7)
    fig.suptitle("In-line oscillating cylinder, Re = 100, KC = 5")
    fig.tight_layout()
    fig.savefig(out / "moving_dutsch.png", dpi=110)
    plt.close(fig)
    return res


def accel(out: Path, quick: bool) -> dict:
    res = {}
    levels = (16,) if quick else (16, 24, 32)
    fig, ax = plt.subplots(figsize=(7, 4))
    for per_d in levels:
        r = vm.accelerating_cylinder(per_d)
        (line,) = ax.plot(r["t"], r["fx_ib"], lw=1.0, label=f"forcing (Uhlmann), {per_d}/D")
        ax.plot(
            r["t"],
            r["fx_cv"],
            "--",
            lw=1.0,
            color=line.get_color(),
            label=f"control volume, {per_d}/D",
        )
        res[str(per_d)] = _thin(r, ("t", "fx_ib", "fx_cv"), 2)
        print(
            f"accel {per_d}/D: diff accel {r['max_diff_accel']:.4f} steady "
            f"{r['max_diff_steady']:.4f} startup {r['max_diff_startup']:.4f} jump "
            f"{r['jump_over_added_ib']:.3f} {r['jump_over_added_cv']:.3f}",
            flush=True,
        )
    ax.axhline(np.pi / 4, color="k", ls=":", label="added mass, rho (pi D^2/4) a")
    ax.set_ylim(0, 2.5)
    ax.set_xlabel("t")
    ax.set_ylabel("F_x / (rho a D^2)")
    ax.set_title("Cylinder accelerated from rest, a = 1 for t < 1, Re = 100 at U = 1")
    ax.legend(fontsize=7)
    fig.tight_layout()
    fig.savefig(out / "moving_accel.png", dpi=110)
    plt.close(fig)
    return res


def pitching(out: Path, quick: bool) -> dict:
    res = {}
    cases = [("stream", 0.5, 24 if quick else 32, 4 if quick else 15)]
    if not quick:
        cases += [("stream", 0.5, 64, 12), ("rest", 0.0, 32, 15)]
    fig, axs = plt.subplots(2, 1, figsize=(8, 6), sharex=True)
    for name, speed, per_c, cycles in cases:
        t0 = time.perf_counter()
        r = vm.pitching_plate(per_c, cycles, speed=speed)
        r["wall_s"] = time.perf_counter() - t0
        lab = f"{name}, {per_c}/c"
        axs[0].plot(r["t"], r["moment"], lw=0.7, label=lab)
        axs[1].plot(r["t"], r["p_max"], lw=0.7, label=lab)
        res[f"{name}_{per_c}"] = _thin(r, (), 1)
        print(
            f"pitching {lab}: moment change {np.max(r['moment_change']):.4f} p_max change "
            f"{np.max(r['p_max_change']):.4f} inertia {r['moment_inertia']:.5f} "
            f"{r['wall_s']:.0f} s",
            flush=True,
        )
    axs[0].set_ylim(-0.4, 0.4)
    axs[0].set_ylabel("M about pivot")
    axs[1].set_ylim(0, 5)
    axs[1].set_ylabel("max |p| in domain")
    axs[1].set_xlabel("t / T")
    axs[0].legend(fontsize=7)
    axs[0].set_title("Plate pitching about its leading edge, theta = 0.3 sin(2 pi t)")
    fig.tight_layout()
    fig.savefig(out / "moving_pitching.png", dpi=110)
    plt.close(fig)
    return res


def main() -> None:
    ap = argparse.ArgumentParser()
    ap.add_argument(
        "--out", default=str(Path(__file__).resolve().parents[1] / "docs" / "cfd" / "_static")
    )
    ap.add_argument("--quick", action="store_true")
    ap.add_argument("--only", choices=PARTS)
    args = ap.parse_args()
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    path = out / "moving_verification.json"
    data: dict = json.loads(path.read_text()) if args.only and path.exists() else {}
    for part, fn in (
        ("galilean", galilean),
        ("dutsch", dutsch),
        ("accel", accel),
        ("pitching", pitching),
    ):
        if args.only in (None, part):
            data[part] = fn(out, args.quick)
            path.write_text(json.dumps(data, indent=1))
    data["reference"] = {"dutsch_1998": vm.DUTSCH_1998}
    path.write_text(json.dumps(data, indent=1))


if __name__ == "__main__":
    main()
