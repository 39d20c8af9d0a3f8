"""nhswim: nonholonomic low-order modelling of undulatory swimming.

The low-order half derives the constrained equations of a two-body
"slot-car" swimmer with CasADi and integrates them with SUNDIALS IDAS; the
CFD half (:mod:`nhswim.cfd`) is an independent Navier--Stokes reference
solver.

The subpackages show the architecture: :mod:`nhswim.model` (what the swimmer
is), :mod:`nhswim.integrate` (how it is integrated in time),
:mod:`nhswim.steady` (how steady swimming is found), :mod:`nhswim.plotting`,
:mod:`nhswim.validation` (the model against the CFD),
:mod:`nhswim.cli` and :mod:`nhswim.cfd`. The names below are re-exported
here and imported on first use (PEP 562), so that ``import nhswim`` and
``import nhswim.cfd`` load neither CasADi nor pandas.
"""

from __future__ import annotations

import importlib
from typing import TYPE_CHECKING, Any

__version__ = "0.1.0"

#: Where each re-exported name lives: ``name -> subpackage``.
_EXPORTS: dict[str, str] = {
    # errors and warnings
    "NhswimError": "nhswim._errors",
    "IntegrationError": "nhswim._errors",
    "SteadyStateNotReached": "nhswim._errors",
    "ConvergenceError": "nhswim._errors",
    "SolverOptionError": "nhswim._errors",
    "ResolutionWarning": "nhswim._errors",
    "ContinuationError": "nhswim.steady",
    # the model
    "Params": "nhswim.model",
    "blasius_drag_coefficient": "nhswim.model",
    "Mechanism": "nhswim.model",
    "RigidBody": "nhswim.model",
    "Load": "nhswim.model",
    "VelocityConstraint": "nhswim.model",
    "SlotCarModel": "nhswim.model",
    "SlotCarEquations": "nhswim.model",
    "slot_car_equations": "nhswim.model",
    "ChainSpec": "nhswim.model",
    "ChainModel": "nhswim.model",
    "Swimmer": "nhswim.model",
    "load_swimmer": "nhswim.model",
    # time integration
    "simulate": "nhswim.integrate",
    "SimulationResult": "nhswim.integrate",
    "SteadyState": "nhswim.integrate",
    "IDASOptions": "nhswim.integrate",
    "simulate_chain": "nhswim.integrate",
    # steady states
    "periodic_orbit": "nhswim.steady",
    "PeriodicOrbit": "nhswim.steady",
    "harmonic_balance": "nhswim.steady",
    "HarmonicBalanceResult": "nhswim.steady",
    "continuation": "nhswim.steady",
    "sweep": "nhswim.steady",
    "calibrate_drag": "nhswim.steady",
    "DragCalibration": "nhswim.steady",
    "chain_orbit": "nhswim.steady",
    "optimal_gait": "nhswim.steady",
}

_SUBPACKAGES = ("cfd", "cli", "integrate", "model", "plotting", "steady", "validation")

__all__ = [
    "ChainModel",
    "ChainSpec",
    "ContinuationError",
    "ConvergenceError",
    "DragCalibration",
    "HarmonicBalanceResult",
    "IDASOptions",
    "IntegrationError",
    "Load",
    "Mechanism",
    "NhswimError",
    "Params",
    "PeriodicOrbit",
    "ResolutionWarning",
    "RigidBody",
    "SimulationResult",
    "SolverOptionError",
    "SlotCarEquations",
    "SlotCarModel",
    "SteadyState",
    "SteadyStateNotReached",
    "Swimmer",
    "VelocityConstraint",
    "blasius_drag_coefficient",
    "calibrate_drag",
    "chain_orbit",
    "continuation",
    "harmonic_balance",
    "load_swimmer",
    "optimal_gait",
    "periodic_orbit",
    "simulate",
    "simulate_chain",
    "slot_car_equations",
    "sweep",
    "__version__",
]


def __getattr__(name: str) -> Any:
    """Import a re-exported name (or a subpackage) on first access."""
    if name in _EXPORTS:
        value = getattr(importlib.import_module(_EXPORTS[name]), name)
    elif name in _SUBPACKAGES:
        value = importlib.import_module(f"{__name__}.{name}")
    else:
        raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
    globals()[name] = value
    return value


def __dir__() -> list[str]:
    return sorted(set(__all__) | set(_SUBPACKAGES))


if TYPE_CHECKING:  # what type checkers and IDEs see: the same names, eagerly
    from nhswim._errors import (
        ConvergenceError,
        IntegrationError,
        NhswimError,
        ResolutionWarning,
        SteadyStateNotReached,
    )
    from nhswim.integrate import (
        IDASOptions,
        SimulationResult,
        SteadyState,
        simulate,
        simulate_chain,
    )
    from nhswim.model import (
        ChainModel,
        ChainSpec,
        Load,
        Mechanism,
        Params,
        RigidBody,
        SlotCarEquations,
        SlotCarModel,
        Swimmer,
        VelocityConstraint,
        blasius_drag_coefficient,
        load_swimmer,
        slot_car_equations,
    )
    from nhswim.steady import (
        ContinuationError,
        DragCalibration,
        HarmonicBalanceResult,
        PeriodicOrbit,
        calibrate_drag,
        chain_orbit,
        continuation,
        harmonic_balance,
        optimal_gait,
        periodic_orbit,
        sweep,
    )
