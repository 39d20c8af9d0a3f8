"""Committed run summaries: the small files of a CFD run that the studies read.

A CFD run folder holds a per-step series of megabytes and checkpoints; the
validation needs only the last period and the swim numbers. A *summary* is a
folder ``ROOT/<resolution>/<case>/`` with ``config.json``, ``phase.csv``,
``swim.json`` (and ``aoa.csv`` when the run wrote one), readable by
:func:`~nhswim.validation.read_run` like a finished run. The studies read
summaries committed under ``docs/validation/_static/runs`` so that the
documentation builds without rerunning any CFD; :func:`export_summary`
writes them from run folders, finished or still under way (then marked not
steady).
"""

from __future__ import annotations

import json
import shutil
from collections.abc import Iterable
from pathlib import Path

from nhswim.validation._runs import CfdRun, read_run

__all__ = ["export_summary", "collect_summaries", "load_summaries", "missing_data_message"]


def export_summary(folder: str | Path, root: str | Path) -> Path:
    """Write the summary of one run folder under ``root/<resolution>/<case>``.

    Parameters
    ----------
    folder : path
        A slot-car run folder (see :func:`~nhswim.validation.read_run`).
    root : path
        Summaries folder.

    Returns
    -------
    pathlib.Path
        The summary folder.

    Raises
    ------
    ValueError
        When ``folder`` is no readable slot-car run.

    See Also
    --------
    nhswim.validation.collect_summaries : Exports every run under a folder.
    nhswim.validation.load_summaries : Reads summaries back.
    nhswim.validation.read_run : Reads a run or a summary.

    Examples
    --------
    A synthetic run exported: the summary has the small files only and reads
    back with the run's case, resolution and speed.

    >>> import tempfile
    >>> from pathlib import Path
    >>> from nhswim.validation import read_run, write_synthetic_run
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     info = write_synthetic_run(Path(tmp) / "run", samples=32, series_periods=1)
    ...     dest = export_summary(Path(tmp) / "run", Path(tmp) / "summaries")
    ...     where = dest.relative_to(Path(tmp) / "summaries").as_posix()
    ...     files = sorted(p.name for p in dest.iterdir())
    ...     summary = read_run(dest)
    >>> where, files
    ('coarse/case4_t10_a02_re3', ['config.json', 'phase.csv', 'swim.json'])
    >>> summary.steady, round(summary.U_s, 6), round(info["U_s"], 6)
    (True, 0.22351, 0.22351)
    """
    run = read_run(folder)
    dest = Path(root) / run.resolution / run.case
    dest.mkdir(parents=True, exist_ok=True)
    shutil.copyfile(Path(folder) / "config.json", dest / "config.json")
    run.phase.to_csv(dest / "phase.csv", index=False, float_format="%.10g")
    aoa = Path(folder) / "aoa.csv"
    if aoa.is_file():
        shutil.copyfile(aoa, dest / "aoa.csv")
    summary = {
        "case": run.case,
        "resolution": run.resolution,
        "analysed_from": run.source,
        "swim": {"steady": run.steady, "periods_run": run.periods_run},
        "numbers": run.numbers,
    }
    (dest / "swim.json").write_text(json.dumps(summary, indent=2, default=float) + "\n")
    return dest


def collect_summaries(run_root: str | Path, root: str | Path) -> tuple[list[Path], list[str]]:
    """Export every slot-car run folder directly under ``run_root``.

    Parameters
    ----------
    run_root : path
        Folder whose subfolders are run folders.
    root : path
        Summaries folder (see :func:`~nhswim.validation.export_summary`).

    Returns
    -------
    (list of Path, list of str)
        The summaries written and one line per folder skipped (and why).

    See Also
    --------
    nhswim.validation.export_summary : Exports one run.
    nhswim.validation.study_main : Its ``--collect`` option calls this.

    Examples
    --------
    Two synthetic runs at two resolutions and a folder that is no run:

    >>> import tempfile
    >>> from pathlib import Path
    >>> from nhswim.validation import write_synthetic_run
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     runs = Path(tmp) / "runs"
    ...     _ = write_synthetic_run(runs / "a", samples=32, resolution="coarse")
    ...     _ = write_synthetic_run(runs / "b", samples=32, resolution="medium")
    ...     (runs / "notes").mkdir()
    ...     written, skipped = collect_summaries(runs, Path(tmp) / "summaries")
    ...     written = [p.relative_to(Path(tmp) / "summaries").as_posix() for p in written]
    >>> written
    ['coarse/case4_t10_a02_re3', 'medium/case4_t10_a02_re3']
    >>> print(skipped[0])
    run folder '...notes' is no slot-car run: it has no config.json
    """
    written, skipped = [], []
    for folder in sorted(p for p in Path(run_root).iterdir() if p.is_dir()):
        try:
            written.append(export_summary(folder, root))
        except ValueError as exc:
            skipped.append(str(exc))
    return written, skipped


def load_summaries(
    root: str | Path, resolution: str, cases: Iterable[str]
) -> tuple[dict[str, CfdRun], list[str]]:
    """The summaries of ``cases`` at ``resolution`` under ``root``, and the cases missing.

    Parameters
    ----------
    root : path
        Summaries folder (``root/<resolution>/<case>``).
    resolution : str
        Grid name of the runs.
    cases : iterable of str
        Table 2 case names.

    Returns
    -------
    (dict of str to CfdRun, list of str)
        The runs found, by case, and the cases without a readable summary.

    See Also
    --------
    nhswim.validation.export_summary : Writes the summaries.
    nhswim.validation.missing_data_message : What to run for the missing cases.
    nhswim.validation.numbers_table : The swim numbers of the runs found.

    Examples
    --------
    >>> import tempfile
    >>> from pathlib import Path
    >>> from nhswim.validation import export_summary, write_synthetic_run
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     _ = write_synthetic_run(Path(tmp) / "run", samples=32)
    ...     _ = export_summary(Path(tmp) / "run", Path(tmp) / "summaries")
    ...     found, missing = load_summaries(
    ...         Path(tmp) / "summaries", "coarse", ["case4_t10_a02_re3", "case4_t20_a02_re3"]
    ...     )
    >>> list(found), missing
    (['case4_t10_a02_re3'], ['case4_t20_a02_re3'])
    >>> found["case4_t10_a02_re3"].period, found["case4_t10_a02_re3"].amplitude
    (1.0, 0.2)
    """
    found, missing = {}, []
    for case in cases:
        folder = Path(root) / resolution / case
        try:
            found[case] = read_run(folder)
        except ValueError:
            missing.append(case)
    return found, missing


def missing_data_message(script: str, missing: Iterable[str], resolution: str, root: Path) -> str:
    """What to run to produce missing summaries, for a study's output.

    Parameters
    ----------
    script : str
        Study name (the script ``studies/<script>.py``).
    missing : iterable of str
        The cases without a summary.
    resolution : str
        Grid name of the runs.
    root : pathlib.Path
        Summaries folder; shown from its ``docs`` part on when it has one.

    Returns
    -------
    str
        One paragraph naming the cases and the commands that produce them.

    See Also
    --------
    nhswim.validation.load_summaries : Finds the missing cases.
    nhswim.validation.comparison_study : Prints this message.

    Examples
    --------
    >>> from pathlib import Path
    >>> root = Path("checkout", "docs", "validation", "_static", "runs")
    >>> print(missing_data_message("period_sweep", ["case4_t20_a02_re3"], "medium", root))
    period_sweep: no CFD run summary at resolution 'medium' under
    docs/validation/_static/runs for case4_t20_a02_re3. Produce them with
    `nhswim cfd run CASE RUNS/CASE --resolution medium` for each case
    (hours per case on 2 cores), then
    `python studies/period_sweep.py --collect RUNS --resolution medium`.
    """
    missing = list(missing)
    parts = Path(root).parts
    # the committed folder is shown relative to the repository
    shown = Path(*parts[parts.index("docs") :]) if "docs" in parts else Path(root)
    return (
        f"{script}: no CFD run summary at resolution {resolution!r} under {shown} for "
        f"{', '.join(missing)}. Produce them with `nhswim cfd run CASE RUNS/CASE "
        f"--resolution {resolution}` for each case (hours per case on 2 cores), then "
        f"`python studies/{script}.py --collect RUNS --resolution {resolution}`."
    )
