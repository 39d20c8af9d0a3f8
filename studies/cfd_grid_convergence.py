"""Grid convergence of the self-propelled slot car with the wall on the fin (sharp forcing).

Case 2 and Case 4 at ``medium``, ``fine`` and ``reference`` (33, 67 and 133
cells per fin chord: a refinement ratio of 2 each time), each run to steady
swimming by the stopping rule that bounds the distance to the limit speed.
For each quantity (the fitted limit speed ``U_s_limit``, the last period's
``U_s``, the amplitudes of ``theta`` and ``F_n`` and the mean zero
angle-of-attack point) the three finest grids give the observed order,
Richardson's extrapolation and Roache's grid convergence index
(:func:`nhswim.cfd.grid_convergence_index`); the speeds are drawn against
cells per fin chord beside the diffuse forcing's (``table2_<res>.csv``) and
the paper's Case 2 at R1, R2 and R3.

The run folders are not committed; their summary is, at
``docs/cfd/_static/slotcar/grid_convergence.csv``.  ``--collect FOLDER ...``
rewrites it from run folders (``nhswim cfd run case2 --resolution reference
--forcing sharp RUNDIR``, and so on), and a folder of the same case and grid
with ``--domain-scale`` is a row of the domain study; ``--bracket BELOW
ABOVE`` adds a row from a run from below and one from above (the mid-point
of their last period means, with half their gap as the bound).

Writes ``grid_convergence.csv`` (the rows), ``grid_convergence_gci.csv``
(order, extrapolation and index per case and quantity),
``grid_convergence_table.csv`` (the rows as the documentation shows them)
and ``cfd_grid_convergence.png`` into the output folder.

Run: ``python studies/cfd_grid_convergence.py [--out-dir DIR] [--collect FOLDER ...]``
"""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import pandas as pd

from nhswim.cfd import grid_convergence_index, speed_limit
from nhswim.cfd.flow.grid import RESOLUTIONS
from nhswim.cfd.runs.run import run_status
from nhswim.cfd.slotcar.cases import slotcar_case

DATA = Path(__file__).resolve().parent.parent / "docs" / "cfd" / "_static" / "slotcar"
SUMMARY = DATA / "grid_convergence.csv"
FIN_CHORD = 0.1665  # L, every Table 2 row
QUANTITIES = ("U_s_limit", "U_s", "theta_amplitude", "F_n_amplitude", "L_NH_mean_over_L2")


def _periods(folder, cfg: dict) -> pd.DataFrame:
    """The period table of a run folder, made from its series.

    Made anew rather than read from ``periods.csv``, which a run writes when
    it ends and which is stale once the run has been continued past that end.
    """
    from nhswim.cfd import period_table, read_series

    return period_table(read_series(folder), float(slotcar_case(cfg["case"])["period"]))


def collect(folders) -> pd.DataFrame:
    """One row per run folder: the grid, how the run started and ended, its numbers.

    The limit speed and its bound are fitted anew from the folder's period
    means (:func:`nhswim.cfd.speed_limit`, the run's ``fit_periods``), so
    runs made before that stopping rule are summarised the same way.
    """
    rows = []
    for folder in folders:
        folder = Path(folder)
        st = run_status(folder)
        cfg = st["config"]
        summ = st.get("swim_summary") or {}
        nums = summ.get("numbers", {})
        swim = summ.get("swim", {})
        periods = _periods(folder, cfg)
        fit = speed_limit(periods, fit_periods=int(cfg.get("fit_periods", 20)))
        res = RESOLUTIONS[cfg["resolution"]]
        scale = float(cfg.get("domain_scale", 1.0))
        grid = res.widened(scale) if scale != 1.0 else res
        rows.append(
            {
                "case": cfg["case"],
                "resolution": cfg["resolution"],
                "domain_scale": scale,
                "cells": grid.nx * grid.ny,
                "d_min": res.d_min,
                "cells_per_chord": FIN_CHORD / res.d_min,
                "forcing": cfg.get("forcing", "diffuse"),
                "initial_speed": float(cfg["initial_speed"]),
                "state": st.get("state"),
                "steady": bool(swim.get("steady", False)),
                "periods_run": int(len(periods)),
                "U_s": float(periods["U_mean"].iloc[-1]),
                "U_s_limit": fit["U_s_limit"],
                "U_s_bound": fit["U_s_bound"],
                **{
                    k: nums.get(k, math.nan)
                    for k in ("theta_amplitude", "F_n_amplitude", "L_NH_mean_over_L2", "Re_L", "St")
                },
            }
        )
    return pd.DataFrame(rows)


def collect_bracket(below, above) -> dict:
    """One row from a run from below and one from above (:func:`nhswim.cfd.bracket_speed`).

    The speed is the mid-point of the two runs' last period means and the
    bound half their relative gap; the amplitudes and the zero point are the
    two runs' means.  The runs need not have run as long (two runs started
    at different times from different sources): while the one from below
    still rises and the one from above still falls, each one's latest mean
    bounds the limit on its side.
    """
    rows = collect([below, above])
    u = [
        _periods(folder, run_status(folder)["config"])["U_mean"].to_numpy(float)
        for folder in (below, above)
    ]
    n = min(len(u[0]), len(u[1]))
    lo, hi = float(u[0][-1]), float(u[1][-1])
    row = rows.iloc[0].to_dict()
    mid = 0.5 * (lo + hi)
    row.update(
        initial_speed=float(rows["initial_speed"].iloc[0]),
        steady=abs(hi - lo) / mid <= 0.005,
        state="bracket",
        periods_run=n,
        U_s=mid,
        U_s_limit=mid,
        U_s_bound=0.5 * abs(hi - lo) / mid,
        **{q: float(rows[q].mean()) for q in QUANTITIES[2:]},
    )
    return row


def best(t: pd.DataFrame) -> pd.DataFrame:
    """One row per case, grid and domain: the bracket where there is one, else the one run."""
    t = t.assign(_rank=(t["state"] != "bracket").astype(int)).sort_values("_rank")
    keep = t.drop_duplicates(["case", "resolution", "domain_scale"], keep="first")
    return keep.drop(columns="_rank").sort_values(["case", "domain_scale", "d_min"])


def orders(t: pd.DataFrame) -> pd.DataFrame:
    """Order, extrapolation and GCI per case and quantity, from its three finest grids."""
    t = best(t)
    base = t[t["domain_scale"] == 1.0]
    rows = []
    for case, g in base.groupby("case"):
        g = g.sort_values("d_min")
        if len(g) < 3:
            continue
        g = g.iloc[:3]
        for q in QUANTITIES:
            r = grid_convergence_index(g[q].tolist(), g["d_min"].tolist())
            rows.append(
                {
                    "case": case,
                    "quantity": q,
                    "grids": " / ".join(g["resolution"]),
                    **dict(zip(("fine", "medium", "coarse"), g[q].tolist(), strict=True)),
                    **r,
                }
            )
    return pd.DataFrame(rows)


def domain_effect(t: pd.DataFrame) -> pd.DataFrame:
    """The limit speed of each widened domain against the same case and grid at scale 1."""
    t = best(t)
    rows = []
    for (case, res), g in t.groupby(["case", "resolution"]):
        base = g[g["domain_scale"] == 1.0]
        if base.empty:
            continue
        u0 = float(base["U_s_limit"].iloc[0])
        for _, row in g[g["domain_scale"] != 1.0].iterrows():
            rows.append(
                {
                    "case": case,
                    "resolution": res,
                    "domain_scale": row["domain_scale"],
                    "U_s_limit": row["U_s_limit"],
                    "U_s_limit_base": u0,
                    "change": row["U_s_limit"] / u0 - 1.0,
                }
            )
    return pd.DataFrame(rows)


def paper_case2() -> pd.DataFrame:
    """The paper's Case 2 at R1, R2, R3, at the cells per fin chord of those grids."""
    return pd.DataFrame(
        [
            {
                "resolution": p["resolution"],
                "cells_per_chord": FIN_CHORD / RESOLUTIONS[p["resolution"]].d_min,
                "U_s": p["U_s"],
            }
            for p in slotcar_case("case2_t10_a02_re3")["paper"]
        ]
    )


def diffuse_rows(cases) -> pd.DataFrame:
    """The diffuse forcing's committed Table 2 speeds of ``cases`` by grid."""
    parts = []
    for level in ("coarse", "medium", "fine"):
        csv = DATA / f"table2_{level}.csv"
        if csv.exists():
            d = pd.read_csv(csv)
            d = d[d["case"].isin(cases)].copy()
            d["cells_per_chord"] = FIN_CHORD / RESOLUTIONS[level].d_min
            parts.append(d[["case", "cells_per_chord", "U_s", "steady"]])
    return pd.concat(parts, ignore_index=True) if parts else pd.DataFrame()


def figure(t: pd.DataFrame):
    """Limit speed against cells per fin chord: sharp, diffuse and the paper's Case 2."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(6.4, 4.4), constrained_layout=True)
    t = best(t)
    base = t[t["domain_scale"] == 1.0]
    diffuse = diffuse_rows(sorted(base["case"].unique()))
    for case, g in base.groupby("case"):
        g = g.sort_values("cells_per_chord")
        label = case.split("_")[0].replace("case", "Case ")
        (line,) = ax.plot(g["cells_per_chord"], g["U_s_limit"], "-", label=f"{label}, wall on fin")
        steady = g["steady"].astype(bool)
        for mask, face in ((steady, line.get_color()), (~steady, "none")):
            ax.plot(
                g["cells_per_chord"][mask],
                g["U_s_limit"][mask],
                "o",
                color=line.get_color(),
                mfc=face,
            )
        if not diffuse.empty:
            d = diffuse[diffuse["case"] == case].sort_values("cells_per_chord")
            ax.plot(
                d["cells_per_chord"],
                d["U_s"],
                "x:",
                color=line.get_color(),
                label=f"{label}, diffuse forcing",
            )
    p = paper_case2()
    ax.plot(p["cells_per_chord"], p["U_s"], "ks--", mfc="none", label="paper, Case 2 (R1-R3)")
    ax.set_xscale("log")
    from matplotlib.ticker import NullFormatter

    ax.set_xticks([17, 33, 67, 133, 238, 555], ["17", "33", "67", "133", "238", "555"])
    ax.xaxis.set_minor_formatter(NullFormatter())
    ax.set_xlabel("cells per fin chord")
    ax.set_ylabel(r"steady speed $U_s$ [$L/T$]")
    ax.set_title(
        "Slot-car speed against grid resolution (open: not steady when stopped)", fontsize=10
    )
    ax.grid(alpha=0.3, which="both")
    ax.legend(fontsize=8)
    return fig


#: the columns of the displayed table and their headers (reStructuredText)
DISPLAY = {
    "case": "case",
    "resolution": "grid",
    "cells_per_chord": "cells per chord",
    "initial_speed": ":math:`U(0)` [L/T]",
    "periods_run": "periods",
    "state": "speed from",
    "steady": "steady",
    "U_s": ":math:`U_s` [L/T]",
    "U_s_limit": "limit [L/T]",
    "U_s_bound": "bound",
    "theta_amplitude": ":math:`\\theta` amplitude [rad]",
    "F_n_amplitude": ":math:`F_n` amplitude [:math:`\\rho L^3/T^2`]",
    "L_NH_mean_over_L2": ":math:`L_{NH}/L_2`",
}


def display_table(t: pd.DataFrame) -> pd.DataFrame:
    """The rows as the documentation shows them (scale-1 domains only)."""
    d = t[t["domain_scale"] == 1.0][list(DISPLAY)].copy()
    d["steady"] = d["steady"].astype(bool).map({True: "yes", False: "no"})
    d["state"] = d["state"].map(lambda x: "two runs" if x == "bracket" else "one run, fit")
    d["cells_per_chord"] = d["cells_per_chord"].map(lambda x: f"{x:.0f}")
    d["U_s_bound"] = d["U_s_bound"].map(lambda x: "" if pd.isna(x) else f"{100 * x:.2f} %")
    for q in ("initial_speed", "U_s", "U_s_limit", *QUANTITIES[2:]):
        d[q] = d[q].map(lambda x: "" if pd.isna(x) else f"{x:.4g}")
    return d.rename(columns=DISPLAY)


#: the quantities of the order table, as the documentation names them
QUANTITY_NAMES = {
    "U_s_limit": ":math:`U_s` (fitted limit) [L/T]",
    "U_s": ":math:`U_s` (last period) [L/T]",
    "theta_amplitude": ":math:`\\theta` amplitude [rad]",
    "F_n_amplitude": ":math:`F_n` amplitude [:math:`\\rho L^3/T^2`]",
    "L_NH_mean_over_L2": ":math:`L_{NH}/L_2`",
}


def display_orders(g: pd.DataFrame) -> pd.DataFrame:
    """The order table as the documentation shows it: values, order, extrapolation, GCI."""
    if g.empty:
        return g

    def num(x: float, fmt: str = "{:.4g}") -> str:
        return "" if pd.isna(x) else fmt.format(x)

    rows = []
    for _, r in g.iterrows():
        rows.append(
            {
                "case": r["case"].split("_")[0].replace("case", "Case "),
                "quantity": QUANTITY_NAMES[r["quantity"]],
                "medium": num(r["coarse"]),
                "fine": num(r["medium"]),
                "reference": num(r["fine"]),
                "order": num(r["order"], "{:.2f}") or "none",
                "extrapolated": num(r["extrapolated"]),
                "GCI (reference)": num(100 * r["gci_fine"], "{:.2f} %"),
                "change fine to reference": num(100 * r["change_fine"], "{:.2f} %"),
            }
        )
    return pd.DataFrame(rows)


def run(out_dir) -> dict:
    """Write the tables and the figure into ``out_dir`` (the docs build calls this)."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    if not SUMMARY.exists():
        return {"rows": 0}
    t = pd.read_csv(SUMMARY)
    t.to_csv(out / "grid_convergence.csv", index=False, float_format="%.6g")
    display_table(t).to_csv(out / "grid_convergence_table.csv", index=False)
    gci = orders(t)
    gci.to_csv(out / "grid_convergence_gci.csv", index=False, float_format="%.6g")
    display_orders(gci).to_csv(out / "grid_convergence_gci_table.csv", index=False)
    dom = domain_effect(t)
    dom.to_csv(out / "grid_convergence_domain.csv", index=False, float_format="%.6g")
    fig = figure(t)
    fig.savefig(out / "cfd_grid_convergence.png", dpi=110)
    import matplotlib.pyplot as plt

    plt.close(fig)
    return {"rows": len(t), "table": t, "gci": gci, "domain": dom}


def main(argv=None) -> int:
    """Command line."""
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--out-dir", default="studies_output", help="folder for the outputs")
    ap.add_argument(
        "--collect",
        nargs="+",
        metavar="FOLDER",
        help=f"rewrite {SUMMARY.name} from these run folders first",
    )
    ap.add_argument(
        "--bracket",
        nargs=2,
        action="append",
        metavar=("BELOW", "ABOVE"),
        help="with --collect: also a row from a run from below and one from above",
    )
    args = ap.parse_args(argv)
    if args.collect:
        t = collect(args.collect)
        if args.bracket:
            t = pd.concat([t, pd.DataFrame([collect_bracket(*b) for b in args.bracket])])
        t.to_csv(SUMMARY, index=False, float_format="%.8g")
        print(f"wrote {SUMMARY}")
    res = run(args.out_dir)
    if res["rows"]:
        cols = ["case", "resolution", "domain_scale", "periods_run", "U_s", "U_s_limit"]
        print(res["table"][cols].to_string(index=False))
        if not res["gci"].empty:
            print(res["gci"][["case", "quantity", "order", "extrapolated", "gci_fine"]])
        if not res["domain"].empty:
            print(res["domain"].to_string(index=False))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
