"""Numeric chain-swimmer model: compiled CasADi functions of state, time and gait.

:class:`ChainModel` turns the symbolic :class:`~nhswim.model.ChainEquations`
of a :class:`~nhswim.model.ChainSpec` into functions of the state ``z``
(free coordinates, then independent velocities), time ``t`` (s) and the gait
vector ``(omega, a_1, phase_1, bias_1, ...)`` of the harmonic driven joints;
the gait stays an input, so one compiled model serves every gait (sweeps,
continuation and the optimal-gait NLP). The physical numbers (lengths,
masses, springs, drag coefficients) are a further input, the parameter
vector of :func:`~nhswim.model.chain_structure`: the equations and the
compiled functions are shared by every swimmer of the same structure, and a
model of new numbers costs no derivation and no compilation.
"""

from __future__ import annotations

from collections.abc import Mapping

import casadi as ca
import numpy as np

from nhswim.model._chain import (
    ChainEquations,
    chain_equations,
    expressions_in_time,
    gait_names,
    gait_vector,
    shared_chain_equations,
    waveform_expressions,
)
from nhswim.model._chain_spec import ChainSpec
from nhswim.model._protocol import CHAIN, Swimmer

__all__ = ["ChainModel"]

SX = ca.SX

#: Outputs of :meth:`ChainModel.outputs`, in order.
OUTPUTS = (
    "coordinate_rates",
    "lambda",
    "fin_force",
    "torque",
    "thrust",
    "power_in",
    "P_drag",
    "P_applied",
    "T",
    "V",
    "h",
)


_TRUNCATED: dict = {}


def _truncated(eqs: ChainEquations, order: int) -> ChainEquations:
    """The truncation of shared equations, once per structure and order."""
    key = (id(eqs), order)
    entry = _TRUNCATED.get(key)
    if entry is None or entry[0] is not eqs:
        entry = (eqs, eqs.truncated(order))
        if len(_TRUNCATED) > 32:
            _TRUNCATED.clear()
        _TRUNCATED[key] = entry
    return entry[1]


class CompiledChain:
    """The compiled functions of one structure's equations, shared by its models.

    Every function takes the state ``z``, time ``t`` (s), the gait vector and
    the physical parameter vector, in that order.
    """

    def __init__(self, eqs: ChainEquations):
        self.equations = eqs
        self.z = eqs.state
        self.t = SX.sym("t")
        self.g = SX.sym("gait", gait_vector(eqs.spec).size)
        self.p = eqs.parameters
        exprs = expressions_in_time(eqs, ("rate",) + OUTPUTS, self.t, self.g)
        self.rate = exprs[0]
        self.outputs = dict(zip(OUTPUTS, exprs[1:], strict=True))
        phi, phid, _ = waveform_expressions(eqs.spec, self.t, self.g)
        self.driven = (ca.vertcat(*phi), ca.vertcat(*phid)) if phi else (SX(0, 1), SX(0, 1))
        ins, names = [self.z, self.t, self.g, self.p], ["z", "t", "gait", "parameters"]
        self.rate_function = ca.Function("chain_rate", ins, [self.rate], names, ["rate"])
        self.output_function = ca.Function(
            "chain_outputs",
            ins,
            list(self.outputs.values()) + list(self.driven),
            names,
            list(OUTPUTS) + ["phi_driven", "phidot_driven"],
        )
        #: IDAS integrators by output grid and options (see simulate_chain)
        self.integrators: dict = {}
        self._maps: dict = {}

    def output_map(self, m: int) -> ca.Function:
        """``output_function`` mapped over ``m`` points (cached)."""
        if m == 1:
            return self.output_function
        F = self._maps.get(m)
        if F is None:
            if len(self._maps) > 16:
                self._maps.clear()
            F = self._maps[m] = self.output_function.map(m)
        return F


_COMPILED: dict = {}


def world_x_on_free_head(model: ChainModel) -> bool:
    """True for a free head with a drag along the world x axis.

    Such a chain is not invariant under turning the whole swimmer, so its
    steady stroke is periodic (no heading change) with the start heading
    free, not a relative periodic orbit.
    """
    return model.head == "free" and any(d.direction == "x" for d in model.spec.drags)


def compiled_chain(eqs: ChainEquations) -> CompiledChain:
    """The :class:`CompiledChain` of shared equations (built once per structure)."""
    entry = _COMPILED.get(id(eqs))
    if entry is None or entry.equations is not eqs:
        if len(_COMPILED) > 32:
            _COMPILED.clear()
        entry = _COMPILED[id(eqs)] = CompiledChain(eqs)
    return entry


class ChainModel(Swimmer):
    """A chain swimmer ready to integrate and to solve for steady strokes.

    Parameters
    ----------
    spec : ChainSpec
        The swimmer.
    order : int, optional
        Truncation order (``3``: the cubic model); slot heads only.
    shared : bool
        ``True`` (default): the equations and compiled functions of the
        spec's structure, shared with every spec of that structure, the
        numbers an input. ``False``: this spec's own derivation with its
        numbers in (:func:`~nhswim.model.chain_equations`), compiled for it
        alone (a check of the shared path; no parameters).

    Attributes
    ----------
    spec : ChainSpec
    equations : ChainEquations
        Symbolic in the physical parameters, shared by the structure
        (:func:`~nhswim.model.shared_chain_equations`).
    gait : numpy.ndarray
        The spec's gait vector.
    parameters : numpy.ndarray
        The spec's physical parameters (SI; names in ``parameter_names``):
        the nonzero numbers of :func:`~nhswim.model.chain_structure`, an
        input of the compiled functions, which every spec of the same
        structure shares (the equations are derived and compiled once).
    state_names : tuple of str
        The state entries (free coordinates, then independent velocities).

    See Also
    --------
    nhswim.model.ChainSpec : The swimmer it models.
    nhswim.model.chain_equations : The symbolic equations it compiles.
    nhswim.integrate.simulate_chain : Integrates it in time.
    nhswim.steady.chain_orbit : Its steady stroke.
    nhswim.steady.optimal_gait : The gait of highest speed or least cost of transport.
    nhswim.SlotCarModel : The dedicated two-body model.

    Examples
    --------
    The slot car as a chain turns its head as :class:`nhswim.SlotCarModel`
    does (``-l2 a omega / (l1 + l2)`` at ``t = 0``):

    >>> from nhswim import Params, SlotCarModel
    >>> from nhswim.model import ChainModel, slot_car_spec
    >>> chain = ChainModel(slot_car_spec(Params.table1()))
    >>> chain.state_names
    ('x', 'theta', 'x_dot')
    >>> float(chain.rate([0, 0, 0], 0.0)[1])  # head turning rate at rest
    -0.41846...
    >>> float(SlotCarModel(Params.table1()).g(0.0, 0.0, 0.0))
    -0.41846...
    """

    def __init__(self, spec: ChainSpec, *, order: int | None = None, shared: bool = True):
        if not isinstance(spec, ChainSpec):
            raise TypeError(f"spec must be a ChainSpec, got {type(spec).__name__}")
        if not isinstance(shared, bool):
            raise TypeError(f"shared must be True or False, got {shared!r}")
        self.spec = spec
        self._shared = shared
        if shared:
            eqs, values = shared_chain_equations(spec)
        else:
            eqs, values = chain_equations(spec), np.zeros(0)
        self.equations = eqs if order is None else _truncated(eqs, int(order))
        self.parameters = values
        self.gait = gait_vector(spec)
        self.gait_names = gait_names(spec)
        c = self._compiled = compiled_chain(self.equations)
        self._z, self._t, self._g, self._p = c.z, c.t, c.g, c.p
        self._rate, self._outputs, self._driven = c.rate, c.outputs, c.driven
        self._wrappers: dict = {}

    @property
    def parameter_names(self) -> tuple[str, ...]:
        """Names of ``parameters`` (see :func:`~nhswim.model.chain_structure`)."""
        return self.equations.parameter_names

    def _wrapped(self, name: str, inner: ca.Function) -> ca.Function:
        F = self._wrappers.get(name)
        if F is None:
            z, t, g = (ca.MX.sym(n, *inner.size_in(i)) for i, n in enumerate(("z", "t", "gait")))
            res = inner.call({"z": z, "t": t, "gait": g, "parameters": ca.DM(self.parameters)})
            outs = [res[k] for k in inner.name_out()]
            F = self._wrappers[name] = ca.Function(
                name, [z, t, g], outs, ["z", "t", "gait"], inner.name_out()
            )
        return F

    @property
    def rate_function(self) -> ca.Function:
        """``rate(z, t, gait)``: the state's time derivative with this model's numbers."""
        return self._wrapped("chain_rate", self._compiled.rate_function)

    @property
    def output_function(self) -> ca.Function:
        """Every output of :meth:`outputs` as a function of ``(z, t, gait)``."""
        return self._wrapped("chain_outputs", self._compiled.output_function)

    # ---------------------------------------------------------------- info
    @property
    def family(self) -> str:
        """``"chain"``: the solvers of :class:`~nhswim.Swimmer` that take it."""
        return CHAIN

    @property
    def state_names(self) -> tuple[str, ...]:
        """The state entries (free coordinates, then independent velocities)."""
        return self.equations.state_names

    @property
    def kind(self) -> str:
        """``"full"``, ``"cubic"`` or ``"order-N"``."""
        o = self.equations.order
        return "full" if o is None else ("cubic" if o == 3 else f"order-{o}")

    @property
    def head(self) -> str:
        """``"slot"`` or ``"free"``."""
        return self.spec.head

    @property
    def period(self) -> float:
        """Stroke period, s."""
        return self.spec.period

    @property
    def fin_names(self) -> tuple[str, ...]:
        """Fin labels."""
        return self.equations.fin_names

    @property
    def driven_names(self) -> tuple[str, ...]:
        """Driven joint angles, e.g. ``("phi1", "phi2")``."""
        return self.equations.driven_names

    @property
    def free_names(self) -> tuple[str, ...]:
        """Free coordinates."""
        return self.equations.mechanism.free_names

    def index(self, name: str) -> int:
        """Position of a state entry."""
        try:
            return self.state_names.index(name)
        except ValueError:
            raise KeyError(f"unknown state {name!r}; known: {self.state_names}") from None

    def truncated(self, order: int = 3) -> ChainModel:
        """The Taylor-truncated model (slot heads only)."""
        return ChainModel(self.spec, order=order, shared=self._shared)

    # ------------------------------------------------------------ evaluation
    def _gait(self, gait):
        return self.gait if gait is None else np.asarray(gait, float)

    def rate(self, z, t: float, gait=None) -> np.ndarray:
        """Time derivative of the state at ``(z, t)``."""
        F = self._compiled.rate_function
        return np.asarray(F(z, t, self._gait(gait), self.parameters), float).ravel()

    def outputs(self, Z, t, gait=None) -> dict[str, np.ndarray]:
        """Every output on a batch of states ``Z`` (``n_state x m``) at times ``t`` (``m``).

        Returns a dict of arrays, one row per component: ``coordinate_rates``,
        ``lambda`` (one per fin, N), ``fin_force`` (x, y per fin, N),
        ``torque`` (per driven joint, N m), ``thrust`` (N), ``power_in`` (W),
        ``P_drag`` (W), ``P_applied`` (W), ``T``, ``V``, ``h`` (J),
        ``phi_driven``, ``phidot_driven``.
        """
        Z = np.atleast_2d(np.asarray(Z, float))
        t = np.atleast_1d(np.asarray(t, float))
        m = t.size
        F = self._compiled.output_map(m)
        g = np.repeat(self._gait(gait)[:, None], m, axis=1)
        p = np.repeat(self.parameters[:, None], m, axis=1)
        res = F(Z.reshape(-1, m), t.reshape(1, m), g, p)
        names = list(OUTPUTS) + ["phi_driven", "phidot_driven"]
        return {k: np.asarray(v, float).reshape(-1, m) for k, v in zip(names, res, strict=True)}

    def initial_state(self, values: Mapping[str, float] | None = None) -> np.ndarray:
        """A state vector: zeros (rest), with the named entries replaced."""
        z = np.zeros(len(self.state_names))
        for k, v in (values or {}).items():
            z[self.index(k)] = float(v)
        return z

    def __repr__(self) -> str:
        return f"ChainModel({self.spec.name!r}, head={self.head!r}, kind={self.kind!r})"
