"""Steady strokes of chain swimmers: (relative) periodic orbits by collocation.

The position of the head never enters the equations of a chain swimmer
(translation symmetry), so it is left out of the orbit: the *reduced* state
is the heading, the passive joint angles and the independent velocities.
With a slot head the reduced state is periodic. With a free head the
equations are also invariant under rotations: a rotation by ``Delta`` shifts
the heading by ``Delta`` and turns the head's world velocity by ``Delta``.
The steady stroke is then a *relative* periodic orbit,

.. math:: z(T) = g_\\Delta\\, z(0), \\qquad \\theta(0) = 0,

with the heading change per stroke ``Delta`` an unknown (zero for a
straight-swimming gait, constant for a turning one) and ``theta(0) = 0`` a
gauge that fixes the orbit's orientation. The stroke is cut into finite
elements with the collocation of :class:`~nhswim.steady.CollocationScheme`,
exactly as for the slot car; the gait vector ``(omega, a_k, phase_k,
bias_k)`` is an input of the compiled problem (and a decision variable of
the optimal-gait NLP, :func:`~nhswim.steady.optimal_gait`). The solve
itself, :func:`~nhswim.steady.chain_orbit`, lives in :mod:`._chain_orbit`.

The Floquet multipliers are those of the reduced stroke map
``z -> g_Delta^-1 Phi_T(z)``; for a free head its trivial multiplier 1
(along the rotation) is removed.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Any

import casadi as ca
import numpy as np
import pandas as pd

from nhswim.model._chain_model import ChainModel, world_x_on_free_head
from nhswim.model._efficiency import Efficiency, stroke_efficiency
from nhswim.steady._collocation import CollocationScheme
from nhswim.steady._orbit_problem import square_system_solver

__all__ = [
    "ChainCollocation",
    "ChainOrbit",
    "ChainOrbitProblem",
    "chain_orbit_problem",
    "make_chain_orbit",
]

SX = ca.SX


def _point_weights(scheme: CollocationScheme) -> np.ndarray:
    """Quadrature weights of the collocation points alone (Gauss or Radau weights)."""
    tau = scheme.tau[1:]
    w = np.zeros(tau.size)
    for r in range(tau.size):
        basis = np.poly1d([1.0])
        for s in range(tau.size):
            if s != r:
                basis *= np.poly1d([1.0, -tau[s]]) / (tau[r] - tau[s])
        w[r] = np.polyint(basis)(1.0)
    return w


def _collocation_matrices(
    scheme: CollocationScheme, K: int, nr: int, n: int, free: bool
) -> tuple[ca.DM, ca.DM]:
    """The linear parts of the residual, sparse: the polynomials' slopes at the
    collocation points (rows ``(k, j, state)``) and ``next start - end`` of each
    element (rows ``(k, state)``; for a free head the last element's next
    start, the rotated first one, is left out)."""
    import scipy.sparse as sp

    d = scheme.degree
    eye, elems = sp.identity(nr), sp.identity(K)
    C, D = np.asarray(scheme.C), np.asarray(scheme.D)
    # columns: K element starts (nr each), then K x d collocation points
    coll_start = sp.kron(elems, sp.kron(C[0:1, 1:].T, eye))
    coll_points = sp.kron(elems, sp.kron(C[1:, 1:].T, eye))
    shift = sp.diags(np.ones(K - 1), 1, shape=(K, K)).tolil()
    if not free:
        shift[K - 1, 0] = 1.0
    cont_start = sp.kron(shift.tocsr() - D[0] * elems, eye)
    cont_points = sp.kron(elems, sp.kron(-D[1:][None, :], eye))
    extra = sp.csr_matrix((nr * K * d, n - nr * K * (d + 1)))
    L_coll = sp.hstack([coll_start, coll_points, extra]).tocoo()
    L_cont = sp.hstack([cont_start, cont_points, extra[: nr * K]]).tocoo()

    def dm(m):
        return ca.DM.triplet(m.row.tolist(), m.col.tolist(), ca.DM(m.data), *m.shape)

    return dm(L_coll), dm(L_cont)


class ChainOrbitProblem:
    """The compiled collocation system of a chain swimmer's stroke.

    The unknowns are the reduced states at the element starts (``n x K``),
    at the collocation points (``n x K d``) and, for a free head, the
    heading change per stroke ``Delta``; the gait vector is a parameter.
    The compiled system (residual, Jacobian, Newton and IPOPT solvers) takes
    the gait and the physical parameters (``model.parameters``) as inputs
    and is shared by every model of the same structure on the same mesh
    (``chain_orbit_problem``); this object binds it to one model's
    numbers.

    Parameters
    ----------
    model : ChainModel
        The swimmer.
    elements : int
        Finite elements ``K`` per stroke.
    scheme : CollocationScheme
        The collocation nodes (``d = scheme.degree`` per element).
    core : optional
        A compiled system of the model's structure on this mesh to bind (a
        new one is compiled when omitted).

    See Also
    --------
    nhswim.steady.chain_orbit : Builds (and caches) it and solves it.
    nhswim.steady.ChainOrbit : A solution (its ``problem``).
    nhswim.steady.CollocationScheme : The nodes and matrices it uses.

    Examples
    --------
    The slot car as a chain: its reduced state is the heading and the
    speed (the position drops out), so 8 elements of degree 3 have
    ``2 x 8 x (1 + 3) = 64`` unknowns; the first collocation time is the
    first Gauss--Legendre node over ``K``. A solved orbit's unknowns make
    the residual vanish.

    >>> import numpy as np
    >>> from nhswim import Params
    >>> from nhswim.model import ChainModel, slot_car_spec
    >>> from nhswim.steady import ChainOrbitProblem, CollocationScheme, chain_orbit
    >>> model = ChainModel(slot_car_spec(Params.table1()))
    >>> prob = ChainOrbitProblem(model, 8, CollocationScheme(3))
    >>> prob.names, prob.n, prob.free
    (('theta', 'x_dot'), 64, False)
    >>> print(f"{prob.nodes()[0, 0] * 8:.6f} {0.5 - np.sqrt(15) / 10:.6f}")
    0.112702 0.112702
    >>> orbit = chain_orbit(model, elements=8, degree=3, warm_periods=5)
    >>> bool(np.max(np.abs(np.asarray(prob.residual(orbit.w, model.gait)))) < 1e-10)
    True
    """

    def __init__(
        self,
        model: ChainModel,
        elements: int,
        scheme: CollocationScheme,
        core: ChainCollocation | None = None,
    ):
        self.model = model
        self.core = ChainCollocation(model, elements, scheme) if core is None else core
        self.parameters = np.asarray(model.parameters, float)
        c = self.core
        self.elements, self.scheme, self.keep, self.names = c.elements, c.scheme, c.keep, c.names
        self.free, self.nr, self.n, self.weights = c.free, c.nr, c.n, c.weights
        self.world_x = c.world_x
        self.i_theta, self.i_vel = c.i_theta, c.i_vel
        self.w = c.w
        self._p = ca.DM(self.parameters)

    def pvec(self, gait) -> np.ndarray:
        """The compiled system's parameter vector: ``gait``, then ``model.parameters``."""
        return np.concatenate([np.asarray(gait, float).ravel(), self.parameters])

    def residual(self, w, gait):
        """The collocation residual at unknowns ``w`` and ``gait`` (numbers or CasADi)."""
        return self.core.residual_function(w, gait, self._p)

    def jacobian(self, w, gait):
        """The residual's Jacobian in ``w``."""
        return self.core.jacobian_function(w, gait, self._p)

    def F(self, zr, t, gait):
        """The reduced state's rate at ``(zr, t)``."""
        return self.core.F(zr, t, gait, self._p)

    def head_velocity(self, zr, t, gait):
        """The head's world velocity at ``(zr, t)``, m/s."""
        return self.core.head_velocity(zr, t, gait, self._p)

    def solver(self, kind: str, options: dict | None = None):
        """IPOPT or Newton solver of the square system (shared by the structure,
        cached); its parameter is :meth:`pvec`."""
        return self.core.solver(kind, options)

    def unpack(self, w):
        """Element-start states ``(n, K)``, collocation states ``(n, K, d)``, ``Delta``."""
        return self.core.unpack(w)

    def nodes(self):
        """Scaled times of the collocation points, ``(K, d)``."""
        return self.core.nodes()

    def guess_from(self, frame: pd.DataFrame, T: float) -> np.ndarray:
        """Unknowns interpolated from one stroke of a simulated chain's frame.

        The frame is a :func:`~nhswim.integrate.simulate_chain` result's (or
        has its ``t`` and state columns).
        """
        return self.core.guess_from(frame, T)

    def monodromy(self, w, gait) -> np.ndarray:
        """Jacobian of the stroke map of the reduced state from the collocation equations."""
        K, d, nr = self.elements, self.scheme.degree, self.nr
        Jm = self.jacobian(w, gait).sparse().toarray()
        M = np.eye(nr)
        D = self.scheme.D
        for k in range(K):
            rows = k * nr * (d + 1) + np.arange(nr * d)
            cx = nr * k + np.arange(nr)
            cc = nr * K + nr * d * k + np.arange(nr * d)
            dC = -np.linalg.solve(Jm[np.ix_(rows, cc)], Jm[np.ix_(rows, cx)]).reshape(d, nr, nr)
            phi = D[0] * np.eye(nr) + np.einsum("j,jab->ab", D[1:], dC)
            M = phi @ M
        return M


class ChainCollocation:
    """The compiled collocation system of one chain structure and mesh.

    Functions of the unknowns ``w``, the gait vector and the physical
    parameter vector; :class:`ChainOrbitProblem` binds one model's numbers.
    Built from any model of the structure.
    """

    def __init__(self, model: ChainModel, elements: int, scheme: CollocationScheme):
        self.elements = K = int(elements)
        self.scheme = scheme
        d = scheme.degree
        names = model.state_names
        self.keep = [i for i, n in enumerate(names) if n not in ("x", "y")]
        self.names = tuple(names[i] for i in self.keep)
        self.free = model.head == "free"
        self.world_x = world_x_on_free_head(model)  # then Delta = 0, the heading free
        nr = self.nr = len(self.keep)
        c = model._compiled
        z, rate, t, g, par = c.z, c.rate, c.t, c.g, c.p
        pos = [model.index(n) for n in ("x", "y") if n in names]
        if ca.depends_on(rate, z[pos]):  # pragma: no cover - translation invariance
            raise RuntimeError("the equations depend on the position")
        zr = SX.sym("zr", nr)
        full = SX.zeros(len(names))
        full[self.keep] = zr
        rate_r = ca.substitute(rate[self.keep], z, full)
        self.F = ca.Function("f", [zr, t, g, par], [rate_r])
        crates = ca.substitute(c.outputs["coordinate_rates"], z, full)
        vel = crates[[model.free_names.index(n) for n in ("x", "y") if n in model.free_names]]
        self.head_velocity = ca.Function("vel", [zr, t, g, par], [vel])
        self.i_theta = self.names.index("theta")
        self.i_vel = [self.names.index(n) if n in self.names else -1 for n in ("x_dot", "y_dot")]
        # the residual as an MX graph: one mapped call of the point function
        # at every collocation point, the polynomials' slopes and ends as
        # constant sparse matrices (cheap to build and to differentiate)
        ng, npar = g.shape[0], par.shape[0]
        n = nr * K * (d + 1) + (1 if self.free else 0)
        W = ca.MX.sym("w", n)
        Pv = ca.MX.sym("p", ng + npar)
        G, P = Pv[:ng], Pv[ng:]
        T = 2 * math.pi / G[0]
        L_coll, L_cont = _collocation_matrices(scheme, K, nr, n, self.free)
        times = ((np.arange(K)[:, None] + scheme.tau[None, 1:]) / K).reshape(1, K * d)
        Xc = ca.reshape(W[nr * K : nr * K * (d + 1)], nr, K * d)
        rates = self.F.map(K * d)(Xc, ca.DM(times) * T, G, P)
        coll = ca.mtimes(L_coll, W) - (T / K) * ca.vec(rates)
        cont = ca.mtimes(L_cont, W)
        if self.free:
            x0 = W[:nr]
            cont = cont + ca.vertcat(ca.MX.zeros(nr * (K - 1)), self._act(x0, W[n - 1], G, P))
        order = np.concatenate(
            [
                np.concatenate(
                    [k * nr * d + np.arange(nr * d), nr * K * d + k * nr + np.arange(nr)]
                )
                for k in range(K)
            ]
        )
        res = ca.vertcat(coll, cont)[order.tolist()]
        if self.world_x:
            res = ca.vertcat(res, W[n - 1])  # no turning: Delta = 0, the heading free
        elif self.free:
            res = ca.vertcat(res, W[self.i_theta])  # gauge: heading zero at the stroke's start
        self.w, self.p, self.g = W, Pv, res
        self.n = n
        self.n_gait = ng
        self.residual = ca.Function("chain_orbit_residual_p", [W, Pv], [res])
        jac = ca.Function("chain_orbit_jac_p", [W, Pv], [ca.jacobian(res, W)])
        w3, g3, p3 = ca.MX.sym("w", n), ca.MX.sym("gait", ng), ca.MX.sym("par", npar)
        self.residual_function = ca.Function(
            "chain_orbit_residual", [w3, g3, p3], [self.residual(w3, ca.vertcat(g3, p3))]
        )
        self.jacobian_function = ca.Function(
            "chain_orbit_jac", [w3, g3, p3], [jac(w3, ca.vertcat(g3, p3))]
        )
        self._solvers: dict = {}
        #: pseudo-arclength correctors by continued entry of ``p`` (see _chain_arclength)
        self.arclength: dict = {}
        self.weights = _point_weights(scheme)

    def _act(self, z0, delta, g, par):
        """The rotated start state ``g_Delta z0`` (heading shifted, head velocity turned)."""
        out = [z0[i] for i in range(self.nr)]
        out[self.i_theta] = z0[self.i_theta] + delta
        if any(i >= 0 for i in self.i_vel):
            v = self.head_velocity(z0, 0.0, g, par)
            c, s = ca.cos(delta), ca.sin(delta)
            rot = [c * v[0] - s * v[1], s * v[0] + c * v[1]]
            for comp, i in enumerate(self.i_vel):
                if i >= 0:
                    out[i] = rot[comp]
        return ca.vertcat(*out)

    def solver(self, kind: str, options: dict | None = None):
        """IPOPT or Newton solver of the square system in ``w`` with parameter ``p``
        (the gait, then the physical parameters), cached."""
        key = (kind, tuple(sorted((options or {}).items())))
        if key not in self._solvers:
            self._solvers[key] = square_system_solver(
                "chain_orbit", kind, options, self.w, self.p, self.g, lambda: self.residual
            )
        return self._solvers[key]

    def unpack(self, w):
        """Element-start states ``(n, K)``, collocation states ``(n, K, d)``, ``Delta``."""
        K, d, nr = self.elements, self.scheme.degree, self.nr
        w = np.asarray(w, float).ravel()
        X0 = w[: nr * K].reshape(K, nr).T
        Xc = w[nr * K : nr * K * (d + 1)].reshape(K * d, nr).T.reshape(nr, K, d)
        delta = float(w[-1]) if self.free else 0.0
        return X0, Xc, delta

    def nodes(self):
        """Scaled times of the collocation points, ``(K, d)``."""
        return (np.arange(self.elements)[:, None] + self.scheme.tau[None, 1:]) / self.elements

    def guess_from(self, frame: pd.DataFrame, T: float) -> np.ndarray:
        """Unknowns interpolated from one stroke of a frame with ``t`` and the state."""
        t = frame["t"].to_numpy() - frame["t"].iloc[0]
        cols = {n: frame[n].to_numpy().copy() for n in self.names}
        delta = []
        if self.world_x:
            delta = [0.0]
        elif self.free:
            th0 = cols["theta"][0]
            c, s = math.cos(th0), math.sin(th0)
            xd, yd = frame["x_dot"].to_numpy(), frame["y_dot"].to_numpy()
            rot = {"x_dot": c * xd + s * yd, "y_dot": -s * xd + c * yd}
            cols.update({k: v for k, v in rot.items() if k in cols})
            cols["theta"] = cols["theta"] - th0
            delta = [cols["theta"][-1]]
        K = self.elements
        out = []
        for times in (np.arange(K) / K, self.nodes().ravel()):
            out.append(
                np.column_stack([np.interp(times * T, t, cols[n]) for n in self.names]).ravel()
            )
        return np.concatenate(out + [np.array(delta)])


_PROBLEMS: dict = {}


def chain_orbit_problem(
    model: ChainModel, elements: int = 40, degree: int = 4, scheme: str = "legendre"
) -> ChainOrbitProblem:
    """The :class:`ChainOrbitProblem` of a model on a mesh, on the shared compiled system.

    The compiled system is keyed by the model's structure (its shared
    equations, :func:`~nhswim.model.shared_chain_equations`) and the mesh:
    a model of new numbers but a known structure compiles nothing. The
    problem bound to the model is cached on the model.
    """
    col = CollocationScheme(int(degree), scheme)
    views = model.__dict__.setdefault("_problems", {})
    prob = views.get((int(elements), col))
    if prob is not None:
        return prob
    c = model._compiled
    key = (id(c), int(elements), col)
    entry = _PROBLEMS.get(key)
    if entry is None or entry[0] is not c:
        entry = (c, ChainCollocation(model, int(elements), col))
        if len(_PROBLEMS) > 32:
            _PROBLEMS.clear()
        _PROBLEMS[key] = entry
    prob = views[(int(elements), col)] = ChainOrbitProblem(model, int(elements), col, entry[1])
    return prob


@dataclass
class ChainOrbit:
    """A steady stroke of a chain swimmer.

    Attributes
    ----------
    gait : numpy.ndarray
        The gait vector of the orbit.
    mean_velocity : numpy.ndarray
        Displacement of the head over the stroke per period, in the frame
        of the stroke's start (heading zero), m/s.
    mean_speed : float
        Its magnitude, m/s.
    heading_change : float
        ``Delta``, rad per stroke (zero for a slot head, and for a free head
        with a drag along the world x axis, whose stroke is periodic, its
        start heading an unknown and its velocity in the world frame).
    turning_rate : float
        ``Delta / T``, rad/s.
    efficiency : Efficiency
        Power, thrust, Froude efficiency, cost of transport, fin forces.
    floquet_multipliers : numpy.ndarray
        Of the reduced stroke map (the trivial rotation multiplier removed
        where the equations are rotation invariant).
    stable : bool
    residual : float
        Largest residual of the collocation equations at the returned
        unknowns (whichever solver finished).
    status : str
        ``"converged"`` (the same word for every solver).
    iterations : int
    solve_time : float
        Wall time of the solver call, s.
    solver : str
        The solver that converged: ``"newton"`` or ``"ipopt"``.

    See Also
    --------
    nhswim.steady.chain_orbit : The solve that returns it.
    nhswim.steady.ChainOrbitProblem : Its collocation system (``problem``).
    nhswim.integrate.ChainSimulationResult : The same stroke at the end of a run.
    nhswim.PeriodicOrbit : The slot car's counterpart.

    Examples
    --------
    The steady stroke of the slot car as a chain: a slot head does not
    turn, the actuation's mean power is dissipated by the drag, and the
    period is ``2 pi / omega``.

    >>> from nhswim import Params
    >>> from nhswim.model import ChainModel, slot_car_spec
    >>> from nhswim.steady import chain_orbit
    >>> orbit = chain_orbit(
    ...     ChainModel(slot_car_spec(Params.table1())), elements=8, degree=3, warm_periods=5
    ... )
    >>> orbit.heading_change, orbit.period  # rad, s
    (0.0, 1.0)
    >>> eff = orbit.efficiency
    >>> print(f"{eff.mean_input_power:.6f} {-eff.mean_drag_power:.6f}")  # W
    0.243191 0.243191
    >>> orbit.stable, orbit.summary()["U_s"] == orbit.mean_speed
    (True, True)
    """

    problem: ChainOrbitProblem = field(repr=False)
    w: np.ndarray = field(repr=False)
    gait: np.ndarray
    mean_velocity: np.ndarray
    mean_speed: float
    heading_change: float
    turning_rate: float
    efficiency: Efficiency
    floquet_multipliers: np.ndarray
    stable: bool
    residual: float
    status: str
    iterations: int
    solve_time: float
    solver: str = "newton"

    @property
    def period(self) -> float:
        """Stroke period, s."""
        return 2 * math.pi / float(self.gait[0])

    @property
    def U_s(self) -> float:
        """Mean speed (the slot car's name), m/s."""
        return self.mean_speed

    def sample(self, n: int = 256) -> pd.DataFrame:
        """The orbit at ``n`` regular times of one stroke (``t = 0`` included, the end
        excluded), from its collocation polynomials: ``t`` and the reduced state."""
        prob = self.problem
        K = prob.elements
        X0, Xc, _ = prob.unpack(self.w)
        s = np.arange(int(n)) / int(n)
        k = np.minimum((s * K).astype(int), K - 1)
        basis = prob.scheme.basis_at(s * K - k)  # (n, d + 1)
        nodes = np.concatenate([X0[:, :, None], Xc], axis=2)[:, k, :]  # (nr, n, d + 1)
        values = np.einsum("nr,inr->in", basis, nodes)
        data = {"t": s * self.period}
        data.update({name: values[i] for i, name in enumerate(prob.names)})
        return pd.DataFrame(data)

    def nodes(self) -> pd.DataFrame:
        """The orbit at its collocation points: ``t`` and the reduced state."""
        X0, Xc, _ = self.problem.unpack(self.w)
        s = self.problem.nodes().ravel()
        data = {"t": s * self.period}
        data.update({n: Xc[i].ravel() for i, n in enumerate(self.problem.names)})
        return pd.DataFrame(data)

    def summary(self) -> dict:
        """JSON-friendly summary."""
        out: dict[str, Any] = {
            **motion_summary(self.problem.model, self),
            "stable": bool(self.stable),
            "floquet_abs_max": float(np.max(np.abs(self.floquet_multipliers)))
            if self.floquet_multipliers.size
            else None,
            "residual": self.residual,
            "status": self.status,
            "iterations": self.iterations,
            "elements": self.problem.elements,
            "degree": self.problem.scheme.degree,
        }
        out.update(self.efficiency.as_dict())
        return out


def motion_summary(m, result) -> dict[str, Any]:
    """The swimmer and the mean motion of a chain's steady stroke, as summaries report them.

    ``result`` has ``gait``, ``mean_speed``, ``mean_velocity``,
    ``heading_change`` and ``turning_rate`` (an orbit or a harmonic balance).
    """
    return {
        "swimmer": m.spec.name,
        "head": m.head,
        "model": m.kind,
        "gait": dict(zip(m.gait_names, map(float, result.gait), strict=True)),
        "mean_speed": result.mean_speed,
        "U_s": result.mean_speed,
        "mean_velocity": [float(v) for v in result.mean_velocity],
        "heading_change": result.heading_change,
        "turning_rate": result.turning_rate,
        "turning_per_stroke": result.heading_change,
    }


def make_chain_orbit(prob, w, g, status="", iters=0, elapsed=0.0, residual=math.nan) -> ChainOrbit:
    """The :class:`ChainOrbit` of a converged unknown vector (efficiency, drift, Floquet)."""
    model = prob.model
    X0, Xc, delta = prob.unpack(w)
    T = 2 * math.pi / g[0]
    s = prob.nodes().ravel()
    Zr = Xc.reshape(prob.nr, -1)
    Z = np.zeros((len(model.state_names), s.size))
    Z[prob.keep] = Zr
    out = model.outputs(Z, s * T, g)
    wts = np.tile(prob.weights / prob.elements, prob.elements)
    names = model.free_names
    vel = np.array([out["coordinate_rates"][names.index(n)] for n in ("x", "y") if n in names])
    mean_vel = vel @ wts
    if vel.shape[0] == 1:
        mean_vel = np.array([mean_vel[0], 0.0])
    speed = float(np.hypot(*mean_vel))
    thrust = out["thrust"][0]
    if prob.free and speed > 0:
        d = mean_vel / speed
        ff = out["fin_force"]
        thrust = sum(ff[2 * i] * d[0] + ff[2 * i + 1] * d[1] for i in range(len(model.fin_names)))
    eff = stroke_efficiency(
        wts,
        speed=speed if prob.free else float(mean_vel[0]),
        thrust=thrust,
        power_in=out["power_in"][0],
        drag_power=out["P_drag"][0],
        fin_forces=out["lambda"],
        torques=out["torque"],
    )
    mult = _multipliers(prob, w, g, delta, X0[:, 0])
    return ChainOrbit(
        problem=prob,
        w=w,
        gait=np.asarray(g, float),
        mean_velocity=mean_vel,
        mean_speed=speed if prob.free else float(mean_vel[0]),
        heading_change=float(delta),
        turning_rate=float(delta / T),
        efficiency=eff,
        floquet_multipliers=mult,
        stable=bool(np.all(np.abs(mult) < 1.0)),
        residual=residual,
        status=status,
        iterations=iters,
        solve_time=elapsed,
    )


def _multipliers(prob: ChainOrbitProblem, w, g, delta: float, z0) -> np.ndarray:
    M = prob.monodromy(w, g)
    if not prob.free or prob.world_x:  # a periodic orbit: no rotation to factor out
        return np.linalg.eigvals(M)
    nr = prob.nr
    # the stroke map followed by the inverse rotation, linearised
    A = np.eye(nr)
    it = prob.i_theta
    iv = [i for i in prob.i_vel if i >= 0]
    if len(iv) == 2:
        c, s = math.cos(delta), math.sin(delta)
        A[np.ix_(iv, iv)] = [[c, s], [-s, c]]
    P = A @ M
    # the rotation's direction at z0: heading +1, head velocity turned
    xi = np.zeros(nr)
    xi[it] = 1.0
    if len(iv) == 2:
        xi[iv[0]], xi[iv[1]] = -z0[iv[1]], z0[iv[0]]
    B = np.eye(nr)
    B[:, it] = xi
    Pb = np.linalg.solve(B, P @ B)
    keep = [i for i in range(nr) if i != it]
    return np.linalg.eigvals(Pb[np.ix_(keep, keep)])
