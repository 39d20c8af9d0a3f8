"""Constrained Lagrangian mechanics of planar rigid-body systems, in CasADi.

This module knows nothing about swimmers. A :class:`Mechanism` holds
generalized coordinates, split into *free* ones (whose motion is solved for)
and *driven* ones (imposed functions of time, such as a joint angle), with
their velocity and acceleration symbols. Given

* rigid bodies whose centre and absolute angle are CasADi ``SX`` expressions
  of the coordinates (holonomic constraints are imposed by this
  parametrisation, e.g. a slot ``y1 = 0`` or a pin joint),
* a potential energy and applied loads, and
* constraints linear in the velocities (nonholonomic, e.g. a knife edge),

:meth:`Mechanism.derive` relaxes the velocity constraints with Lagrange
multipliers and solves the multiplier form of Lagrange's equations

.. math::

    \\frac{d}{dt}\\frac{\\partial L}{\\partial \\dot q_k}
    - \\frac{\\partial L}{\\partial q_k} = \\sum_h \\lambda_h a_{hk} + Q_k,

together with the constraints differentiated once, for the accelerations and
the multipliers. The rows of the driven coordinates then give the
generalized actuation forces (joint torques) that impose their motion.

The saddle-point system is solved by block elimination: the constraints fix
the *dependent* velocities and accelerations, the equations projected on the
constraints' null space (Maggi's form) give the independent accelerations,
and the rows of the dependent coordinates give the multipliers. Only a
``p x p`` and a ``dof x dof`` matrix are inverted symbolically, so a
singular mass matrix (massless bodies) is fine as long as the constrained
system is not.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field

import casadi as ca

__all__ = [
    "RigidBody",
    "Load",
    "VelocityConstraint",
    "Mechanism",
    "ConstrainedEquations",
]

SX = ca.SX


@dataclass(frozen=True)
class RigidBody:
    """A planar rigid body.

    Parameters
    ----------
    name : str
        Label.
    mass : float or casadi.SX
        Mass, kg.
    inertia : float or casadi.SX
        Moment of inertia about the centre of mass, kg m^2.
    position : casadi.SX
        Centre of mass ``(x, y)``, m, as an expression of the coordinates.
    angle : casadi.SX
        Absolute angle, rad, as an expression of the coordinates.

    See Also
    --------
    nhswim.Mechanism : Its ``derive`` method takes the bodies.
    nhswim.Load : A force or moment on a body.

    Examples
    --------
    A simple pendulum, a point mass on a massless rod of length
    ``l = 0.5 m`` under gravity: ``theta_ddot = -(g / l) sin(theta)``.

    >>> import math
    >>> import casadi as ca
    >>> from nhswim import Mechanism, RigidBody
    >>> mech = Mechanism(["theta"])
    >>> theta, l, g = mech["theta"], 0.5, 9.81
    >>> bob = RigidBody("bob", 1.0, 0.0, ca.vertcat(l * ca.sin(theta), -l * ca.cos(theta)), theta)
    >>> eq = mech.derive([bob], potential=1.0 * g * bob.position[1])
    >>> acc = ca.Function("acc", [mech.q, mech.qdot], [eq.accelerations])
    >>> round(float(acc(0.3, 0.0)), 6), round(-g / l * math.sin(0.3), 6)
    (-5.798106, -5.798106)
    """

    name: str
    mass: float | SX
    inertia: float | SX
    position: SX
    angle: SX


@dataclass(frozen=True)
class Load:
    """A force and a moment applied to a body.

    Its generalized force follows from virtual work,
    ``Q_k = F . d(point)/dq_k + M d(angle)/dq_k``.

    Parameters
    ----------
    point : casadi.SX
        Point of application ``(x, y)``, m.
    force : casadi.SX
        Force ``(F_x, F_y)``, N, in the inertial frame.
    moment : float or casadi.SX, optional
        Moment, N m (counter-clockwise positive).
    angle : casadi.SX, optional
        Absolute angle of the loaded body (required with a moment).

    See Also
    --------
    nhswim.Mechanism : Its ``derive`` method takes the loads.
    nhswim.RigidBody : The bodies they act on.
    nhswim.model.drag_force : A drag law to use as a force.

    Examples
    --------
    A wheel (``J = 0.5 kg m^2``) on a fixed axle, turned by a vertical
    force ``F = 3 N`` at its rim (radius ``r = 0.2 m``) and a moment
    ``M = 2 N m``: ``alpha_ddot = (F r cos(alpha) + M) / J``.

    >>> import math
    >>> import casadi as ca
    >>> from nhswim import Load, Mechanism, RigidBody
    >>> mech = Mechanism(["alpha"])
    >>> alpha = mech["alpha"]
    >>> wheel = RigidBody("wheel", 1.0, 0.5, ca.vertcat(0, 0), alpha)
    >>> rim = ca.vertcat(0.2 * ca.cos(alpha), 0.2 * ca.sin(alpha))
    >>> push = Load(rim, ca.vertcat(0, 3.0))
    >>> turn = Load(wheel.position, ca.vertcat(0, 0), moment=2.0, angle=alpha)
    >>> eq = mech.derive([wheel], loads=[push, turn])
    >>> acc = ca.Function("acc", [mech.q, mech.qdot], [eq.accelerations])
    >>> round(float(acc(0.5, 0.0)), 6), round((3.0 * 0.2 * math.cos(0.5) + 2.0) / 0.5, 6)
    (5.053099, 5.053099)
    """

    point: SX
    force: SX
    moment: float | SX = 0.0
    angle: SX | None = None


@dataclass(frozen=True)
class VelocityConstraint:
    """A constraint linear in the velocities.

    It reads ``sum_k a_k(q, t) qdot_k + a0(q, t) = 0``.

    Parameters
    ----------
    name : str
        Label; its multiplier is reported under this name.
    rate : casadi.SX
        The left-hand side as an expression of the mechanism's coordinates,
        velocities and time. It must be linear in the velocities.

    See Also
    --------
    nhswim.Mechanism : ``knife_edge`` builds the no-side-slip constraint;
        ``derive`` relaxes the constraints with multipliers.
    nhswim.model.ConstrainedEquations : The multipliers it gets.

    Examples
    --------
    A uniform disk (``m = 1 kg``, ``r = 0.2 m``, ``J = m r^2 / 2``)
    rolling without slipping, ``x_dot - r phi_dot = 0``, pushed at its
    centre by ``F = 3 N``: ``x_ddot = F / (m + J / r^2) = 2 m/s^2``, and
    the multiplier is the friction force at the ground,
    ``m x_ddot - F = -1 N``.

    >>> import casadi as ca
    >>> from nhswim import Load, Mechanism, RigidBody, VelocityConstraint
    >>> mech = Mechanism(["x", "phi"])
    >>> disk = RigidBody("disk", 1.0, 0.5 * 0.2**2, ca.vertcat(mech["x"], 0), -mech["phi"])
    >>> rolling = VelocityConstraint("rolling", mech.rate("x") - 0.2 * mech.rate("phi"))
    >>> eq = mech.derive(
    ...     [disk], constraints=[rolling], dependent=["phi"],
    ...     loads=[Load(disk.position, ca.vertcat(3.0, 0))],
    ... )
    >>> f = ca.Function("f", [mech.q, mech.qdot], [eq.accelerations, eq.multipliers])
    >>> acc, friction = f([0, 0], [0, 0])
    >>> round(float(acc), 6), round(float(friction), 6)
    (2.0, -1.0)
    """

    name: str
    rate: SX


@dataclass(frozen=True)
class ConstrainedEquations:
    """Solved equations of motion, as CasADi expressions.

    Every expression depends on the free coordinates, the independent
    velocities, the driven coordinates with their first and second time
    derivatives, time, and any extra symbols the model used (parameters,
    a drag force). The dependent velocities have been eliminated.

    Attributes
    ----------
    mechanism : Mechanism
        The coordinates and symbols the expressions are written in.
    independent, dependent : tuple of str
        Free coordinates whose velocities are states / fixed by constraints.
    coordinate_rates : casadi.SX
        Time derivatives of the free coordinates (independent velocities and
        the constraint-determined dependent ones), free-coordinate order.
    accelerations : casadi.SX
        Time derivatives of the independent velocities.
    multipliers : casadi.SX
        Lagrange multipliers, one per velocity constraint (the constraint
        forces along the constraints' normals).
    actuation : casadi.SX
        Generalized forces that impose the driven coordinates.
    energy : dict of str to casadi.SX
        ``T`` kinetic and ``V`` potential energy; ``h = p . qdot - L`` the
        energy function; the powers ``P_applied`` (applied loads),
        ``P_actuation`` (actuation), ``P_constraint`` (``-lambda . a0``, zero
        for scleronomic constraints); ``dL_dt`` the explicit time derivative
        of the Lagrangian. Along any motion
        ``dh/dt = P_applied + P_actuation + P_constraint - dL_dt``.
    constraint_names : tuple of str
        Names of the velocity constraints, in the order of
        ``multipliers``.

    See Also
    --------
    nhswim.Mechanism : ``derive`` returns it.
    nhswim.model.ChainEquations : Wraps it for a chain swimmer.

    Examples
    --------
    A knife edge at the centre of a body (a unicycle, ``m = 2 kg``)
    heading ``theta = 0.3 rad``, moving at ``x_dot = 1 m/s`` and turning at
    ``0.5 rad/s``. The constraint fixes ``y_dot = tan(theta) x_dot``; the
    multiplier is the centripetal force ``-m u theta_dot`` with the speed
    ``u = x_dot / cos(theta)``:

    >>> import math
    >>> import casadi as ca
    >>> from nhswim import Mechanism, RigidBody
    >>> mech = Mechanism(["x", "y", "theta"])
    >>> theta = mech["theta"]
    >>> body = RigidBody("unicycle", 2.0, 0.1, ca.vertcat(mech["x"], mech["y"]), theta)
    >>> edge = mech.knife_edge("edge", body.position, theta)
    >>> eq = mech.derive([body], constraints=[edge], dependent=["y"])
    >>> eq.independent, eq.dependent, eq.constraint_names
    (('x', 'theta'), ('y',), ('edge',))
    >>> f = ca.Function("f", [mech.q, mech.qdot], [eq.coordinate_rates, eq.multipliers])
    >>> rates, lam = f([0, 0, 0.3], [1.0, 0, 0.5])
    >>> round(float(rates[1]), 6), round(math.tan(0.3), 6)
    (0.309336, 0.309336)
    >>> round(float(lam), 6), round(-2.0 * 0.5 / math.cos(0.3), 6)
    (-1.046752, -1.046752)
    """

    mechanism: Mechanism
    independent: tuple[str, ...]
    dependent: tuple[str, ...]
    coordinate_rates: SX
    accelerations: SX
    multipliers: SX
    actuation: SX
    energy: dict[str, SX] = field(default_factory=dict)
    constraint_names: tuple[str, ...] = ()


def _solve_small(A: SX, b: SX) -> SX:
    """Symbolic ``A \\ b`` for a small dense system (exact rational form)."""
    n = A.shape[0]
    if n == 1:
        return b / A
    if n <= 4:
        return ca.mtimes(ca.inv_minor(A), b)
    return ca.solve(A, b)


class Mechanism:
    """Generalized coordinates of a planar mechanism and their symbols.

    Parameters
    ----------
    free : sequence of str
        Names of the free coordinates (solved for).
    driven : sequence of str, optional
        Names of the driven coordinates (imposed functions of time).

    Attributes
    ----------
    q, qdot, qddot : casadi.SX
        Column vectors of all coordinates (free first, then driven), their
        velocities and accelerations.
    t : casadi.SX
        Time.

    See Also
    --------
    nhswim.RigidBody, nhswim.Load, nhswim.VelocityConstraint
    nhswim.model.ConstrainedEquations : What ``derive`` returns.
    nhswim.slot_car_equations : The slot car derived with it.
    nhswim.model.chain_equations : Chain swimmers derived with it.

    Examples
    --------
    A unit mass on a slot, pushed by a constant force ``F``:

    >>> import casadi as ca
    >>> m = Mechanism(["x"])
    >>> body = RigidBody("cart", 1.0, 0.0, ca.vertcat(m["x"], 0), ca.SX(0))
    >>> F = ca.SX.sym("F")
    >>> eq = m.derive([body], loads=[Load(body.position, ca.vertcat(F, 0))])
    >>> eq.accelerations
    SX(F)
    """

    def __init__(self, free: Sequence[str], driven: Sequence[str] = ()):
        self.free_names = tuple(free)
        self.driven_names = tuple(driven)
        names = self.names
        if not self.free_names:
            raise ValueError("free: at least one free coordinate is required")
        if len(set(names)) != len(names):
            raise ValueError(f"coordinate names must be unique, got {names}")
        self.q = ca.vertcat(*[SX.sym(n) for n in names])
        self.qdot = ca.vertcat(*[SX.sym(f"{n}_dot") for n in names])
        self.qddot = ca.vertcat(*[SX.sym(f"{n}_ddot") for n in names])
        self.t = SX.sym("t")

    @property
    def names(self) -> tuple[str, ...]:
        """All coordinate names, free first."""
        return self.free_names + self.driven_names

    def __getitem__(self, name: str) -> SX:
        return self.q[self.index(name)]

    def rate(self, name: str) -> SX:
        """Velocity symbol of the named coordinate."""
        return self.qdot[self.index(name)]

    def index(self, name: str) -> int:
        """Position of a coordinate in ``q``."""
        try:
            return self.names.index(name)
        except ValueError:
            raise KeyError(f"unknown coordinate {name!r}; known: {self.names}") from None

    # ----------------------------------------------------------- kinematics
    def time_derivative(self, expr, *, order: int = 1) -> SX:
        """Total time derivative of an expression of ``(q, qdot, t)``.

        First order uses the velocities; the second uses the accelerations.
        """
        expr = SX(expr)
        out = expr
        for _ in range(order):
            out = (
                ca.jtimes(out, self.q, self.qdot)
                + ca.jtimes(out, self.qdot, self.qddot)
                + ca.jacobian(out, self.t)
            )
        return out

    def knife_edge(self, name: str, point: SX, heading: SX) -> VelocityConstraint:
        """The no-side-slip constraint of a fin, a keel or a knife edge.

        The velocity of ``point`` has no component along the normal
        ``n = (sin(heading), -cos(heading))``, so the multiplier of the
        constraint is the force on the body along ``n``.

        Parameters
        ----------
        name : str
            Label of the constraint.
        point : casadi.SX
            Position of the constrained point.
        heading : casadi.SX
            Absolute angle of the direction the point may move along.
        """
        normal = ca.vertcat(ca.sin(heading), -ca.cos(heading))
        return VelocityConstraint(name, ca.dot(normal, self.time_derivative(point)))

    # ------------------------------------------------------------ dynamics
    def derive(
        self,
        bodies: Sequence[RigidBody],
        *,
        constraints: Sequence[VelocityConstraint] = (),
        dependent: Sequence[str] = (),
        loads: Sequence[Load] = (),
        potential=0.0,
    ) -> ConstrainedEquations:
        """Derive and solve the equations of motion.

        Parameters
        ----------
        bodies : sequence of RigidBody
            The bodies.
        constraints : sequence of VelocityConstraint, optional
            Velocity constraints, relaxed with Lagrange multipliers.
        dependent : sequence of str, optional
            Free coordinates whose velocities the constraints determine, one
            per constraint; their block of the constraint matrix must be
            invertible.
        loads : sequence of Load, optional
            Applied (non-conservative) loads.
        potential : float or casadi.SX, optional
            Potential energy ``V(q, t)``, J.

        Returns
        -------
        ConstrainedEquations
        """
        q, qdot, nf = self.q, self.qdot, len(self.free_names)
        dependent = tuple(dependent)
        dep, ind = self._split_free(dependent, len(constraints))
        T = self._kinetic_energy(bodies)
        V = SX(potential)
        L = T - V
        Q = self._generalised_forces(loads)
        # Lagrange's equations, E(q, qdot, qddot, t) = A^T lambda (+ actuation)
        p = ca.gradient(L, qdot)
        E = self.time_derivative(p) - ca.gradient(L, q) - Q
        rates, A, a0 = _constraint_rates(constraints, qdot)
        udot, qdd_sol, lam = self._accelerations(E, rates, A, dep, ind)
        if nf < q.shape[0]:
            E_d = ca.substitute(E[nf:], self.qddot[:nf], qdd_sol)
            actuation = E_d - ca.mtimes(A[:, nf:].T, lam) if dep else E_d
        else:
            actuation = SX.zeros(0, 1)
        elim, rates_f = self._eliminate_dependent(A, a0, dep, ind)
        energy = {
            "T": T,
            "V": V,
            "h": ca.dot(p, qdot) - L,
            "P_applied": ca.dot(Q, qdot),
            "P_actuation": ca.dot(actuation, qdot[nf:]) if nf < q.shape[0] else SX(0),
            "P_constraint": -ca.dot(lam, a0) if dep else SX(0),
            "dL_dt": ca.jacobian(L, self.t),
        }
        return ConstrainedEquations(
            mechanism=self,
            independent=tuple(self.names[i] for i in ind),
            dependent=dependent,
            coordinate_rates=elim(rates_f),
            accelerations=elim(udot),
            multipliers=elim(lam),
            actuation=elim(actuation),
            energy={k: elim(v) for k, v in energy.items()},
            constraint_names=tuple(c.name for c in constraints),
        )

    def _split_free(self, dependent: tuple[str, ...], n_constraints: int):
        """Indices of the dependent and of the independent free coordinates."""
        nf = len(self.free_names)
        if len(dependent) != n_constraints:
            raise ValueError(
                f"dependent: need one dependent coordinate per constraint "
                f"({n_constraints}), got {len(dependent)}"
            )
        dep = [self.index(n) for n in dependent]
        if any(i >= nf for i in dep) or len(set(dep)) != len(dep):
            raise ValueError(f"dependent: must be distinct free coordinates, got {dependent}")
        return dep, [i for i in range(nf) if i not in dep]

    def _kinetic_energy(self, bodies: Sequence[RigidBody]) -> SX:
        """Kinetic energy of the bodies, translation of the centre and rotation."""
        T = SX(0)
        for b in bodies:
            vel = self.time_derivative(b.position)
            omega = self.time_derivative(b.angle)
            T += 0.5 * b.mass * ca.dot(vel, vel) + 0.5 * b.inertia * omega**2
        return T

    def _generalised_forces(self, loads: Sequence[Load]) -> SX:
        """Generalised forces of the applied loads, by virtual work."""
        q = self.q
        Q = SX.zeros(q.shape[0])
        for ld in loads:
            Q += ca.mtimes(ca.jacobian(ld.point, q).T, ld.force)
            if not (isinstance(ld.moment, (int, float)) and ld.moment == 0):
                if ld.angle is None:
                    raise ValueError("Load with a moment needs the body's angle")
                Q += ca.jacobian(ld.angle, q).T * ld.moment
        return Q

    def _accelerations(self, E: SX, rates: SX, A: SX, dep: list[int], ind: list[int]):
        """Independent accelerations, all free accelerations and the multipliers.

        The free accelerations are parametrised by the independent ones,
        ``qdd_f = S udot + s0``, so that the differentiated constraints
        ``A_f qdd_f + gamma = 0`` hold; the reduced equations
        ``S^T (M_ff qdd_f + E0_f) = 0`` give ``udot``, and the dependent rows
        of ``M_ff qdd_f + E0_f = A_f^T lambda`` give the multipliers.
        """
        nf = len(self.free_names)
        qdd_f = self.qddot[:nf]
        zero_f = SX.zeros(nf)
        M_ff = ca.jacobian(E[:nf], qdd_f)
        E0_f = ca.substitute(E[:nf], qdd_f, zero_f)
        gamma = ca.substitute(self.time_derivative(rates), qdd_f, zero_f)
        A_dep = A[:, dep]
        A_ind = A[:, ind]
        n_ind = len(ind)
        S = SX.zeros(nf, n_ind)
        s0 = SX.zeros(nf)
        if ind:
            S[ind, :] = SX.eye(n_ind)
        if dep:
            S[dep, :] = -_solve_small(A_dep, A_ind)
            s0[dep] = -_solve_small(A_dep, gamma)
        Mr = ca.mtimes([S.T, M_ff, S])
        udot = -_solve_small(Mr, ca.mtimes(S.T, ca.mtimes(M_ff, s0) + E0_f))
        qdd_sol = ca.mtimes(S, udot) + s0
        resid_f = ca.mtimes(M_ff, qdd_sol) + E0_f  # = A_f^T lambda
        lam = _solve_small(A_dep.T, resid_f[dep]) if dep else SX.zeros(0, 1)
        return udot, qdd_sol, lam

    def _eliminate_dependent(self, A: SX, a0: SX, dep: list[int], ind: list[int]):
        """Substitution of the dependent velocities, and the free coordinates' rates.

        Returns the function that replaces the dependent velocities in an
        expression by their solution of the constraints, and the rates of
        the free coordinates with that solution in place.
        """
        qdot, nf = self.qdot, len(self.free_names)
        rates_f = SX(qdot[:nf])
        if not dep:
            return SX, rates_f
        A_dep = A[:, dep]
        known = ca.mtimes(A[:, ind], qdot[ind]) + ca.mtimes(A[:, nf:], qdot[nf:]) + a0
        qdot_dep = -_solve_small(A_dep, known)
        qdot_dep_sym = qdot[dep]
        rates_f[dep] = qdot_dep

        def elim(expr):
            return ca.substitute(SX(expr), qdot_dep_sym, qdot_dep)

        return elim, rates_f


def _constraint_rates(constraints: Sequence[VelocityConstraint], qdot: SX):
    """Constraint rates ``A qdot + a0`` and their ``A`` and ``a0``.

    Raises :class:`ValueError` unless the rates are linear in the velocities.
    """
    if constraints:
        rates = ca.vertcat(*[c.rate for c in constraints])
    else:
        rates = SX.zeros(0, 1)
    A = ca.jacobian(rates, qdot)
    a0 = ca.substitute(rates, qdot, SX.zeros(qdot.shape))
    if ca.depends_on(A, qdot):
        raise ValueError("constraints: rates must be linear in the velocities")
    return rates, A, a0
