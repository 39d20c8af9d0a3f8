"""Several slot-car cases run (or resumed) into one run folder each.

:func:`run_table` runs the Table 2 cases of the self-propelled slot car
serially or on a :class:`concurrent.futures.Executor`, skipping the folders
that already hold a steady or finished run.
"""

from __future__ import annotations

from pathlib import Path

from nhswim.cfd.runs.run import resume, run_case, run_status
from nhswim.cfd.slotcar.case import SLOTCAR_DEFAULTS, SOLVER_KEYS, slotcar_config
from nhswim.cfd.slotcar.cases import slotcar_case

__all__ = ["run_table"]


def _run_one(case: str, folder: str, options: dict) -> dict:
    path = Path(folder)
    if (path / "config.json").exists():
        state = run_status(path).get("state")
        if state in ("steady", "finished"):
            return {"case": case, "folder": folder, "state": state, "skipped": True}
        res = resume(path, progress=False)
    else:
        res = run_case(case, path, progress=False, **options)
    return {"case": case, "folder": folder, **res}


def run_table(cases, root, *, executor=None, **options) -> list[dict]:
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
    **options
        Case and run options for :func:`~nhswim.cfd.run_case`
        (``resolution``, ``max_periods``...).

    Returns
    -------
    list of dict
        Per case: ``case``, ``folder``, ``state``, ``step``, ``t`` and the swim status.

    Raises
    ------
    ValueError
        If a name is not a Table 2 case or an option is not valid; every
        name and the options are checked before anything runs.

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
    root.mkdir(parents=True, exist_ok=True)
    jobs = [(c, str(root / c), dict(options)) for c in names]
    if executor is None:
        return [_run_one(*j) for j in jobs]
    futures = [executor.submit(_run_one, *j) for j in jobs]
    return [f.result() for f in futures]
