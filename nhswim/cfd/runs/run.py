"""Run control: time series, snapshots, atomic checkpoints and bit-identical restart.

:func:`run_case` runs a case into a folder, :func:`resume` continues it from
its newest checkpoint that verifies, :func:`run_status` reports its state and
:func:`read_series` reads its time series.  A run folder holds ``config.json``,
``status.json`` (state, process, heartbeat), ``series.csv`` (and optionally
``series.parquet``), ``snapshots/snap_NNNNNNNN.nc`` (CF-1.8 NetCDF3 classic,
cell centres) and ``checkpoints/chk_NNNNNNNN.npz`` with its ``.sha256`` and
the pointer ``latest.json``.  Every file is moved into place with
:func:`os.replace`; a resumed run continues bit-identically.  Snapshot
writing and the fault rules live in ``_snapshots`` and ``_runfolder``.

The run folder, the snapshot files and the handling of killed runs, bad
checkpoints and edited configurations are described in the CFD
documentation, page ``running``.
"""

from __future__ import annotations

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

from nhswim.cfd.errors import CFDBlowUp, CFDError, CheckpointError
from nhswim.cfd.flow.solver import FlowState
from nhswim.cfd.runs import _runfolder as _rf
from nhswim.cfd.runs._snapshots import write_snapshot
from nhswim.cfd.runs.cases import build_case, case_config
from nhswim.cfd.runs.stepper import Stepper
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
}
# t_end and the steady-swim stopping rule of the slot car may change on resume: they
# decide when a run stops, not how it evolves
_RUN_KEYS = set(RUN_DEFAULTS) | {"t_end", "force_tol", "speed_tol", "steady_periods", "min_periods"}


_atomic_write, _write_json = _rf.atomic_write, _rf.write_json


def _physics(cfg: dict) -> dict:
    """The part of a configuration that must match on resume."""
    return {k: v for k, v in cfg.items() if k not in _RUN_KEYS}


def _full_config(case: str, options: dict) -> dict:
    run_opts = {k: options.pop(k) for k in list(options) if k in RUN_DEFAULTS}
    cfg = case_config(case, **options)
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
def _save_checkpoint(folder: Path, s: FlowState, cfg: dict, stepper: Stepper | None = None) -> Path:
    arrays = {k: getattr(s, k) for k in FlowState.ARRAYS if getattr(s, k) is not None}
    scalars = {k: getattr(s, k) for k in FlowState.SCALARS}
    extra = stepper.state_dict() if stepper is not None else {}
    if extra:  # bodies: free-body state and last loads (a bare solver carries none)
        arrays["bodies"] = np.array(json.dumps(extra, sort_keys=True))
    buf = io.BytesIO()
    np.savez(
        buf,
        **arrays,
        scalars=np.array(json.dumps(scalars)),
        config=np.array(json.dumps(cfg, sort_keys=True)),
    )
    data = buf.getvalue()
    path = folder / "checkpoints" / f"chk_{s.step:08d}.npz"
    _atomic_write(path, data)
    digest = hashlib.sha256(data).hexdigest()
    _atomic_write(_rf.sidecar(path), _rf.sidecar_text(path, digest))
    _write_json(
        folder / "checkpoints" / "latest.json",
        {"file": path.name, "sha256": digest, "step": s.step, "t": s.t, "config": cfg},
    )
    keep = int(cfg.get("keep_checkpoints", 2))
    old = sorted(
        p
        for p in (folder / "checkpoints").glob("chk_*.npz")
        if _rf.checkpoint_step(p.name) is not None
    )[:-keep]
    for p in old:
        p.unlink(missing_ok=True)
        _rf.sidecar(p).unlink(missing_ok=True)
    return path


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
    return pd.read_csv(Path(folder) / "series.csv")


def _flush_series(folder: Path, rows: list[dict], parquet: bool = False) -> None:
    if not rows:
        return
    path = folder / "series.csv"
    old = path.read_bytes() if path.exists() else b""
    text = pd.DataFrame(rows).to_csv(index=False, header=not old, float_format="%.17g")
    _atomic_write(path, old + text.encode())
    rows.clear()
    if parquet:
        _write_parquet(folder)


def _write_parquet(folder: Path) -> None:
    """Rewrite ``series.parquet`` from ``series.csv`` (the CSV is the record)."""
    _require_pyarrow()
    buf = io.BytesIO()
    read_series(folder).to_parquet(buf, index=False)
    _atomic_write(folder / "series.parquet", buf.getvalue())


def _last_series_step(folder: Path) -> int | None:
    path = folder / "series.csv"
    if not path.exists():
        return None
    lines = path.read_text().splitlines()
    return int(lines[-1].split(",", 2)[1]) if len(lines) > 1 else None


def _truncate_series(folder: Path, step: int) -> None:
    path = folder / "series.csv"
    if not path.exists():
        return
    lines = path.read_text().splitlines(keepends=True)
    keep = lines[:1] + [ln for ln in lines[1:] if int(ln.split(",", 2)[1]) <= step]
    _atomic_write(path, "".join(keep).encode())


# ---- the run loop ---------------------------------------------------------------
def _progress(total: float, initial: float):
    try:
        from tqdm.auto import tqdm
    except ImportError:  # pragma: no cover - tqdm is optional
        return None
    return tqdm(
        total=total,
        initial=initial,
        unit="T",
        disable=None,
        file=sys.stderr,
        bar_format="{l_bar}{bar}| t={n:.4g}/{total:.4g} [{elapsed}<{remaining}]",
    )


def _outputs_reached(t: float, interval: float) -> int:
    """How many output times ``k * interval`` (k >= 1) the time ``t`` has reached.

    A time within ``1e-9 * interval`` below an output time counts as reaching it
    (round-off of the summed time steps).
    """
    return math.floor(t / interval + 1e-9)


def _loop(
    folder: Path, cfg: dict, solver: Stepper, s: FlowState, progress: bool, status: _rf.RunStatus
) -> dict:
    t_end = float(cfg["t_end"])
    rows: list[dict] = []
    snap_dt = cfg["snapshot_interval"]
    next_k = _outputs_reached(s.t, snap_dt) + 1 if snap_dt else None
    (folder / "snapshots").mkdir(exist_ok=True)
    bar = _progress(t_end, s.t) if progress else None
    steps_here = 0
    final = "finished"
    if solver.finished(s):  # e.g. a swimmer resumed after steady swimming was reached
        final = "steady"
    pq = bool(cfg.get("series_parquet", False))
    last_row = _last_series_step(folder)
    status.write("running", s.step, s.t)
    try:
        while final != "steady" and s.t < t_end - 1e-12 * max(1.0, t_end):
            if cfg["max_steps"] is not None and steps_here >= cfg["max_steps"]:
                _flush_series(folder, rows, pq)
                _save_checkpoint(folder, s, cfg, solver)
                status.write("stopped", s.step, s.t, message="max_steps reached")
                return {"state": "stopped", "step": s.step, "t": s.t}
            dt = solver.choose_dt(s)
            t_old = s.t
            solver.step(s, min(dt, t_end - s.t))
            steps_here += 1
            if bar is not None:
                bar.update(s.t - t_old)
                if steps_here % 20 == 0 and (text := solver.progress_text()):
                    bar.set_postfix_str(text, refresh=False)
            if s.step % cfg["series_every"] == 0:
                rows.append(solver.diagnostics(s))
                last_row = s.step
            if next_k is not None and (k := _outputs_reached(s.t, snap_dt)) >= next_k:
                # the first step at or past output time k*snap_dt (several passed in one
                # step: one snapshot, for the last of them); its exact time is recorded
                write_snapshot(
                    folder / "snapshots" / f"snap_{s.step:08d}.nc",
                    solver,
                    s,
                    requested_time=k * snap_dt,
                    case=cfg["case"],
                )
                next_k = k + 1
            if s.step % cfg["checkpoint_every"] == 0:
                _flush_series(folder, rows, pq)
                _save_checkpoint(folder, s, cfg, solver)
                status.write("running", s.step, s.t, **_swim(solver))
            elif status.due():  # the heartbeat
                status.write("running", s.step, s.t, **_swim(solver))
            if solver.finished(s):  # a swimmer: steady swimming reached
                final = "steady"
                break
    except CFDBlowUp as exc:
        _flush_series(folder, rows, pq)
        status.write("blown-up", exc.step, exc.time, message=str(exc))
        raise
    except CFDError as exc:  # e.g. a free body's sub-iterations did not converge
        _flush_series(folder, rows, pq)
        status.write("failed", s.step, s.t, message=f"{type(exc).__name__}: {exc}")
        raise
    except BaseException as exc:  # Ctrl-C, a full disk...: not running any more
        try:
            status.write(
                "interrupted", s.step, s.t, message=f"{type(exc).__name__}: {exc}".rstrip(": ")
            )
        except OSError:
            pass
        raise
    finally:
        if bar is not None:
            bar.close()
    if last_row != s.step:
        rows.append(solver.diagnostics(s))
    _flush_series(folder, rows, pq)
    _save_checkpoint(folder, s, cfg, solver)
    # the end of the run: t_end (the last step is cut to land on it), or the time the
    # steady-swim rule stopped the run
    write_snapshot(
        folder / "snapshots" / f"snap_{s.step:08d}.nc",
        solver,
        s,
        requested_time=t_end if final == "finished" else s.t,
        case=cfg["case"],
    )
    solver.finalize(folder, read_series(folder))
    status.write(final, s.step, s.t, **_swim(solver))
    return {"state": final, "step": s.step, "t": s.t, **_swim(solver)}


def _swim(solver: Stepper) -> dict:
    """Steady-swim status of a self-propelled case (empty for other cases)."""
    st = solver.swim_status()
    if st is None:
        return {}
    return {
        "swim": {
            "steady": bool(st["steady"]),
            "steady_from_period": st["period"],
            "periods_run": int(st["periods_run"]),
            "U": float(st["U"]),
        }
    }


def run_case(
    case: str,
    folder: str | os.PathLike,
    *,
    progress: bool = True,
    overwrite: bool = False,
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
    **options
        Case options (see :func:`~nhswim.cfd.case_config`) and run
        options from ``nhswim.cfd.runs.run.RUN_DEFAULTS`` (``series_every``,
        ``checkpoint_every``, ``snapshot_interval``, ``keep_checkpoints``,
        ``max_steps``, ``series_parquet``).

    Returns
    -------
    dict
        ``state`` (``"finished"`` or ``"stopped"``), ``step``, ``t``.

    Raises
    ------
    CFDBlowUp
        If the flow blows up; the last good checkpoint is kept.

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
    if folder.exists() and not folder.is_dir():
        raise ValueError(f"folder = {str(folder)!r} exists and is not a folder")
    if (folder / "config.json").exists() and not overwrite:
        raise ValueError(f"folder = {str(folder)!r} already holds a run; use resume")
    try:  # before any computation: a run that cannot write is refused at once
        folder.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise ValueError(f"folder = {str(folder)!r} cannot be created ({exc.strerror})") from None
    if not os.access(folder, os.W_OK | os.X_OK):
        raise ValueError(f"folder = {str(folder)!r} is not writable")
    _rf.refuse_live(folder)
    # an overwritten run leaves nothing a later resume or status could take for its own
    old = [
        folder / "series.csv",
        folder / "series.parquet",
        folder / "status.json",
        folder / "checkpoints" / "latest.json",
    ]
    old += [
        p for pat in ("chk_*.npz", "chk_*.npz.sha256") for p in (folder / "checkpoints").glob(pat)
    ]
    old += list((folder / "snapshots").glob("snap_*.nc"))
    for p in old:
        p.unlink(missing_ok=True)
    status = _rf.RunStatus(folder, cfg)
    status.write("running", 0, 0.0)  # the record of config.json, before the file itself
    _write_json(folder / "config.json", cfg)
    solver, s = build_case(cfg)
    return _loop(folder, cfg, solver, s, progress, status)


def resume(folder: str | os.PathLike, *, progress: bool = True, **changes) -> dict:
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
        are named), or if a live process still runs the folder.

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
    st, _ = _rf.read_status(folder)  # an unreadable status.json is no record: not a refusal
    _rf.refuse_live(folder)
    s, ck_cfg, body_state, found = _load_verified(folder)
    _rf.config_edits(folder, st, _physics(ck_cfg), _physics)
    requested = dict(ck_cfg)
    requested["max_steps"] = None  # a stop limit applies to one invocation only
    requested.update({k: v for k, v in changes.items() if v is not None})
    cfg = _full_config(requested.pop("case"), requested)
    diff = {
        k
        for k in set(_physics(cfg)) | set(_physics(ck_cfg))
        if _physics(cfg).get(k) != _physics(ck_cfg).get(k)
    }
    if diff:
        detail = ", ".join(
            f"{k}: checkpoint {ck_cfg.get(k)!r} vs requested {cfg.get(k)!r}" for k in sorted(diff)
        )
        raise ValueError(
            f"resume refused, the configuration differs from the checkpoint's ({detail})"
        )
    extra = {"resumed_from": {"file": found["path"].name, "step": s.step, "t": s.t}}
    if found["rejected"] or found["pointer_problem"]:
        extra["fallback"] = _rf.fallback(folder, found, s.step, s.t)
    status = _rf.RunStatus(folder, cfg, extra)
    _truncate_series(folder, s.step)
    if cfg["series_parquet"] and (folder / "series.csv").exists():
        _write_parquet(folder)
    status.write("running", s.step, s.t)  # the record of config.json, before the file
    _write_json(folder / "config.json", cfg)
    solver, _ = build_case(cfg)
    if body_state is not None:
        solver.load_state(body_state)
    elif solver.state_dict():  # the case carries state that the checkpoint lacks
        raise CheckpointError("checkpoint holds no body state, but the case has bodies")
    res = _loop(folder, cfg, solver, s, progress, status)
    return {**res, **({"fallback": extra["fallback"]} if "fallback" in extra else {})}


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
    (a resume refuses them); ``checkpoint_problem`` and ``status_problem``
    say what is wrong with ``latest.json`` or ``status.json``.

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
            live = _rf.liveness(st)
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
    if (folder / "series.csv").exists():
        df = read_series(folder)
        if len(df):
            out["last"] = {
                k: (v.item() if hasattr(v, "item") else v) for k, v in df.iloc[-1].to_dict().items()
            }
    out["snapshots"] = len(list((folder / "snapshots").glob("*.nc")))
    done = out.get("state") in ("steady", "finished")
    if done and (folder / "swim.json").exists():
        out["swim_summary"] = json.loads((folder / "swim.json").read_text())
    elif out["config"].get("case") in SLOTCAR_CASES and (folder / "series.csv").exists():
        # a run in progress (or resumed after an earlier end): analyse its series as it is
        from nhswim.cfd.slotcar.case import analyse_series

        res = analyse_series(out["config"], read_series(folder))
        out["swim_summary"] = {k: v for k, v in res.items() if k not in ("periods", "phase", "aoa")}
    return out
