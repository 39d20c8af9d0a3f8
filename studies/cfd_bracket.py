"""A slot car's steady speed approached from below and from above, and where one-run fits stopped.

Two runs of the same case and grid, started below and above the limit
speed (``nhswim cfd bracket``, or two ``nhswim cfd run`` folders), give
period-mean speeds that close on the limit from either side; the stopping
rule of one run (a geometric relaxation fitted to its last 20 periods,
``nhswim.cfd.speed_limit``) is evaluated along each run, so the figure shows
where a single run would have been declared steady and at what speed.

The run folders are not committed; their period means are, as
``docs/cfd/_static/slotcar/bracket_<name>.csv`` (``period``, ``U_below``,
``U_above``).  ``--collect NAME BELOW ABOVE`` writes one from two run folders.

Writes ``cfd_bracket_<name>.png`` and ``cfd_bracket_<name>.csv`` (the
bracket per period and the one-run fits) into the output folder.

Run: ``python studies/cfd_bracket.py [--out-dir DIR] [--collect NAME BELOW ABOVE]``
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path

import numpy as np
import pandas as pd

from nhswim.cfd import period_table, read_series, speed_limit

DATA = Path(__file__).resolve().parent.parent / "docs" / "cfd" / "_static" / "slotcar"


def period_means(folder) -> np.ndarray:
    """Mean speed of every complete period of a slot-car run folder."""
    folder = Path(folder)
    cfg = json.loads((folder / "config.json").read_text())
    from nhswim.cfd.slotcar.cases import slotcar_case

    period = float(slotcar_case(cfg["case"])["period"])
    return period_table(read_series(folder), period)["U_mean"].to_numpy(float)


def collect(name: str, below, above) -> Path:
    """Write ``bracket_<name>.csv`` from the two run folders.

    Every complete period of each run; the shorter run's column is empty past
    its end (two runs started at different times).
    """
    lo, hi = period_means(below), period_means(above)
    n = max(len(lo), len(hi))

    def padded(u):
        return np.concatenate([u, np.full(n - len(u), np.nan)])

    out = DATA / f"bracket_{name}.csv"
    frame = pd.DataFrame({"period": np.arange(n), "U_below": padded(lo), "U_above": padded(hi)})
    frame.to_csv(out, index=False, float_format="%.8g")
    return out


def analyse(t: pd.DataFrame, *, tol: float = 5e-3, min_periods: int = 20) -> dict:
    """The bracket's gap by period, and where each run alone would have stopped.

    A run alone stops at the first period from ``min_periods`` on whose
    fitted bound (:func:`nhswim.cfd.speed_limit`, 20 periods) is within
    ``tol``; the per-period speed and force tests of the full rule are left
    out, so this is the earliest it could stop.  ``U_s`` and ``bound`` come
    from each run's last period mean (one run may have run longer).
    """
    t = t.copy()
    mid = 0.5 * (t["U_below"] + t["U_above"])
    t["gap"] = (t["U_above"] - t["U_below"]) / mid
    stops = {}
    for side in ("U_below", "U_above"):
        u = t[side].dropna().to_numpy(float)
        stop = None
        for k in range(min_periods, len(u) + 1):
            fit = speed_limit(u[:k], fit_periods=20)
            if fit["U_s_bound"] <= tol:
                stop = {"period": k - 1, "U_s": float(u[k - 1]), **fit}
                break
        stops[side] = stop
    closed = t.index[t["gap"].abs() <= tol]
    first = int(t.loc[closed[0], "period"]) if len(closed) else None
    lo, hi = float(t["U_below"].dropna().iloc[-1]), float(t["U_above"].dropna().iloc[-1])
    return {
        "table": t,
        "one_run_stops": stops,
        "closed_at": first,
        "U_s": 0.5 * (lo + hi),
        "bound": abs(hi - lo) / (lo + hi),
    }


def _label(name: str) -> str:
    """``case4_medium_sharp`` as words: ``Case 4, medium grid, wall on the fin``."""
    parts = name.split("_")
    words = [parts[0].replace("case", "Case ")]
    words += [f"{p} grid" for p in parts[1:] if p not in ("sharp", "diffuse")]
    words += ["wall on the fin" if "sharp" in parts else "diffuse forcing"]
    return ", ".join(words)


def figure(name: str, res: dict):
    """Both runs' period means, the bracket's mid-point and the one-run stops."""
    import matplotlib.pyplot as plt

    t = res["table"]
    fig, ax = plt.subplots(figsize=(6.6, 4.2), constrained_layout=True)
    ax.plot(t["period"], t["U_below"], "-", color="C0", label="run from below")
    ax.plot(t["period"], t["U_above"], "-", color="C3", label="run from above")
    ax.axhline(res["U_s"], color="k", lw=0.8, ls="--", label=f"bracket mid-point {res['U_s']:.4f}")
    for side, color in (("U_below", "C0"), ("U_above", "C3")):
        stop = res["one_run_stops"][side]
        if stop is not None:
            ax.plot(stop["period"], stop["U_s"], "o", mfc="none", ms=9, color=color)
            ax.annotate(
                f"one-run rule stops: {stop['U_s']:.4f}\n(bound {100 * stop['U_s_bound']:.2f} %)",
                (stop["period"], stop["U_s"]),
                textcoords="offset points",
                xytext=(8, -26 if side == "U_below" else 10),
                fontsize=8,
                color=color,
            )
    ax.set_xlabel("stroke period")
    ax.set_ylabel(r"period-mean speed $U$ [$L/T$]")
    ax.set_title(f"Approach to steady swimming from both sides\n{_label(name)}", fontsize=10)
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="upper right")
    return fig


def run(out_dir) -> dict:
    """Analyse and draw every committed bracket (the docs build calls this)."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    results = {}
    for csv in sorted(DATA.glob("bracket_*.csv")):
        name = csv.stem.removeprefix("bracket_")
        res = analyse(pd.read_csv(csv))
        res["table"].to_csv(out / f"cfd_bracket_{name}.csv", index=False, float_format="%.6g")
        fig = figure(name, res)
        fig.savefig(out / f"cfd_bracket_{name}.png", dpi=110)
        import matplotlib.pyplot as plt

        plt.close(fig)
        summary = {
            "U_s": res["U_s"],
            "bound": res["bound"],
            "closed_at": res["closed_at"],
            "periods": int(len(res["table"])),
            "one_run_stops": {
                k: None if v is None else {q: v[q] for q in ("period", "U_s", "U_s_bound")}
                for k, v in res["one_run_stops"].items()
            },
        }
        (out / f"cfd_bracket_{name}.json").write_text(
            json.dumps(summary, indent=2, default=lambda x: None if math.isnan(x) else x) + "\n"
        )
        results[name] = summary
    return results


def main(argv=None) -> int:
    """Command line."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out-dir", default="studies_output", help="folder for the outputs")
    ap.add_argument("--collect", nargs=3, metavar=("NAME", "BELOW", "ABOVE"))
    args = ap.parse_args(argv)
    if args.collect:
        print(f"wrote {collect(*args.collect)}")
    print(json.dumps(run(args.out_dir), indent=2))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
