"""Harmonic balance for the periodic steady swim of the slot car.

The steady state is sought as truncated Fourier series in the stroke
frequency ``omega``,

.. math::

    v(t) = V_0 + \\sum_{k=1}^{H} V_k^c \\cos k\\omega t + V_k^s \\sin k\\omega t,
    \\qquad
    \\theta(t) = \\Theta_0 + \\sum_{k=1}^{H} \\Theta_k^c \\cos k\\omega t
    + \\Theta_k^s \\sin k\\omega t,

(with ``v = V_0 = U_s`` held constant in the paper's ansatz). The residuals
``r_v = dv/dt - f(v, theta, t)`` and ``r_theta = dtheta/dt - g(v, theta, t)``
are evaluated at ``N`` equally spaced times of one stroke and projected on the
retained harmonics by the discrete Fourier transform (the
alternating-frequency-time, or trigonometric-collocation, scheme). The square
system of projected residuals is built with CasADi SX, with time scaled by
the period and the physical parameters as inputs, so it is compiled once per
model structure (full or truncated) and layout (``H``, ``N``, held speed) and
reused for every parameter value; it is solved by IPOPT (zero objective,
equality constraints) or by CasADi's Newton root finder.

See the documentation page "Harmonic balance" for the theory, the choice of
``N`` and the measured convergence in ``H``.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, cast, overload

import casadi as ca
import numpy as np
import pandas as pd

from nhswim._checks import finite_real, flag, integer
from nhswim._errors import CONVERGED, ConvergenceError
from nhswim.integrate._stroke import SteadyState, SteadyStateAttributes, parabolic_peak
from nhswim.model._drag import drag_force, drag_force_numpy
from nhswim.model._params import Params
from nhswim.model._protocol import CHAIN, SLOT_CAR, swimmer_family
from nhswim.model._slotcar import PARAMETER_SYMBOLS, SlotCarModel
from nhswim.steady._arguments import (
    check_hb_size,
    positive_tolerance,
    real_vector,
    solver_options,
)
from nhswim.steady._hb_system import (
    _PEAK_POINTS,
    SOLVERS,
    SUMMARY_SAMPLES,
    _basis,
    _from_unknowns,
    _initial_guess,
    _max_residual,
    _structure,
    _System,
    _system,
    _to_unknowns,
    default_samples,
)
from nhswim.steady._orbit_problem import PARAMETERS, parameter_vector

if TYPE_CHECKING:
    from nhswim.model._chain_model import ChainModel
    from nhswim.steady._chain_hb_result import ChainHarmonicBalanceResult

__all__ = ["HarmonicBalanceResult", "harmonic_balance", "default_samples"]


@dataclass(frozen=True)
class HarmonicBalanceResult(SteadyStateAttributes):
    """A converged harmonic-balance solution.

    Attributes
    ----------
    U_s, theta_mean, theta_c, theta_s, theta_amplitude, theta_phase, theta_peak,
    lambda_max, mean_thrust, mean_drag : float
        The same summary values as a simulated steady state
        (:class:`~nhswim.SteadyState`): ``U_s`` and the ``theta`` terms come
        from the Fourier coefficients; ``theta_peak``, ``lambda_max`` (the
        fin-normal force's maximum over the stroke, N), ``mean_thrust`` and
        ``mean_drag`` (N) are measured on the HB waveform over a fine grid.
    steady_state : SteadyState
        Those values as a :class:`~nhswim.SteadyState`.
    coefficients : pandas.DataFrame
        Columns ``k, v_cos, v_sin, theta_cos, theta_sin`` (``k`` the
        harmonic, 0 to ``H``); row ``k = 0`` holds the means (in the
        ``*_cos`` columns; its ``*_sin`` entries are zero). Units m/s and
        rad. The same layout as :attr:`nhswim.PeriodicOrbit.fourier`,
        also available here as :attr:`fourier`.
    harmonics : int
        Retained harmonics ``H``.
    hold_speed : bool
        Whether ``v`` was held constant (the paper's ansatz).
    samples : int
        Collocation times per stroke ``N``.
    solver : str
        ``"ipopt"`` or ``"newton"``.
    status : str
        ``"converged"`` (the same word for every solver).
    iterations : int
        Solver iterations.
    max_residual : float
        Largest absolute projected residual at the solution (m/s^2 for the
        speed equations, rad/s for the angle equations).
    params : Params
        Parameters of the model.
    model_kind : str
        ``"full"`` or ``"cubic"``.
    solve_time : float
        Wall time of the solve, s (without building).

    See Also
    --------
    nhswim.harmonic_balance : The solve that returns it.
    nhswim.PeriodicOrbit : The collocation orbit, its reference.
    nhswim.SteadyState : The record of ``steady_state``.

    Examples
    --------
    The paper's ansatz (one harmonic, constant speed): the table holds the
    mean speed and the head angle's first harmonic, the waveform at
    ``t = 0`` is ``theta_mean + theta_c``, and the speed is 0.2 % below the
    collocation orbit's, which resolves the speed's second harmonic.

    >>> from nhswim import Params, SlotCarModel, harmonic_balance, periodic_orbit
    >>> model = SlotCarModel(Params.table1())
    >>> hb = harmonic_balance(model, 1)
    >>> table = hb.coefficients
    >>> print(f"{table.v_cos[0]:.6f} {table.theta_cos[1]:.6f} {table.theta_sin[1]:.6f}")
    0.566774 0.023447 -0.071058
    >>> v0, theta0 = hb.waveform(0.0)
    >>> bool(abs(theta0 - (hb.theta_mean + hb.theta_c)) < 1e-15), hb.as_vector().size
    (True, 6)
    >>> orbit = periodic_orbit(model, elements=10, degree=4, solver="newton")
    >>> print(f"{100 * (hb.U_s / orbit.U_s - 1):.2f} %")
    -0.22 %
    """

    coefficients: pd.DataFrame
    harmonics: int
    hold_speed: bool
    samples: int
    solver: str
    status: str
    iterations: int
    max_residual: float
    params: Params
    model_kind: str
    solve_time: float
    steady_state: SteadyState = field(repr=False)
    # set by harmonic_balance after construction (init=False: not constructor arguments)
    _vector: np.ndarray = field(init=False, repr=False)
    _model: SlotCarModel = field(init=False, repr=False)

    @property
    def fourier(self) -> pd.DataFrame:
        """Alias of ``coefficients`` (the name a periodic orbit uses)."""
        return self.coefficients

    def as_vector(self) -> np.ndarray:
        """Coefficient vector ``[v_0, v_c1, v_s1, ..., theta_0, theta_c1, ...]``.

        Length ``2 (2H + 1)``; pass it (or the result itself) as ``initial``
        to warm-start the next solve.
        """
        return self._vector.copy()

    def waveform(self, t) -> tuple[np.ndarray, np.ndarray]:
        """``v`` (m/s) and ``theta`` (rad) of the HB solution at times ``t`` (s)."""
        t = np.asarray(t, float)
        B, _ = _basis(self.params.omega, self.harmonics, t)
        n = 2 * self.harmonics + 1
        v = B @ self._vector[:n]
        th = B @ self._vector[n:]
        return v.reshape(t.shape), th.reshape(t.shape)

    def evaluate(self, t=None) -> pd.DataFrame:
        """The HB waveform and the forces it implies on a time grid.

        Parameters
        ----------
        t : array_like, optional
            Times, s; by default 128 points over one stroke.

        Returns
        -------
        pandas.DataFrame
            Columns ``t, v, theta, phi, lambda, thrust``.
        """
        if t is None:
            t = np.arange(128) * (self.params.period / 128)
        t = np.asarray(t, float).ravel()
        v, th = self.waveform(t)
        lam = self._model.constraint_force(v, th, t)
        thrust = self._model.thrust(v, th, t)
        return pd.DataFrame(
            {
                "t": t,
                "v": v,
                "theta": th,
                "phi": self._model.phi(t),
                "lambda": lam,
                "thrust": thrust,
            }
        )

    def summary(self) -> dict:
        """JSON-friendly summary."""
        out = {
            "model": self.model_kind,
            "params": self.params.as_dict(),
            "harmonics": self.harmonics,
            "hold_speed": self.hold_speed,
            "samples": self.samples,
            "solver": self.solver,
            "status": self.status,
            "iterations": self.iterations,
            "max_residual": self.max_residual,
        }
        out.update({k: float(v) for k, v in vars(self.steady_state).items()})
        return out


def _vector_from(initial, H: int) -> np.ndarray:
    """Full coefficient vector (length 2 (2H+1)) from a warm start."""
    n = 2 * H + 1
    if isinstance(initial, HarmonicBalanceResult):
        # truncate or zero-pad the other result's harmonics
        m = 2 * initial.harmonics + 1
        old = initial.as_vector()
        keep = min(m, n)
        vec = np.zeros(2 * n)
        vec[:keep], vec[n : n + keep] = old[:keep], old[m : m + keep]
        return vec
    ss = getattr(initial, "steady_state", initial)
    if isinstance(ss, SteadyState):
        vals = [ss.U_s, ss.theta_mean, ss.theta_c, ss.theta_s]
        if not all(math.isfinite(x) for x in vals):
            raise ValueError("initial: the steady state given has NaN values (not steady)")
        vec = np.zeros(2 * n)
        vec[0], vec[n], vec[n + 1], vec[n + 2] = vals
        return vec
    if isinstance(initial, Mapping):
        slots = {"U_s": 0, "theta_mean": n, "theta_c": n + 1, "theta_s": n + 2}
        vec = np.zeros(2 * n)
        for key, val in initial.items():
            if key not in slots:
                raise ValueError(f"initial: unknown entry {key!r}; allowed: {', '.join(slots)}")
            vec[slots[key]] = finite_real(f"initial[{key!r}]", val)
        return vec
    arr = real_vector("initial", initial)
    if arr.size != 2 * n:
        raise ValueError(
            f"initial: a coefficient vector for harmonics = {H} must have 2 (2H+1) = {2 * n} "
            f"entries (HarmonicBalanceResult.as_vector()), got {arr.size}"
        )
    return arr.copy()


# ----------------------------------------------------------------------------- result


def _coefficient_table(vec: np.ndarray, H: int) -> pd.DataFrame:
    n = 2 * H + 1
    k = np.arange(H + 1)
    v_cos = np.concatenate([vec[:1], vec[1:n:2]])
    v_sin = np.concatenate([[0.0], vec[2:n:2]])
    th = vec[n:]
    th_cos = np.concatenate([th[:1], th[1::2]])
    th_sin = np.concatenate([[0.0], th[2::2]])
    return pd.DataFrame(
        {"k": k, "v_cos": v_cos, "v_sin": v_sin, "theta_cos": th_cos, "theta_sin": th_sin}
    )


def _vector_from_table(table: pd.DataFrame, H: int) -> np.ndarray:
    """Inverse of :func:`_coefficient_table`: the ``as_vector()`` layout of a
    coefficient table (rows ``k = 0..H`` are used)."""
    out = []
    for col in ("v", "theta"):
        out.append(float(table[f"{col}_cos"].iloc[0]))
        for k in range(1, H + 1):
            out += [float(table[f"{col}_cos"].iloc[k]), float(table[f"{col}_sin"].iloc[k])]
    return np.array(out)


def _peak(fun, t: np.ndarray, y: np.ndarray, dt: float) -> float:
    """Maximum of a smooth periodic function sampled as ``y`` on the grid ``t``.

    The grid maximum is refined on a local grid of 65 points spanning the two
    neighbouring intervals, then by the parabola through the three best points
    (error of order ``(dt/32)^3`` times the third derivative).
    """
    k = int(np.argmax(y))
    half = _PEAK_POINTS // 2
    h = dt / half
    s = t[k] + h * np.arange(-half, half + 1)
    ys = np.asarray(fun(s), float)
    j = int(np.clip(np.argmax(ys), 1, len(s) - 2))
    best = parabolic_peak(ys[j - 1 : j + 2])
    return float(max(best, ys[j], y[k]))


_FORCES: dict = {}


def _force_functions(model: SlotCarModel) -> tuple[ca.Function, ca.Function]:
    """``(lambda, thrust)`` on the summary grid and ``lambda`` on a peak grid, cached.

    Both take ``(v, theta, s, p)`` rows (phase ``s = t / T``, parameters ``p``).
    """
    eqs, structure = _structure(model)
    funs = _FORCES.get(structure)
    if funs is None:
        funs = []
        for n, names in ((SUMMARY_SAMPLES, ("lambda", "thrust")), (_PEAK_POINTS, ("lambda",))):
            v, th, s = (ca.SX.sym(k, 1, n) for k in ("v", "theta", "s"))
            p = ca.SX.sym("p", len(PARAMETERS))
            a, omega, b = p[0], p[1], p[2]
            body = [p[3 + i] for i in range(len(PARAMETER_SYMBOLS))]
            ph = 2 * math.pi * s
            F = eqs.function(names).map(n)
            out = F(
                v,
                th,
                a * ca.sin(ph),
                a * omega * ca.cos(ph),
                -a * omega**2 * ca.sin(ph),
                drag_force(v, b),
                *body,
            )
            out = out if isinstance(out, tuple) else (out,)
            funs.append(ca.Function("hb_forces", [v, th, s, p], list(out)))
        funs = tuple(funs)
        if len(_FORCES) > 16:
            _FORCES.clear()
        _FORCES[structure] = funs
    return funs


def _summary(model: SlotCarModel, vec: np.ndarray, H: int) -> SteadyState:
    p = model.params
    n = 2 * H + 1
    T = p.period
    t = np.arange(SUMMARY_SAMPLES) * (T / SUMMARY_SAMPLES)
    B, _ = _basis(p.omega, H, t)
    v, th = B @ vec[:n], B @ vec[n:]
    forces, lam_peak = _force_functions(model)
    pvec = parameter_vector(p)
    lam, thrust = (np.asarray(x, float).ravel() for x in forces(v, th, t / T, pvec))
    dt = T / SUMMARY_SAMPLES

    def wave(s):
        b, _ = _basis(p.omega, H, s)
        return b @ vec[:n], b @ vec[n:]

    def lam_at(s):
        vs, ths = wave(s)
        return np.asarray(lam_peak(vs, ths, s / T, pvec), float).ravel()

    def abs_theta(s):
        return np.abs(wave(s)[1])

    def theta_at(s):
        return wave(s)[1]

    def minus_theta(s):
        return -wave(s)[1]

    theta_c, theta_s = float(vec[n + 1]), float(vec[n + 2])
    return SteadyState(
        U_s=float(vec[0]),
        theta_mean=float(vec[n]),
        theta_c=theta_c,
        theta_s=theta_s,
        theta_amplitude=float(math.hypot(theta_c, theta_s)),
        theta_phase=float(math.atan2(theta_c, theta_s)),
        theta_peak=_peak(abs_theta, t, np.abs(th), dt),
        theta_peak_amplitude=0.5 * (_peak(theta_at, t, th, dt) + _peak(minus_theta, t, -th, dt)),
        lambda_max=_peak(lam_at, t, lam, dt),
        mean_thrust=float(np.mean(thrust)),
        mean_drag=float(np.mean(drag_force_numpy(v, p.drag))),
    )


# ----------------------------------------------------------------------------- solve
@overload
def harmonic_balance(
    model: SlotCarModel,
    harmonics: int = 1,
    *,
    hold_speed: bool | None = None,
    samples: int | None = None,
    initial=None,
    solver: str | None = None,
    tol: float = 1e-12,
    ipopt_options: Mapping | None = None,
    allow_large: bool = False,
) -> HarmonicBalanceResult: ...


@overload
def harmonic_balance(
    model: ChainModel,
    harmonics: int = 1,
    *,
    hold_speed: bool | None = None,
    samples: int | None = None,
    initial=None,
    solver: str | None = None,
    tol: float = 1e-12,
    ipopt_options: Mapping | None = None,
    allow_large: bool = False,
) -> ChainHarmonicBalanceResult: ...


def harmonic_balance(
    model: SlotCarModel | ChainModel,
    harmonics: int = 1,
    *,
    hold_speed: bool | None = None,
    samples: int | None = None,
    initial=None,
    solver: str | None = None,
    tol: float = 1e-12,
    ipopt_options: Mapping | None = None,
    allow_large: bool = False,
) -> HarmonicBalanceResult | ChainHarmonicBalanceResult:
    """Periodic steady swim by harmonic balance.

    Parameters
    ----------
    model : SlotCarModel or ChainModel
        Full or truncated (cubic) model; its ``omega`` sets the base frequency.
        A :class:`~nhswim.model.ChainModel` is balanced in its reduced state
        (the states :func:`~nhswim.steady.chain_orbit` treats as periodic:
        heading, passive joints, independent velocities; for a free head
        the relative periodic stroke, heading change per stroke an unknown)
        at its own gait, and returns a
        :class:`~nhswim.steady.ChainHarmonicBalanceResult`; see the
        documentation page "Chain swimmers" for the method and its
        measured convergence.
    harmonics : int
        Number ``H >= 1`` of retained harmonics of ``theta`` (and of ``v``
        unless the speed is held; of every reduced state of a chain).
    hold_speed : bool, optional
        Hold ``v = U_s`` constant (the paper's ansatz). Default: true for
        ``H = 1``, false otherwise. The mean ``theta_mean`` is always an
        unknown, balanced by the mean of the angle equation (it comes out
        zero for the symmetric stroke). Slot car only: a chain takes
        ``None`` or ``False``.
    samples : int, optional
        Collocation times per stroke ``N >= 2H + 1``; by default enough to
        be alias-free for the cubic model (``max(32, 16 H)`` for the full
        model and for a chain).
    initial : HarmonicBalanceResult, SteadyState, SimulationResult, mapping or array, optional
        Warm start: another result (of any ``H``; its coefficients are
        truncated or padded), a steady state or mapping with ``U_s``,
        ``theta_mean``, ``theta_c``, ``theta_s``, or a coefficient vector as
        returned by :meth:`HarmonicBalanceResult.as_vector`. Default: the
        linear ``theta`` response at the speed that balances the mean of
        ``dv/dt``. For a chain: its own result (of any ``H``), a
        :class:`~nhswim.steady.ChainOrbit` or a coefficient vector
        (:meth:`~nhswim.steady.ChainHarmonicBalanceResult.as_vector`);
        default: the last of 40 strokes of a run from rest.
    solver : {"ipopt", "newton", "auto"}, optional
        IPOPT on the square equality system with zero objective (the slot
        car's default: globalised by its filter line search), or CasADi's
        plain Newton root finder (faster per solve, no globalisation), or
        Newton and then IPOPT from the same guess where Newton does not
        reach ``tol`` (``"auto"``, a chain's default, as for
        :func:`~nhswim.steady.chain_orbit`).
    tol : float
        Largest accepted absolute projected residual (0 < tol < 1); also
        IPOPT's ``tol`` and ``constr_viol_tol``.
    ipopt_options : mapping, optional
        Further IPOPT options (e.g. ``{"max_iter": 20}``); for
        ``solver="newton"`` the options of :func:`casadi.rootfinder` (none
        with ``solver="auto"``).
    allow_large : bool
        Solve even when ``harmonics * samples`` is above the size bound
        40,000 (``harmonics = 50`` with the full model's default 800
        samples; about three minutes to build and solve); for a chain the
        bound is on ``harmonics * samples * states`` (``harmonics = 35``
        for the three-link swimmer's two states).

    Returns
    -------
    HarmonicBalanceResult or ChainHarmonicBalanceResult

    Raises
    ------
    TypeError
        On an argument of the wrong type (``True``, ``"4"``, ``None`` for an
        integer, a string for ``initial``), named.
    ValueError
        On a bad argument, naming it and its allowed range, and on a system
        above the size bound without ``allow_large``; for a chain without a
        driven joint (no stroke fixes the phase and the period) or a free
        head with a drag along the world ``x`` axis (no rotation
        invariance, so no relative periodic stroke).
    SolverOptionError
        When the solver rejects an option of ``ipopt_options`` (also a
        :class:`ValueError`).
    ConvergenceError
        When the solver fails or the projected residual stays above
        ``tol``; carries the status, the iterations and the largest residual.

    See Also
    --------
    nhswim.periodic_orbit : The same stroke by collocation (the reference).
    nhswim.simulate : The stroke as the end of a run from rest.
    nhswim.continuation : Collocation orbits along a parameter.
    nhswim.HarmonicBalanceResult : What it returns.
    nhswim.steady.chain_orbit : A chain's stroke by collocation.
    nhswim.steady.ChainHarmonicBalanceResult : What a chain's balance returns.

    Examples
    --------
    With two harmonics and a free speed the balance resolves the speed's
    second harmonic: its mean speed agrees with the collocation orbit to
    2e-7 m/s and its head-angle amplitude to seven digits, where the
    paper's one-harmonic ansatz is 0.2 % off (see :class:`~nhswim.HarmonicBalanceResult`).

    >>> from nhswim import Params, SlotCarModel, harmonic_balance, periodic_orbit
    >>> model = SlotCarModel(Params.table1())
    >>> hb = harmonic_balance(model, 2, hold_speed=False, solver="newton")
    >>> orbit = periodic_orbit(model, elements=10, degree=4, solver="newton")
    >>> print(f"{hb.U_s:.7f} {orbit.U_s:.7f}")  # m/s
    0.5679998 0.5679997
    >>> print(f"{hb.theta_amplitude:.7f} {orbit.theta_amplitude:.7f}")  # rad
    0.0747004 0.0747004
    >>> hb.max_residual < 1e-12
    True

    The slot car written as a chain (:func:`~nhswim.model.slot_car_spec`)
    balances the same equations in the state ``(theta, x_dot)``: at the
    same ``H`` and ``N`` its coefficients are the slot car's to round-off.

    >>> from nhswim.model import ChainModel, slot_car_spec
    >>> chain = harmonic_balance(ChainModel(slot_car_spec(Params.table1())), 2)
    >>> chain.names, chain.solver, chain.samples == hb.samples
    (('theta', 'x_dot'), 'newton', True)
    >>> print(f"{chain.mean_speed:.7f}")  # m/s
    0.5679998
    >>> diff = (chain.coefficients.x_dot_cos - hb.coefficients.v_cos).abs().max()
    >>> bool(diff < 1e-14)
    True
    """
    if swimmer_family("model", model, (SLOT_CAR, CHAIN)) == CHAIN:
        from nhswim.steady._chain_hb import chain_harmonic_balance

        return chain_harmonic_balance(
            cast("ChainModel", model),
            harmonics,
            hold_speed=hold_speed,
            samples=samples,
            initial=initial,
            solver=solver,
            tol=tol,
            ipopt_options=ipopt_options,
            allow_large=allow_large,
        )
    model = cast("SlotCarModel", model)
    solver = "ipopt" if solver is None else solver
    H = integer("harmonics", harmonics, 1)
    hold_speed = H == 1 if hold_speed is None else flag("hold_speed", hold_speed)
    if samples is None:
        N = default_samples(model, H, hold_speed)
    else:
        N = integer("samples", samples, 2 * H + 1)
    check_hb_size(H, N, allow_large)
    opts, tol = _solver_options(solver, tol, ipopt_options)
    vec0 = _initial_guess(model, H) if initial is None else _vector_from(initial, H)
    if not np.all(np.isfinite(vec0)):
        raise ValueError("initial: the coefficients must be finite")
    x0 = _to_unknowns(vec0, H, hold_speed)

    system = _system(model, H, N, hold_speed, solver, opts)
    pvec = parameter_vector(model.params)
    what = f"harmonic balance (H = {H}, {model.kind} model)"
    x, status, iterations, elapsed = _run_solver(system, solver, x0, pvec, what)
    if model.order is None and np.isfinite(x[system.theta0]):
        # the full model is 2 pi-periodic in theta: report the mean in (-pi, pi]
        x[system.theta0] = math.remainder(float(x[system.theta0]), 2 * math.pi)
    max_res = _max_residual(system, x, pvec)
    # the residual, checked here, decides: a solver's "success" is not enough
    if not max_res <= tol:
        raise ConvergenceError(what, status, iterations, max_res)

    vec = _from_unknowns(x, H, hold_speed)
    result = HarmonicBalanceResult(
        coefficients=_coefficient_table(vec, H),
        harmonics=H,
        hold_speed=hold_speed,
        samples=N,
        solver=solver,
        status=CONVERGED,
        iterations=iterations,
        max_residual=max_res,
        params=model.params,
        model_kind=model.kind,
        solve_time=elapsed,
        steady_state=_summary(model, vec, H),
    )
    # frozen: the private fields are set as dataclasses' own __init__ sets fields
    object.__setattr__(result, "_vector", vec)
    object.__setattr__(result, "_model", model)
    return result


def _solver_options(solver: str, tol, options: Mapping | None) -> tuple[dict, float]:
    """The solver's options (IPOPT's tolerances set from ``tol``) and ``tol``."""
    if solver not in SOLVERS:
        raise ValueError(f"solver = {solver!r} is not allowed: must be one of {SOLVERS}")
    tol = positive_tolerance("tol", tol)
    opts = solver_options("ipopt_options", options)
    if solver == "ipopt":
        opts.setdefault("tol", tol)
        opts.setdefault("constr_viol_tol", tol)
    return opts, tol


def _iterations(stats: Mapping) -> int:
    return int(stats.get("iter_count", stats.get("n_iter", 0)) or 0)


def _run_solver(system: _System, solver: str, x0, pvec, what: str):
    """Unknowns, status, iterations and wall time of one solve.

    A solver that raises is reported as a :class:`~nhswim.ConvergenceError`
    with the last line of its message.
    """
    t0 = time.perf_counter()
    try:
        if solver == "ipopt":
            sol = system.solver(x0=x0, p=pvec, lbg=0, ubg=0)
            x = np.asarray(sol["x"], float).ravel()
        else:
            x = np.asarray(system.solver(x0, pvec), float).ravel()
    except RuntimeError as exc:
        stats = system.solver.stats()
        raise ConvergenceError(
            what,
            f"solver error: {str(exc).strip().splitlines()[-1] if str(exc).strip() else exc}",
            _iterations(stats),
            math.inf,
        ) from None
    elapsed = time.perf_counter() - t0
    stats = system.solver.stats()
    return x, str(stats.get("return_status", "unknown")), _iterations(stats), elapsed
