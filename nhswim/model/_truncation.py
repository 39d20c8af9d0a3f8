"""Polynomial truncation of model equations with a bookkeeping parameter.

Each variable declared *small* is replaced by ``eps * variable``; the
expression is expanded in a Taylor series in ``eps`` about zero with
:func:`casadi.taylor` and ``eps`` is set back to one. Variables that are not
declared small (the forward speed, a drag force symbol, the parameters) are
untouched and enter the coefficients exactly.
"""

from __future__ import annotations

from collections.abc import Sequence

import casadi as ca

__all__ = ["truncate", "order_in"]


def truncate(expr: ca.SX, small: Sequence[ca.SX], order: int) -> ca.SX:
    """Expand ``expr`` to ``order`` in the small variables.

    Parameters
    ----------
    expr : casadi.SX
        Expression (any shape).
    small : sequence of casadi.SX
        Scalar symbols treated as of first order in the bookkeeping
        parameter.
    order : int
        Highest total order kept (>= 0).

    Returns
    -------
    casadi.SX
        The polynomial part of ``expr`` of total degree <= ``order`` in the
        small variables.

    Raises
    ------
    ValueError
        When ``order`` is not an integer >= 0.

    See Also
    --------
    nhswim.model.order_in : The degrees an expression has.
    nhswim.SlotCarModel : ``truncated`` gives the cubic slot-car model.
    nhswim.SlotCarEquations : ``truncated`` truncates every expression.

    Examples
    --------
    The cubic truncation of ``sin(x)`` is ``x - x^3 / 6``; a variable
    that is not small (here ``v``) enters its coefficients exactly:

    >>> import casadi as ca
    >>> from nhswim.model import truncate
    >>> x, v = ca.SX.sym("x"), ca.SX.sym("v")
    >>> cubic = ca.Function("cubic", [x, v], [truncate(ca.sin(v * x), [x], 3)])
    >>> round(float(cubic(0.1, 2.0)), 6), round(2.0 * 0.1 - (2.0 * 0.1) ** 3 / 6, 6)
    (0.198667, 0.198667)
    """
    if int(order) != order or order < 0:
        raise ValueError(f"order = {order!r} is out of range: must be an integer >= 0")
    eps = ca.SX.sym("eps")
    small_v = ca.vertcat(*small)
    scaled = ca.substitute(ca.SX(expr), small_v, eps * small_v)
    series = ca.taylor(scaled, eps, 0, int(order))
    return ca.simplify(ca.substitute(series, eps, ca.SX(1.0)))


def order_in(expr: ca.SX, small: Sequence[ca.SX], max_order: int = 12, tol: float = 0.0):
    """Lowest and highest total degree of ``expr`` in the small variables.

    The expression is scaled as in :func:`truncate` and its Taylor
    coefficients in the bookkeeping parameter are tested for being
    identically zero (structurally zero, or zero at random points).

    Parameters
    ----------
    expr : casadi.SX
        A scalar expression.
    small : sequence of casadi.SX
        Scalar symbols of first order.
    max_order : int
        Highest degree tested.
    tol : float
        A coefficient counts as zero when its values at the test points are
        at most ``tol * k!`` in magnitude (``k`` the degree).

    Returns
    -------
    tuple of int
        ``(lowest, highest)`` degree present up to ``max_order``; ``highest``
        equals ``max_order`` when the expression is not a polynomial of lower
        degree. ``(None, None)`` for an expression that is zero.

    See Also
    --------
    nhswim.model.truncate : Keeps the terms up to a degree.

    Examples
    --------
    >>> import casadi as ca
    >>> from nhswim.model import order_in
    >>> x, y = ca.SX.sym("x"), ca.SX.sym("y")
    >>> order_in(x**2 + x**3 * y, [x]), order_in(x**2 + x**3 * y, [x, y])
    ((2, 3), (2, 4))

    ``cos(x) - 1`` starts at degree 2 and is no polynomial:

    >>> order_in(ca.cos(x) - 1, [x], max_order=8)
    (2, 8)
    """
    import numpy as np

    eps = ca.SX.sym("eps")
    small_v = ca.vertcat(*small)
    scaled = ca.substitute(ca.SX(expr), small_v, eps * small_v)
    syms = ca.symvar(scaled)
    syms = [s for s in syms if not ca.is_equal(s, eps)]
    rng = np.random.default_rng(1)
    points = rng.uniform(0.3, 1.3, size=(len(syms), 5))
    coeff = scaled
    present = []
    factorial = 1.0
    for k in range(max_order + 1):
        at0 = ca.substitute(coeff, eps, ca.SX(0.0))
        fun = ca.Function("c", syms, [at0])
        vals = np.array([float(fun(*points[:, j])) for j in range(points.shape[1])])
        if np.any(np.abs(vals) > tol * factorial):
            present.append(k)
        coeff = ca.jacobian(coeff, eps)
        factorial *= k + 1
    if not present:
        return (None, None)
    return (present[0], present[-1])
