"""Harmonic balance for chain swimmers: the steady stroke as truncated Fourier series.

Private support of :func:`nhswim.harmonic_balance` for a
:class:`~nhswim.model.ChainModel`. The unknowns are the Fourier coefficients
(``H`` harmonics of the stroke frequency) of the *reduced* state that
:func:`~nhswim.steady.chain_orbit` treats as periodic: the heading, the
passive joint angles and the independent velocities (the head's position
drops out by translation symmetry). The equations are the chain's reduced
ODE ``z' = F(z, t)``: the fins' multipliers are eliminated in the derivation
(:class:`~nhswim.Mechanism` solves the constraints for the dependent
velocities and the multipliers), so there is no algebraic part to balance.

With a free head the steady stroke is a relative periodic orbit
``z(T) = g_Delta z(0)``. It is written ``z(t) = g_{Delta t / T} zeta(t)``
with ``zeta`` periodic; rotation invariance turns the equations into

.. math:: \\zeta' = F(\\zeta, t) - \\frac{\\Delta}{T}\\, \\xi(\\zeta, t),

``xi`` the rotation's generator (heading ``+1``, head velocity ``v`` turned
to ``(-v_y, v_x)``), with ``Delta`` an unknown and the gauge
``zeta_theta(0) = 0`` (the orbit's ``theta(0) = 0``).

The residual is sampled at ``N`` equally spaced phases and projected on the
retained harmonics by the discrete Fourier transform, as for the slot car
(:mod:`._hb_system`), which gives a square system; with ``N = 2H + 1`` it is
plain collocation at the samples. The system is an MX graph with the gait
and the physical parameters as inputs, compiled once per structure and
layout and solved by CasADi's Newton root finder, with IPOPT where Newton
does not reach the tolerance.
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping
from dataclasses import dataclass

import casadi as ca
import numpy as np

from nhswim._bounds import MAX_HB_SIZE
from nhswim._checks import check_size, flag, integer, short_repr
from nhswim._errors import CONVERGED, ConvergenceError
from nhswim.model._chain_model import ChainModel, world_x_on_free_head
from nhswim.steady._arguments import build_solver, positive_tolerance, real_vector
from nhswim.steady._arguments import solver_options as solver_options_arg
from nhswim.steady._chain_hb_result import ChainHarmonicBalanceResult, make_result
from nhswim.steady._hb_system import (
    _IPOPT_DEFAULTS,
    FULL_MODEL_MIN_SAMPLES,
    FULL_MODEL_SAMPLES_PER_HARMONIC,
    _basis,
)

__all__ = ["chain_harmonic_balance", "chain_default_samples", "ChainReduced"]

#: Solvers of a chain's balance: Newton, then IPOPT where it fails (``"auto"``).
CHAIN_SOLVERS = ("auto", "newton", "ipopt")
#: Strokes of the default warm-start run from rest (as :func:`chain_orbit`'s).
WARM_PERIODS = 40


def chain_default_samples(harmonics: int) -> int:
    """Default samples per stroke ``N = max(32, 16 H)``, the slot car's full-model rule.

    A chain's reduced equations are rational in the joint angles (the
    constraint block is inverted), so the residual's spectrum is infinite
    and decays geometrically; the oversampling keeps its aliasing below
    round-off (on the built-ins ``N`` and ``2N`` give the same coefficients
    to 1e-16).
    """
    return max(FULL_MODEL_MIN_SAMPLES, FULL_MODEL_SAMPLES_PER_HARMONIC * harmonics)


# ----------------------------------------------------------------------------- the reduced ODE
class ChainReduced:
    """The reduced state of a chain structure and its functions ``(zr, t, gait, p)``.

    ``F``: the reduced state's rate; ``velocity``: the head's world velocity
    ``(v_x, v_y)`` (``v_y = 0`` for a slot head).
    """

    def __init__(self, model: ChainModel):
        names = model.state_names
        self.keep = [i for i, n in enumerate(names) if n not in ("x", "y")]
        self.names = tuple(names[i] for i in self.keep)
        self.free = model.head == "free"
        self.world_x = world_x_on_free_head(model)  # then Delta = 0, the heading free
        nr = self.nr = len(self.keep)
        c = model._compiled
        zr = ca.SX.sym("zr", nr)
        full = ca.SX.zeros(len(names))
        full[self.keep] = zr
        rate = ca.substitute(c.rate[self.keep], c.z, full)
        self.F = ca.Function("f", [zr, c.t, c.g, c.p], [rate])
        crates = ca.substitute(c.outputs["coordinate_rates"], c.z, full)
        free_names = model.free_names
        vx = crates[free_names.index("x")] if "x" in free_names else ca.SX(0)
        vy = crates[free_names.index("y")] if "y" in free_names else ca.SX(0)
        self.velocity = ca.Function("vel", [zr, c.t, c.g, c.p], [ca.vertcat(vx, vy)])
        self.i_theta = self.names.index("theta")
        self.i_vel = [self.names.index(n) if n in self.names else -1 for n in ("x_dot", "y_dot")]
        self.n_gait, self.n_par = c.g.shape[0], c.p.shape[0]

    def generator(self, Z, V):
        """The rotation's generator at states ``Z`` (``nr x m``) of head velocities ``V``."""
        rows = [ca.MX.zeros(1, Z.shape[1]) for _ in range(self.nr)]
        rows[self.i_theta] = ca.MX.ones(1, Z.shape[1])
        ix, iy = self.i_vel
        if ix >= 0:
            rows[ix] = -V[1, :]
        if iy >= 0:
            rows[iy] = V[0, :]
        return ca.vertcat(*rows)

    def rotated(self, Z: np.ndarray, t: np.ndarray, alpha: np.ndarray, pvec) -> np.ndarray:
        """``g_alpha`` applied to the states ``Z`` (``nr x m``) at times ``t``, per column."""
        Z = np.array(Z, float, copy=True)
        if not self.free or self.world_x:
            return Z
        g, p = pvec[: self.n_gait], pvec[self.n_gait :]
        m = t.size
        V = np.asarray(self.velocity.map(m)(Z, t[None, :], g, p), float).reshape(2, m)
        c, s = np.cos(alpha), np.sin(alpha)
        rot = (c * V[0] - s * V[1], s * V[0] + c * V[1])
        for comp, i in enumerate(self.i_vel):
            if i >= 0:
                Z[i] = rot[comp]
        Z[self.i_theta] = Z[self.i_theta] + alpha
        return Z


_REDUCED: dict = {}


def reduced(model: ChainModel) -> ChainReduced:
    """The :class:`ChainReduced` of a model's structure (built once per structure)."""
    c = model._compiled
    entry = _REDUCED.get(id(c))
    if entry is None or entry[0] is not c:
        if len(_REDUCED) > 32:
            _REDUCED.clear()
        entry = _REDUCED[id(c)] = (c, ChainReduced(model))
    return entry[1]


# ----------------------------------------------------------------------------- the system
@dataclass
class _System:
    residual: ca.Function
    solvers: dict
    x: ca.MX
    p: ca.MX
    r: ca.MX
    n: int


def _projection(H: int, N: int) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    s = np.arange(N) / N
    B, dB = _basis(2 * math.pi, H, s)  # dB: derivative per unit phase s = t / T
    P = B.T.copy() * (2.0 / N)
    P[0] /= 2.0
    return s, B, dB, P


def _build(red: ChainReduced, H: int, N: int) -> _System:
    m, nr = 2 * H + 1, red.nr
    s, B, dB, P = _projection(H, N)
    n = nr * m + (1 if red.free else 0)
    x = ca.MX.sym("c", n)
    p = ca.MX.sym("p", red.n_gait + red.n_par)
    G, Par = p[: red.n_gait], p[red.n_gait :]
    T = 2 * math.pi / G[0]
    C = ca.reshape(x[: nr * m], m, nr)  # column i: the coefficients of state i
    Z = ca.mtimes(ca.DM(B), C).T  # nr x N
    dZ = ca.mtimes(ca.DM(dB), C).T / T
    t = ca.DM(s[None, :]) * T
    r = dZ - red.F.map(N)(Z, t, G, Par)
    if red.free:
        V = red.velocity.map(N)(Z, t, G, Par)
        r = r + (x[n - 1] / T) * red.generator(Z, V)
    R = ca.vec(ca.mtimes(ca.DM(P), r.T))  # state-major, as the unknowns
    if red.world_x:
        R = ca.vertcat(R, x[n - 1])  # no turning: Delta = 0, the start heading free
    elif red.free:
        # gauge: zeta_theta(0) = mean + sum of the cosine coefficients = 0
        start = red.i_theta * m
        R = ca.vertcat(R, x[start] + ca.sum1(x[start + 1 : start + m : 2]))
    residual = ca.Function("chain_hb_residual", [x, p], [R], ["x", "p"], ["r"])
    return _System(residual, {}, x, p, R, n)


_SYSTEMS: dict = {}


def _system(model: ChainModel, H: int, N: int) -> _System:
    red = reduced(model)
    c = model._compiled
    key = (id(c), H, N)
    entry = _SYSTEMS.get(key)
    if entry is None or entry[0] is not c:
        if len(_SYSTEMS) > 64:
            _SYSTEMS.clear()
        entry = _SYSTEMS[key] = (c, _build(red, H, N))
    return entry[1]


def _solver(sys_: _System, kind: str, opts: dict, tol: float) -> ca.Function:
    key = (kind, tol, tuple(sorted((k, repr(v)) for k, v in opts.items())))
    S = sys_.solvers.get(key)
    if S is None:
        if kind == "ipopt":
            ipopt = {**_IPOPT_DEFAULTS, "tol": tol, "constr_viol_tol": tol, **opts}

            def make():
                return ca.nlpsol(
                    "chain_hb",
                    "ipopt",
                    {"x": sys_.x, "p": sys_.p, "f": 0, "g": sys_.r},
                    {"ipopt": ipopt, "print_time": False, "error_on_fail": False},
                )
        else:
            newton = {"abstol": 0.01 * tol, "abstolStep": 1e-16, "max_iter": 50}
            newton.update(opts, error_on_fail=False)

            def make():
                return ca.rootfinder("chain_hb", "newton", sys_.residual, newton)

        S = sys_.solvers[key] = build_solver("ipopt_options", kind, opts, opts, make)
    return S


def _run(S: ca.Function, kind: str, x0, pvec) -> tuple[np.ndarray, str, int]:
    try:
        if kind == "ipopt":
            x = np.asarray(S(x0=x0, p=pvec, lbg=0, ubg=0)["x"], float).ravel()
        else:
            x = np.asarray(S(x0, pvec), float).ravel()
    except RuntimeError as exc:
        lines = str(exc).strip().splitlines()
        return np.full(len(x0), math.nan), f"solver error: {lines[-1] if lines else exc}", 0
    st = S.stats()
    iters = int(st.get("iter_count", st.get("n_iter", 0)) or 0)
    return x, str(st.get("return_status", "unknown")), iters


def _max_residual(sys_: _System, x, pvec) -> float:
    if not np.all(np.isfinite(x)):
        return math.inf
    r = np.asarray(sys_.residual(x, pvec), float).ravel()
    return float(np.max(np.abs(r))) if np.all(np.isfinite(r)) else math.inf


# ----------------------------------------------------------------------------- guesses
def coefficients_from_samples(
    red: ChainReduced, Z: np.ndarray, T: float, delta: float, H: int, pvec
) -> np.ndarray:
    """Unknowns from the reduced states ``Z`` (``nr x n``) at ``n >= 2H + 1`` regular
    times of one stroke from ``t = 0``, heading ``theta(0)`` taken out."""
    n = Z.shape[1]
    s = np.arange(n) / n
    Z = np.asarray(Z, float)
    if red.world_x:
        delta = 0.0
    elif red.free:
        # the stroke's start frame, then the co-rotating frame: zeta = g_{-alpha} z
        alpha = Z[red.i_theta, 0] + delta * s
        Z = red.rotated(Z, s * T, -alpha, pvec)
    B, _ = _basis(2 * math.pi, H, s)
    P = B.T * (2.0 / n)
    P[0] /= 2.0
    coef = (P @ Z.T).T  # nr x (2H + 1)
    return np.concatenate([coef.ravel(), [delta] if red.free else []])


def _warm_start(model: ChainModel, red: ChainReduced, g, H: int, pvec) -> np.ndarray:
    """Unknowns from the last of :data:`WARM_PERIODS` strokes of a run from rest."""
    from nhswim.integrate._chain_simulate import final_stroke

    n = max(64, 4 * H + 4)
    T = 2 * math.pi / float(g[0])
    _, Zall = final_stroke(model, g, WARM_PERIODS, n, rtol=1e-8, atol=1e-10)
    Z = Zall[red.keep]
    delta = float(Z[red.i_theta, -1] - Z[red.i_theta, 0]) if red.free else 0.0
    return coefficients_from_samples(red, Z[:, :n], T, delta, H, pvec)


def _from_initial(initial, model, red: ChainReduced, H: int, n: int, pvec) -> np.ndarray:
    from nhswim.steady._relative_orbit import ChainOrbit

    if isinstance(initial, ChainHarmonicBalanceResult):
        if initial.names != red.names:
            raise ValueError(
                f"initial: a balance of another swimmer (states {initial.names}, here {red.names})"
            )
        old, m_old, m = initial.as_vector(), 2 * initial.harmonics + 1, 2 * H + 1
        keep = min(m_old, m)
        out = np.zeros(n)
        for i in range(red.nr):
            out[i * m : i * m + keep] = old[i * m_old : i * m_old + keep]
        if red.free:
            out[-1] = initial.heading_change
        return out
    if isinstance(initial, ChainOrbit):
        if initial.problem.names != red.names:
            raise ValueError(
                f"initial: an orbit of another swimmer (states {initial.problem.names}, "
                f"here {red.names})"
            )
        frame = initial.sample(max(64, 4 * H + 4))
        Z = frame[list(red.names)].to_numpy().T
        return coefficients_from_samples(red, Z, initial.period, initial.heading_change, H, pvec)
    if isinstance(initial, Mapping) or isinstance(initial, str):
        raise TypeError(
            "initial must be a chain's HarmonicBalanceResult, a ChainOrbit or a coefficient "
            f"vector, got {type(initial).__name__} {short_repr(initial)}"
        )
    arr = real_vector("initial", initial)
    if arr.size != n:
        raise ValueError(
            f"initial: a coefficient vector for harmonics = {H} of this swimmer must have "
            f"{n} entries (as_vector()), got {arr.size}"
        )
    return arr.copy()


# ----------------------------------------------------------------------------- checks
def check_balanceable(model: ChainModel) -> None:
    """Refuse a chain whose steady stroke is no (relative) periodic orbit of the gait."""
    if not model.driven_names:
        raise ValueError(
            f"model: swimmer {model.spec.name!r} has no driven joint, so no stroke: its "
            "motion is autonomous and has no phase or period to balance (harmonic balance "
            "needs a driven joint)"
        )


# ----------------------------------------------------------------------------- solve
def chain_harmonic_balance(
    model: ChainModel,
    harmonics,
    *,
    hold_speed,
    samples,
    initial,
    solver,
    tol,
    ipopt_options,
    allow_large,
) -> ChainHarmonicBalanceResult:
    """:func:`nhswim.harmonic_balance` for a chain swimmer (see its documentation)."""
    H = integer("harmonics", harmonics, 1)
    if hold_speed is not None and flag("hold_speed", hold_speed):
        raise ValueError(
            f"hold_speed = {short_repr(hold_speed)}: a chain's states all carry the H "
            "harmonics (hold_speed is the slot car's; give None or False)"
        )
    N = chain_default_samples(H) if samples is None else integer("samples", samples, 2 * H + 1)
    solver = "auto" if solver is None else solver
    if not isinstance(solver, str) or solver not in CHAIN_SOLVERS:
        raise ValueError(
            f"solver = {short_repr(solver)} is not allowed for a chain: must be one of "
            f"{CHAIN_SOLVERS}"
        )
    tol = positive_tolerance("tol", tol)
    opts = solver_options_arg("ipopt_options", ipopt_options)
    if solver == "auto" and opts:
        raise ValueError(
            f"ipopt_options = {opts!r} need solver='ipopt' or solver='newton' "
            "(solver='auto' runs both with their defaults)"
        )
    check_balanceable(model)
    red = reduced(model)
    n = red.nr * (2 * H + 1) + (1 if red.free else 0)
    check_size(
        "harmonics * samples * states",
        H * N * red.nr,
        MAX_HB_SIZE,
        unit="",
        cost=f"a Jacobian of {n}^2 entries, each summed over the {N} samples",
        allow_large=allow_large,
    )
    g = np.asarray(model.gait, float)
    pvec = np.concatenate([g, np.asarray(model.parameters, float)])
    if initial is None:
        x0 = _warm_start(model, red, g, H, pvec)
    else:
        x0 = _from_initial(initial, model, red, H, n, pvec)
    if not np.all(np.isfinite(x0)):
        raise ValueError("initial: the coefficients must be finite")
    sys_ = _system(model, H, N)
    what = f"harmonic balance (H = {H}, chain {model.spec.name!r}, {model.kind})"
    t0 = time.perf_counter()
    kinds = ("newton", "ipopt") if solver == "auto" else (solver,)
    status, iters, res, x, used = "unknown", 0, math.inf, x0, kinds[0]
    for kind in kinds:
        S = _solver(sys_, kind, {} if solver == "auto" else opts, tol)
        x, status, iters = _run(S, kind, x0, pvec)
        res = _max_residual(sys_, x, pvec)
        used = kind
        if res <= tol:
            break
    elapsed = time.perf_counter() - t0
    # the residual, checked here, decides: a solver's "success" is not enough
    if not res <= tol:
        raise ConvergenceError(what, status, iters, res)
    return make_result(
        model,
        red,
        x,
        pvec,
        H=H,
        N=N,
        solver=used,
        status=CONVERGED,
        iterations=iters,
        max_residual=res,
        solve_time=elapsed,
    )
