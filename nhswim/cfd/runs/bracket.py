"""The steady speed of a slot car bracketed by two runs, one from above and one from below.

A run's steady speed is reached by a relaxation that can have more than one
time scale (the speed's own, set by the swimmer's mass and the fin's drag
slope, and the slower development of the wake), so a fit of the last
periods' means to one geometric relaxation can be fooled by a pause in the
approach.  Two runs of the same case started on either side of the limit
bound it without a model of the approach: while neither overtakes the
other, the limit lies between their period means, so half their gap bounds
the distance of their mid-point to it.  :func:`bracket_speed` runs the two
side by side, a few periods at a time, until that gap is within the
tolerance.
"""

from __future__ import annotations

import math
from pathlib import Path

from nhswim.cfd.runs.run import resume, run_case, run_status
from nhswim.cfd.slotcar.cases import slotcar_case

__all__ = ["bracket_speed"]


def _check(name: str, value: object, lo: float, hi: float, *, integer: bool = False) -> None:
    """A number in ``(lo, hi]`` (an integer in ``[lo, hi]``), or a ValueError naming it."""
    if integer:
        if isinstance(value, bool) or not isinstance(value, int) or not lo <= value <= hi:
            raise ValueError(
                f"{name} = {value!r} is not an integer in the allowed range [{lo}, {hi}]"
            )
    elif (
        isinstance(value, bool)
        or not isinstance(value, int | float)
        or not (lo < float(value) <= hi)
    ):
        raise ValueError(f"{name} = {value!r} is not in the allowed range ({lo:g}, {hi:g}]")


def _advance(
    case: str, folder: str, t_end: float, speed: float, warm: str | None, options: dict
) -> dict:
    """Run or continue ``folder`` to ``t_end``; the last period's mean speed."""
    path = Path(folder)
    if (path / "config.json").exists():
        if run_status(path).get("t", 0.0) < t_end - 1e-9:
            # a folder's own stopping rule stays off (a folder started by hand may have it on)
            resume(path, t_end=t_end, min_periods=options["min_periods"], progress=False)
    elif warm is None:
        run_case(case, path, progress=False, t_end=t_end, initial_speed=speed, **options)
    else:
        run_case(
            case, path, progress=False, t_end=t_end, warm_start=warm, warm_speed=speed, **options
        )
    st = run_status(path)
    swim = st.get("swim") or {}
    return {"t": st.get("t"), "U_s": swim.get("U_s"), "U_s_limit": swim.get("U_s_limit")}


def bracket_speed(
    case: str,
    root,
    *,
    below: float,
    above: float,
    tol: float = 5e-3,
    chunk: int = 10,
    max_periods: int = 300,
    warm_start=None,
    executor=None,
    progress=None,
    **options,
) -> dict:
    """Steady speed of a slot-car case between a run from below and a run from above.

    Parameters
    ----------
    case : str
        A Table 2 name (or alias).
    root : path
        Folder of the two runs, ``root/below`` and ``root/above`` (created;
        existing ones are continued, so a bracket that was stopped resumes).
    below, above : float
        Initial speeds of the two runs, ``0 < below < above <= 10`` (``L/T``),
        on either side of the limit.
    tol : float
        Largest relative gap ``|U_above - U_below| / U_mid`` of the two
        runs' last period means, in ``(0, 0.5]``.
    chunk : int
        Periods run between comparisons, in ``[1, 1000]``.
    max_periods : int
        Most periods of each run, in ``[chunk, 100000]``.
    warm_start : path, optional
        A slot-car run folder both runs start from (:func:`~nhswim.cfd.run_case`),
        at the speeds ``below`` and ``above`` (its flow shifted to each).
    executor : concurrent.futures.Executor, optional
        Where the two runs go (a two-process pool runs them side by side);
        one after the other in this process when None.
    progress : object, optional
        Anything with ``update(n)``, called with ``chunk`` after each chunk.
    **options
        Case and run options for both runs (``resolution``, ``forcing``...);
        each run's own stopping rule is switched off (``min_periods`` above
        ``max_periods``), the bracket decides.

    Returns
    -------
    dict
        ``U_s`` (the mid-point of the two last period means), ``bound``
        (half the relative gap: the distance of ``U_s`` to the limit while
        the runs have not crossed), ``closed`` (the gap is within ``tol``),
        ``crossed`` (the run from below ended above the other: the bracket
        no longer bounds the limit), ``periods``, ``history`` (per chunk:
        ``periods``, ``U_below``, ``U_above``) and the two ``folders``.

    Raises
    ------
    ValueError
        If an argument is out of its range (the message names it), or
        ``root`` cannot be created.

    See Also
    --------
    nhswim.cfd.steady_state : The one-run stopping rule (a fitted relaxation).
    nhswim.cfd.run_case : Each of the two runs.

    Examples
    --------
    Two runs of Case 4 on the coarsest grid, one period each from 0.1 and
    0.4 ``L/T``: far apart after one period, so the bracket is still open:

    >>> import tempfile
    >>> from nhswim.cfd import bracket_speed
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     b = bracket_speed("case4", tmp, below=0.1, above=0.4, chunk=1, max_periods=1,
    ...                       resolution="C0")
    >>> b["closed"], b["periods"], b["history"][0]["U_below"] < b["history"][0]["U_above"]
    (False, 1, True)
    """
    row = slotcar_case(case)
    _check("below", below, 0.0, 10.0)
    _check("above", above, 0.0, 10.0)
    if not below < above:
        raise ValueError(f"below = {below!r} must be less than above = {above!r}")
    _check("tol", tol, 0.0, 0.5)
    _check("chunk", chunk, 1, 1000, integer=True)
    _check("max_periods", max_periods, 1, 100000, integer=True)
    if max_periods < chunk:
        raise ValueError(f"max_periods = {max_periods} is less than chunk = {chunk}")
    for key in ("initial_speed", "t_end", "max_periods", "min_periods", "warm_speed"):
        if key in options:
            raise ValueError(f"option {key!r} is set by bracket_speed itself")
    root = Path(root)
    try:  # before any computation: a bracket that cannot write is refused at once
        root.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ValueError(f"root = {str(root)!r} cannot be created ({exc.strerror})") from None
    period = float(row["period"])
    folders = {"below": str(root / "below"), "above": str(root / "above")}
    common = {**options, "min_periods": min(max_periods + 1, 10000)}
    history: list[dict] = []
    done = 0  # periods both runs have completed (a bracket that was stopped goes on)
    if all((Path(f) / "config.json").exists() for f in folders.values()):
        done = min(
            int(math.floor(run_status(f).get("t", 0.0) / period + 1e-6)) for f in folders.values()
        )
        done = min(done, max_periods - chunk)  # at least one comparison, none past the end
    while True:
        done = min(done + chunk, max_periods)
        t_end = done * period
        warm = None if warm_start is None else str(warm_start)
        jobs = {
            side: (row["name"], folders[side], t_end, float(u0), warm, common)
            for side, u0 in (("below", below), ("above", above))
        }
        if executor is None:
            res = {side: _advance(*job) for side, job in jobs.items()}
        else:
            futures = {side: executor.submit(_advance, *job) for side, job in jobs.items()}
            res = {side: f.result() for side, f in futures.items()}
        u_lo, u_hi = float(res["below"]["U_s"]), float(res["above"]["U_s"])
        history.append({"periods": done, "U_below": u_lo, "U_above": u_hi})
        if progress is not None:
            progress.update(chunk)
        mid = 0.5 * (u_lo + u_hi)
        gap = abs(u_hi - u_lo) / mid if mid > 0 else math.inf
        if gap <= tol or done >= max_periods:
            break
    return {
        "case": row["name"],
        "U_s": mid,
        "bound": 0.5 * gap,
        "closed": gap <= tol,
        "crossed": u_lo > u_hi,
        "periods": done,
        "tol": tol,
        "history": history,
        "folders": folders,
    }
