"""Table 2 regenerated: steady swimming of every slot-car case beside the paper's values.

Reads the run folders ``ROOT/<case>`` written by
``nhswim.cfd.runs.table.run_table`` (or ``nhswim cfd run <case> ROOT/<case>``),
one row per case: steady or not, periods run, ``U_s`` (mean speed of the
last period) and, for runs still approaching steady swimming, the speed
extrapolated from the period means, ``Re_L``, ``St`` by the stated
definition and by the fixed-excursion convention, amplitudes of ``theta``
and ``F_n``, period means of ``L_NH`` and ``L_cp`` over ``L2``, and the
paper's ``Re_L``, ``St`` and derived ``U_s`` at the paper's resolution.

By default the table is read from the copy committed at
``docs/cfd/_static/slotcar/table2_<resolution>.csv`` and drawn; ``--root``
collects it anew from run folders (and ``--run`` runs the missing cases
first, which takes hours at ``coarse``).

Run: ``python studies/cfd_table2.py --resolution coarse [--root RUNS [--run]]``;
the reference table with the wall on the fin, rows side by side on two
processes, each started from its neighbour: ``python studies/cfd_table2.py
--resolution reference --root RUNS --run --forcing sharp --jobs 2 --warm``
"""

from __future__ import annotations

import argparse
from pathlib import Path

import numpy as np
import pandas as pd

from nhswim.cfd.runs.run import run_status
from nhswim.cfd.slotcar.cases import SLOTCAR_CASES, slotcar_case

DATA = Path(__file__).resolve().parent.parent / "docs" / "cfd" / "_static" / "slotcar"


def collect(root: Path | str, resolution: str) -> pd.DataFrame:
    """One row per case found under ``root`` (cases without a run folder are left out)."""
    rows = []
    for case in SLOTCAR_CASES:
        folder = Path(root) / case
        if not (folder / "config.json").exists():
            continue
        st = run_status(folder)
        summ = st.get("swim_summary", {})
        nums = summ.get("numbers", {})
        swim = summ.get("swim", {})
        paper = [p for p in slotcar_case(case)["paper"] if p["resolution"] == "R2"]
        paper = paper[0] if paper else slotcar_case(case)["paper"][0]
        rows.append(
            {
                "case": case,
                "resolution": st["config"].get("resolution", resolution),
                "forcing": st["config"].get("forcing", "diffuse"),
                "state": st.get("state"),
                "steady": bool(swim.get("steady", False)),
                "periods_run": swim.get("periods_run"),
                **{
                    k: nums.get(k, np.nan)
                    for k in (
                        "U_s",
                        "U_s_limit",
                        "U_s_bound",
                        "U_s_extrapolated",
                        "Re_L",
                        "Re_L_extrapolated",
                        "St",
                        "St_fixed_Am",
                        "theta_amplitude",
                        "F_n_amplitude",
                        "L_NH_mean_over_L2",
                        "L_cp_mean_over_L2",
                        "alpha_at_mean_max_deg",
                    )
                },
                "paper_resolution": paper["resolution"],
                "paper_U_s": paper["U_s"],
                "paper_Re_L": paper["Re_L"],
                "paper_St": paper["St"],
            }
        )
    return pd.DataFrame(rows)


def figure(table: pd.DataFrame, resolution: str):
    """Our steady speed (and its extrapolation) against the paper's, case by case."""
    import matplotlib.pyplot as plt

    fig, ax = plt.subplots(figsize=(9, 4), constrained_layout=True)
    x = np.arange(len(table))
    ax.bar(x - 0.2, table["paper_U_s"], 0.4, label="paper (R2), U_s = Re_L nu / L")
    ax.bar(x + 0.2, table["U_s"], 0.4, label=f"nhswim ({resolution}), last period")
    ax.plot(
        x + 0.2,
        table["U_s_extrapolated"],
        "k_",
        ms=14,
        mew=2,
        label="nhswim, extrapolated to steady",
    )
    ax.set_xticks(x, table["case"], rotation=35, ha="right", fontsize=8)
    ax.set_ylabel(r"$U_s$ [$L/T$]")
    ax.legend(fontsize=8)
    ax.grid(alpha=0.3, axis="y")
    return fig


def main(argv=None) -> int:
    """Command line: collect (optionally run) and draw."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--resolution", default="coarse", help="slot-car resolution name")
    ap.add_argument("--root", help="folder holding one run folder per case")
    ap.add_argument("--run", action="store_true", help="run the missing cases first")
    ap.add_argument("--max-periods", type=int, default=150, help="period limit of --run")
    ap.add_argument(
        "--forcing", choices=("diffuse", "sharp"), default="diffuse", help="forcing of --run"
    )
    ap.add_argument("--jobs", type=int, default=1, help="processes of --run (rows side by side)")
    ap.add_argument(
        "--warm",
        action="store_true",
        help="--run starts each row from its neighbour (TABLE2_WARM_FROM) at the neighbour's "
        "limit speed scaled by the fine grid's ratio of the two rows",
    )
    ap.add_argument("--out-dir", default="nhswim-output/studies", help="where the figure goes")
    args = ap.parse_args(argv)
    csv = DATA / f"table2_{args.resolution}.csv"
    if args.root:
        if args.run:
            from concurrent.futures import ProcessPoolExecutor

            from nhswim.cfd.runs.table import TABLE2_WARM_FROM, run_table, scaled_speeds

            opts: dict = {
                "resolution": args.resolution,
                "max_periods": args.max_periods,
                "forcing": args.forcing,
            }
            if args.warm:
                fine = pd.read_csv(DATA / "table2_fine.csv")
                opts["warm_from"] = TABLE2_WARM_FROM
                opts["warm_speed"] = scaled_speeds(
                    dict(zip(fine["case"], fine["U_s"], strict=True))
                )
            if args.jobs > 1:
                with ProcessPoolExecutor(args.jobs) as pool:
                    run_table(SLOTCAR_CASES, args.root, executor=pool, **opts)
            else:
                run_table(SLOTCAR_CASES, args.root, **opts)
        table = collect(args.root, args.resolution)
        csv.parent.mkdir(parents=True, exist_ok=True)
        table.to_csv(csv, index=False, float_format="%.6g")
    table = pd.read_csv(csv)
    out = Path(args.out_dir)
    out.mkdir(parents=True, exist_ok=True)
    path = out / f"table2_{args.resolution}.png"
    figure(table, args.resolution).savefig(path, dpi=110)
    print(table.to_string(index=False))
    print(f"figure: {path}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
