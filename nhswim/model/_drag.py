"""The head's laminar skin-friction drag, ``D = b |v|^(3/2) sign(v)``.

Automatic differentiation of ``v sqrt(|v|)`` at ``v = 0`` multiplies an
infinite derivative of the square root by zero and returns NaN, although the
true derivative ``(3/2) b sqrt(|v|)`` is zero there. Simulation from rest
needs that derivative (IDAS builds Jacobians, and its first step starts at
``v = 0``), so the law is written with a branch that is exactly zero at the
origin: CasADi differentiates each branch on its own and selects, and the
untaken branch's NaN never propagates.
"""

from __future__ import annotations

import casadi as ca
import numpy as np

__all__ = ["drag_force", "drag_force_numpy"]


def drag_force(v, b):
    """Drag force on the head as a CasADi expression, N.

    Parameters
    ----------
    v : casadi.SX or casadi.MX
        Forward speed of the head, m/s.
    b : float or casadi.SX
        Lumped drag coefficient, N (m/s)^(-3/2).

    Returns
    -------
    casadi.SX or casadi.MX
        ``b |v|^(3/2) sign(v)``: positive for forward motion; it acts against
        the motion. Its derivative is exact, also at ``v = 0``.

    See Also
    --------
    nhswim.blasius_drag_coefficient : ``b`` from the fluid and the fin.
    nhswim.model.LinkDrag : Drag laws of a chain swimmer.
    nhswim.calibrate_drag : ``b`` fitted to a measured speed.

    Examples
    --------
    At 0.25 m/s with ``b = 2 N (m/s)^-1.5`` the drag is
    ``2 * 0.25^1.5 = 0.25 N``; its slope ``(3/2) b sqrt(|v|)`` is
    ``1.5 N s/m`` there and zero (not NaN) at rest:

    >>> import casadi as ca
    >>> from nhswim.model import drag_force
    >>> v = ca.SX.sym("v")
    >>> D = drag_force(v, 2.0)
    >>> f = ca.Function("f", [v], [D, ca.jacobian(D, v)])
    >>> [float(x) for x in f(0.25)], [float(x) for x in f(0.0)]
    ([0.25, 1.5], [0.0, 0.0])
    >>> float(f(-0.25)[0])  # against the motion either way
    -0.25
    """
    return b * ca.if_else(v != 0, v * ca.sqrt(ca.fabs(v)), 0)


def drag_force_numpy(v, b: float):
    """NumPy version of :func:`drag_force` (array in, array out), N."""
    v = np.asarray(v, dtype=float)
    return b * v * np.sqrt(np.abs(v))
