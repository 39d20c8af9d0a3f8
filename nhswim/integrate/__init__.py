"""How the swimmer is integrated in time: SUNDIALS IDAS through CasADi.

:func:`simulate` integrates a model from rest (or any initial state) with the
tolerances of :class:`IDASOptions`, detects the steady state from one stroke
to the next and returns a :class:`SimulationResult` (a tidy
:class:`pandas.DataFrame` and the :class:`SteadyState` of the last stroke);
given a :class:`~nhswim.model.ChainModel` it hands over to
:func:`simulate_chain` (a :class:`ChainSimulationResult`).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from nhswim._lazy import lazy_exports

#: Where each name lives (imported on first access, PEP 562, so that the
#: solvers that need only the stroke's record do not import pandas).
_EXPORTS: dict[str, str] = {
    "ChainSimulationResult": "nhswim.integrate._chain_simulate",
    "simulate_chain": "nhswim.integrate._chain_simulate",
    "IDASOptions": "nhswim.integrate._options",
    "SimulationResult": "nhswim.integrate._simulate",
    "simulate": "nhswim.integrate._simulate",
    "SteadyState": "nhswim.integrate._stroke",
}

__all__ = [
    "ChainSimulationResult",
    "IDASOptions",
    "SimulationResult",
    "SteadyState",
    "simulate",
    "simulate_chain",
]


__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS, globals())
del lazy_exports


if TYPE_CHECKING:
    from nhswim.integrate._chain_simulate import ChainSimulationResult, simulate_chain
    from nhswim.integrate._options import IDASOptions
    from nhswim.integrate._simulate import SimulationResult, simulate
    from nhswim.integrate._stroke import SteadyState
