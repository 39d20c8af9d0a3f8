"""Verification cases of the immersed boundary for moving rigid bodies.

Each function runs one case and returns a plain dict of numbers (lists for
histories), so that tests, the benchmark script and the documentation share
one implementation.  Lengths are in the body's reference length (cylinder
diameter ``D`` or plate chord ``c``), velocities in the reference speed, the
fluid density is 1; forces are per unit density and depth (``L^3/T^2``) and
moments per unit density and depth (``L^4/T^2``).

:func:`galilean_check`
    A cylinder towed at speed ``U`` through fluid at rest against the fixed
    cylinder in a uniform stream ``U``, both started impulsively: the drag
    histories must agree (Galilean invariance) to well within their
    grid-refinement difference.
:func:`oscillating_cylinder`
    The in-line oscillating cylinder of Dütsch, Durst, Becker & Lienhart
    (1998, J. Fluid Mech. 360, 249-271), ``x(t) = -A sin(2 pi f t)`` in fluid at
    rest: drag and inertia (Morison) coefficients of the in-line force, period
    by period.
:func:`pitching_plate`
    A flat plate with rounded ends pitching about its leading-edge centre for
    many cycles: moment and pressure amplitudes cycle by cycle (bounded and
    periodic, no drift), and the part of the moment in phase with the angular
    acceleration (the added moment of inertia).
"""

from __future__ import annotations

import math

import numpy as np

from nhswim.cfd.flow.boundary import BoundaryConditions
from nhswim.cfd.flow.grid import Axis, Grid, stretched_axis
from nhswim.cfd.immersed.motion import PrescribedMotion
from nhswim.cfd.immersed.shapes import Body, Circle, Plate

__all__ = [
    "DUTSCH_1998",
    "box_grid",
    "towed_cylinder_setup",
    "galilean_check",
    "cell_average",
    "morison_coefficients",
    "oscillating_cylinder",
    "accelerating_cylinder",
    "flat_plate_added_inertia",
    "pitching_plate",
    "cycle_statistics",
]

#: Morison coefficients of the in-line force, Re = 100, KC = 5, from
#: Dütsch et al. (1998): drag ``cd`` and inertia ``ci`` of
#: ``F = -rho C_d D |u| u / 2 - rho C_i (pi D^2 / 4) du/dt``.
DUTSCH_1998 = {"re": 100.0, "kc": 5.0, "cd": 2.09, "ci": 1.45}


# ---- grids ------------------------------------------------------------------------------
def _axis(lo: float, hi: float, flo: float, fhi: float, d: float, ratio: float) -> Axis:
    """Stretched axis: uniform ``d`` on ``[flo, fhi]``, growth near ``ratio`` to the ends."""
    n = round((fhi - flo) / d)
    for length in (flo - lo, hi - fhi):
        if length > 0:
            n += math.ceil(math.log1p(length * (ratio - 1) / (d * ratio)) / math.log(ratio))
    return stretched_axis(int(n), lo, hi, flo, fhi, d)


def box_grid(
    domain: tuple[float, float, float, float],
    fine: tuple[float, float, float, float],
    spacing: float,
    *,
    ratio: float = 1.06,
) -> Grid:
    """Grid with a uniform fine box and geometric growth to the domain's sides.

    Parameters
    ----------
    domain : tuple of float
        ``(x0, x1, y0, y1)`` of the domain.
    fine : tuple of float
        ``(x0, x1, y0, y1)`` of the uniform box, inside ``domain``.
    spacing : float
        Cell width in the fine box (length units), ``> 0``.
    ratio : float
        Target growth ratio outside the box, in ``(1, 1.15]``.
    """
    if not (spacing > 0 and math.isfinite(spacing)):
        raise ValueError(f"spacing = {spacing!r} is not in the allowed range (0, inf)")
    if not 1.0 < ratio <= 1.15:
        raise ValueError(f"ratio = {ratio!r} is not in the allowed range (1, 1.15]")
    x0, x1, y0, y1 = domain
    fx0, fx1, fy0, fy1 = fine
    return Grid(_axis(x0, x1, fx0, fx1, spacing, ratio), _axis(y0, y1, fy0, fy1, spacing, ratio))


def _fixed_steps(duration: float, dt_target: float) -> tuple[int, float]:
    n = max(1, math.ceil(duration / dt_target - 1e-9))
    return n, duration / n


def _check_int(name: str, value, lo: int, hi: int) -> int:
    if not (isinstance(value, (int, np.integer)) and lo <= value <= hi):
        raise ValueError(f"{name} = {value!r} is not an integer in the allowed range [{lo}, {hi}]")
    return int(value)


def _check_forcing(forcing: str) -> str:
    from nhswim.cfd.immersed.ibm import FORCINGS

    if forcing not in FORCINGS:
        raise ValueError(f"forcing = {forcing!r} is not one of {FORCINGS}")
    return forcing


def _check_pos(name: str, value, hi: float = math.inf) -> float:
    v = float(value)
    if not (0 < v < hi and math.isfinite(v)):
        raise ValueError(f"{name} = {value!r} is not in the allowed range (0, {hi:g})")
    return v


# ---- 1. Galilean check ---------------------------------------------------------------------
def towed_cylinder_setup(
    re: float, per_d: int, tow: float, dt: float, *, speed: float = 1.0, forcing: str = "diffuse"
):
    """Cylinder of diameter 1 towed at ``speed`` along ``-x`` through fluid at rest.

    The domain ``[-(tow + 10), 30] x [-15, 15]`` has free-slip walls on all
    four sides (a closed tank of the fixed case's width, blockage 1/30); the
    uniform fine box ``[-(tow + 1), 4] x [-1.5, 1.5]`` holds the whole path
    of the cylinder (centre from 0 to ``-tow``) with the fixed case's fine
    box around it at every time.

    Parameters
    ----------
    re : float
        ``speed D / nu``.
    per_d : int
        Cells per diameter of the fine box.
    tow : float
        Tow distance in ``D``.
    dt : float
        Fixed time step.
    speed : float
        Towing speed.
    forcing : {"diffuse", "sharp"}
        Immersed-boundary forcing (:class:`~nhswim.cfd.ImmersedBoundary`).

    Returns
    -------
    solver, flow, state
        As :func:`nhswim.cfd.cylinder_setup`, body named ``"cylinder"``.
    """
    from nhswim.cfd.flow.solver import Solver
    from nhswim.cfd.immersed.coupling import ImmersedFlow

    forcing = _check_forcing(forcing)
    grid = box_grid((-(tow + 10.0), 30.0, -15.0, 15.0), (-(tow + 1.0), 4.0, -1.5, 1.5), 1.0 / per_d)
    bc = BoundaryConditions(west="slip", east="slip", south="slip", north="slip")
    solver = Solver(grid, bc, speed / re, dt=dt)
    motion = PrescribedMotion(
        x=lambda t: -speed * t, rates=lambda t: (-speed, 0.0, 0.0, 0.0, 0.0, 0.0)
    )
    flow = ImmersedFlow(solver, [Body(Circle(0.5), motion, name="cylinder")], forcing=forcing)
    state = solver.state_from_functions(lambda x, y: 0 * x, lambda x, y: 0 * x)
    return solver, flow, state


def _drag_history(flow, state, n: int, dt: float, speed: float = 1.0, box=None):
    """Drag histories: Uhlmann load, the load the flow reports, and optionally a control volume."""
    t, cd, cd_flow, cd_cv = np.empty(n), np.empty(n), np.empty(n), np.full(n, np.nan)
    cv = None if box is None else _control_volume(flow, box)
    for k in range(n):
        if cv is None:
            flow.step(state, dt)
        else:
            cd_cv[k] = 2.0 * cv.step(state, dt)[1].fx / speed**2
        load = flow.ib.load("cylinder")
        t[k], cd[k] = load.t, 2.0 * load.fx / speed**2
        cd_flow[k] = 2.0 * flow.loads["cylinder"].fx / speed**2
    return t, cd, cd_flow, cd_cv


def cell_average(q: np.ndarray, per_d: int, dt: float, speed: float = 1.0) -> np.ndarray:
    """Running mean of a step history over the time a body takes to cross one cell.

    The window is ``round(1 / (per_d speed dt))`` samples (odd windows centred,
    even ones half a sample late); the ends, where the window does not fit,
    are NaN.
    """
    m = max(1, int(round(1.0 / (per_d * speed * dt))))
    out = np.full(len(q), np.nan)
    if len(q) >= m:
        c = np.convolve(np.asarray(q, float), np.ones(m) / m, mode="valid")
        out[m // 2 : m // 2 + len(c)] = c
    return out


def galilean_check(
    re: float = 100.0,
    per_d: int = 16,
    t_end: float = 6.0,
    *,
    refined: int | None = None,
    courant: float = 0.2,
    t_skip: float = 0.5,
    control_volume: bool = False,
    forcing: str = "diffuse",
) -> dict:
    """Drag history of a towed cylinder against the fixed cylinder in a stream.

    Both start impulsively at ``t = 0`` with fixed, equal time steps
    ``dt = courant / per_d`` (``D = U = 1``), the fixed one in the domain of
    :func:`nhswim.cfd.cylinder_setup`.  The study is described in the CFD
    documentation, page ``ib_moving`` (section "Galilean invariance").

    Parameters
    ----------
    re : float
        ``U D / nu``, in ``(0, 1000]``.
    per_d : int
        Cells per diameter of the fine box (8 to 96).
    t_end : float
        End time in ``D/U`` (tow distance), in ``(0, 40]``.
    refined : int, optional
        Cells per diameter of a second fixed-cylinder run; its difference from
        the first is the grid-refinement yardstick.
    courant : float
        ``U dt / dx``, in ``(0, 0.5]``.
    t_skip : float
        Start of the compared window (the first steps carry the impulsive
        start's singular force).
    control_volume : bool
        Also take the towed cylinder's drag from a control volume fixed in
        the grid around its whole path, ``[-(t_end + 1.5), 2] x [-2, 2]``.
    forcing : {"diffuse", "sharp"}
        Immersed-boundary forcing (:class:`~nhswim.cfd.ImmersedBoundary`) of all the cylinders.

    Returns
    -------
    dict
        ``t``, ``cd_fixed``, ``cd_towed`` (histories), ``max_diff`` and
        ``rms_diff`` (towed minus fixed over ``[t_skip, t_end]``),
        ``max_diff_averaged`` (the same after ``cell_average`` of both),
        ``max_diff_late`` (cell-averaged, over the second half of the run),
        ``noise_towed``, ``noise_fixed`` (largest deviation of each history
        from its cell average in the window: the cell-crossing ripple),
        ``cd_end_fixed``, ``cd_end_towed``; ``cd_towed_reported`` and
        ``max_diff_reported``: the same for the load the flow reports
        (``flow.loads``, which may take the interior momentum differently from
        the Uhlmann load :meth:`ImmersedBoundary.load
        <nhswim.cfd.ImmersedBoundary.load>` used for ``cd_*``); with ``refined`` also
        ``cd_refined`` (on the coarse times) and ``max_diff_refinement``;
        with ``control_volume`` also ``cd_towed_cv``, ``noise_towed_cv`` and
        ``max_diff_cv`` (control volume against the fixed cylinder).

    See Also
    --------
    nhswim.cfd.cylinder_setup : The fixed cylinder in a stream.
    nhswim.cfd.verification.moving.oscillating_cylinder : A cylinder moving back and forth.
    nhswim.cfd.verification.moving.accelerating_cylinder : A cylinder accelerated from rest.

    Examples
    --------
    The run is too long for an example; its filter ``cell_average`` removes
    a ripple with the period of one cell crossing (8 samples here):

    >>> import numpy as np
    >>> from nhswim.cfd.verification.moving import cell_average
    >>> t = np.arange(64) / 64
    >>> avg = cell_average(2.0 + 0.1 * np.sin(2 * np.pi * 8 * t), per_d=8, dt=1 / 64)
    >>> int(np.isnan(avg).sum()), bool(np.nanmax(np.abs(avg - 2.0)) < 1e-12)
    (7, True)
    """
    from nhswim.cfd.verification.cylinder import cylinder_setup

    re = _check_pos("re", re, 1000.0 + 1e-9)
    per_d = _check_int("per_d", per_d, 8, 96)
    t_end = _check_pos("t_end", t_end, 40.0 + 1e-9)
    courant = _check_pos("courant", courant, 0.5 + 1e-12)
    forcing = _check_forcing(forcing)
    n, dt = _fixed_steps(t_end, courant / per_d)
    _, flow_f, s_f = cylinder_setup(re, per_d, dt=dt, forcing=forcing)
    t, cd_fixed = _drag_history(flow_f, s_f, n, dt)[:2]
    _, flow_t, s_t = towed_cylinder_setup(re, per_d, t_end, dt, forcing=forcing)
    box = (-(t_end + 1.5), 2.0, -2.0, 2.0) if control_volume else None
    _, cd_towed, cd_reported, cd_cv = _drag_history(flow_t, s_t, n, dt, box=box)
    avg_f, avg_t = cell_average(cd_fixed, per_d, dt), cell_average(cd_towed, per_d, dt)
    win = (t >= t_skip - 1e-12) & np.isfinite(avg_f)
    late = win & (t >= 0.5 * t_end)
    diff = cd_towed[win] - cd_fixed[win]
    out = {
        "re": re,
        "per_d": per_d,
        "t_end": t_end,
        "dt": dt,
        "t_skip": t_skip,
        "cells_fixed": flow_f.solver.grid.ncells,
        "cells_towed": flow_t.solver.grid.ncells,
        "t": t.tolist(),
        "cd_fixed": cd_fixed.tolist(),
        "cd_towed": cd_towed.tolist(),
        "max_diff": float(np.max(np.abs(diff))),
        "rms_diff": float(np.sqrt(np.mean(diff**2))),
        "max_diff_averaged": float(np.max(np.abs(avg_t[win] - avg_f[win]))),
        "max_diff_late": float(np.max(np.abs(avg_t[late] - avg_f[late]))),
        "noise_towed": float(np.max(np.abs(cd_towed[win] - avg_t[win]))),
        "noise_fixed": float(np.max(np.abs(cd_fixed[win] - avg_f[win]))),
        "cd_end_fixed": float(cd_fixed[-1]),
        "cd_end_towed": float(cd_towed[-1]),
        "cd_towed_reported": cd_reported.tolist(),
        "max_diff_reported": float(np.max(np.abs(cd_reported[win] - cd_fixed[win]))),
    }
    if box is not None:
        cv = cd_cv
        avg_cv = cell_average(cv, per_d, dt)
        out.update(
            cd_towed_cv=cv.tolist(),
            noise_towed_cv=float(np.max(np.abs(cv[win] - avg_cv[win]))),
            max_diff_cv=float(np.max(np.abs(cv[win] - cd_fixed[win]))),
        )
    if refined is not None:
        refined = _check_int("refined", refined, 8, 96)
        n2, dt2 = _fixed_steps(t_end, courant / refined)
        _, flow_r, s_r = cylinder_setup(re, refined, dt=dt2, forcing=forcing)
        t2, cd2 = _drag_history(flow_r, s_r, n2, dt2)[:2]
        cd_r = np.interp(t, t2, cd2)
        out.update(
            refined=refined,
            cd_refined=cd_r.tolist(),
            max_diff_refinement=float(np.max(np.abs(cd_r[win] - cd_fixed[win]))),
        )
    return out


# ---- 2. in-line oscillating cylinder ----------------------------------------------------------
def morison_coefficients(
    t: np.ndarray,
    force: np.ndarray,
    velocity: np.ndarray,
    acceleration: np.ndarray,
    *,
    diameter: float = 1.0,
    u_max: float = 1.0,
    omega: float,
) -> tuple[float, float]:
    """Drag and inertia coefficients of an in-line force over whole periods.

    For ``F = -C_d D |u| u / 2 - C_i (pi D^2/4) du/dt`` (per unit density),
    with ``u = -U_m cos(omega t)``, projecting on ``u`` and on ``du/dt`` over
    whole periods gives ``C_d = -3 pi <F u> / (2 D U_m^3)`` and
    ``C_i = -8 <F du/dt> / (pi D^2 U_m^2 omega^2)`` (the Fourier averages of
    Keulegan & Carpenter 1958).  ``<.>`` is the trapezoidal time mean over
    the samples, which must span whole periods.

    Parameters
    ----------
    t : ndarray
        Sample times (time units), spanning whole periods.
    force : ndarray
        In-line force per unit density and depth at ``t`` (``L^3/T^2``).
    velocity, acceleration : ndarray
        Body velocity ``u`` and acceleration ``du/dt`` at ``t``.
    diameter : float
        Cylinder diameter ``D`` (length units).
    u_max : float
        Velocity amplitude ``U_m`` (length/time).
    omega : float
        Angular frequency of the motion (1/time).

    Returns
    -------
    cd : float
        Drag coefficient ``C_d``.
    ci : float
        Inertia coefficient ``C_i``.

    See Also
    --------
    nhswim.cfd.verification.moving.oscillating_cylinder : Uses it period by period.

    Examples
    --------
    A force built from the Morison formula with ``C_d = 2.09``,
    ``C_i = 1.45`` (Dütsch et al. at ``KC = 5``: ``omega = 2 pi / 5``), over
    two periods, is fitted back.

    >>> import numpy as np
    >>> omega = 2 * np.pi / 5
    >>> t = np.linspace(0.0, 10.0, 4001)
    >>> u, a = -np.cos(omega * t), omega * np.sin(omega * t)
    >>> force = -2.09 * np.abs(u) * u / 2 - 1.45 * np.pi / 4 * a
    >>> cd, ci = morison_coefficients(t, force, u, a, omega=omega)
    >>> round(cd, 4), round(ci, 4)
    (2.09, 1.45)
    """
    t = np.asarray(t, float)
    span = t[-1] - t[0]

    def mean(g):
        return float(np.trapezoid(g, t) / span)

    fu = mean(np.asarray(force) * np.asarray(velocity))
    fa = mean(np.asarray(force) * np.asarray(acceleration))
    cd = -3.0 * math.pi * fu / (2.0 * diameter * u_max**3)
    ci = -8.0 * fa / (math.pi * diameter**2 * u_max**2 * omega**2)
    return cd, ci


def oscillating_cylinder(
    per_d: int = 16,
    periods: int = 5,
    *,
    re: float = 100.0,
    kc: float = 5.0,
    courant: float = 0.25,
    half: float = 15.0,
    control_volume: bool = False,
    forcing: str = "diffuse",
) -> dict:
    """In-line oscillating cylinder in fluid at rest (Dütsch et al. 1998).

    ``x(t) = -A sin(2 pi f t)`` with ``D = U_m = 1``, ``f = 1/KC``, ``A =
    KC/(2 pi)``, in a free-slip square tank, at a fixed step with a whole
    number of steps per period.  The set-up and the study are described in
    the CFD documentation, page ``ib_moving`` (section "Dütsch et al.").

    Parameters
    ----------
    per_d : int
        Cells per diameter in the fine box (8 to 96).
    periods : int
        Periods of the motion to run (1 to 50), from rest.
    re : float
        ``U_m D / nu``, in ``(0, 1000]``.
    kc : float
        Keulegan-Carpenter number ``U_m / (f D)``, in ``(0, 20]``.
    courant : float
        Target ``U_m dt / dx`` of the fixed step.
    half : float
        Half-width of the tank (diameters), at least ``3 + KC/(2 pi) + 2``.
    control_volume : bool
        Also take the force from a control volume fixed in the grid.
    forcing : {"diffuse", "sharp"}
        Immersed-boundary forcing (:class:`~nhswim.cfd.ImmersedBoundary`).

    Returns
    -------
    dict
        ``t``, ``fx`` (histories of the Uhlmann load :meth:`ImmersedBoundary.load
        <nhswim.cfd.ImmersedBoundary.load>`), ``cd``, ``ci`` (lists: Morison coefficients
        of each period), ``cd_last``, ``ci_last`` (last period),
        ``morison_rms`` (RMS difference, last period, between the force and
        the Morison force with Dütsch's coefficients, relative to the force
        amplitude), ``cl_max`` (largest ``|C_L|`` of the last period),
        ``cd_reported``, ``ci_reported`` (last period, from the load the flow
        reports, ``flow.loads``), and the grid.
        With ``control_volume`` also ``fx_cv`` (the control-volume force on
        the box ``[-2.5, 2.5] x [-1.5, 1.5]``), ``cd_cv``, ``ci_cv`` (its
        Morison coefficients, last period) and ``cv_diff`` (largest
        ``|F_IB - F_CV|`` over the last period relative to the force amplitude;
        ``cv_diff_reported`` the same for the reported load).

    See Also
    --------
    nhswim.cfd.verification.moving.morison_coefficients : The per-period fit.
    nhswim.cfd.verification.moving.galilean_check : A cylinder towed at constant speed.
    nhswim.cfd.ControlVolume : The control-volume force of ``control_volume``.

    Examples
    --------
    The first period, from rest, at ``KC = 1`` on the coarsest grid in the
    smallest tank allowed:

    >>> r = oscillating_cylinder(8, 1, kc=1.0, courant=0.5, half=5.2)
    >>> r["steps_per_period"], r["dt"], len(r["t"])
    (16, 0.0625, 17)
    >>> round(r["ci"][0], 1)
    0.8
    """
    from nhswim.cfd.flow.solver import Solver
    from nhswim.cfd.immersed.coupling import ImmersedFlow

    per_d = _check_int("per_d", per_d, 8, 96)
    periods = _check_int("periods", periods, 1, 50)
    re = _check_pos("re", re, 1000.0 + 1e-9)
    kc = _check_pos("kc", kc, 20.0 + 1e-9)
    half = _check_pos("half", half, 100.0)
    forcing = _check_forcing(forcing)
    if half < 3.0 + kc / (2 * math.pi) + 2.0:
        raise ValueError(
            f"half = {half!r} is too small for KC = {kc}: need at least "
            f"{3.0 + kc / (2 * math.pi) + 2.0:.3g}"
        )
    f = 1.0 / kc
    period, omega, amp = kc, 2 * math.pi * f, kc / (2 * math.pi)
    n_per, dt = _fixed_steps(period, courant / per_d)
    grid = box_grid((-half, half, -half, half), (-3.0, 3.0, -1.5, 1.5), 1.0 / per_d)
    bc = BoundaryConditions(west="slip", east="slip", south="slip", north="slip")
    solver = Solver(grid, bc, 1.0 / re, dt=dt)

    def rates(t):
        return (
            -amp * omega * math.cos(omega * t),
            0.0,
            0.0,
            amp * omega**2 * math.sin(omega * t),
            0.0,
            0.0,
        )

    motion = PrescribedMotion(x=lambda t: -amp * math.sin(omega * t), rates=rates)
    flow = ImmersedFlow(solver, [Body(Circle(0.5), motion, name="cylinder")], forcing=forcing)
    s = solver.state_from_functions(lambda x, y: 0 * x, lambda x, y: 0 * x)
    n = n_per * periods
    t, fx, fy, fcv, frep = (np.zeros(n + 1) for _ in range(5))
    cv = _control_volume(flow, (-2.5, 2.5, -1.5, 1.5)) if control_volume else None
    for k in range(1, n + 1):
        if cv is None:
            flow.step(s, dt)
        else:
            fcv[k] = cv.step(s, dt)[1].fx
        load = flow.ib.load("cylinder")
        t[k], fx[k], fy[k] = load.t, load.fx, load.fy
        frep[k] = flow.loads["cylinder"].fx
    u = -omega * amp * np.cos(omega * t)
    a = omega**2 * amp * np.sin(omega * t)
    cds, cis = [], []
    for p in range(periods):
        sl = slice(p * n_per, (p + 1) * n_per + 1)
        if p == 0:  # the first sample of the first period is the start (no force yet)
            sl = slice(1, n_per + 1)
        cd, ci = morison_coefficients(t[sl], fx[sl], u[sl], a[sl], omega=omega)
        cds.append(cd)
        cis.append(ci)
    last = slice((periods - 1) * n_per, periods * n_per + 1)
    ref = -0.5 * DUTSCH_1998["cd"] * np.abs(u) * u - DUTSCH_1998["ci"] * math.pi / 4 * a
    amp_f = 0.5 * (fx[last].max() - fx[last].min())
    rms = float(np.sqrt(np.mean((fx[last] - ref[last]) ** 2)) / amp_f)
    extra = {}
    if cv is not None:
        cd_cv, ci_cv = morison_coefficients(t[last], fcv[last], u[last], a[last], omega=omega)
        extra = {
            "fx_cv": fcv.tolist(),
            "cd_cv": cd_cv,
            "ci_cv": ci_cv,
            "cv_diff_reported": float(np.max(np.abs(frep[last] - fcv[last])) / amp_f),
            "cv_diff": float(np.max(np.abs(fx[last] - fcv[last])) / amp_f),
        }
    cd_rep, ci_rep = morison_coefficients(t[last], frep[last], u[last], a[last], omega=omega)
    return extra | {
        "cd_reported": cd_rep,
        "ci_reported": ci_rep,
        "re": re,
        "kc": kc,
        "per_d": per_d,
        "periods": periods,
        "dt": dt,
        "steps_per_period": n_per,
        "cells": grid.ncells,
        "shape": list(grid.shape),
        "half_width": half,
        "t": t.tolist(),
        "fx": fx.tolist(),
        "fy": fy.tolist(),
        "cd": cds,
        "ci": cis,
        "cd_last": cds[-1],
        "ci_last": cis[-1],
        "morison_rms": rms,
        "force_amplitude": float(amp_f),
        "cl_max": float(2.0 * np.max(np.abs(fy[last]))),
    }


def _control_volume(flow, box):
    from nhswim.cfd.immersed.loads import ControlVolume

    return ControlVolume(flow, box, about=(0.0, 0.0))


# ---- 4. accelerating cylinder: forcing against control volume ---------------------------------
def accelerating_cylinder(
    per_d: int = 16,
    *,
    accel: float = 1.0,
    t_accel: float = 1.0,
    t_end: float = 1.5,
    re: float = 100.0,
    courant: float = 0.2,
    forcing: str = "diffuse",
) -> dict:
    """Cylinder accelerated from rest along ``-x`` in fluid at rest: forcing vs control volume.

    ``u(t) = -accel * min(t, t_accel)`` (``D = 1``) in a free-slip tank, with
    a control volume fixed in the grid.  The set-up and the study are
    described in the CFD documentation, page ``ib_moving`` (section
    "Accelerating body").

    Parameters
    ----------
    per_d : int
        Cells per diameter in the fine box (8 to 96).
    accel : float
        Acceleration (``D/T^2``), in ``(0, 100)``.
    t_accel : float
        Duration of the acceleration, in ``(0, 10)``; the speed stays
        ``accel t_accel`` after it.
    t_end : float
        End time, in ``(0, 10)``; the cylinder may travel at most 1.9 D.
    re : float
        ``accel t_accel D / nu``, in ``(0, 1000]``.
    courant : float
        Target ``u_max dt / dx`` of the fixed step; the acceleration must
        span more than ten steps.
    forcing : {"diffuse", "sharp"}
        Immersed-boundary forcing (:class:`~nhswim.cfd.ImmersedBoundary`).

    Returns
    -------
    dict
        Histories ``t``, ``fx_ib`` (Uhlmann load), ``fx_cv`` (control
        volume); ``added_mass_force`` (``pi/4 accel``); ``max_diff_accel``,
        ``max_diff_steady`` (largest ``|F_IB - F_CV|`` during and after the
        acceleration, each without the ten steps after its start) and
        ``max_diff_startup`` (over those steps), relative to the added-mass
        force; ``jump_over_added_ib``, ``jump_over_added_cv``: the drop of
        each force when the acceleration stops (quadratic fits either side,
        extrapolated to ``t_accel``) over the added-mass force, which a
        potential flow would give as exactly 1.

    See Also
    --------
    nhswim.cfd.ControlVolume : The momentum balance it compares with.
    nhswim.cfd.verification.moving.oscillating_cylinder : Periodic acceleration.
    nhswim.cfd.verification.moving.galilean_check : Constant speed.

    Examples
    --------
    The run is too long for an example; its tank at 8 cells per diameter
    and its yardstick, the added-mass force ``pi/4`` for ``accel = 1``:

    >>> import math
    >>> import numpy as np
    >>> from nhswim.cfd.verification.moving import box_grid
    >>> grid = box_grid((-12.0, 12.0, -12.0, 12.0), (-3.0, 2.0, -1.5, 1.5), 1 / 8)
    >>> grid.ncells, float(np.diff(grid.x.faces).min()), float(grid.x.faces[0])
    (8428, 0.125, -12.0)
    >>> round(math.pi / 4, 6)
    0.785398
    """
    from nhswim.cfd.flow.solver import Solver
    from nhswim.cfd.immersed.coupling import ImmersedFlow

    per_d = _check_int("per_d", per_d, 8, 96)
    accel = _check_pos("accel", accel, 100.0)
    t_accel = _check_pos("t_accel", t_accel, 10.0)
    t_end = _check_pos("t_end", t_end, 10.0)
    re = _check_pos("re", re, 1000.0 + 1e-9)
    forcing = _check_forcing(forcing)
    if 0.5 * accel * t_accel**2 + accel * t_accel * max(0.0, t_end - t_accel) > 1.9:
        raise ValueError(
            "accel, t_accel, t_end move the cylinder more than 1.9 D; the tank's "
            "fine box holds only that much"
        )
    u_max = accel * t_accel
    n, dt = _fixed_steps(t_end, courant / (per_d * u_max))
    grid = box_grid((-12.0, 12.0, -12.0, 12.0), (-3.0, 2.0, -1.5, 1.5), 1.0 / per_d)
    bc = BoundaryConditions(west="slip", east="slip", south="slip", north="slip")
    solver = Solver(grid, bc, u_max / re, dt=dt)

    def x(t):
        tt = min(t, t_accel)
        return -0.5 * accel * tt**2 - u_max * max(0.0, t - t_accel)

    def rates(t):
        return (-accel * min(t, t_accel), 0.0, 0.0, -accel if t < t_accel else 0.0, 0.0, 0.0)

    flow = ImmersedFlow(
        solver,
        [Body(Circle(0.5), PrescribedMotion(x=x, rates=rates), name="cylinder")],
        forcing=forcing,
    )
    s = solver.state_from_functions(lambda x, y: 0 * x, lambda x, y: 0 * x)
    cv = _control_volume(flow, (-2.5, 1.5, -1.25, 1.25))
    t, fib, fcv = np.empty(n), np.empty(n), np.empty(n)
    for k in range(n):
        ibl, cvl = cv.step(s, dt)
        t[k], fib[k], fcv[k] = ibl.t, ibl.fx, cvl.fx
    f_am = math.pi / 4 * accel
    skip = 10 * dt  # the start-up and switch-off transients of the forcing (a few steps)
    start = (t <= skip + 1e-12) | ((t > t_accel) & (t <= t_accel + skip + 1e-12))
    acc = (t <= t_accel + 1e-12) & ~start
    after = (t > t_accel) & ~start
    diff = np.abs(fib - fcv) / f_am
    jump = {}
    for name, f in (("ib", fib), ("cv", fcv)):
        wl = (t > t_accel - 0.25) & (t <= t_accel + 1e-12)
        wr = (t > t_accel + skip) & (t < t_accel + skip + 0.3)
        if wl.sum() > 3 and wr.sum() > 3:
            left = np.polyval(np.polyfit(t[wl], f[wl], 2), t_accel)
            right = np.polyval(np.polyfit(t[wr], f[wr], 2), t_accel)
            jump[name] = float((left - right) / f_am)
    return {
        "per_d": per_d,
        "accel": accel,
        "t_accel": t_accel,
        "t_end": t_end,
        "re": re,
        "dt": dt,
        "cells": grid.ncells,
        "t": t.tolist(),
        "fx_ib": fib.tolist(),
        "fx_cv": fcv.tolist(),
        "added_mass_force": f_am,
        "skip": skip,
        "max_diff_accel": float(diff[acc].max()),
        "max_diff_steady": float(diff[after].max()) if after.any() else 0.0,
        "max_diff_startup": float(diff[start].max()),
        "jump_over_added_ib": jump.get("ib"),
        "jump_over_added_cv": jump.get("cv"),
    }


# ---- 3. pitching plate -----------------------------------------------------------------------
def flat_plate_added_inertia(chord: float, pivot_from_centre: float) -> float:
    """Potential-flow added moment of inertia of a thin flat plate (per unit density, depth).

    For a plate of half-chord ``b`` rotating about a point at distance ``e``
    from its mid-chord, ``I_a = pi b^4/8 + pi b^2 e^2`` (the rotational added
    inertia about the centre plus the normal added mass ``pi b^2`` at arm
    ``e``; e.g. Newman 1977, *Marine Hydrodynamics*, section 4.13).

    Parameters
    ----------
    chord : float
        Chord ``c = 2 b`` of the plate (length units), ``> 0``.
    pivot_from_centre : float
        Distance ``e`` of the rotation axis from mid-chord (length units).

    Returns
    -------
    float
        ``I_a`` per unit density and depth (``L^4``).

    See Also
    --------
    nhswim.cfd.verification.moving.pitching_plate : Compares it with the moment in phase with
        the angular acceleration.

    Examples
    --------
    A unit chord (``b = 1/2``) about its mid-chord, ``pi/128``, and about
    its leading edge (``e = 1/2``), ``pi/128 + pi/16 = 9 pi/128``.

    >>> import math
    >>> round(flat_plate_added_inertia(1.0, 0.0), 6), round(math.pi / 128, 6)
    (0.024544, 0.024544)
    >>> round(flat_plate_added_inertia(1.0, 0.5), 6), round(9 * math.pi / 128, 6)
    (0.220893, 0.220893)
    """
    b = 0.5 * _check_pos("chord", chord)
    return math.pi * b**4 / 8.0 + math.pi * b**2 * float(pivot_from_centre) ** 2


def cycle_statistics(t: np.ndarray, q: np.ndarray, period: float) -> dict:
    """Per-cycle amplitude ``(max - min)/2``, maximum ``|q|`` and mean of a history.

    Returns
    -------
    dict
        ``amplitude``, ``max_abs``, ``mean`` (lists, one per whole cycle
        covered by the samples).
    """
    t, q = np.asarray(t, float), np.asarray(q, float)
    ncyc = int(math.floor((t[-1] + 1e-9 * period) / period))
    amp, mx, mean = [], [], []
    for c in range(ncyc):
        sel = (t > c * period + 1e-12) & (t <= (c + 1) * period + 1e-9 * period)
        qs = q[sel]
        amp.append(float(0.5 * (qs.max() - qs.min())))
        mx.append(float(np.max(np.abs(qs))))
        mean.append(float(np.trapezoid(qs, t[sel]) / (t[sel][-1] - t[sel][0])))
    return {"amplitude": amp, "max_abs": mx, "mean": mean}


def _relative_changes(values: list[float], last: int) -> list[float]:
    v = np.asarray(values[-(last + 1) :])
    return (np.abs(np.diff(v)) / np.abs(v[1:])).tolist()


def pitching_plate(
    per_chord: int = 32,
    cycles: int = 10,
    *,
    amplitude: float = 0.3,
    period: float = 1.0,
    chord: float = 0.5,
    thickness: float = 0.05,
    speed: float = 0.5,
    re: float = 500.0,
    courant: float = 0.25,
    last: int | None = None,
    forcing: str = "diffuse",
) -> dict:
    """Flat plate with rounded ends pitching about its leading-edge centre.

    ``theta(t) = amplitude sin(2 pi t / period)`` about the origin, the
    plate along ``+x`` at ``theta = 0``, in a stream (``speed > 0``) or in
    fluid at rest.  The set-up and the study are described in the CFD
    documentation, page ``ib_moving`` (section "What users trip over").

    Parameters
    ----------
    per_chord : int
        Cells per chord in the fine box (8 to 256).
    cycles : int
        Pitching cycles to run (2 to 100).
    amplitude : float
        Pitch amplitude (rad), in ``(0, 0.8)``.
    period : float
        Pitch period (time units), ``> 0``.
    chord : float
        Chord ``c`` including the rounded ends (length units), ``> 0``.
    thickness : float
        Plate thickness (length units), in ``(0, c/2)``.
    speed : float
        Free-stream speed, ``>= 0`` (0: fluid at rest).
    re : float
        ``U_ref c / nu``, in ``(0, 1e4]``, with ``U_ref = speed`` or, at rest,
        the trailing-edge speed amplitude ``amplitude (2 pi / period) chord``.
    courant : float
        Target ``v_max dt / h`` of the fixed step, with ``v_max`` the stream
        plus the trailing-edge speed plus ``U_ref``.
    last : int, optional
        Cycles over which the ``*_change`` entries are taken.
    forcing : {"diffuse", "sharp"}
        Immersed-boundary forcing (:class:`~nhswim.cfd.ImmersedBoundary`).

    Returns
    -------
    dict
        Histories ``t``, ``moment`` (about the pivot, from ``flow.loads``), ``fy``, ``p_max``
        (largest ``|p|`` over the domain), ``p_near`` (largest ``|p|`` in the
        fluid within two cells of the surface), ``p_inside`` (largest ``|p|``
        at cell centres inside the plate); per-cycle statistics of each;
        ``*_change`` (relative cycle-to-cycle change of the per-cycle
        amplitude or maximum over the ``last`` cycles, default the last
        four or all but the first); ``moment_inertia``
        (``-<M alpha>/<alpha^2>`` over the last cycle, the apparent added
        moment of inertia) and ``added_inertia_potential`` (thin-plate
        potential flow, :func:`flat_plate_added_inertia`).

    See Also
    --------
    nhswim.cfd.verification.moving.flat_plate_added_inertia : The potential-flow added inertia.
    nhswim.cfd.Plate : The plate's shape.
    nhswim.cfd.PrescribedMotion : Its pitching motion.

    Examples
    --------
    Two cycles in fluid at rest on the coarsest grid, at a small amplitude
    with a large step; ``Re`` is based on the trailing-edge speed:

    >>> import math
    >>> r = pitching_plate(8, 2, amplitude=0.05, speed=0.0, courant=0.5, thickness=0.1)
    >>> r["steps_per_period"], round(r["nu"], 10), round(math.pi / 20 * 0.5 / 500, 10)
    (11, 0.0001570796, 0.0001570796)
    >>> b, e = 0.25, 0.2
    >>> round(r["added_inertia_potential"], 6), round(math.pi * (b**4 / 8 + b**2 * e**2), 6)
    (0.009388, 0.009388)
    >>> round(r["moment_change"][0], 2)
    0.01
    """
    from nhswim.cfd.flow.solver import Solver
    from nhswim.cfd.immersed.coupling import ImmersedFlow

    per_chord = _check_int("per_chord", per_chord, 8, 256)
    cycles = _check_int("cycles", cycles, 1, 100)
    amplitude = _check_pos("amplitude", amplitude, 0.8)
    period = _check_pos("period", period)
    chord = _check_pos("chord", chord)
    thickness = _check_pos("thickness", thickness, 0.5 * chord)
    if not (speed >= 0 and math.isfinite(speed)):
        raise ValueError(f"speed = {speed!r} is not in the allowed range [0, inf)")
    re = _check_pos("re", re, 1e4 + 1e-9)
    if cycles < 2:
        raise ValueError(f"cycles = {cycles!r} is not in the allowed range [2, 100]")
    last = min(4, cycles - 1) if last is None else _check_int("last", last, 1, cycles - 1)
    forcing = _check_forcing(forcing)
    omega = 2 * math.pi / period
    u_ref = speed if speed > 0 else amplitude * omega * chord
    c = chord
    h = c / per_chord
    fine = (-0.4 * c, 1.6 * c, -0.6 * c, 0.6 * c)
    if speed > 0:
        grid = box_grid((-3 * c, 8 * c, -3 * c, 3 * c), fine, h)
        bc = BoundaryConditions()
    else:
        grid = box_grid((-3 * c, 4 * c, -3 * c, 3 * c), fine, h)
        bc = BoundaryConditions(west="slip", east="slip", south="slip", north="slip")
    vmax = speed + amplitude * omega * c + u_ref
    n_per, dt = _fixed_steps(period, courant * h / vmax)
    solver = Solver(grid, bc, u_ref * c / re, inflow=speed, dt=dt)

    def rates(t):
        return (
            0.0,
            0.0,
            amplitude * omega * math.cos(omega * t),
            0.0,
            0.0,
            -amplitude * omega**2 * math.sin(omega * t),
        )

    motion = PrescribedMotion(theta=lambda t: amplitude * math.sin(omega * t), rates=rates)
    start = 0.5 * thickness  # leading-edge semicircle centred at the pivot
    plate = Body(Plate(c - thickness, thickness, start=0.0), motion, name="plate")
    flow = ImmersedFlow(solver, [plate], forcing=forcing)
    s = solver.state_from_functions(lambda x, y: speed + 0 * x, lambda x, y: 0 * x)
    xc, yc = np.meshgrid(grid.x.centres, grid.y.centres, indexing="ij")
    band = 2.0 * h
    # cells that can come near the plate, to keep the near-surface search small
    near_box = (np.abs(xc - 0.5 * c) < 0.5 * c + start + 2 * band) & (np.abs(yc) < 0.7 * c)
    ib, jb = np.nonzero(near_box)
    xb, yb = xc[ib, jb], yc[ib, jb]
    n = n_per * cycles
    t, mom, fy, pmax, pnear, pin = (np.empty(n) for _ in range(6))
    for k in range(n):
        flow.step(s, dt)
        load = flow.loads["plate"]
        t[k], mom[k], fy[k] = load.t, load.moment, load.fy
        pmax[k] = float(np.max(np.abs(s.p)))
        d = plate.sdf(xb, yb, s.t)
        sel = (d > 0) & (d < band)
        pnear[k] = float(np.max(np.abs(s.p[ib[sel], jb[sel]])))
        sel = d < 0
        pin[k] = float(np.max(np.abs(s.p[ib[sel], jb[sel]])))
    alpha = -amplitude * omega**2 * np.sin(omega * t)
    lastc = t > (cycles - 1) * period + 1e-9
    inertia = -float(
        np.trapezoid(mom[lastc] * alpha[lastc], t[lastc])
        / np.trapezoid(alpha[lastc] ** 2, t[lastc])
    )
    stats = {
        name: cycle_statistics(t, q, period)
        for name, q in (
            ("moment", mom),
            ("fy", fy),
            ("p_max", pmax),
            ("p_near", pnear),
            ("p_inside", pin),
        )
    }
    out = {
        "per_chord": per_chord,
        "cycles": cycles,
        "amplitude": amplitude,
        "period": period,
        "chord": c,
        "thickness": thickness,
        "speed": speed,
        "re": re,
        "nu": u_ref * c / re,
        "dt": dt,
        "steps_per_period": n_per,
        "cells": grid.ncells,
        "shape": list(grid.shape),
        "t": t.tolist(),
        "moment": mom.tolist(),
        "fy": fy.tolist(),
        "p_max": pmax.tolist(),
        "p_near": pnear.tolist(),
        "p_inside": pin.tolist(),
        "cycle": stats,
        "moment_change": _relative_changes(stats["moment"]["amplitude"], last),
        "p_max_change": _relative_changes(stats["p_max"]["max_abs"], last),
        "p_near_change": _relative_changes(stats["p_near"]["max_abs"], last),
        "p_inside_change": _relative_changes(stats["p_inside"]["max_abs"], last),
        "moment_inertia": inertia,
        "added_inertia_potential": flat_plate_added_inertia(c, 0.5 * c - start),
    }
    return out
