"""Several slot-car cases run (or resumed) into one run folder each.

:func:`run_table` runs the Table 2 cases of the self-propelled slot car
serially or on a :class:`concurrent.futures.Executor`, skipping the folders
that already hold a steady or finished run.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Mapping
from concurrent.futures import FIRST_COMPLETED, wait
from pathlib import Path

from nhswim.cfd.runs.run import resume, run_case, run_status
from nhswim.cfd.slotcar.case import SLOTCAR_DEFAULTS, SOLVER_KEYS, slotcar_config
from nhswim.cfd.slotcar.cases import slotcar_case

__all__ = ["run_table", "TABLE2_WARM_FROM", "scaled_speeds"]

#: A neighbour for each Table 2 row to start from (``run_table(warm_from=...)``):
#: Case 2 from rest; Cases 1, 3 and 4 from Case 2 (the fin moved or
#: lengthened); the Case 4 family from its baseline, one parameter changed
#: at a time, the far ends (``a = 0.4``, ``T = 4``, ``re1``) from their
#: nearer neighbours.
TABLE2_WARM_FROM: dict[str, str] = {
    "case1_t10_a02_re3": "case2_t10_a02_re3",
    "case3_t10_a02_re3": "case2_t10_a02_re3",
    "case4_t10_a02_re3": "case2_t10_a02_re3",
    "case4_t10_a015_re3": "case4_t10_a02_re3",
    "case4_t10_a03_re3": "case4_t10_a02_re3",
    "case4_t10_a04_re3": "case4_t10_a03_re3",
    "case4_t05_a02_re3": "case4_t10_a02_re3",
    "case4_t20_a02_re3": "case4_t10_a02_re3",
    "case4_t40_a02_re3": "case4_t20_a02_re3",
    "case4_t10_a02_re2": "case4_t10_a02_re3",
    "case4_t10_a02_re1": "case4_t10_a02_re2",
}

#: ``warm_speed(case, source, status)``: the speed a warm-started row starts at
SpeedRule = Callable[[str, str, dict], "float | None"]


def scaled_speeds(estimates: Mapping[str, float]) -> SpeedRule:
    """A ``warm_speed`` rule: the source's speed times the ratio of two estimates.

    Parameters
    ----------
    estimates : mapping
        A speed per Table 2 row (``L/T``), e.g. from a coarser grid; only
        ratios are used.

    Returns
    -------
    callable
        ``rule(case, source, status)``: the source run's fitted limit speed
        (its last period's speed when there is none) times
        ``estimates[case] / estimates[source]``; None (the source's speed)
        when either estimate is missing.

    Examples
    --------
    A source that swims at 0.2 and rows estimated at 0.1 and 0.15 elsewhere:

    >>> from nhswim.cfd.runs.table import scaled_speeds
    >>> rule = scaled_speeds({"case2_t10_a02_re3": 0.1, "case4_t10_a02_re3": 0.15})
    >>> status = {"swim": {"U_s": 0.199, "U_s_limit": 0.2}}
    >>> round(rule("case4_t10_a02_re3", "case2_t10_a02_re3", status), 12)
    0.3
    >>> rule("case1_t10_a02_re3", "case2_t10_a02_re3", status) is None
    True
    """
    table = {slotcar_case(k)["name"]: float(v) for k, v in estimates.items()}
    for k, v in table.items():
        if not (v > 0 and math.isfinite(v)):
            raise ValueError(f"estimates[{k!r}] = {v!r} is not in the allowed range (0, inf)")

    def rule(case: str, source: str, status: dict) -> float | None:
        if case not in table or source not in table:
            return None
        swim = status.get("swim", {})
        u = swim.get("U_s_limit")
        if u is None or not math.isfinite(float(u)):
            u = swim.get("U_s", swim.get("U"))
        if u is None or not math.isfinite(float(u)):
            return None
        return float(u) * table[case] / table[source]

    return rule


def _run_one(
    case: str, folder: str, options: dict, source: str | None = None, speed: float | None = None
) -> dict:
    path = Path(folder)
    if (path / "config.json").exists():
        state = run_status(path).get("state")
        if state in ("steady", "finished"):
            return {"case": case, "folder": folder, "state": state, "skipped": True}
        res = resume(path, progress=False)
    else:
        res = run_case(case, path, progress=False, warm_start=source, warm_speed=speed, **options)
    return {"case": case, "folder": folder, **res}


def run_table(
    cases,
    root,
    *,
    executor=None,
    warm_from: Mapping[str, str] | None = None,
    warm_speed: SpeedRule | None = None,
    **options,
) -> list[dict]:
    """Run (or resume) several slot-car cases, one run folder each under ``root``.

    Parameters
    ----------
    cases : iterable of str
        Table 2 names (or aliases).
    root : path
        Parent folder; case ``c`` runs in ``root / c``.  A finished or steady
        run there is skipped, an interrupted one resumed.
    executor : concurrent.futures.Executor, optional
        Where to run them (e.g. a ``ProcessPoolExecutor``); serially when None.
    warm_from : mapping, optional
        Case to the case it starts from (:func:`~nhswim.cfd.run_case`'s
        ``warm_start``, the source's folder under ``root``), e.g.
        :data:`TABLE2_WARM_FROM`; a row starts once its source's run has
        ended, and rows without a source start from rest.  A source that is
        not among ``cases`` must already have ended in its folder.
    warm_speed : callable, optional
        ``warm_speed(case, source, status)`` (``status``: the source's
        :func:`~nhswim.cfd.run_status`) gives the speed a warm-started row
        starts at (``run_case``'s ``warm_speed``; None for the source's),
        e.g. :func:`scaled_speeds`.  Called in this process.
    **options
        Case and run options for :func:`~nhswim.cfd.run_case`
        (``resolution``, ``max_periods``...).

    Returns
    -------
    list of dict
        Per case, in the order given: ``case``, ``folder``, ``state``,
        ``step``, ``t`` and the swim status.

    Raises
    ------
    ValueError
        If a name is not a Table 2 case, an option is not valid, or the
        sources form a cycle or name a case that is neither run here nor
        ended under ``root``; all checked before anything runs.

    See Also
    --------
    nhswim.cfd.run_case : Runs one case.
    nhswim.cfd.resume : Continues an interrupted one.
    nhswim.cfd.run_status : The state of each folder.
    nhswim.cfd.slotcar_config : The options of a slot-car case.

    Examples
    --------
    A slot-car run takes minutes even on the coarsest grid, so this only
    shows the checks: an unknown name is refused before any folder is
    made.

    >>> import tempfile
    >>> from pathlib import Path
    >>> from nhswim.cfd import run_table
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     try:
    ...         run_table(["case4", "case5"], Path(tmp) / "runs", resolution="C0")
    ...     except ValueError as exc:
    ...         print(exc)
    ...     print((Path(tmp) / "runs").exists())
    case = 'case5' is not one of [...]
    False
    """
    names = [slotcar_case(c)["name"] for c in cases]  # validates every name first
    slotcar_config(
        names[0],
        **{
            k: v
            for k, v in options.items()
            if k in SLOTCAR_DEFAULTS or k in SOLVER_KEYS or k in ("max_periods", "t_end")
        },
    )
    root = Path(root)
    sources = _sources(names, root, warm_from)
    root.mkdir(parents=True, exist_ok=True)

    def job(case: str) -> tuple:
        src = sources.get(case)
        if src is None:
            return (case, str(root / case), dict(options))
        status = run_status(root / src)
        speed = None if warm_speed is None else warm_speed(case, src, status)
        return (case, str(root / case), dict(options), str(root / src), speed)

    results: dict[str, dict] = {}
    pending = list(names)

    def ready() -> list[str]:
        return [c for c in pending if sources.get(c) is None or sources[c] not in pending]

    if executor is None:
        while pending:
            case = ready()[0]
            pending.remove(case)
            results[case] = _run_one(*job(case))
        return [results[c] for c in names]
    running: dict = {}
    while pending or running:
        for case in ready():
            if case not in running.values():
                running[executor.submit(_run_one, *job(case))] = case
        done, _ = wait(list(running), return_when=FIRST_COMPLETED)
        for fut in done:
            case = running.pop(fut)
            results[case] = fut.result()  # a failed source stops the table here
            pending.remove(case)
    return [results[c] for c in names]


def _sources(names: list[str], root: Path, warm_from: Mapping[str, str] | None) -> dict:
    """The checked source of each case to run (cases without one are left out)."""
    if warm_from is None:
        return {}
    out: dict[str, str] = {}
    for case, src in warm_from.items():
        case, src = slotcar_case(case)["name"], slotcar_case(src)["name"]
        if case not in names:
            continue
        if src == case:
            raise ValueError(f"warm_from[{case!r}] is the case itself")
        if src not in names:
            state = (
                run_status(root / src).get("state")
                if (root / src / "config.json").exists()
                else None
            )
            if state not in ("steady", "finished"):
                raise ValueError(
                    f"warm_from[{case!r}] = {src!r} is not run here and has not ended "
                    f"under {str(root)!r} (its state: {state})"
                )
        out[case] = src
    for case in out:  # a chain of sources must end
        seen, c = {case}, case
        while c in out:
            c = out[c]
            if c in seen:
                raise ValueError(f"warm_from has a cycle through {case!r}")
            seen.add(c)
    return out
