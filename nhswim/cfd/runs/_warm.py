"""A slot-car run started from another run's state: a neighbouring case, perhaps at a new speed."""

from __future__ import annotations

import copy
import dataclasses
import hashlib
import math
from pathlib import Path

from nhswim.cfd.flow.solver import FlowState
from nhswim.cfd.runs._checkpoint import load_verified
from nhswim.cfd.slotcar.cases import SLOTCAR_CASES, slotcar_case

__all__ = ["warm_start"]


def warm_start(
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
    s, src, bodies, found = load_verified(source)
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
