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
``_series``, the lock in ``_lock``, snapshot writing in ``_snapshots`` and the
fault rules in ``_runfolder``.

The run folder, the snapshot files and the handling of killed runs, bad
checkpoints and edited configurations are described in the CFD
documentation, page ``running``.
"""

from __future__ import annotations

import copy
import dataclasses
import hashlib
import io
import json
import math
import os
import sys
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from nhswim._files import remove_temporaries
from nhswim.cfd.errors import CheckpointError
from nhswim.cfd.flow.solver import FlowState
from nhswim.cfd.runs import _runfolder as _rf
from nhswim.cfd.runs import _series
from nhswim.cfd.runs._lock import RunLock, lock_holder
from nhswim.cfd.runs._loop import StopSignals, loop, save_checkpoint
from nhswim.cfd.runs._snapshots import write_snapshot
from nhswim.cfd.runs.cases import build_case, case_config
from nhswim.cfd.slotcar.cases import SLOTCAR_CASES, slotcar_case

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


# ---- checkpoints -------------------------------------------------------------
def _load_checkpoint(folder: Path) -> tuple[FlowState, dict, dict | None]:
    """State, configuration and body state of the newest checkpoint that verifies."""
    return _load_verified(folder)[:3]


def _load_verified(folder: Path) -> tuple[FlowState, dict, dict | None, dict]:
    """The newest checkpoint that verifies (the module ``nhswim.cfd.runs._runfolder``)."""
    found = _rf.find_checkpoint(folder)
    path = found["path"]
    try:
        with np.load(io.BytesIO(found["data"]), allow_pickle=False) as z:
            scal = json.loads(str(z["scalars"]))
            cfg = json.loads(str(z["config"]))
            arrs = {k: np.array(z[k]) for k in FlowState.ARRAYS if k in z.files}
            bodies = json.loads(str(z["bodies"])) if "bodies" in z.files else None
    except (OSError, ValueError, KeyError) as exc:  # checksum right, content not a checkpoint
        raise CheckpointError(f"checkpoint {path} cannot be read ({exc})") from None
    # the arrays as stored: u, v, p, and the histories that were not None (None if absent)
    fields: dict[str, Any] = {k: arrs.get(k) for k in FlowState.ARRAYS}
    s = FlowState(
        **fields,
        t=float(scal["t"]),
        step=int(scal["step"]),
        dt_prev=float(scal["dt_prev"]),
        inflow=float(scal["inflow"]),
    )
    if s.step != found["step"]:
        raise CheckpointError(f"checkpoint {path} holds step {s.step}, not the step its name says")
    return s, cfg, bodies, found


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
        None if warm_start is None else _warm_start(Path(warm_start), folder, cfg, speed=warm_speed)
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


def _warm_start(
    source: Path, folder: Path, cfg: dict, speed: float | None = None
) -> tuple[FlowState, dict, dict]:
    """Flow state, body state and record of a warm start from the run folder ``source``.

    The state is that of ``source``'s newest verified checkpoint, which must
    lie at the end of one of its stroke periods, with the clock set to
    ``t = 0`` and no completed periods; refusals are :class:`ValueError`.
    With ``speed`` the body starts at that speed and the flow is shifted by
    the difference (histories dropped).
    """
    name = f"warm_start = {str(source)!r}"
    if cfg["case"] not in SLOTCAR_CASES:
        raise ValueError(f"{name}: a warm start applies to slot-car cases, not {cfg['case']!r}")
    if not source.is_dir():
        raise ValueError(f"{name} is not a run folder")
    if folder.exists() and source.resolve() == folder.resolve():
        raise ValueError(f"{name} is the run folder itself; the new run needs its own folder")
    s, src, bodies, found = _load_verified(source)
    if src.get("case") not in SLOTCAR_CASES or bodies is None or "flow" not in bodies:
        raise ValueError(f"{name} is not a slot-car run folder (its case is {src.get('case')!r})")
    if src.get("resolution") != cfg["resolution"]:
        raise ValueError(
            f"{name} is at resolution {src.get('resolution')!r}, the new run at "
            f"{cfg['resolution']!r}; a warm start needs the same grid (no interpolation "
            "between grids)"
        )
    if float(src.get("domain_scale", 1.0)) != float(cfg.get("domain_scale", 1.0)):
        raise ValueError(
            f"{name} has domain_scale {src.get('domain_scale', 1.0)!r}, the new run "
            f"{cfg.get('domain_scale', 1.0)!r}; a warm start needs the same grid (no "
            "interpolation between grids)"
        )
    period = float(slotcar_case(src["case"])["period"])
    periods = s.t / period
    if round(periods) < 1 or abs(periods - round(periods)) > 1e-6:
        raise ValueError(
            f"{name}: its checkpoint {found['path'].name} is at t = {s.t:.9g}, "
            f"{periods:.6f} periods of T = {period:g}, not at the end of a period; "
            f"continue it to one (nhswim cfd resume {source} --t-end "
            f"{max(1, math.ceil(periods)) * period:g}) and start from it then"
        )
    flow = copy.deepcopy(bodies["flow"])
    flow["rotation"]["t"] = 0.0  # the new run's clock
    if flow.get("load") is not None:
        flow["load"][3] = 0.0
    body = {"flow": flow, "periods": [], "samples": []}
    state = dataclasses.replace(s, t=0.0, step=0)
    u_source = float(flow["rotation"]["speed"])
    if speed is not None and float(speed) != u_source:
        # seen from the body, a change of swimming speed is a uniform change of
        # the oncoming flow: u + dU everywhere (divergence-free, the new inflow);
        # the convection histories belong to the old field
        du = float(speed) - u_source
        flow["rotation"]["speed"] = float(speed)
        state = dataclasses.replace(
            state, u=state.u + du, inflow=float(speed), hu_prev=None, hv_prev=None, dt_prev=0.0
        )
    record = {
        "folder": str(source.resolve()),
        "case": src["case"],
        "file": found["path"].name,
        "step": s.step,
        "t": s.t,
        "periods": int(round(periods)),
        "U": u_source,
        "U_start": float(flow["rotation"]["speed"]),
        "sha256": hashlib.sha256(found["data"]).hexdigest(),
    }
    return state, body, record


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
            s, ck_cfg, body_state, found = _load_verified(folder)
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
