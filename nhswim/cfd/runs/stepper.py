"""The stepper contract: what the run loop of :mod:`nhswim.cfd.runs.run` drives.

:func:`~nhswim.cfd.build_case` returns a :class:`Stepper` and its initial
:class:`~nhswim.cfd.FlowState`; the run loop, the snapshots and the
benchmarks use nothing else of it.  A stepper

- advances the state (:meth:`~Stepper.step`, :meth:`~Stepper.choose_dt`,
  :meth:`~Stepper.advance`) and reports its integral quantities
  (:meth:`~Stepper.diagnostics`, one row of the run's series);
- names the flow solver, grid and boundary conditions underneath
  (:attr:`~Stepper.solver`, :attr:`~Stepper.grid`, :attr:`~Stepper.bc`);
- carries, in :meth:`~Stepper.state_dict` and :meth:`~Stepper.load_state`,
  what a checkpoint must hold beyond the ``FlowState`` for a bit-identical
  restart (free-body states, last loads, a swimmer's period summaries; an
  empty dict when there is nothing);
- answers the optional questions with explicit defaults instead of being
  probed for them: :meth:`~Stepper.finished` (``False``: run to ``t_end``),
  :meth:`~Stepper.swim_status` (``None``: nothing to report),
  :meth:`~Stepper.progress_text` (``""``), :meth:`~Stepper.solid_fraction`
  (``None``: no bodies) and :meth:`~Stepper.finalize` (``None``: no outputs
  of its own).

:class:`~nhswim.cfd.Solver` implements it with its own members (the flow
core does not depend on run control); :class:`~nhswim.cfd.ImmersedFlow`,
:class:`~nhswim.cfd.ImmersedCase` and :class:`~nhswim.cfd.SlotCarCase`
subclass it and inherit the defaults they do not override.
"""

from __future__ import annotations

from abc import abstractmethod
from collections.abc import Callable
from pathlib import Path
from typing import TYPE_CHECKING, Protocol, runtime_checkable

import numpy as np

from nhswim.cfd.flow.boundary import BoundaryConditions
from nhswim.cfd.flow.grid import Grid
from nhswim.cfd.flow.solver import FlowState, Solver

if TYPE_CHECKING:
    import pandas as pd

__all__ = ["Stepper"]


@runtime_checkable
class Stepper(Protocol):
    """What the run loop drives: step, time step, diagnostics, checkpoint state, stop rule.

    A structural interface (``isinstance(obj, Stepper)`` checks that every
    member is there); classes may also subclass it to inherit the defaults of
    the optional members.  States are stepped in place; times are in the
    case's unit ``T``.

    See Also
    --------
    nhswim.cfd.build_case : Returns a stepper and its initial state.
    nhswim.cfd.run_case : The run loop that drives one.
    nhswim.cfd.Solver : A bare flow.
    nhswim.cfd.ImmersedFlow : A flow with immersed bodies.
    nhswim.cfd.ImmersedCase : A flow with bodies from their descriptions.
    nhswim.cfd.SlotCarCase : The self-propelled slot car.

    Examples
    --------
    Every case of :func:`~nhswim.cfd.build_case` is a stepper; a bare
    solver carries nothing beyond the flow state, never stops early and has
    no bodies:

    >>> from nhswim.cfd import Stepper, build_case, case_config
    >>> solver, s = build_case(case_config("taylor-green", n=16, nu=0.1))
    >>> isinstance(solver, Stepper), solver.solver is solver
    (True, True)
    >>> solver.state_dict(), solver.finished(s), solver.swim_status()
    ({}, False, None)
    >>> solver.solid_fraction(s.t) is None
    True

    A minimal stepper states the required members and inherits the rest;
    here the state's time just moves on:

    >>> class Clock(Stepper):
    ...     solver = grid = bc = None  # no flow underneath
    ...     def choose_dt(self, s):
    ...         return 0.25
    ...     def step(self, s, dt=None):
    ...         s.t += self.choose_dt(s) if dt is None else dt
    ...         s.step += 1
    ...         return s
    ...     def diagnostics(self, s):
    ...         return {"t": s.t, "step": s.step}
    >>> s = Clock().advance(s, 1.1)
    >>> s.step, round(s.t, 12)
    (5, 1.1)
    """

    # ---- what it steps -------------------------------------------------------------
    @property
    @abstractmethod
    def solver(self) -> Solver:
        """The flow solver underneath (a bare :class:`~nhswim.cfd.Solver`: itself)."""

    @property
    def grid(self) -> Grid:
        """The staggered grid of the flow (by default the solver's)."""
        return self.solver.grid

    @property
    def bc(self) -> BoundaryConditions:
        """The boundary conditions of the four sides (by default the solver's)."""
        return self.solver.bc

    # ---- stepping ------------------------------------------------------------------
    @abstractmethod
    def choose_dt(self, s: FlowState) -> float:
        """The next time step (``T``) for the state ``s``."""

    @abstractmethod
    def step(self, s: FlowState, dt: float | None = None) -> FlowState:
        """Advance ``s`` by one step of ``dt`` (``T``; None: :meth:`choose_dt`), in place."""

    @abstractmethod
    def diagnostics(self, s: FlowState) -> dict[str, float]:
        """Integral quantities of ``s``: one row of the run's series (``t``, ``step``...)."""

    def advance(
        self, s: FlowState, t_end: float, callback: Callable[[FlowState], None] | None = None
    ) -> FlowState:
        """Step ``s`` until ``t_end`` (``T``), the last step shortened to land on it.

        ``callback(s)`` runs after every step.
        """
        while s.t < t_end - 1e-12 * max(1.0, abs(t_end)):
            self.step(s, min(self.choose_dt(s), t_end - s.t))
            if callback is not None:
                callback(s)
        return s

    # ---- checkpoints ---------------------------------------------------------------
    def state_dict(self) -> dict:
        """What a checkpoint holds beyond the ``FlowState``, as JSON-serialisable data.

        Empty when the stepper carries nothing else (the default).
        """
        return {}

    def load_state(self, d: dict) -> None:
        """Restore what :meth:`state_dict` wrote.

        Raises
        ------
        ValueError
            If ``d`` holds state that this stepper does not carry (the default
            carries none).
        """
        if d:
            raise ValueError(
                f"{type(self).__name__} carries no state beyond the flow state, got {sorted(d)}"
            )

    # ---- stopping and reporting --------------------------------------------------
    def finished(self, s: FlowState) -> bool:
        """True once the run may stop before ``t_end`` (default: never)."""
        return False

    def swim_status(self) -> dict | None:
        """Steady-swim status (``steady``, ``period``, ``periods_run``, ``U``), or None.

        None (the default) for a stepper that does not swim.
        """
        return None

    def progress_text(self) -> str:
        """Short status for a progress bar (default: empty)."""
        return ""

    def solid_fraction(self, t: float) -> np.ndarray | None:
        """Solid fraction of the bodies at cell centres at time ``t``, shape ``(nx, ny)``.

        None (the default) when there are no bodies.
        """
        return None

    def finalize(self, folder: Path, series: pd.DataFrame) -> dict | None:
        """Write the stepper's own outputs of a finished run into ``folder``.

        ``series`` is the run's series (:func:`~nhswim.cfd.read_series`).
        Returns a summary, or None (the default: nothing written).
        """
        return None
