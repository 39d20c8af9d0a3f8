"""Floquet multipliers of a periodic orbit from IDAS forward sensitivities.

The one-stroke map of ``(v, theta)`` is integrated by IDAS and
differentiated by CasADi; the eigenvalues of its Jacobian (the monodromy
matrix) are the Floquet multipliers. The collocation orbit gives the same
matrix from its own equations (``OrbitProblem.monodromy``); this is the
independent check.
"""

from __future__ import annotations

from typing import Any

import casadi as ca
import numpy as np

from nhswim.model._slotcar import SlotCarModel

__all__ = ["floquet_multipliers"]


def floquet_multipliers(model: SlotCarModel, x0, *, rtol: float = 1e-10, atol: float = 1e-12):
    """Floquet multipliers and one-stroke map of ``(v, theta)`` from IDAS sensitivities.

    Parameters
    ----------
    model : SlotCarModel
        The model (its parameters are used).
    x0 : array_like
        ``(v, theta)`` at ``t = 0`` on the orbit (m/s, rad).
    rtol, atol : float
        IDAS tolerances of the one-stroke integration (relative; absolute,
        in m/s and rad).

    Returns
    -------
    multipliers : numpy.ndarray
        Eigenvalues of the monodromy matrix.
    end_state : numpy.ndarray
        ``(v, theta)`` after one stroke.

    See Also
    --------
    nhswim.periodic_orbit : Gives the orbit's start and the multipliers from
        its collocation equations.
    nhswim.PeriodicOrbit : Its ``floquet_multipliers`` and ``stable``.

    Examples
    --------
    From the start of the collocation orbit, one stroke returns to it; the
    IDAS multipliers agree with the collocation ones, and their product is
    ``exp`` of the stroke integral of the divergence of the vector field
    (Liouville's formula), computed here independently from the equations.

    >>> import casadi as ca
    >>> import numpy as np
    >>> from nhswim import Params, SlotCarModel, periodic_orbit
    >>> from nhswim.steady import floquet_multipliers
    >>> model = SlotCarModel(Params.table1())
    >>> orbit = periodic_orbit(model, elements=10, degree=4, solver="newton")
    >>> mult, end = floquet_multipliers(model, orbit.initial_state)
    >>> bool(np.max(np.abs(end - orbit.initial_state)) < 1e-8)
    True
    >>> np.round(np.sort(np.abs(mult)), 6), np.round(np.sort(np.abs(orbit.floquet_multipliers)), 6)
    (array([0.326198, 0.792308]), array([0.326198, 0.792308]))
    >>> sym, ex = model.symbols, model.expressions
    >>> x = ca.vertcat(sym["v"], sym["theta"])
    >>> rhs = ca.vertcat(ex["vdot"], ex["thetadot"])
    >>> div = ca.Function("div", [x, sym["t"]], [ca.trace(ca.jacobian(rhs, x))])
    >>> t = np.linspace(0.0, orbit.period, 64, endpoint=False)
    >>> wave = orbit.evaluate(t)
    >>> mean_div = np.mean([float(div([v, th], ti)) for v, th, ti in zip(wave.v, wave.theta, t)])
    >>> print(f"{np.exp(mean_div * orbit.period):.6f} {abs(np.prod(mult)):.6f}")
    0.258449 0.258449
    """
    key = ("monodromy", rtol, atol)
    F = model._integrators.get(key)
    if F is None:
        s = model.symbols
        x = ca.vertcat(s["v"], s["theta"])
        dae: dict[str, Any] = {
            "x": x,
            "t": s["t"],
            "ode": ca.vertcat(model.expressions["vdot"], model.expressions["thetadot"]),
        }
        integ = ca.integrator(
            "monodromy", "idas", dae, 0.0, model.params.period, {"reltol": rtol, "abstol": atol}
        )
        X = ca.MX.sym("x0", 2)
        xf = integ(x0=X)["xf"]
        F = ca.Function("monodromy", [X], [xf, ca.jacobian(xf, X)])
        model._integrators[key] = F
    xf, M = F(np.asarray(x0, float))
    return np.linalg.eigvals(np.asarray(M)), np.asarray(xf).ravel()
