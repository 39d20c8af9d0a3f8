"""Exception types raised by nhswim.

Every failure that a user can act on has its own type, so that calling code
can tell a bad input from a solver that did not converge.
"""

from __future__ import annotations

__all__ = [
    "NhswimError",
    "IntegrationError",
    "SteadyStateNotReached",
    "ConvergenceError",
    "SolverOptionError",
    "ResolutionWarning",
]

#: The ``status`` of every result the package returns from a nonlinear solve
#: (periodic and chain orbits, continuation rows, harmonic balance, optimal
#: gaits): one word whichever solver converged (IPOPT says ``Solve_Succeeded``,
#: the Newton iteration ``success``); the solver is named by the result's
#: ``solver``. A solve that does not converge raises :class:`ConvergenceError`,
#: which keeps the solver's own status.
CONVERGED = "converged"


class NhswimError(RuntimeError):
    """Base class of the errors that nhswim raises on purpose."""


class IntegrationError(NhswimError):
    """The time integrator (SUNDIALS IDAS) failed before the final time.

    Attributes
    ----------
    t_reached : float
        Last time, in seconds, up to which the solution is valid.
    reason : str
        The integrator's own account of the failure.
    """

    def __init__(self, t_reached: float, reason: str):
        self.t_reached = float(t_reached)
        self.reason = str(reason)
        super().__init__(f"IDAS failed at t = {self.t_reached:.6g} s: {self.reason}")


class SteadyStateNotReached(NhswimError):
    """A steady-state value was requested from a run that never settled."""


class ConvergenceError(NhswimError):
    """A nonlinear solver (IPOPT, a root finder) did not converge.

    Attributes
    ----------
    status : str
        The solver's return status (e.g. IPOPT's ``return_status``).
    iterations : int
        Iterations taken.
    max_residual : float
        Largest absolute residual of the equations at the last iterate.
    """

    def __init__(self, what: str, status: str, iterations: int, max_residual: float):
        self.status = str(status)
        self.iterations = int(iterations)
        self.max_residual = float(max_residual)
        super().__init__(
            f"{what} did not converge: status {self.status!r} after {self.iterations} "
            f"iterations, largest residual {self.max_residual:.3g}"
        )


class SolverOptionError(NhswimError, ValueError):
    """Options given for a solver (IPOPT, CasADi's Newton) were rejected.

    Also a :class:`ValueError`: the options are a bad argument of the call.

    Attributes
    ----------
    argument : str
        The keyword that carried the options (e.g. ``"solver_options"``).
    solver : str
        The solver that rejected them.
    option : str or None
        The rejected option, when the solver's message names one of them.
    options : dict
        All the options given.
    reason : str
        The solver's own account.
    """

    def __init__(self, argument: str, solver: str, option, options: dict, reason: str):
        self.argument = str(argument)
        self.solver = str(solver)
        self.option = option
        self.options = dict(options)
        self.reason = str(reason)
        shown = {option: self.options[option]} if option is not None else self.options
        super().__init__(f"{self.argument} {shown!r} rejected by {self.solver}: {self.reason}")


class ResolutionWarning(UserWarning):
    """A sampled quantity (e.g. a stroke mean) is not resolved by the samples."""
