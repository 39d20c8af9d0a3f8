"""The chain swimmer's equations, derived by :class:`~nhswim.Mechanism`.

Coordinates: the head's centre ``x`` (and ``y`` for a free head), its
heading ``theta``, and the joint angles ``phi1 .. phi{N-1}``; the driven
joints' angles are *driven* coordinates of the mechanism, the passive ones
free. Link ``k`` has the absolute angle ``psi_k = theta + phi1 + ... + phik``
and its centre is

.. math:: G_0 = (x, y), \\quad G_k = G_{k-1} - l_{k-1} e(\\psi_{k-1}) - l_k e(\\psi_k),

with ``l_k`` the half lengths and ``e(psi) = (cos psi, sin psi)``. Each fin
adds the no-side-slip constraint of its point, relaxed with a multiplier
(the fin's normal force); springs enter the potential energy; dampers and
drag laws are applied loads. One velocity per fin is *dependent* (fixed by
the constraints); :func:`chain_equations` picks those coordinates so that
the constraint block stays regular over every heading and a wide range of
shapes.
"""

from __future__ import annotations

import functools
import itertools
from collections.abc import Sequence
from dataclasses import dataclass

import casadi as ca
import numpy as np

from nhswim.model._chain_spec import ChainSpec, LinkDrag
from nhswim.model._drag import drag_force
from nhswim.model._mechanics import ConstrainedEquations, Load, Mechanism, RigidBody
from nhswim.model._truncation import truncate

__all__ = ["ChainEquations", "chain_equations"]

SX = ca.SX


def _e(angle):
    return ca.vertcat(ca.cos(angle), ca.sin(angle))


def _law(u, b: float, exponent: float):
    """``b |u|^exponent sign(u)`` with exact derivatives at ``u = 0``."""
    if b == 0:
        return SX(0)
    if exponent == 1.5:
        return drag_force(u, b)
    if exponent == 1:
        return b * u
    return b * u * ca.fabs(u)


@dataclass(frozen=True)
class ChainEquations:
    """The solved equations of a chain swimmer, as CasADi expressions.

    Attributes
    ----------
    spec : ChainSpec
        The swimmer.
    mechanism : Mechanism
        Coordinates and symbols (free: ``x``, ``y``, ``theta``, passive
        joints; driven: the driven joints).
    equations : ConstrainedEquations
        The builder's output.
    state : casadi.SX
        The state ``(q_free, u)``: free coordinates, then the independent
        velocities.
    state_names : tuple of str
        Names of the state entries (velocities as ``<coordinate>_dot``).
    driven : casadi.SX
        Driven angles, their rates and accelerations, stacked (inputs).
    expressions : dict of str to casadi.SX
        ``rate`` (time derivative of the state), ``lambda`` (fin normal
        forces, N), ``torque`` (driven-joint torques, N m), ``thrust`` (fin
        forces along the slot for a slot head, along the head's axis for a
        free head, N), ``power_in`` (actuation power, W), ``T``, ``V``, ``h``
        (energies, J), ``P_applied`` (power of dampers and drag, W),
        ``P_drag`` (power of the drag laws, W), ``coordinate_rates`` (rates of
        every free coordinate), ``fin_force`` (each fin's force, x and y, N).
    order : int or None
        Truncation order (``None``: full equations).

    See Also
    --------
    nhswim.model.chain_equations : Derives them.
    nhswim.model.ChainModel : Compiles them into functions of state, time and gait.
    nhswim.model.ConstrainedEquations : The builder's output inside.
    nhswim.SlotCarEquations : The two-body slot car's own equations.

    Examples
    --------
    The slot car as a chain: with the head at rest and the tail swinging
    through ``phi1 = 0`` at ``phi1_dot``, the fin turns the head at
    ``-l2 phi1_dot / (l1 + l2)``, a third of ``phi1_dot`` here (``l2 =
    0.1665 m``, ``l1 + l2 = 0.5 m``):

    >>> import casadi as ca
    >>> from nhswim import Params
    >>> from nhswim.model import chain_equations, slot_car_spec
    >>> eqs = chain_equations(slot_car_spec(Params.table1()))
    >>> eqs.state_names, eqs.driven_names, eqs.fin_names
    (('x', 'theta', 'x_dot'), ('phi1',), ('fin',))
    >>> rates = ca.Function("rates", [eqs.state, eqs.driven], [eqs.expressions["rate"]])
    >>> theta_dot = float(rates([0, 0, 0], [0, 1.0, 0])[1])  # phi1 = 0, phi1_dot = 1 rad/s
    >>> round(theta_dot, 6)
    -0.333
    >>> eqs.truncated(3).order
    3
    """

    spec: ChainSpec
    mechanism: Mechanism
    equations: ConstrainedEquations
    state: SX
    state_names: tuple[str, ...]
    driven: SX
    expressions: dict
    order: int | None = None

    @property
    def fin_names(self) -> tuple[str, ...]:
        """Fin labels, in order."""
        return tuple(f.name for f in self.spec.fins)

    @property
    def driven_names(self) -> tuple[str, ...]:
        """Names of the driven joint angles."""
        return self.mechanism.driven_names

    def truncated(self, order: int = 3) -> ChainEquations:
        """Taylor truncation in the heading, joint angles and their rates.

        Only for a slot head (a free head's heading is not small). The
        small variables are ``theta``, every joint angle, every joint rate
        and every driven joint's acceleration, as for the slot car.
        """
        if self.spec.head != "slot":
            raise ValueError("model: the cubic truncation needs head = 'slot' (a free head turns)")
        if self.order is not None:
            raise ValueError("truncated: these equations are already truncated")
        m = self.mechanism
        small = [m["theta"]] + [m[n] for n in m.names if n.startswith("phi")]
        small += [m.rate(n) for n in m.names if n.startswith("phi")]
        small += [m.qddot[m.index(n)] for n in m.driven_names]
        keep = (
            "rate",
            "lambda",
            "torque",
            "thrust",
            "power_in",
            "T",
            "V",
            "h",
            "P_applied",
            "P_drag",
            "coordinate_rates",
            "fin_force",
        )
        exprs = {k: truncate(self.expressions[k], small, order) for k in keep}
        return ChainEquations(
            self.spec,
            m,
            self.equations,
            self.state,
            self.state_names,
            self.driven,
            exprs,
            int(order),
        )


def _geometry(spec: ChainSpec, mech: Mechanism):
    """Absolute angles and centres of the links."""
    x = mech["x"]
    y = mech["y"] if spec.head == "free" else SX(0)
    psi = [mech["theta"]]
    for k in range(1, len(spec.links)):
        psi.append(psi[-1] + mech[f"phi{k}"])
    half = [li.length / 2 for li in spec.links]
    centres = [ca.vertcat(x, y)]
    for k in range(1, len(spec.links)):
        centres.append(centres[-1] - half[k - 1] * _e(psi[k - 1]) - half[k] * _e(psi[k]))
    return psi, centres


def _drag_loads(mech: Mechanism, d: LinkDrag, psi, centres) -> tuple[list[Load], SX]:
    """The loads of one drag law and their power."""
    G, ang = centres[d.link], psi[d.link]
    vel = mech.time_derivative(G)
    loads: list[Load] = []
    if d.direction == "x":
        force = ca.vertcat(-_law(vel[0], d.coefficient, d.exponent), 0)
    else:
        e = _e(ang)
        nrm = ca.vertcat(-ca.sin(ang), ca.cos(ang))
        force = -_law(ca.dot(vel, e), d.coefficient, d.exponent) * e
        if d.normal:
            force = force - d.normal * ca.dot(vel, nrm) * nrm
    power = ca.dot(force, vel)
    moment = SX(0)
    if d.rotational:
        omega = mech.time_derivative(ang)
        moment = -d.rotational * omega
        power = power + moment * omega
    loads.append(Load(G, force, moment, ang))
    return loads, power


def _choose_dependent(spec: ChainSpec, mech: Mechanism, rates: SX) -> tuple[str, ...]:
    """Dependent coordinates whose constraint block is regular.

    Candidates in order of preference: ``theta``, the passive joints, ``y``,
    ``x``. The first set whose block's determinant keeps at least 1e-3 of
    its largest magnitude over headings around the circle (within 0.6 rad
    of the slot for a slot head) and shapes with joint angles up to 0.6 rad
    is taken.
    """
    p = len(spec.fins)
    free = mech.free_names
    order = (
        ["theta"] + [n for n in free if n.startswith("phi")] + [n for n in ("y", "x") if n in free]
    )
    A = ca.jacobian(rates, mech.qdot)
    Af = ca.Function("A", [mech.q], [A])
    rng = np.random.default_rng(11)
    nq = mech.q.shape[0]
    pts = []
    headings = np.linspace(-np.pi, np.pi, 13)[:-1] if spec.head == "free" else [-0.6, 0.0, 0.6]
    for heading in headings:
        for _ in range(3):
            q = rng.uniform(-0.6, 0.6, nq)
            q[mech.index("theta")] = heading
            pts.append(np.asarray(Af(q)))
    pts.append(np.asarray(Af(np.zeros(nq))))
    best, best_ratio = None, -1.0
    for combo in itertools.combinations(order, p):
        cols = [mech.index(n) for n in combo]
        dets = np.array([abs(np.linalg.det(a[:, cols])) for a in pts])
        scale = dets.max()
        if scale <= 1e-12:
            continue
        ratio = dets.min() / scale
        if ratio >= 1e-3:
            return combo
        if ratio > best_ratio:
            best, best_ratio = combo, ratio
    hint = f" (the least singular choice is {best})" if best else ""
    raise ValueError(
        f"fins: no choice of {p} dependent coordinates among {tuple(order)} keeps the fin "
        f"constraints regular over all headings{hint}; give ChainSpec.dependent explicitly "
        "or move the fins (with world-frame head velocities, a free head can carry one more "
        "fin than it has passive joints)"
    )


@functools.lru_cache(maxsize=32)
def chain_equations(spec: ChainSpec) -> ChainEquations:
    """Derive the equations of a chain swimmer (numbers in, symbols for the state).

    Parameters
    ----------
    spec : ChainSpec
        The swimmer (masses, lengths, springs and drag coefficients enter as
        numbers; the driven joints' waveforms are inputs).

    Returns
    -------
    ChainEquations
        Cached per spec.

    Raises
    ------
    ValueError
        When the fins leave no degree of freedom, a slot head is massless,
        or no choice of dependent coordinates keeps the fin constraints
        regular.

    See Also
    --------
    nhswim.model.ChainEquations : What it returns.
    nhswim.model.ChainModel : The numeric model built on it.
    nhswim.model.ChainSpec : Its input.
    nhswim.slot_car_equations : The same for the two-body slot car, symbolic
        in the parameters.

    Examples
    --------
    The Chaplygin sleigh (2 kg, ``J = 0.3 kg m^2``, knife edge 0.3 m
    behind the centre) moving at ``(1, 0.5) m/s`` with heading 0 must
    turn at ``0.5 / 0.3 rad/s``; its kinetic energy is then
    ``m |v|^2 / 2 + J thetadot^2 / 2 = 1.25 + 0.416667 J``:

    >>> import casadi as ca
    >>> from nhswim.model import chain_equations, load_swimmer
    >>> eqs = chain_equations(load_swimmer("sleigh"))
    >>> eqs.state_names, eqs.equations.dependent
    (('x', 'y', 'theta', 'x_dot', 'y_dot'), ('theta',))
    >>> energy = ca.Function("T", [eqs.state], [eqs.expressions["T"]])
    >>> round(float(energy([0, 0, 0, 1.0, 0.5])), 6)
    1.666667
    """
    n = len(spec.links)
    free = ["x"] + (["y"] if spec.head == "free" else []) + ["theta"]
    free += [f"phi{k}" for k in range(1, n) if not spec.joints[k - 1].driven]
    driven = [f"phi{k}" for k in range(1, n) if spec.joints[k - 1].driven]
    if len(spec.fins) >= len(free):
        raise ValueError(
            f"fins: {len(spec.fins)} fin(s) on {len(free)} free coordinate(s) {tuple(free)} leave "
            "no degree of freedom; use fewer fins, passive joints or a free head"
        )
    mech = Mechanism(free, driven)
    psi, centres = _geometry(spec, mech)
    bodies = [
        RigidBody(li.name or f"link{k}", li.mass, li.inertia, centres[k], psi[k])
        for k, li in enumerate(spec.links)
    ]
    if spec.head == "slot" and spec.links[0].mass <= 0:
        raise ValueError("links[0].mass: a slot head needs a mass > 0")
    fins, normals = [], []
    for f in spec.fins:
        ang = psi[f.link]
        point = centres[f.link] + f.offset * _e(ang)
        fins.append(mech.knife_edge(f.name, point, ang))
        normals.append(ca.vertcat(ca.sin(ang), -ca.cos(ang)))
    rates = ca.vertcat(*[c.rate for c in fins])
    dependent = (
        tuple(spec.dependent)
        if spec.dependent is not None
        else _choose_dependent(spec, mech, rates)
    )
    potential = SX(0)
    loads: list[Load] = []
    for k in range(1, n):
        j = spec.joints[k - 1]
        if j.driven:
            continue
        phi = mech[f"phi{k}"]
        potential += 0.5 * j.stiffness * (phi - j.rest_angle) ** 2
        if j.damping:
            torque = -j.damping * mech.rate(f"phi{k}")
            zero = SX.zeros(2, 1)
            loads += [
                Load(centres[k], zero, torque, psi[k]),
                Load(centres[k - 1], zero, -torque, psi[k - 1]),
            ]
    P_drag = SX(0)
    for d in spec.drags:
        more, power = _drag_loads(mech, d, psi, centres)
        loads += more
        P_drag += power
    eq = mech.derive(
        bodies, constraints=fins, dependent=dependent, loads=loads, potential=potential
    )
    return _assemble(spec, mech, eq, normals, P_drag)


def _assemble(spec, mech, eq, normals, P_drag) -> ChainEquations:
    nf = len(mech.free_names)
    ind = [mech.index(nm) for nm in eq.independent]
    state = ca.vertcat(mech.q[:nf], mech.qdot[ind])
    names = mech.free_names + tuple(f"{nm}_dot" for nm in eq.independent)
    nd = len(mech.driven_names)
    driven = ca.vertcat(mech.q[nf:], mech.qdot[nf:], mech.qddot[nf:])
    elim = _eliminator(mech, eq)
    lam = eq.multipliers
    direction = ca.vertcat(1, 0) if spec.head == "slot" else _e(mech["theta"])
    fin_force = ca.vertcat(*[lam[i] * normals[i] for i in range(len(normals))])
    thrust = SX(0)
    for i in range(len(normals)):
        thrust += lam[i] * ca.dot(normals[i], direction)
    exprs = {
        "rate": ca.vertcat(eq.coordinate_rates, eq.accelerations),
        "coordinate_rates": eq.coordinate_rates,
        "lambda": lam,
        "torque": eq.actuation if nd else SX.zeros(0, 1),
        "thrust": elim(thrust),
        "fin_force": elim(fin_force),
        "power_in": eq.energy["P_actuation"],
        "T": eq.energy["T"],
        "V": eq.energy["V"],
        "h": eq.energy["h"],
        "P_applied": eq.energy["P_applied"],
        "P_drag": elim(P_drag),
    }
    return ChainEquations(spec, mech, eq, state, names, driven, exprs)


def _eliminator(mech: Mechanism, eq: ConstrainedEquations):
    """Replace the dependent velocities by their solution of the constraints."""
    dep = [mech.index(nm) for nm in eq.dependent]
    if not dep:
        return SX
    sym = mech.qdot[dep]
    sol = eq.coordinate_rates[dep]

    def elim(expr):
        return ca.substitute(SX(expr), sym, sol)

    return elim


def waveform_expressions(spec: ChainSpec, t: SX, gait: SX) -> tuple[list, list, list]:
    """Driven angles, rates and accelerations as expressions of ``t`` and the gait.

    ``gait = (omega, a_1, phase_1, bias_1, a_2, ...)`` over the harmonic
    driven joints, in order.
    """
    omega = gait[0]
    phi, phid, phidd = [], [], []
    h = 0
    for j in spec.joints:
        if not j.driven:
            continue
        if j.waveform is None:
            a, ph, b = gait[1 + 3 * h], gait[2 + 3 * h], gait[3 + 3 * h]
            h += 1
            arg = omega * t + ph
            phi.append(b + a * ca.sin(arg))
            phid.append(a * omega * ca.cos(arg))
            phidd.append(-a * omega**2 * ca.sin(arg))
        else:
            w = SX(j.waveform(t, omega))
            wd = ca.jacobian(w, t)
            phi.append(w)
            phid.append(wd)
            phidd.append(ca.jacobian(wd, t))
    return phi, phid, phidd


def gait_vector(spec: ChainSpec) -> np.ndarray:
    """The gait parameters ``(omega, a_1, phase_1, bias_1, ...)`` of a spec."""
    out = [spec.omega]
    for j in spec.joints:
        if j.harmonic:
            out += [j.amplitude, j.phase, j.bias]
    return np.array(out, float)


def gait_names(spec: ChainSpec) -> tuple[str, ...]:
    """Names of the gait parameters, e.g. ``("omega", "a1", "phase1", "bias1")``."""
    out = ["omega"]
    for k, j in enumerate(spec.joints, start=1):
        if j.harmonic:
            out += [f"a{k}", f"phase{k}", f"bias{k}"]
    return tuple(out)


def expressions_in_time(eqs: ChainEquations, names: Sequence[str], t: SX, gait: SX) -> list[SX]:
    """The named expressions with the driven waveforms substituted."""
    phi, phid, phidd = waveform_expressions(eqs.spec, t, gait)
    if not phi:
        return [SX(eqs.expressions[n]) for n in names]
    new = ca.vertcat(*phi, *phid, *phidd)
    return [ca.substitute(SX(eqs.expressions[n]), eqs.driven, new) for n in names]
