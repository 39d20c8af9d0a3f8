"""Reading a run folder's newest checkpoint that verifies (its state, configuration, bodies)."""

from __future__ import annotations

import io
import json
from pathlib import Path
from typing import Any

import numpy as np

from nhswim.cfd.errors import CheckpointError
from nhswim.cfd.flow.solver import FlowState
from nhswim.cfd.runs import _runfolder as _rf

__all__ = ["load_checkpoint", "load_verified"]


def load_checkpoint(folder: Path) -> tuple[FlowState, dict, dict | None]:
    """State, configuration and body state of the newest checkpoint that verifies."""
    return load_verified(folder)[:3]


def load_verified(folder: Path) -> tuple[FlowState, dict, dict | None, dict]:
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
