"""The steady stroke of a chain swimmer: :func:`chain_orbit`.

Checks the arguments, starts from a short simulation from rest (or a given
orbit or unknown vector) and solves the collocation system of
:class:`~nhswim.steady.ChainOrbitProblem` by CasADi's Newton root finder,
with IPOPT from the same guess where Newton fails.
"""

from __future__ import annotations

import math
import time

import numpy as np

from nhswim._bounds import MAX_PERIODS
from nhswim._checks import integer
from nhswim._errors import CONVERGED, ConvergenceError
from nhswim.model._chain_model import ChainModel
from nhswim.model._protocol import CHAIN, swimmer_family
from nhswim.steady._arguments import build_solver, real_vector
from nhswim.steady._arguments import solver_options as solver_options_arg
from nhswim.steady._entry_checks import chain_mesh, choice
from nhswim.steady._relative_orbit import (
    ChainOrbit,
    ChainOrbitProblem,
    chain_orbit_problem,
    make_chain_orbit,
)

__all__ = ["chain_orbit"]


def chain_orbit(
    model: ChainModel,
    *,
    gait=None,
    elements: int = 40,
    degree: int = 4,
    scheme: str = "legendre",
    initial: ChainOrbit | np.ndarray | None = None,
    solver: str = "auto",
    solver_options: dict | None = None,
    warm_periods: int = 40,
    allow_large: bool = False,
) -> ChainOrbit:
    """The steady stroke of a chain swimmer (a relative periodic orbit for a free head).

    Parameters
    ----------
    model : ChainModel
        The chain swimmer.
    gait : array_like, optional
        Gait vector (``model.gait`` by default).
    elements, degree : int
        The collocation mesh, as for :func:`~nhswim.periodic_orbit`
        (``elements >= 4``).
    scheme : {"legendre", "radau"}
        Collocation nodes.
    initial : ChainOrbit or array, optional
        Warm start (an orbit on the same mesh, or an unknown vector); by
        default a :func:`~nhswim.integrate.simulate_chain` run from rest of
        ``warm_periods`` strokes.
    solver : {"auto", "newton", "ipopt"}
        CasADi's Newton root finder, then IPOPT from the same guess where it
        fails (``"auto"``, the default), or either alone.
    solver_options : dict, optional
        Options of the solver.
    warm_periods : int
        Strokes of the warm-start run from rest (when ``initial`` is not
        given; 1 to 100,000).
    allow_large : bool
        Solve even above the bound of ``elements * degree`` (2,000).

    Returns
    -------
    ChainOrbit

    Raises
    ------
    TypeError, ValueError
        On a bad argument, named with its allowed range.
    SolverOptionError
        When the solver rejects an option of ``solver_options``.
    ConvergenceError
        When the solver does not converge.

    See Also
    --------
    nhswim.integrate.simulate_chain : The stroke as the end of a run from rest.
    nhswim.steady.optimal_gait : The gait that is fastest or cheapest.
    nhswim.steady.ChainOrbit : What it returns.
    nhswim.steady.ChainOrbitProblem : The collocation system it solves.
    nhswim.periodic_orbit : The slot car's orbit.

    Examples
    --------
    The paper's slot car as a chain swimmer has the slot car's orbit: on the
    same mesh the mean speed and the Floquet multipliers of
    :func:`~nhswim.periodic_orbit` agree to twelve and six digits.

    >>> import numpy as np
    >>> from nhswim import Params, SlotCarModel, periodic_orbit
    >>> from nhswim.model import ChainModel, slot_car_spec
    >>> from nhswim.steady import chain_orbit
    >>> chain = chain_orbit(
    ...     ChainModel(slot_car_spec(Params.table1())), elements=10, degree=4, warm_periods=5
    ... )
    >>> slot = periodic_orbit(SlotCarModel(Params.table1()), elements=10, degree=4, solver="newton")
    >>> print(f"{chain.mean_speed:.12f} {slot.U_s:.12f}")  # m/s
    0.567999669250 0.567999669250
    >>> np.round(np.sort(np.abs(chain.floquet_multipliers)), 6)
    array([0.326198, 0.792308])
    """
    swimmer_family("model", model, (CHAIN,))
    elements, degree = chain_mesh(elements, degree, allow_large)
    scheme = choice("scheme", scheme, ("legendre", "radau"))
    solver = choice("solver", solver, ("auto", "newton", "ipopt"))
    solver_options = solver_options_arg("solver_options", solver_options)
    warm_periods = integer("warm_periods", warm_periods, 1, MAX_PERIODS)
    if solver == "auto" and solver_options:
        raise ValueError(
            f"solver_options = {solver_options!r} need solver='ipopt' or solver='newton' "
            "(solver='auto' runs both with their defaults)"
        )
    prob = chain_orbit_problem(model, elements, degree, scheme)
    g = model.gait if gait is None else real_vector("gait", gait)
    if g.shape != model.gait.shape:
        raise ValueError(f"gait has {g.size} values: need {model.gait.size} {model.gait_names}")
    if not g[0] > 0:
        raise ValueError(f"gait: omega = {g[0]!r} is out of range: must be > 0")
    if isinstance(initial, ChainOrbit):
        w0 = transfer_chain(initial, prob)
    elif initial is not None:
        w0 = real_vector("initial", initial)
        if w0.size != prob.n:
            raise ValueError(f"initial has {w0.size} entries; this mesh needs {prob.n}")
    else:
        w0 = _guess(model, prob, g, warm_periods)
    t0 = time.perf_counter()
    used = "newton" if solver == "auto" else solver
    w, status, iters, ok = _solve(prob, used, solver_options, w0, g)
    if not ok and solver == "auto":
        used = "ipopt"
        w, status, iters, ok = _solve(prob, used, None, w0, g)
    elapsed = time.perf_counter() - t0
    residual = float(np.max(np.abs(np.asarray(prob.residual(w, g)))))
    if not ok or not math.isfinite(residual) or residual > 1e-8:
        raise ConvergenceError("chain orbit (collocation)", status, iters, residual)
    orbit = make_chain_orbit(prob, w, g, CONVERGED, iters, elapsed, residual)
    orbit.solver = used
    return orbit


def _guess(model: ChainModel, prob: ChainOrbitProblem, g, periods: int) -> np.ndarray:
    import pandas as pd

    from nhswim.integrate._chain_simulate import final_stroke

    n = max(64, 4 * prob.elements)
    # a guess for Newton, which converges on the same orbit from it; tighter
    # tolerances cost IDAS 2-3x the time and change the orbit by < 1e-13
    t, Z = final_stroke(model, g, periods, n, rtol=1e-6, atol=1e-8)
    frame = pd.DataFrame({"t": t, **dict(zip(model.state_names, Z, strict=True))})
    return prob.guess_from(frame, 2 * math.pi / g[0])


def transfer_chain(initial: ChainOrbit, prob: ChainOrbitProblem) -> np.ndarray:
    """The unknowns of ``prob`` from a chain orbit (on the same mesh only)."""
    if initial.problem.core is not prob.core and initial.w.size != prob.n:
        raise ValueError(
            f"initial is a chain orbit on another mesh ({initial.problem.elements} elements of "
            f"degree {initial.problem.scheme.degree}); solve on its mesh or give none"
        )
    return initial.w


def _solve(prob, solver, options, w0, g):
    given = dict(options or {})
    S = build_solver("solver_options", solver, given, given, lambda: prob.solver(solver, given))
    p = prob.pvec(g)
    if solver == "ipopt":
        sol = S(x0=w0, p=p, lbg=0, ubg=0)
        st = S.stats()
        return (
            np.asarray(sol["x"]).ravel(),
            st["return_status"],
            int(st["iter_count"]),
            bool(st["success"]),
        )
    w = np.asarray(S(w0, p)).ravel()
    st = S.stats()
    return (
        w,
        st.get("return_status", "unknown"),
        int(st.get("iter_count", -1)),
        bool(st.get("success", False)),
    )
