"""Running a Table 2 case: configuration, stepper with steady-swim stopping, outputs.

A slot-car case configuration is a plain dict (stored in run folders like any
case): the Table 2 name, the resolution (a name of
:data:`nhswim.cfd.flow.grid.RESOLUTIONS`: ``coarse``, ``medium`` and ``fine`` run here, the
paper's ``R1``-``R3`` on bigger machines), the coupling, the initial speed
and the stopping rule.  :class:`SlotCarCase` steps it with the solver's
interface (``step``, ``choose_dt``, ``diagnostics``, ``state_dict``...), so
the run loop of :mod:`nhswim.cfd.runs.run` drives it like any other case; it
also watches every completed period and reports :meth:`SlotCarCase.finished`
once steady swimming is reached (:func:`nhswim.cfd.slotcar.swimming.steady_state`).

Outputs written by :meth:`SlotCarCase.finalize` next to the run's series:

``periods.csv``
    One row per period (:func:`nhswim.cfd.slotcar.swimming.period_table`).
``phase.csv``
    The last complete period on 200 uniform phases: ``theta``, ``F_n``,
    ``L_NH``, ``L_cp``, ``U``, ``fx`` and ``alpha_at_mean`` (angle of attack at
    the period-mean zero-AOA point).
``aoa.csv``
    Angle of attack along body 2 at ten equal instants of that period.
``swim.json``
    Steady state or not, periods run, ``U_s``, ``Re_L``, ``St`` in both
    conventions, the period means of ``L_NH`` and ``L_cp``, and the paper's
    values of the row.
"""

from __future__ import annotations

import copy
import json
import math
from pathlib import Path

import numpy as np
import pandas as pd

from nhswim._files import atomic_write
from nhswim.cfd.flow.boundary import BoundaryConditions
from nhswim.cfd.flow.grid import RESOLUTIONS, slot_car_grid
from nhswim.cfd.flow.solver import FlowState, Solver
from nhswim.cfd.runs.stepper import Stepper
from nhswim.cfd.slotcar.cases import SLOTCAR_CASES, slotcar_case
from nhswim.cfd.slotcar.geometry import SlotCarGeometry
from nhswim.cfd.slotcar.selfpropelled import SlotCarFlow
from nhswim.cfd.slotcar.swimming import (
    aoa_at,
    aoa_snapshots,
    extrapolated_speed,
    period_table,
    phase_resolved,
    steady_state,
    swim_numbers,
)

#: Solver options a slot-car configuration passes through.
SOLVER_KEYS = ("dt", "fourier", "cfl_max", "pressure_solver")

__all__ = [
    "SLOTCAR_DEFAULTS",
    "DEFAULT_MAX_PERIODS",
    "SOLVER_KEYS",
    "is_slotcar_case",
    "slotcar_config",
    "SlotCarCase",
    "build_slotcar",
    "analyse_series",
]

#: Options of a slot-car case and their defaults.
SLOTCAR_DEFAULTS: dict = {
    "resolution": "coarse",
    "domain_scale": 1.0,  # the far field scaled about the anchor (Resolution.widened)
    "coupling": "explicit",
    "initial_speed": 1.0,
    "force_tol": 0.05,
    "speed_tol": 5e-4,
    "limit_tol": 5e-3,  # bound on |U_s - U_s_limit| / U_s_limit (steady_state, speed_limit)
    "fit_periods": 20,  # period means fitted for that bound
    "steady_periods": 3,
    "min_periods": 20,  # the wake of the impulsive start needs this long (steady_state)
    "ib_width": 1.0,
    "forcing": "diffuse",  # the fin's immersed-boundary forcing: "diffuse" or "sharp"
    "cfl": 0.5,
    "fin_thickness": 0.12,
    "nu": None,  # None: the Reynolds group's viscosity from Table 2
}


def is_slotcar_case(name: str) -> bool:
    """True for a Table 2 case name or an alias ``case1`` ... ``case4``."""
    try:
        slotcar_case(name)
    except ValueError:
        return False
    return True


def period_step(t: float, dt: float, period: float) -> float:
    """The step from ``t`` of at most ``dt`` that lands on the next period end.

    Parameters
    ----------
    t : float
        The time now.
    dt : float
        The step the flow allows.
    period : float
        The stroke period ``T``.

    Returns
    -------
    float
        ``dt``, or the rest of the period when that is at most ``dt``, or
        half of it when it is less than ``2 dt``.  A time within ``1e-9 T``
        below a period end counts as at it.

    Examples
    --------
    >>> period_step(0.0, 0.02, 1.0), period_step(0.97, 0.02, 1.0)
    (0.02, 0.015000000000000013)
    >>> round(period_step(0.99, 0.02, 1.0), 12)
    0.01
    """
    k = math.floor(t / period + 1e-9)
    rest = (k + 1) * period - t
    if rest <= dt:
        return rest
    if rest < 2.0 * dt:
        return 0.5 * rest
    return dt


#: Periods run at most when neither ``max_periods`` nor ``t_end`` is given.
DEFAULT_MAX_PERIODS = 100


def slotcar_config(
    name: str, *, max_periods: int | None = None, t_end: float | None = None, **overrides
) -> dict:
    """Complete, validated configuration of a Table 2 case.

    Parameters
    ----------
    name : str
        A name of ``nhswim.cfd.SLOTCAR_CASES`` or ``case1`` ... ``case4``.
    max_periods : int, optional
        Stop after this many stroke periods if steady swimming has not been
        reached (default 100, ``nhswim.cfd.slotcar.case.DEFAULT_MAX_PERIODS``);
        sets ``t_end``.
    t_end : float, optional
        The same limit as a time (``max_periods`` wins when both are given).
    **overrides
        Any key of ``nhswim.cfd.slotcar.case.SLOTCAR_DEFAULTS`` (``resolution``,
        ``domain_scale`` (the far field's size over the resolution's, in
        ``[1, 8]``), ``coupling``, ``initial_speed``, ``force_tol``, ``speed_tol``,
        ``limit_tol``, ``fit_periods``, ``steady_periods``, ``min_periods``,
        ``ib_width``, ``forcing``
        (``"diffuse"`` or ``"sharp"``), ``cfl``, ``fin_thickness``, ``nu``),
        plus the solver options ``dt``, ``fourier``, ``cfl_max``,
        ``pressure_solver``; ``None`` values are ignored.

    Returns
    -------
    dict
        ``case`` (the full Table 2 name), every option with its default
        filled in, ``nu`` (the Reynolds group's viscosity unless given) and
        ``t_end``.

    Raises
    ------
    ValueError
        If the name is not a Table 2 case, an option is unknown or a value is
        out of its range (the message names the field).

    See Also
    --------
    nhswim.cfd.slotcar_case : The row's physical parameters.
    nhswim.cfd.SlotCarCase : The stepper of this configuration.
    nhswim.cfd.case_config : Passes Table 2 names on to this function.
    nhswim.cfd.run_case : Runs it into a run folder.

    Examples
    --------
    ``max_periods`` counts stroke periods: three periods of
    ``case4_t20_a02_re3`` (``T = 2``) end at ``t = 6``; the viscosity is
    that of Reynolds group 3:

    >>> from nhswim.cfd import group_viscosity, slotcar_config
    >>> cfg = slotcar_config("case4_t20_a02_re3", max_periods=3)
    >>> cfg["case"], cfg["t_end"], cfg["resolution"], cfg["coupling"]
    ('case4_t20_a02_re3', 6.0, 'coarse', 'explicit')
    >>> cfg["nu"] == group_viscosity(3), round(cfg["nu"] * 1e5, 3)
    (True, 2.566)

    Without a limit the run stops at steady swimming or after 100 periods:

    >>> slotcar_config("case2", resolution="C0")["t_end"]
    100.0
    """
    row = slotcar_case(name)
    if max_periods is not None:
        given: object = max_periods  # as given
        if isinstance(given, bool) or not isinstance(given, int) or not (1 <= given <= 100000):
            raise ValueError(
                f"max_periods = {max_periods!r} is not an integer in the allowed range [1, 100000]"
            )
        t_end = max_periods * row["period"]
    elif t_end is None:
        t_end = DEFAULT_MAX_PERIODS * row["period"]
    if not (
        isinstance(t_end, int | float)
        and not isinstance(t_end, bool)
        and 0 < t_end < 1e7
        and math.isfinite(t_end)
    ):
        raise ValueError(f"t_end = {t_end!r} is not in the allowed range (0, 1e7)")
    cfg = {
        "case": row["name"],
        **copy.deepcopy(SLOTCAR_DEFAULTS),
        "dt": None,
        "fourier": 1.0,
        "cfl_max": 1.5,
        "pressure_solver": "auto",
    }
    for k, v in overrides.items():
        if v is None:
            continue
        if k not in cfg or k == "case":
            raise ValueError(
                f"option {k!r} is not valid for case {name!r}; valid: {sorted(set(cfg) - {'case'})}"
            )
        cfg[k] = v
    if cfg["resolution"] not in RESOLUTIONS:
        raise ValueError(f"resolution = {cfg['resolution']!r} is not one of {sorted(RESOLUTIONS)}")
    scale = cfg["domain_scale"]
    if (
        isinstance(scale, bool)
        or not isinstance(scale, int | float)
        or not (1.0 <= float(scale) <= 8.0)
    ):
        raise ValueError(f"domain_scale = {scale!r} is not in the allowed range [1, 8]")
    cfg["domain_scale"] = float(scale)
    if cfg["coupling"] not in ("explicit", "subiterations") and not isinstance(
        cfg["coupling"], dict
    ):
        raise ValueError(f"coupling = {cfg['coupling']!r} is not one of explicit, subiterations")
    if cfg["forcing"] not in ("diffuse", "sharp"):
        raise ValueError(f"forcing = {cfg['forcing']!r} is not one of diffuse, sharp")
    for key, lo, hi in (
        ("initial_speed", 0.0, 10.0),
        ("force_tol", 0.0, 1.0),
        ("speed_tol", 0.0, 1.0),
        ("limit_tol", 0.0, 1.0),
        ("fin_thickness", 0.0, 0.5),
        ("ib_width", 0.5, 4.0),
        ("cfl", 0.0, 1.0),
    ):
        v = cfg[key]
        if (
            isinstance(v, bool)
            or not isinstance(v, int | float)
            or not (lo < float(v) <= hi and math.isfinite(float(v)))
        ):
            raise ValueError(f"{key} = {v!r} is not in the allowed range ({lo:g}, {hi:g}]")
    for key, lo, hi in (
        ("steady_periods", 1, 100),
        ("min_periods", 1, 10000),
        ("fit_periods", 6, 1000),
    ):
        v = cfg[key]
        if isinstance(v, bool) or not isinstance(v, int) or not lo <= v <= hi:
            raise ValueError(f"{key} = {v!r} is not an integer in the allowed range [{lo}, {hi}]")
    if cfg["nu"] is None:
        cfg["nu"] = row["nu"]
    elif not (float(cfg["nu"]) > 0 and math.isfinite(float(cfg["nu"]))):
        raise ValueError(f"nu = {cfg['nu']!r} is not in the allowed range (0, inf)")
    cfg["t_end"] = float(t_end)
    return cfg


class SlotCarCase(Stepper):
    """A Table 2 case as a stepper for the run loop.

    A :class:`~nhswim.cfd.Stepper` that stops once swimming is steady
    (:meth:`finished`), reports its swimming in :meth:`swim_status`, carries
    the body and the period summaries in checkpoints and writes its analysis
    in :meth:`finalize`.

    Parameters
    ----------
    cfg : dict
        From :func:`slotcar_config`.

    Attributes
    ----------
    solver : Solver
        The flow solver (also its ``grid`` and ``bc``).
    flow : SlotCarFlow
        The coupled flow, fin and body.
    row : dict
        The case's parameters and the paper's values (:func:`slotcar_case`).

    See Also
    --------
    nhswim.cfd.slotcar_config : The configuration it takes.
    nhswim.cfd.SlotCarFlow : The coupled flow, fin and body it steps.
    nhswim.cfd.run_case : The run loop that drives it.
    nhswim.cfd.analyse_series : The analysis of its series.
    nhswim.cfd.Stepper : The contract it implements for the run loop.

    Examples
    --------
    Case 4 on the coarsest grid ``C0`` (160 x 112 cells), starting from the
    uniform stream at ``1 L/T``; the step keeps at least 50 steps per
    stroke period:

    >>> from nhswim.cfd import SlotCarCase, slotcar_config
    >>> case = SlotCarCase(slotcar_config("case4", resolution="C0", max_periods=2))
    >>> case.period, case.row["name"], case.solver.grid.shape
    (1.0, 'case4_t10_a02_re3', (160, 112))
    >>> round(case.geometry.fin_chord, 6), round(case.geometry.fin_start, 6)
    (0.1665, 0.1665)
    >>> state = case.initial_state()
    >>> round(float(state.u.mean()), 6), bool(case.choose_dt(state) <= case.period / 50)
    (1.0, True)
    """

    def __init__(self, cfg: dict) -> None:
        self.cfg = cfg
        self.row = slotcar_case(cfg["case"])
        r = self.row
        self.geometry = SlotCarGeometry(
            fin_length=r["fin_length"],
            fin_leading_edge=r["fin_leading_edge"],
            fin_thickness=float(cfg["fin_thickness"]),
        )
        scale = float(cfg.get("domain_scale", 1.0))
        if scale == 1.0:
            grid = slot_car_grid(cfg["resolution"])
        else:
            grid = RESOLUTIONS[cfg["resolution"]].widened(scale).build()
        opts = {k: cfg[k] for k in ("cfl", "dt", "fourier", "cfl_max", "pressure_solver")}
        self._solver = Solver(
            grid, BoundaryConditions(), float(cfg["nu"]), inflow=float(cfg["initial_speed"]), **opts
        )
        self.flow = SlotCarFlow(
            self.solver,
            self.geometry,
            r["amplitude"],
            r["period"],
            coupling=cfg["coupling"],
            initial_speed=float(cfg["initial_speed"]),
            width=float(cfg["ib_width"]),
            forcing=str(cfg.get("forcing", "diffuse")),
        )
        self.period = float(r["period"])
        self._periods: list[dict] = []  # summaries of completed periods
        self._steady, self._steady_checked = False, -1  # the stopping rule's last answer
        self._status: tuple[int, dict] | None = None  # swim status of n completed periods
        self._samples: list[tuple[float, float, float]] = []  # (t, U, fx) in this period

    @property
    def solver(self) -> Solver:
        """The flow solver (its body-force hook is the fin's immersed boundary)."""
        return self._solver

    def initial_state(self) -> FlowState:
        """Uniform stream at the initial speed."""
        u0 = float(self.cfg["initial_speed"])
        return self.solver.state_from_functions(lambda x, y: u0 + 0 * x, lambda x, y: 0 * x)

    # ---- stepping -------------------------------------------------------------------
    def choose_dt(self, s: FlowState) -> float:
        """Step size (flow and fin Courant numbers, and 50 steps per stroke at least).

        The steps land on the ends of the stroke periods: a step that would
        pass one is cut to end there, and the one before it shares the rest
        with it when the rest is less than two steps (no sliver of a step).
        A run that stops at a period's end (the steady-swim rule) thus stops
        at a whole number of periods.
        """
        return period_step(s.t, self.flow.choose_dt(s), self.period)

    def step(self, s: FlowState, dt: float | None = None) -> FlowState:
        """One coupled step; completed periods are summarised for the stopping rule."""
        t_old = s.t
        self.flow.step(s, dt)
        load = self.flow.load
        assert load is not None  # every step sets it
        u, fx = self.flow.rotation.speed, load.fx
        k_old = math.floor(t_old / self.period + 1e-9)
        k_new = math.floor(s.t / self.period + 1e-9)
        if not self._samples:
            self._samples.append((t_old, u, fx))  # first step of a run
        self._samples.append((s.t, u, fx))
        if k_new > k_old:
            self._close_period(k_old)
        return s

    def _close_period(self, k: int) -> None:
        t, u, fx = (np.array(c) for c in zip(*self._samples, strict=True))
        df = pd.DataFrame({"t": t, "U": u, "fx": fx})
        tab = period_table(df, self.period)
        row = tab[tab["period"] == k] if len(tab) else tab
        if len(row):
            self._periods.append(
                {c: float(row[c].iloc[0]) for c in ("period", "U_mean", "fx_mean", "fx_amplitude")}
            )
        self._samples = self._samples[-2:]  # the next period starts between these two

    def swim_status(self) -> dict:
        """Steady-swim test on the completed periods so far.

        Beyond :func:`~nhswim.cfd.steady_state`'s fields (among them ``U_s``,
        the last period's mean speed, ``U_s_limit``, the limit fitted to the
        period means, and ``U_s_bound``, the bound on their relative
        distance): ``U`` (the current speed, L/T), ``distance`` (how far the
        last period is from the tolerances: the largest of ``force_ratio /
        force_tol``, ``speed_change / speed_tol`` and, once there is a bound,
        ``U_s_bound / limit_tol``; at most 1 in a steady period),
        ``periods_to_go`` (an estimate of the periods still to run until
        steady swimming is declared, from the decay of all three over the
        last periods; ``None`` while one does not decay or there is no bound
        yet) and ``expected_end`` (the time of that, T; ``None`` when not
        known).
        """
        n = len(self._periods)
        if self._status is None or self._status[0] != n:
            self._status = (n, self._period_status())
        st = dict(self._status[1])
        st["U"] = self.flow.rotation.speed
        return st

    def _period_status(self) -> dict:
        tab = pd.DataFrame(self._periods)
        if not len(tab):
            return {
                "steady": False,
                "period": None,
                "periods_run": 0,
                "distance": None,
                "periods_to_go": None,
                "expected_end": None,
            }
        tab["U_change"] = tab["U_mean"].pct_change()
        rule = _rule(self.cfg)
        tol = {"force": rule["force_tol"], "speed": rule["speed_tol"], "limit": rule["limit_tol"]}
        n_steady = rule["n_periods"]
        st = steady_state(tab, **rule)
        last = [
            st["force_ratio"] / tol["force"],
            st["speed_change"] / tol["speed"],
            st["U_s_bound"] / tol["limit"],
        ]
        finite = [d for d in last if math.isfinite(d)]
        st["distance"] = max(finite) if finite else None
        to_go = None if st["steady"] else _periods_to_steady(tab, tol, n_steady, self.cfg, st)
        st["periods_to_go"] = 0.0 if st["steady"] else to_go
        st["expected_end"] = None if to_go is None else (len(tab) + to_go) * self.period
        return st

    def finished(self, s: FlowState) -> bool:
        """True once steady swimming has been reached (tested once per completed period)."""
        n = len(self._periods)
        if n == 0:
            return False
        if self._steady_checked != n:
            self._steady = bool(self.swim_status()["steady"])
            self._steady_checked = n
        return self._steady

    def progress_text(self) -> str:
        """Short status for a progress bar: periods, speed, distance to the steady tolerances.

        ``bound`` is the bound on the last period-mean speed's distance to
        the fitted limit against ``limit_tol`` (``?`` while there is none).
        """
        st = self.swim_status()
        rule = _rule(self.cfg)
        text = f"periods={st['periods_run']} U={st['U']:.4f}"
        if st.get("distance") is not None:
            b = st.get("U_s_bound", math.nan)
            bound = f"{b:.1e}" if math.isfinite(b) else "?"
            text += (
                f" steady: bound {bound}/{rule['limit_tol']:g}"
                f" dU {st['speed_change']:.1e}/{rule['speed_tol']:g}"
                f" Fx {st['force_ratio']:.3f}/{rule['force_tol']:g}"
            )
        return text

    def diagnostics(self, s: FlowState) -> dict[str, float]:
        """The solver's integral quantities and the fin and body quantities."""
        out = self.solver.diagnostics(s)
        out.update({k: v for k, v in self.flow.fin_diagnostics(s).items() if k != "t"})
        return out

    def solid_fraction(self, t: float) -> np.ndarray:
        """The fin's solid fraction averaged to cell centres."""
        return self.flow.ib.cell_fraction(t)

    # ---- checkpoints ---------------------------------------------------------------------
    def state_dict(self) -> dict:
        """Body state, last load and the stopping rule's period summaries."""
        return {
            "flow": self.flow.state_dict(),
            "periods": self._periods,
            "samples": [list(x) for x in self._samples],
        }

    def load_state(self, d: dict) -> None:
        """Restore :meth:`state_dict`."""
        self.flow.load_state(d["flow"])
        self._periods = [dict(p) for p in d["periods"]]
        self._steady_checked, self._status = -1, None
        self._samples = [tuple(x) for x in d["samples"]]
        self.solver.set_inflow(lambda t: self.flow.rotation.at(t)[3])

    # ---- outputs -----------------------------------------------------------------------
    def analyse(self, series: pd.DataFrame) -> dict:
        """Period table, last period, angle-of-attack snapshots and swim numbers of a series."""
        return analyse_series(self.cfg, series)

    def finalize(self, folder: Path, series: pd.DataFrame) -> dict:
        """Write ``periods.csv``, ``phase.csv``, ``aoa.csv`` and ``swim.json`` into ``folder``."""
        res = self.analyse(series)
        folder = Path(folder)
        for name in ("periods", "phase", "aoa"):
            if name in res:
                atomic_write(
                    folder / f"{name}.csv",
                    res[name].to_csv(index=False, float_format="%.10g").encode(),
                )
        summary = swim_summary(self.cfg, res)
        atomic_write(
            folder / "swim.json", (json.dumps(summary, indent=2, default=float) + "\n").encode()
        )
        return summary


def swim_summary(cfg: dict, res: dict) -> dict:
    """The ``swim.json`` document of an analysis (:func:`analyse_series`): its fields, and
    ``units`` (in the case's ``L`` and ``T``), ``parameters`` (the Table 2 row),
    ``settings`` (the run's configuration) and ``provenance``
    (:func:`nhswim._provenance.describe`)."""
    from nhswim._provenance import CFD_UNITS, describe

    row = slotcar_case(cfg["case"])
    params: dict[str, object] = {
        k: v for k, v in row.items() if isinstance(v, (int, float, str)) and k != "paper"
    }
    params["nu"] = cfg.get("nu")
    summary = {k: v for k, v in res.items() if k not in ("periods", "phase", "aoa")}
    return describe(summary, parameters=params, settings=dict(cfg), table=CFD_UNITS)


def analyse_series(cfg: dict, series: pd.DataFrame) -> dict:
    """Analysis of a slot-car run's per-step series (needs no grid or flow).

    Parameters
    ----------
    cfg : dict
        The run's configuration (:func:`nhswim.cfd.slotcar_config`).
    series : pandas.DataFrame
        Its per-step series (:func:`nhswim.cfd.read_series`), at least
        ``t``, ``U``, ``fx``, ``theta``, ``omega``.

    Returns
    -------
    dict
        ``case``, ``resolution``, ``swim`` (:func:`~nhswim.cfd.steady_state`),
        ``periods`` (:func:`~nhswim.cfd.period_table`) and, once a
        period is complete, ``phase`` (the last period, with ``alpha_at_mean``
        at the period's least-squares zero-AOA point), ``aoa`` (ten
        instants), ``numbers`` (``U_s`` = the last period's mean speed,
        ``U_s_limit`` (the limit fitted to the period means, the steady
        speed to quote), ``U_s_bound`` (the bound on ``|U_s - U_s_limit| /
        U_s_limit``), ``U_s_limit_error``, ``limit_ratio`` and ``Re_L_limit``
        (:func:`~nhswim.cfd.speed_limit`), ``Re_L``, ``St`` in both
        conventions, ``L_NH`` and ``L_cp`` over ``L2``, amplitudes of
        ``theta`` and ``F_n``) and ``paper``.

    See Also
    --------
    nhswim.cfd.period_table : The per-period table.
    nhswim.cfd.steady_state : The steady-swim test.
    nhswim.cfd.swim_numbers : ``U_s``, ``Re_L`` and ``St``.
    nhswim.cfd.run_status : Reports this for a slot-car run in progress.

    Examples
    --------
    A synthetic series of case 4 swimming at a constant ``U = 0.25`` with
    a force that averages to zero over each period: steady from the first
    period whose speed change is known (period 1), ``Re_L = U L / nu =
    0.25 / 2.566e-5``, ``St = 2 * 0.333 sin(0.2) / 0.25 = 0.529``, and the
    amplitudes of ``theta`` and ``F_n`` as imposed:

    >>> import math
    >>> import numpy as np, pandas as pd
    >>> from nhswim.cfd import analyse_series, slotcar_config
    >>> cfg = slotcar_config("case4", min_periods=1)
    >>> t = np.linspace(0.0, 4.0, 801)
    >>> w = 2 * np.pi
    >>> series = pd.DataFrame({"t": t, "U": 0.25, "fx": 0.1 * np.sin(w * t),
    ...                        "theta": 0.05 * np.sin(w * t),
    ...                        "omega": 0.05 * w * np.cos(w * t), "F_n": 0.2 * np.cos(w * t)})
    >>> res = analyse_series(cfg, series)
    >>> res["swim"]["steady"], res["swim"]["period"], res["swim"]["periods_run"]
    (True, 1, 4)
    >>> n = res["numbers"]
    >>> round(n["U_s"], 6), round(n["Re_L"], 1), round(n["St"], 3)
    (0.25, 9742.1, 0.529)
    >>> round(n["theta_amplitude"], 6), round(n["F_n_amplitude"], 6)
    (0.05, 0.2)
    >>> round(0.25 / cfg["nu"], 1), round(2 * 0.333 * math.sin(0.2) / 0.25, 3)
    (9742.1, 0.529)
    """
    from nhswim.cfd.slotcar.geometry import FinMotion, RotationState

    row = slotcar_case(cfg["case"])
    period = float(row["period"])
    g = SlotCarGeometry(
        fin_length=row["fin_length"],
        fin_leading_edge=row["fin_leading_edge"],
        fin_thickness=float(cfg["fin_thickness"]),
    )
    motion = FinMotion(g, RotationState(), row["amplitude"], period)
    tab = period_table(series, period)
    st = (
        steady_state(tab, **_rule(cfg))
        if len(tab)
        else {"steady": False, "period": None, "periods_run": 0}
    )
    out = {"case": cfg["case"], "resolution": cfg["resolution"], "swim": st, "periods": tab}
    if len(tab) == 0:
        return out
    last = tab.iloc[-1]
    phase = phase_resolved(series, period)
    l_nh = float(last.get("L_NH_lsq", math.nan))
    if math.isfinite(l_nh):
        phase["alpha_at_mean"] = aoa_at(phase, motion, l_nh)
    out["phase"] = phase
    out["aoa"] = aoa_snapshots(series, motion, period)
    nums = swim_numbers(
        float(last["U_mean"]), float(cfg["nu"]), period, row["amplitude"], g.length, g.L2
    )
    out["numbers"] = {
        **nums,
        "L_NH_mean_over_L2": l_nh / g.L2,
        "L_cp_mean_over_L2": float(last.get("L_cp_mean", math.nan)) / g.L2,
        "theta_amplitude": float(last.get("theta_amplitude", math.nan)),
        "F_n_amplitude": float(last.get("F_n_amplitude", math.nan)),
    }
    out["numbers"].update(
        {k: st[k] for k in ("U_s_limit", "U_s_bound", "U_s_limit_error", "limit_ratio")}
    )
    if math.isfinite(out["numbers"]["U_s_limit"]):
        out["numbers"]["Re_L_limit"] = out["numbers"]["U_s_limit"] * g.length / float(cfg["nu"])
    out["numbers"].update(extrapolated_speed(tab))
    if math.isfinite(out["numbers"]["U_s_extrapolated"]):
        out["numbers"]["Re_L_extrapolated"] = (
            out["numbers"]["U_s_extrapolated"] * g.length / float(cfg["nu"])
        )
    if "alpha_at_mean" in phase:
        out["numbers"]["alpha_at_mean_max_deg"] = float(
            np.degrees(np.abs(phase["alpha_at_mean"]).max())
        )
    out["paper"] = row["paper"]
    return out


def _periods_to_steady(
    tab: pd.DataFrame, tol: dict, n_steady: int, cfg: dict, st: dict
) -> float | None:
    """Periods still to run until steady swimming, extrapolated from the last periods.

    Each of ``|mean F_x| / amplitude`` and the relative speed change is fitted
    by an exponential over the last (up to) eight periods, and the bound on
    the distance to the limit (``st["U_s_bound"]``) shrinks by the fitted
    ratio ``st["limit_ratio"]`` a period; the estimate is the latest of the
    periods where they reach their tolerances, plus the consecutive steady
    periods still to be confirmed, and at least the ``min_periods`` still to
    run.  ``None`` while a quantity above its tolerance does not decay or
    there is no bound.
    """
    n = len(tab)
    q = {
        "force": (tab["fx_mean"].abs() / tab["fx_amplitude"]).to_numpy(),
        "speed": tab["U_change"].abs().to_numpy(),
    }
    hit = 0.0
    for key, vals in q.items():
        k = np.arange(n, dtype=float)[-8:]
        v = vals[-8:]
        ok = np.isfinite(v) & (v > 0)
        if ok.any() and v[ok][-1] <= tol[key]:
            continue
        if ok.sum() < 3:
            return None
        slope, icpt = np.polyfit(k[ok], np.log(v[ok]), 1)
        if not slope < 0:
            return None
        hit = max(hit, (math.log(tol[key]) - icpt) / slope - (n - 1))
    bound, r = st.get("U_s_bound", math.nan), st.get("limit_ratio", math.nan)
    if not bound <= tol["limit"]:
        if not (math.isfinite(bound) and 0 < r < 1):
            return None
        hit = max(hit, math.log(tol["limit"] / bound) / math.log(r))
    return max(math.ceil(max(hit, 0.0)) + n_steady - 1, _min_periods(cfg) - n, 0)


def _min_periods(cfg: dict) -> int:
    """The configuration's ``min_periods`` (run folders written before it existed: the default)."""
    return int(cfg.get("min_periods", SLOTCAR_DEFAULTS["min_periods"]))


def _rule(cfg: dict) -> dict:
    """The stopping rule's settings of a configuration, as :func:`steady_state` takes them.

    Run folders written before ``limit_tol`` or ``fit_periods`` existed get the defaults.
    """
    return {
        "force_tol": float(cfg["force_tol"]),
        "speed_tol": float(cfg["speed_tol"]),
        "n_periods": int(cfg["steady_periods"]),
        "min_periods": _min_periods(cfg),
        "limit_tol": float(cfg.get("limit_tol", SLOTCAR_DEFAULTS["limit_tol"])),
        "fit_periods": int(cfg.get("fit_periods", SLOTCAR_DEFAULTS["fit_periods"])),
    }


def build_slotcar(cfg: dict) -> tuple[SlotCarCase, FlowState]:
    """Stepper and initial state of a slot-car configuration (see :func:`slotcar_config`)."""
    name = cfg["case"]
    if name not in SLOTCAR_CASES:
        raise ValueError(f"case = {name!r} is not a slot-car case")
    cfg = slotcar_config(
        name,
        **{
            k: v
            for k, v in cfg.items()
            if k in SLOTCAR_DEFAULTS or k in SOLVER_KEYS or k == "t_end"
        },
    )
    case = SlotCarCase(cfg)
    return case, case.initial_state()
