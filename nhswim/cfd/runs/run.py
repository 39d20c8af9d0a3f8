"""Run control: time series, snapshots, atomic checkpoints and bit-identical restart.

:func:`run_case` runs a case into a folder, :func:`resume` continues it from
its newest checkpoint that verifies, :func:`run_status` reports its state and
:func:`read_series` reads its time series.  A run folder holds ``config.json``,
``status.json`` (state, process, heartbeat), ``series.csv`` (and optionally
``series.parquet``), ``snapshots/snap_NNNNNNNN.nc`` (CF-1.8 NetCDF3 classic,
cell centres) and ``checkpoints/chk_NNNNNNNN.npz`` with its ``.sha256`` and
the pointer ``latest.json``.  Every file but the series (appended
to) is moved into place with :func:`os.replace`; a resumed run continues
bit-identically.  While a process runs the folder it holds ``run.lock``.
The run loop and its stop signals live in ``_loop``, the series in
``_series``, the lock in ``_lock``, snapshot writing in ``_snapshots``, the
fault rules in ``_runfolder``, checkpoint reading in ``_checkpoint``, warm
starts in ``_warm`` and :func:`run_status` in ``status``.

The run folder, the snapshot files and the handling of killed runs, bad
checkpoints and edited configurations are described in the CFD
documentation, page ``running``.
"""

from __future__ import annotations

import json
import os
import sys
from pathlib import Path

import pandas as pd

from nhswim._files import remove_temporaries
from nhswim.cfd.errors import CheckpointError
from nhswim.cfd.flow.solver import FlowState
from nhswim.cfd.runs import _runfolder as _rf
from nhswim.cfd.runs import _series
from nhswim.cfd.runs._checkpoint import load_verified
from nhswim.cfd.runs._lock import RunLock
from nhswim.cfd.runs._loop import StopSignals, loop, save_checkpoint
from nhswim.cfd.runs._snapshots import write_snapshot
from nhswim.cfd.runs._warm import warm_start as warm_start_state
from nhswim.cfd.runs.cases import build_case, case_config
from nhswim.cfd.runs.status import run_status
from nhswim.cfd.slotcar.cases import SLOTCAR_CASES

__all__ = ["run_case", "resume", "run_status", "read_series", "write_snapshot", "RUN_DEFAULTS"]

#: Run-control options (may differ between a run and its resume).
RUN_DEFAULTS = {
    "series_every": 10,  # steps between rows of series.csv
    "checkpoint_every": 500,  # steps between checkpoints
    "snapshot_interval": None,  # time between snapshots (None: only the final one)
    "keep_checkpoints": 2,
    "max_steps": None,  # stop after this many steps in this invocation (testing, batch slots)
    "series_parquet": False,  # also write series.parquet (needs pyarrow)
    "first_checkpoint_s": 60.0,  # wall-clock seconds to the first checkpoint (None: none)
}
# t_end and the steady-swim stopping rule of the slot car may change on resume: they
# decide when a run stops, not how it evolves
_RUN_KEYS = set(RUN_DEFAULTS) | {
    "t_end",
    "force_tol",
    "speed_tol",
    "limit_tol",
    "fit_periods",
    "steady_periods",
    "min_periods",
}


_write_json = _rf.write_json
_save_checkpoint = save_checkpoint


def _physics(cfg: dict) -> dict:
    """The part of a configuration that must match on resume."""
    return {k: v for k, v in cfg.items() if k not in _RUN_KEYS}


def _full_config(case: str, options: dict) -> dict:
    run_opts = {k: options.pop(k) for k in list(options) if k in RUN_DEFAULTS}
    warm = options.pop("warm_start", None)  # the record of a warm start (a resumed one)
    cfg = case_config(case, **options)
    if warm is not None:
        cfg["warm_start"] = warm
    for k, v in RUN_DEFAULTS.items():
        cfg[k] = run_opts.get(k, v)
    if "series_every" not in run_opts and cfg["case"] in SLOTCAR_CASES:
        cfg["series_every"] = 1  # the period analysis of a swimmer wants every step
    for k in ("series_every", "checkpoint_every", "keep_checkpoints"):
        if not (isinstance(cfg[k], int) and cfg[k] >= 1):
            raise ValueError(f"{k} = {cfg[k]!r} is not an integer in the allowed range [1, inf)")
    si = cfg["snapshot_interval"]
    if si is not None and not si > 0:
        raise ValueError(f"snapshot_interval = {si!r} is not in the allowed range (0, inf)")
    ms = cfg["max_steps"]
    if ms is not None and not (isinstance(ms, int) and ms >= 1):
        raise ValueError(f"max_steps = {ms!r} is not an integer in the allowed range [1, inf)")
    fc = cfg["first_checkpoint_s"]
    if fc is not None and not (
        isinstance(fc, (int, float)) and not isinstance(fc, bool) and 0 <= fc < float("inf")
    ):
        raise ValueError(f"first_checkpoint_s = {fc!r} is not in the allowed range [0, inf)")
    if not isinstance(cfg["series_parquet"], bool):
        raise ValueError(f"series_parquet = {cfg['series_parquet']!r} is not true or false")
    if cfg["series_parquet"]:
        _require_pyarrow()
    return cfg


def _require_pyarrow() -> None:
    try:
        import pyarrow  # noqa: F401
    except ImportError:
        raise ValueError(
            "series_parquet = True needs pyarrow, which is not installed "
            "(pip install pyarrow); series.csv is always written"
        ) from None


# ---- snapshots and series ------------------------------------------------------
def read_series(folder: str | os.PathLike) -> pd.DataFrame:
    """The time series of a run folder as a DataFrame.

    Parameters
    ----------
    folder : path
        The run folder (its ``series.csv`` is read).

    Returns
    -------
    pandas.DataFrame
        One row per ``series_every`` steps (and one for the last step): the
        solver's integral quantities ``t``, ``step``, ``dt``, ``inflow``,
        ``kinetic_energy``, ``max_divergence``, ``net_flux``, ``courant``,
        ``max_speed`` (``Solver.diagnostics``), with the body
        loads or, for a slot car, the fin and body quantities.

    Raises
    ------
    ValueError
        If a line before the last is not a row of the series (the file and
        line are named).  A partial last row (a write cut short) is left out
        with a :class:`RuntimeWarning`.

    See Also
    --------
    nhswim.cfd.run_case : Write a run folder.
    nhswim.cfd.run_status : The state of a run folder.
    nhswim.cfd.period_table : Per-period means of a swimmer's series.

    Examples
    --------
    The kinetic energy of the Taylor-Green vortex decays as
    ``exp(-4 nu t)``; between the first and the last row of a run on a
    16 x 16 grid the decay matches it to 0.3 %:

    >>> import math, tempfile
    >>> from pathlib import Path
    >>> from nhswim.cfd import read_series, run_case
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     _ = run_case("taylor-green", Path(tmp) / "tg", n=16, nu=0.1, t_end=0.5,
    ...                  series_every=1, progress=False)
    ...     series = read_series(Path(tmp) / "tg")
    >>> series["step"].tolist()
    [1, 2, 3, 4]
    >>> ke, t = series["kinetic_energy"], series["t"]
    >>> decay = ke.iloc[-1] / ke.iloc[0]
    >>> exact = math.exp(-4 * 0.1 * (t.iloc[-1] - t.iloc[0]))
    >>> round(float(decay), 3), bool(abs(decay / exact - 1) < 3e-3)
    (0.87, True)
    """
    return _series.read_series(folder)


def run_case(
    case: str,
    folder: str | os.PathLike,
    *,
    progress: bool = True,
    overwrite: bool = False,
    force_unlock: bool = False,
    warm_start: str | os.PathLike | None = None,
    warm_speed: float | None = None,
    **options,
) -> dict:
    """Run a named case from its initial condition, writing a run folder.

    Parameters
    ----------
    case : str
        A case name from ``nhswim.cfd.CASES`` or a Table 2 slot-car name.
    folder : path
        Run folder (created).  An existing run there is refused unless
        ``overwrite``.
    progress : bool
        Show a progress bar with time-to-go (only on a terminal; needs tqdm).
    overwrite : bool
        Replace a run already in ``folder`` (its series, status, checkpoints
        and snapshots are removed first).
    force_unlock : bool
        Take over the folder's lock (``run.lock``) even when its holder
        cannot be shown to be gone (a process on another host with a recent
        heartbeat); a live process on this host is never overridden.
    warm_start : path, optional
        A slot-car run folder at the same resolution whose newest verified
        checkpoint lies at the end of one of its stroke periods: the run
        starts from its flow (``u``, ``v``, ``p`` and the solver's
        histories) and body state (speed ``U``, angle ``theta``, ``omega``)
        instead of the uniform stream, with its own clock from ``t = 0``,
        its own configuration and no completed periods (``initial_speed``
        is not used).  ``config.json`` records it under ``warm_start``
        (``folder``, ``case``, ``file``, ``step``, ``t``, ``periods``,
        ``U``, ``U_start``, ``sha256``).
    warm_speed : float, optional
        With ``warm_start``: the swimming speed to start at, in ``(0, 10]``
        ``L/T``, instead of the source's.  The source's flow is shifted by
        the difference, a uniform change of the velocity seen from the body
        (the Adams-Bashforth histories are dropped, so the first step is a
        first-order one, as from rest).  For starting a row near its limit
        speed when that is known, e.g. from a fitted relaxation.
    **options
        Case options (see :func:`~nhswim.cfd.case_config`) and run
        options from ``nhswim.cfd.runs.run.RUN_DEFAULTS`` (``series_every``,
        ``checkpoint_every``, ``snapshot_interval``, ``keep_checkpoints``,
        ``max_steps``, ``series_parquet``, ``first_checkpoint_s``: wall-clock
        seconds after which a first checkpoint is written whatever
        ``checkpoint_every`` says, default 60).

    Returns
    -------
    dict
        ``state`` (``"finished"``, ``"steady"`` or ``"stopped"``), ``step``, ``t``.

    Raises
    ------
    CFDBlowUp
        If the flow blows up; the last good checkpoint is kept.
    ValueError
        If an option is out of its range, or ``warm_start`` is not a
        slot-car run folder of a slot-car case at the same resolution whose
        checkpoint lies at a period end (the message says which).
    CheckpointError
        If no checkpoint of ``warm_start`` verifies.
    RunLocked
        If another process runs the folder (its lock names the holder).
    RunInterrupted
        On SIGINT or SIGTERM, after the step under way, a verified
        checkpoint and the series are written (``status.json`` says
        ``interrupted``; :func:`resume` continues).
    OSError
        If a file cannot be written (a full disk); the error names the
        file and ``status.json`` says ``failed``.

    See Also
    --------
    nhswim.cfd.resume : Continue a run from its newest checkpoint.
    nhswim.cfd.run_status : The state of a run folder.
    nhswim.cfd.read_series : The run's time series.
    nhswim.cfd.case_config : The case options.
    nhswim.cfd.run_table : Several slot-car cases, one folder each.

    Examples
    --------
    Four steps of the Taylor-Green vortex on a 16 x 16 grid, the last one cut
    to land on ``t_end``; the folder holds the configuration, the series,
    the final snapshot and a checkpoint:

    >>> import tempfile
    >>> from pathlib import Path
    >>> from nhswim.cfd import run_case
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     folder = Path(tmp) / "tg"
    ...     res = run_case("taylor-green", folder, n=16, nu=0.1, t_end=0.5, progress=False)
    ...     files = sorted(p.relative_to(folder).as_posix() for p in folder.rglob("*")
    ...                    if p.is_file())
    >>> res["state"], res["step"], round(res["t"], 6)
    ('finished', 4, 0.5)
    >>> files
    ['checkpoints/chk_00000004.npz', 'checkpoints/chk_00000004.npz.sha256',
     'checkpoints/latest.json', 'config.json', 'series.csv',
     'snapshots/snap_00000004.nc', 'status.json']
    """
    folder = Path(folder)
    cfg = _full_config(case, dict(options))
    if warm_speed is not None:
        if warm_start is None:
            raise ValueError("warm_speed applies to a warm start only; give warm_start too")
        given: object = warm_speed  # as given
        if (
            isinstance(given, bool)
            or not isinstance(given, int | float)
            or not (0.0 < float(given) <= 10.0)
        ):
            raise ValueError(f"warm_speed = {warm_speed!r} is not in the allowed range (0, 10]")
    warm = (
        None
        if warm_start is None
        else warm_start_state(Path(warm_start), folder, cfg, speed=warm_speed)
    )
    if warm is not None:
        cfg["warm_start"] = warm[2]
    if folder.exists() and not folder.is_dir():
        raise ValueError(f"folder = {str(folder)!r} exists and is not a folder")
    try:  # before any computation: a run that cannot write is refused at once
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ValueError(f"folder = {str(folder)!r} cannot be created ({exc.strerror})") from None
    if not os.access(folder, os.W_OK | os.X_OK):
        raise ValueError(f"folder = {str(folder)!r} is not writable")
    with RunLock(folder, "nhswim cfd run", force=force_unlock) as lock:
        if (folder / "config.json").exists() and not overwrite:
            raise ValueError(_holds_a_run(folder, case))
        if not force_unlock:
            _rf.refuse_live(folder)
        _note_takeover(lock)
        remove_temporaries(folder)
        # an overwritten run leaves nothing a later resume or status could take for its own
        old = [
            folder / "series.csv",
            folder / "series.parquet",
            folder / "status.json",
            folder / "checkpoints" / "latest.json",
        ]
        old += [
            p
            for pat in ("chk_*.npz", "chk_*.npz.sha256")
            for p in (folder / "checkpoints").glob(pat)
        ]
        old += list((folder / "snapshots").glob("snap_*.nc"))
        for p in old:
            p.unlink(missing_ok=True)
        status = _rf.RunStatus(folder, cfg, beat=lock.beat)
        with StopSignals("nhswim cfd run") as stop:
            try:
                status.write("running", 0, 0.0)  # the record of config.json, before the file
                _write_json(folder / "config.json", cfg)
            except OSError as exc:
                _start_failed(folder, status, exc)
                raise
            solver, s = build_case(cfg)
            if warm is not None:
                s = warm[0]
                solver.load_state(warm[1])
            return loop(folder, cfg, solver, s, progress, status, stop, None)


def _holds_a_run(folder: Path, case: str) -> str:
    """The refusal of ``run`` on a folder that holds a run, naming the next command."""
    try:
        _rf.find_checkpoint(folder)
    except CheckpointError:
        return (
            f"folder = {str(folder)!r} already holds a run, with no checkpoint to resume "
            f"from; to start it again (discarding it): nhswim cfd run {case} {folder} "
            "... --overwrite"
        )
    return (
        f"folder = {str(folder)!r} already holds a run; continue it with: nhswim cfd "
        f"resume {folder}, or start it again (discarding it) with --overwrite"
    )


def _start_failed(
    folder: Path, status: _rf.RunStatus, exc: OSError, s: FlowState | None = None, keep=False
) -> None:
    """A run that could not write its first files: say so in ``status.json``.

    If even that cannot be written, a new run leaves no status at all (``keep``:
    a resumed one keeps the status it had).
    """
    where = f" {exc.filename}" if exc.filename else ""
    step, t = (0, 0.0) if s is None else (s.step, s.t)
    try:
        status.write("failed", step, t, message=f"OSError: cannot write{where}: {exc.strerror}")
    except OSError:
        if not keep:
            (folder / "status.json").unlink(missing_ok=True)


def _note_takeover(lock: RunLock) -> None:
    if lock.taken_over:
        print(f"nhswim.cfd: took over the stale lock of {lock.taken_over}", file=sys.stderr)


def resume(
    folder: str | os.PathLike, *, progress: bool = True, force_unlock: bool = False, **changes
) -> dict:
    """Continue a run from its newest checkpoint that verifies.

    The checkpoint is the newest ``checkpoints/chk_NNNNNNNN.npz`` whose
    SHA-256 matches its recorded checksums (see the module docstring).
    When newer checkpoints are passed over (corrupt, missing, unverifiable),
    the run falls back to that one: a line on stderr and the ``fallback``
    entry of the result and of ``status.json`` name it and the steps lost;
    the passed-over files are renamed ``*.npz.rejected``.

    Parameters
    ----------
    folder : path
        The run folder.
    progress : bool
        Show a progress bar with time-to-go (only on a terminal; needs tqdm).
    force_unlock : bool
        Take over the folder's lock as :func:`run_case` does.
    **changes
        New values for ``t_end`` or run options; any other key must equal the
        checkpoint's configuration.

    Returns
    -------
    dict
        As :func:`nhswim.cfd.run_case` (``state``, ``step``, ``t``), with
        ``fallback`` when newer checkpoints were passed over.

    Raises
    ------
    CheckpointError
        If no checkpoint verifies, or ``latest.json`` names a file that is not
        a checkpoint of the folder.
    ValueError
        If ``changes`` alter the physics or numerics of the run, if
        ``config.json`` was edited since the run wrote it (the differing fields
        are named; with or without ``status.json``), or if ``series.csv`` has
        a bad line among the rows of the checkpoint (a partial last row is
        dropped with a line on stderr).
    RunLocked
        If another process runs the folder (its lock names the holder).
    RunInterrupted
        On SIGINT or SIGTERM, as for :func:`run_case`.

    See Also
    --------
    nhswim.cfd.run_case : Start a run.
    nhswim.cfd.run_status : Which checkpoint a resume would start from.
    nhswim.cfd.read_series : The run's time series.

    Examples
    --------
    A run stopped after two of its four steps (``max_steps``) and resumed
    ends at the same step and time, with one series row per step, as the
    uninterrupted run:

    >>> import tempfile
    >>> from pathlib import Path
    >>> from nhswim.cfd import read_series, resume, run_case
    >>> with tempfile.TemporaryDirectory() as tmp:
    ...     folder = Path(tmp) / "tg"
    ...     first = run_case("taylor-green", folder, n=16, nu=0.1, t_end=0.5,
    ...                      series_every=1, max_steps=2, progress=False)
    ...     second = resume(folder, progress=False)
    ...     steps = read_series(folder)["step"].tolist()
    >>> first["state"], first["step"], second["state"], second["step"], round(second["t"], 6)
    ('stopped', 2, 'finished', 4, 0.5)
    >>> steps
    [1, 2, 3, 4]
    """
    folder = Path(folder)
    if not folder.is_dir():
        raise ValueError(f"folder = {str(folder)!r} is not a run folder")
    with RunLock(folder, "nhswim cfd resume", force=force_unlock) as lock:
        st, _ = _rf.read_status(folder)  # an unreadable status.json is no record
        if not force_unlock:
            _rf.refuse_live(folder)
        _note_takeover(lock)
        remove_temporaries(folder)
        try:
            s, ck_cfg, body_state, found = load_verified(folder)
        except CheckpointError as exc:
            raise CheckpointError(f"{exc}; {_start_again(folder)}") from None
        _rf.config_edits(folder, st, ck_cfg)
        requested = dict(ck_cfg)
        requested["max_steps"] = None  # a stop limit applies to one invocation only
        requested.update({k: v for k, v in changes.items() if v is not None})
        cfg = _full_config(requested.pop("case"), requested)
        # the checkpoint's own configuration completed the same way, so that an
        # option added since it was written compares as its default
        stored = dict(ck_cfg)
        stored["max_steps"] = None
        ck_full = _full_config(stored.pop("case"), stored)
        diff = {
            k
            for k in set(_physics(cfg)) | set(_physics(ck_full))
            if _physics(cfg).get(k) != _physics(ck_full).get(k)
        }
        if diff:
            detail = ", ".join(
                f"{k}: checkpoint {ck_full.get(k)!r} vs requested {cfg.get(k)!r}"
                for k in sorted(diff)
            )
            raise ValueError(
                f"resume refused, the configuration differs from the checkpoint's ({detail})"
            )
        last_row = _series.cut_series(folder, s.step)  # before anything else is written
        extra = {"resumed_from": {"file": found["path"].name, "step": s.step, "t": s.t}}
        if found["rejected"] or found["pointer_problem"]:
            extra["fallback"] = _rf.fallback(folder, found, s.step, s.t)
        status = _rf.RunStatus(folder, cfg, extra, beat=lock.beat)
        if cfg["series_parquet"] and (folder / "series.csv").exists():
            _series.write_parquet(folder)
        with StopSignals("nhswim cfd resume") as stop:
            try:
                status.write("running", s.step, s.t)  # the record of config.json, before it
                _write_json(folder / "config.json", cfg)
                _rf.record_config(folder, cfg)
            except OSError as exc:
                try:  # config.json as it still is: the record must keep matching it
                    status.cfg = json.loads((folder / "config.json").read_text())
                except (OSError, ValueError):
                    pass
                _start_failed(folder, status, exc, s, keep=True)
                raise
            solver, _ = build_case(cfg)
            if body_state is not None:
                solver.load_state(body_state)
            elif solver.state_dict():  # the case carries state that the checkpoint lacks
                raise CheckpointError("checkpoint holds no body state, but the case has bodies")
            res = loop(folder, cfg, solver, s, progress, status, stop, last_row)
    return {**res, **({"fallback": extra["fallback"]} if "fallback" in extra else {})}


def _start_again(folder: Path) -> str:
    """The command that starts a run again in ``folder`` (when it cannot be resumed)."""
    try:
        case = json.loads((folder / "config.json").read_text()).get("case", "CASE")
    except (OSError, ValueError, AttributeError):
        case = "CASE"
    return f"to start the run again (discarding it): nhswim cfd run {case} {folder} ... --overwrite"
