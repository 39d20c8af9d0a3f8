"""What the swimmer is: parameters, the constrained Lagrangian and its truncation.

The general machinery is independent of any one swimmer: the
constrained-Lagrangian builder (:class:`Mechanism` with :class:`RigidBody`,
:class:`Load` and :class:`VelocityConstraint`, giving
:class:`ConstrainedEquations`), the Taylor truncation in a bookkeeping
parameter (:func:`truncate`, :func:`order_in`), the drag law
(:func:`drag_force`) and the display of equations (:func:`to_sympy`,
:func:`format_equations`).

Each swimmer is one private module built on that machinery, with its own
parameter set; the two-body slot car (:class:`Params`, :func:`slot_car_equations`,
:class:`SlotCarEquations`, :class:`SlotCarModel`) and the general chain
swimmer (:class:`ChainSpec` of :class:`Link`, :class:`Joint`, :class:`Fin`
and :class:`LinkDrag`; :func:`chain_equations`, :class:`ChainModel`), of
which the slot car is the two-link, slot-head, one-fin instance
(:func:`slot_car_spec`). :class:`Efficiency` and :func:`stroke_efficiency`
measure a stroke's power, Froude efficiency and cost of transport.
Both numeric models implement :class:`Swimmer`, what the integrators and the
steady-state solvers need of a model.

The names are imported on first use (PEP 562), so that importing a light
part (the parameter table, the protocol) loads no CasADi.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from nhswim._lazy import lazy_exports

#: Where each name lives: ``name -> module``.
_EXPORTS: dict[str, str] = {
    "ChainEquations": "nhswim.model._chain",
    "chain_equations": "nhswim.model._chain",
    "chain_structure": "nhswim.model._chain",
    "shared_chain_equations": "nhswim.model._chain",
    "ChainModel": "nhswim.model._chain_model",
    "ChainSpec": "nhswim.model._chain_spec",
    "Fin": "nhswim.model._chain_spec",
    "Joint": "nhswim.model._chain_spec",
    "Link": "nhswim.model._chain_spec",
    "LinkDrag": "nhswim.model._chain_spec",
    "slot_car_spec": "nhswim.model._chain_spec",
    "format_equations": "nhswim.model._display",
    "to_sympy": "nhswim.model._display",
    "drag_force": "nhswim.model._drag",
    "Efficiency": "nhswim.model._efficiency",
    "stroke_efficiency": "nhswim.model._efficiency",
    "ConstrainedEquations": "nhswim.model._mechanics",
    "Load": "nhswim.model._mechanics",
    "Mechanism": "nhswim.model._mechanics",
    "RigidBody": "nhswim.model._mechanics",
    "VelocityConstraint": "nhswim.model._mechanics",
    "Params": "nhswim.model._params",
    "blasius_drag_coefficient": "nhswim.model._params",
    "Swimmer": "nhswim.model._protocol",
    "SlotCarEquations": "nhswim.model._slotcar",
    "SlotCarModel": "nhswim.model._slotcar",
    "slot_car_equations": "nhswim.model._slotcar",
    "load_swimmer": "nhswim.model._swimmer_file",
    "parse_swimmer": "nhswim.model._swimmer_file",
    "order_in": "nhswim.model._truncation",
    "truncate": "nhswim.model._truncation",
}

__all__ = [
    "ChainEquations",
    "ChainModel",
    "ChainSpec",
    "ConstrainedEquations",
    "Efficiency",
    "Fin",
    "Joint",
    "Link",
    "LinkDrag",
    "Load",
    "Mechanism",
    "Params",
    "RigidBody",
    "SlotCarEquations",
    "SlotCarModel",
    "Swimmer",
    "VelocityConstraint",
    "blasius_drag_coefficient",
    "chain_equations",
    "chain_structure",
    "shared_chain_equations",
    "drag_force",
    "format_equations",
    "load_swimmer",
    "order_in",
    "parse_swimmer",
    "slot_car_equations",
    "slot_car_spec",
    "stroke_efficiency",
    "to_sympy",
    "truncate",
]


__getattr__, __dir__ = lazy_exports(__name__, _EXPORTS, globals(), dir_globals=True)
del lazy_exports


if TYPE_CHECKING:  # what type checkers and IDEs see: the same names, eagerly
    from nhswim.model._chain import (
        ChainEquations,
        chain_equations,
        chain_structure,
        shared_chain_equations,
    )
    from nhswim.model._chain_model import (
        ChainModel,
    )
    from nhswim.model._chain_spec import (
        ChainSpec,
        Fin,
        Joint,
        Link,
        LinkDrag,
        slot_car_spec,
    )
    from nhswim.model._display import (
        format_equations,
        to_sympy,
    )
    from nhswim.model._drag import (
        drag_force,
    )
    from nhswim.model._efficiency import (
        Efficiency,
        stroke_efficiency,
    )
    from nhswim.model._mechanics import (
        ConstrainedEquations,
        Load,
        Mechanism,
        RigidBody,
        VelocityConstraint,
    )
    from nhswim.model._params import (
        Params,
        blasius_drag_coefficient,
    )
    from nhswim.model._protocol import (
        Swimmer,
    )
    from nhswim.model._slotcar import (
        SlotCarEquations,
        SlotCarModel,
        slot_car_equations,
    )
    from nhswim.model._swimmer_file import (
        load_swimmer,
        parse_swimmer,
    )
    from nhswim.model._truncation import (
        order_in,
        truncate,
    )
