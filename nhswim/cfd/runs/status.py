"""The state of a run folder, checked against its process, checkpoints and series.

:func:`run_status` is re-exported by :mod:`nhswim.cfd.runs.run` and
:mod:`nhswim.cfd`; what it reports is described in the CFD documentation,
page ``running``.
"""

from __future__ import annotations

import json
import os
from pathlib import Path

from nhswim.cfd.errors import CheckpointError
from nhswim.cfd.runs import _runfolder as _rf
from nhswim.cfd.runs import _series
from nhswim.cfd.runs._lock import lock_holder
from nhswim.cfd.slotcar.cases import SLOTCAR_CASES

__all__ = ["run_status"]


def run_status(folder: str | os.PathLike) -> dict:
    """Summary of a run folder: state, step, time, last integral quantities, checkpoint.

    A status that says ``running`` is checked against its process and
    heartbeat (see the module docstring): when the process is
    gone (on this host) or the heartbeat is older than ``stale_after_s`` (on
    another host), ``state`` is ``interrupted``, ``recorded_state`` is
    ``running`` and ``interrupted`` says why; ``liveness`` carries the
    reason and the heartbeat's age either way.  For any state but
    ``running`` and ``finished``, ``resume_from`` names the checkpoint a
    :func:`resume` would start from (the newest that verifies) and
    ``steps_to_redo``, the steps since it.  ``config_edited`` lists the
    fields in which ``config.json`` differs from the run's record of it
    (a resume refuses them); ``checkpoint_problem``, ``status_problem``
    and ``series_problem`` say what is wrong with ``latest.json``,
    ``status.json`` or ``series.csv`` (a partial or bad row: ``last`` is
    then the last good row).  ``lock`` describes the folder's lock while
    one exists: its holder and whether it is ``held`` (a live process)
    or stale.  A status copied with its folder from another one (a copy of
    a running run) is not taken for a live run.

    Parameters
    ----------
    folder : path
        The run folder.

    Returns
    -------
    dict
        ``folder``, ``config`` (``config.json``), the fields of
        ``status.json`` (``state``, ``step``, ``t``, ``process``,
        heartbeat...), ``checkpoint`` (file, step, time and SHA-256 of the
        newest), ``last`` (the last row of the series), ``snapshots`` (their
        number), and the entries above where they apply; for a slot car,
        ``swim_summary``.

    Raises
    ------
    ValueError
        If the folder holds no run or its ``config.json`` is not JSON.

    See Also
    --------
    nhswim.cfd.run_case : Start a run.
    nhswim.cfd.resume : Continue it.
    nhswim.cfd.read_series : The whole time series.

    Examples
    --------
    A run stopped by ``max_steps`` after two steps can be resumed from the
    checkpoint of step 2, with no steps to redo:

    >>> import tempfile
    >>> from pathlib import Path
    >>> from nhswim.cfd import run_case, run_status
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     folder = Path(tmp) / "tg"
    ...     _ = run_case("taylor-green", folder, n=16, nu=0.1, t_end=0.5,
    ...                  series_every=1, max_steps=2, progress=False)
    ...     st = run_status(folder)
    >>> st["state"], st["step"], st["checkpoint"]["step"], st["snapshots"]
    ('stopped', 2, 2, 0)
    >>> st["resume_from"]["file"], st["resume_from"]["steps_to_redo"]
    ('chk_00000002.npz', 0)
    >>> round(st["last"]["t"], 4), st["config"]["n"]
    (0.2973, 16)
    """
    folder = Path(folder)
    if not (folder / "config.json").exists():
        raise ValueError(f"folder = {str(folder)!r} holds no run (no config.json)")
    try:
        config = json.loads((folder / "config.json").read_text())
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as exc:
        raise ValueError(f"{folder / 'config.json'} cannot be read as JSON ({exc})") from None
    out = {"folder": str(folder), "config": config}
    st, problem = _rf.read_status(folder)
    if problem:
        out["status_problem"] = problem
    if st is not None:
        record = st.pop("config", None)
        out.update(st)
        if isinstance(record, dict) and isinstance(config, dict):
            edited = _rf.differing(record, config)
            if edited:
                out["config_edited"] = edited
        if st.get("state") in _rf.LIVE_STATES:
            live = _rf.liveness(st, folder=folder)
            out["liveness"] = live
            if live["alive"] is False:
                out.update(
                    state="interrupted", recorded_state=st["state"], interrupted=live["reason"]
                )
    try:
        meta, ptr_problem = _rf.read_pointer(folder)
    except CheckpointError as exc:
        meta, ptr_problem = None, str(exc)
    if meta is not None:
        out["checkpoint"] = {k: meta.get(k) for k in ("file", "step", "t", "sha256")}
    elif (folder / "checkpoints").exists():
        out["checkpoint_problem"] = ptr_problem
    if out.get("state") not in ("running", "finished", "steady") or ptr_problem:
        try:
            found = _rf.find_checkpoint(folder)
        except CheckpointError as exc:
            out["resume_from"] = {"error": str(exc)}
        else:
            out["resume_from"] = {
                "file": found["path"].name,
                "step": found["step"],
                "passed_over": [r["reason"] for r in found["rejected"]],
            }
            step = out.get("step")
            if isinstance(step, int) and found["step"] > step:
                # killed between a checkpoint and the status write after it (and
                # perhaps before latest.json named it: then its time is not known here)
                out["step"] = found["step"]
                if meta is not None and meta["file"] == found["path"].name:
                    out["t"] = meta.get("t")
            if isinstance(out.get("step"), int):
                out["resume_from"]["steps_to_redo"] = max(0, out["step"] - found["step"])
    lock = lock_holder(folder)
    if lock is not None:
        out["lock"] = lock
    df = None
    if (folder / "series.csv").exists():
        sc = _series.scan(folder / "series.csv")
        if sc.problem():
            out["series_problem"] = sc.problem()
        df = _series.read_series(folder, strict=False)
        if len(df):
            out["last"] = {
                k: (v.item() if hasattr(v, "item") else v) for k, v in df.iloc[-1].to_dict().items()
            }
    out["snapshots"] = len(list((folder / "snapshots").glob("*.nc")))
    done = out.get("state") in ("steady", "finished")
    if done and (folder / "swim.json").exists():
        out["swim_summary"] = json.loads((folder / "swim.json").read_text())
    elif out["config"].get("case") in SLOTCAR_CASES and df is not None and len(df):
        # a run in progress (or resumed after an earlier end): analyse its series as it is
        from nhswim.cfd.slotcar.case import analyse_series

        res = analyse_series(out["config"], df)
        out["swim_summary"] = {k: v for k, v in res.items() if k not in ("periods", "phase", "aoa")}
    return out
