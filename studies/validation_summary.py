"""The validation in a few small tables: model against CFD per case, the Re-St fits, the drag law.

Reads what the other validation studies wrote into the output folder
(``validation_fig7.csv``, ``validation_fig8_9.csv``, ``validation_figA1.csv``,
``validation_table2.csv``, ``validation_fig10_fits.csv`` and the two
leave-one-out tables) and writes rounded, reader-sized tables that the
validation page includes as they are, so its numbers always come from the
committed run summaries:

* ``validation_metrics.csv``: per case and model variant (knife edge at mid
  body 2, or at the CFD's mean zero angle-of-attack point), the model over
  CFD amplitude ratios and phase differences (rad, positive: the model
  leads) of ``theta`` and ``F_n``;
* ``validation_questions.csv``: per case, the paper's questions (i) and (ii):
  the largest angle of attack at the mean ``L_NH`` over the period and
  ``L_NH / L2``, with ``L_cp / L2``;
* ``validation_fits.csv``: the fitted exponents ``alpha`` of ``St ~ Re^-alpha``
  per family, with their 95 % intervals, for nhswim's CFD and the paper;
* ``validation_drag.csv``: the predictive drag law's leave-one-out errors;
* ``validation_table2s.csv``: ``U_s``, ``Re_L`` and ``St`` in both conventions
  beside the paper's R2 row (a short form of the Table 2 study's own CSV);
* ``validation_resolutions.csv``: Cases 2 and 4 compared at every resolution
  whose run summary is committed (coarse, medium, fine, reference);
* ``validation_fine.csv`` and ``validation_fits_fine.csv``: every case
  compared at ``fine``, and the Re-St exponents from the ``fine`` runs.

Run (after the other validation studies, into the same folder):
``python studies/validation_summary.py [--out-dir DIR]``
"""

from __future__ import annotations

import argparse
from pathlib import Path

import pandas as pd

SOURCES = ("validation_fig7.csv", "validation_fig8_9.csv", "validation_figA1.csv")


#: The model-over-CFD columns of every comparison table, and their headings.
RATIOS = {
    "theta_amplitude_ratio": "theta ampl. ratio",
    "theta_phase_difference": "theta phase [rad]",
    "F_n_amplitude_ratio": "F_n ampl. ratio",
    "F_n_phase_difference": "F_n phase [rad]",
}


def comparison_table(rows: pd.DataFrame, leading: dict[str, str]) -> pd.DataFrame:
    """Rows of :func:`nhswim.validation.validate` as a reader's table.

    The variant that also moves the normal force to the CFD's centre of
    pressure is left out; ``leading`` maps the columns shown before the
    ratios to their headings (``"variant"`` becomes the knife edge).
    """
    cols = {**leading, **RATIOS}
    t = rows[rows["variant"] != "measured NH and CP"]
    t = t[list(cols)].rename(columns=cols)
    t["knife edge"] = t["knife edge"].replace({"measured NH": "measured L_NH"})
    return t.round(3)


def metrics(out: Path) -> pd.DataFrame:
    """Model against CFD per case and variant (without the CP-moved variant)."""
    parts = [pd.read_csv(out / f) for f in SOURCES if (out / f).exists()]
    if not parts:
        return pd.DataFrame()
    t = pd.concat(parts).drop_duplicates(subset=["case", "variant"])
    return comparison_table(t, {"case": "case", "variant": "knife edge"})


def questions(out: Path) -> pd.DataFrame:
    """The paper's questions (i)-(ii) per case, from the Table 2 study."""
    f = out / "validation_table2.csv"
    if not f.exists():
        return pd.DataFrame()
    t = pd.read_csv(f).dropna(subset=["U_s"]).drop_duplicates("case")
    cols = {
        "case": "case",
        "alpha_at_mean_max_deg": "max abs(alpha) at mean L_NH [deg]",
        "L_NH_mean_over_L2": "L_NH / L2",
        "L_cp_mean_over_L2": "L_cp / L2",
    }
    return t[list(cols)].rename(columns=cols).round(3)


def table2(out: Path) -> pd.DataFrame:
    """Table 2 beside the paper: ``U_s``, ``Re_L``, ``St`` (both conventions), one row per case."""
    f = out / "validation_table2.csv"
    if not f.exists():
        return pd.DataFrame()
    t = pd.read_csv(f).dropna(subset=["U_s"])
    t = t[(t["paper_resolution"] == "R2")]
    cols = {
        "case": "case",
        "periods_run": "periods",
        "U_s": "U_s",
        "Re_L": "Re_L",
        "St": "St",
        "St_fixed_Am": "St (A_m fixed)",
        "paper_U_s": "paper U_s",
        "paper_Re_L": "paper Re_L",
        "paper_St": "paper St",
    }
    t = t[list(cols)].rename(columns=cols)
    t["Re_L"] = t["Re_L"].round(0).astype(int)
    t["paper Re_L"] = t["paper Re_L"].round(0).astype(int)
    return t.round(3)


def fits(out: Path) -> pd.DataFrame:
    """Re-St exponents per family and source."""
    f = out / "validation_fig10_fits.csv"
    if not f.exists():
        return pd.DataFrame()
    t = pd.read_csv(f)
    t = t[["source", "varied", "n", "alpha", "alpha_low", "alpha_high"]]
    return t.rename(columns={"alpha_low": "95 % low", "alpha_high": "95 % high"}).round(3)


def drag(out: Path) -> pd.DataFrame:
    """Leave-one-out speed errors of the drag law, with and without the pressure term."""
    names = {
        "validation_drag_loo.csv": "friction + pressure",
        "validation_drag_loo_friction.csv": "friction only",
    }
    cols = []
    for f, label in names.items():
        if (out / f).exists():
            t = pd.read_csv(out / f).set_index("case")
            cols.append((100 * t["relative_error"]).round(1).rename(f"{label}: error [%]"))
    if not cols:
        return pd.DataFrame()
    t = pd.concat(cols, axis=1)
    t.insert(0, "U_s CFD", pd.read_csv(out / next(iter(names))).set_index("case")["U_s_cfd"])
    return t.reset_index()


SUMMARIES = Path(__file__).resolve().parent.parent / "docs" / "validation" / "_static" / "runs"
CONVERGENCE_CASES = ("case2_t10_a02_re3", "case4_t10_a02_re3")


def by_resolution(summaries: Path = SUMMARIES) -> pd.DataFrame:
    """Model against CFD for Cases 2 and 4 at every resolution with a committed summary."""
    from nhswim.validation import load_summaries, validate

    parts = []
    for case in CONVERGENCE_CASES:
        for res in ("coarse", "medium", "fine", "reference"):
            runs, _ = load_summaries(summaries, res, [case])
            if runs:
                parts.append(validate(list(runs.values()), sensitivity=True))
    if not parts:
        return pd.DataFrame()
    leading = {
        "case": "case",
        "resolution": "resolution",
        "steady": "steady",
        "U_s_cfd": "U_s",
        "variant": "knife edge",
        "L_NH_mean_over_L2": "L_NH / L2",
    }
    return comparison_table(pd.concat(parts, ignore_index=True), leading)


def at_resolution(resolution: str, summaries: Path = SUMMARIES) -> pd.DataFrame:
    """Model against CFD for every case with a committed summary at ``resolution``."""
    from nhswim.cfd import SLOTCAR_CASES
    from nhswim.validation import load_summaries, validate

    runs, _ = load_summaries(summaries, resolution, SLOTCAR_CASES)
    if not runs:
        return pd.DataFrame()
    leading = {
        "case": "case",
        "variant": "knife edge",
        "U_s_cfd": "U_s",
        "L_NH_mean_over_L2": "L_NH / L2",
    }
    return comparison_table(validate(list(runs.values()), sensitivity=True), leading)


def fits_at(resolution: str, summaries: Path = SUMMARIES) -> pd.DataFrame:
    """Re-St exponents per family from the summaries at ``resolution`` (stated St)."""
    from nhswim.cfd import SLOTCAR_CASES
    from nhswim.validation import numbers_table, re_st_families, re_st_fit

    cases = [c for c in SLOTCAR_CASES if re_st_families(c)]
    ours, _ = numbers_table(summaries, resolution, cases)
    if len(ours) < 2:
        return pd.DataFrame()
    t = re_st_fit(ours)[["varied", "n", "alpha", "alpha_low", "alpha_high"]]
    t.insert(0, "source", f"nhswim CFD ({resolution})")
    return t.rename(columns={"alpha_low": "95 % low", "alpha_high": "95 % high"}).round(3)


def run(out_dir) -> dict:
    """Write the four tables into ``out_dir`` (empty tables say the data is missing)."""
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    res = {}
    for name, fn in (
        ("metrics", metrics),
        ("questions", questions),
        ("table2", table2),
        ("fits", fits),
        ("drag", drag),
        ("resolutions", lambda _out: by_resolution()),
        ("fine", lambda _out: at_resolution("fine")),
        ("fits_fine", lambda _out: fits_at("fine")),
    ):
        t = fn(out)
        if t.empty:
            t = pd.DataFrame({"note": ["no run summaries yet"]})
        t.to_csv(out / f"validation_{'table2s' if name == 'table2' else name}.csv", index=False)
        res[name] = t
    return res


def main(argv=None) -> int:
    """Command line."""
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out-dir", default="nhswim-output/studies", help="the studies' folder")
    args = ap.parse_args(argv)
    with pd.option_context("display.width", 160):
        for name, t in run(args.out_dir).items():
            print(f"# {name}\n{t.to_string(index=False)}\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
