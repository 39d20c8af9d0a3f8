"""Numeric chain-swimmer model: compiled CasADi functions of state, time and gait.

:class:`ChainModel` turns the symbolic :class:`~nhswim.model.ChainEquations`
of a :class:`~nhswim.model.ChainSpec` into functions of the state ``z``
(free coordinates, then independent velocities), time ``t`` (s) and the gait
vector ``(omega, a_1, phase_1, bias_1, ...)`` of the harmonic driven joints;
the gait stays an input, so one compiled model serves every gait (sweeps,
continuation and the optimal-gait NLP).
"""

from __future__ import annotations

import functools
from collections.abc import Mapping

import casadi as ca
import numpy as np

from nhswim.model._chain import (
    ChainEquations,
    chain_equations,
    expressions_in_time,
    gait_names,
    gait_vector,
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


@functools.lru_cache(maxsize=16)
def _truncated(spec: ChainSpec, order: int) -> ChainEquations:
    return chain_equations(spec).truncated(order)


class ChainModel(Swimmer):
    """A chain swimmer ready to integrate and to solve for steady strokes.

    Parameters
    ----------
    spec : ChainSpec
        The swimmer.
    order : int, optional
        Truncation order (``3``: the cubic model); slot heads only.

    Attributes
    ----------
    spec : ChainSpec
    equations : ChainEquations
    gait : numpy.ndarray
        The spec's gait vector.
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

    def __init__(self, spec: ChainSpec, *, order: int | None = None):
        if not isinstance(spec, ChainSpec):
            raise TypeError(f"spec must be a ChainSpec, got {type(spec).__name__}")
        self.spec = spec
        self.equations = chain_equations(spec) if order is None else _truncated(spec, int(order))
        eqs = self.equations
        self.gait = gait_vector(spec)
        self.gait_names = gait_names(spec)
        self._z = eqs.state
        self._t = SX.sym("t")
        self._g = SX.sym("gait", self.gait.size)
        exprs = expressions_in_time(eqs, ("rate",) + OUTPUTS, self._t, self._g)
        self._rate = exprs[0]
        self._outputs = dict(zip(OUTPUTS, exprs[1:], strict=True))
        phi, phid, _ = waveform_expressions(spec, self._t, self._g)
        self._driven = (ca.vertcat(*phi), ca.vertcat(*phid)) if phi else (SX(0, 1), SX(0, 1))
        ins, names = [self._z, self._t, self._g], ["z", "t", "gait"]
        self.rate_function = ca.Function("chain_rate", ins, [self._rate], names, ["rate"])
        self.output_function = ca.Function(
            "chain_outputs",
            ins,
            list(self._outputs.values()) + list(self._driven),
            names,
            list(OUTPUTS) + ["phi_driven", "phidot_driven"],
        )
        self._integrators: dict = {}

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
        return ChainModel(self.spec, order=order)

    # ------------------------------------------------------------ evaluation
    def _gait(self, gait):
        return self.gait if gait is None else np.asarray(gait, float)

    def rate(self, z, t: float, gait=None) -> np.ndarray:
        """Time derivative of the state at ``(z, t)``."""
        return np.asarray(self.rate_function(z, t, self._gait(gait)), float).ravel()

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
        F = self.output_function.map(m) if m > 1 else self.output_function
        g = np.repeat(self._gait(gait)[:, None], m, axis=1)
        res = F(Z.reshape(-1, m), t.reshape(1, m), g)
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
