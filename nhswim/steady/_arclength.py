"""Pseudo-arclength continuation of the zeros of ``G(w, mu) = 0``.

A general engine, independent of the swimmer: it follows a branch of
solutions ``(w, mu)`` of a square CasADi system through folds, where a
natural-parameter method (fix ``mu``, solve for ``w``) must stop. Each step
predicts along the secant of the last two points, then corrects with Newton's
method on the system augmented by the pseudo-arclength condition

.. math:: \\langle z - z_\\text{pred}, t \\rangle_W = 0, \\qquad z = (w, \\mu),

with ``t`` the unit secant and ``W`` a weight that balances the ``n``
state entries against the one parameter. The step length adapts to the
Newton iteration count and is halved on failure.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, field
from typing import Any

import casadi as ca
import numpy as np

from nhswim._errors import NhswimError

__all__ = ["ArclengthSolver", "BranchPoint", "ContinuationError"]


class ContinuationError(NhswimError):
    """A branch could not be continued.

    Parameters
    ----------
    message : str
        Where and why the branch stopped.
    branch : object
        What was computed before the stop.
    where : float
        Parameter value at the last converged point.

    Attributes
    ----------
    branch : object
        What was computed before the stop (a list of points or a
        :class:`pandas.DataFrame`, depending on the caller).
    where : float
        Parameter value at the last converged point.

    See Also
    --------
    nhswim.continuation : Raises it when a point cannot be solved.
    nhswim.steady.ArclengthSolver : The branch-following engine.

    Examples
    --------
    A caller keeps what was computed before the stop (here a stand-in for
    the rows :func:`~nhswim.continuation` attaches):

    >>> import nhswim
    >>> from nhswim import ContinuationError
    >>> try:
    ...     raise ContinuationError("stopped at omega = 9.5", branch=[6.0, 7.0, 8.0], where=8.0)
    ... except ContinuationError as err:
    ...     print(err.where, len(err.branch), isinstance(err, nhswim.NhswimError))
    8.0 3 True
    """

    def __init__(self, message: str, branch, where: float):
        self.branch = branch
        self.where = float(where)
        super().__init__(message)


@dataclass
class BranchPoint:
    """One converged point of a branch.

    Parameters
    ----------
    w : numpy.ndarray
        The state part of the solution.
    mu : float
        The parameter.
    s : float
        Weighted arclength from the first point of the branch (the sum of
        the weighted distances between consecutive points).
    iterations : int
        Newton iterations of its correction (0 for the two given points).
    tangent_mu : float
        Parameter component of the unit secant tangent at the point (NaN
        until set); its sign change marks a fold.
    events : list of str
        ``"fold"`` when the tangent's parameter component changed sign
        between the previous point and this one.

    See Also
    --------
    nhswim.steady.ArclengthSolver : Its ``follow`` returns them.

    Examples
    --------
    Along the parabola ``mu = w**2`` (a fold at ``mu = 0``), from
    ``w = -1`` to beyond ``w = 1``: with one state entry the weighted
    arclength is the length of the polygon through the points, close to the
    curve's own arclength ``[w sqrt(1 + 4 w^2) / 2 + asinh(2 w) / 4]``.

    >>> import casadi as ca
    >>> import numpy as np
    >>> from nhswim.steady import ArclengthSolver
    >>> w, mu, p = ca.SX.sym("w"), ca.SX.sym("mu"), ca.SX.sym("p", 0, 1)
    >>> solver = ArclengthSolver(ca.Function("G", [w, mu, p], [w**2 - mu]))
    >>> pts, _ = solver.follow(
    ...     (np.array([-1.0]), 1.0), (np.array([-0.95]), 0.9025), lambda m: m > 1.0,
    ...     step=0.1, min_step=1e-4, max_step=0.3,
    ... )
    >>> def arc(x):
    ...     return x * np.sqrt(1 + 4 * x**2) / 2 + np.arcsinh(2 * x) / 4
    >>> last = pts[-1]
    >>> print(f"{last.s:.2f} {arc(last.w[0]) - arc(-1.0):.2f}")
    2.98 2.98
    >>> [pt.events for pt in pts].count(["fold"]), pts[1].tangent_mu < 0 < last.tangent_mu
    (1, True)
    """

    w: np.ndarray
    mu: float
    s: float
    iterations: int
    tangent_mu: float = math.nan
    events: list = field(default_factory=list)


class ArclengthSolver:
    """Newton corrector for the augmented pseudo-arclength system.

    Parameters
    ----------
    residual : casadi.Function
        ``G(w, mu, p) -> g`` with ``g`` of the size of ``w`` (square), ``mu``
        a scalar and ``p`` fixed parameters (may be empty).
    tol : float
        Absolute tolerance on the residual's max norm.
    max_iter : int
        Newton iterations per correction.

    See Also
    --------
    nhswim.continuation : Uses it for orbits (``arclength=True``).
    nhswim.steady.BranchPoint : The points it returns.
    nhswim.ContinuationError : What the orbit continuation raises on a stop.

    Examples
    --------
    The branch of ``w**2 - mu = 0`` from ``(w, mu) = (-1, 1)`` turns at the
    fold ``mu = 0`` (where fixing ``mu`` and solving for ``w`` fails) and
    comes back to ``mu > 1`` on the ``w > 0`` half; every point solves the
    equation to round-off and the fold is reported.

    >>> import casadi as ca
    >>> import numpy as np
    >>> from nhswim.steady import ArclengthSolver
    >>> w, mu, p = ca.SX.sym("w"), ca.SX.sym("mu"), ca.SX.sym("p", 0, 1)
    >>> solver = ArclengthSolver(ca.Function("G", [w, mu, p], [w**2 - mu]))
    >>> pts, reason = solver.follow(
    ...     (np.array([-1.0]), 1.0), (np.array([-0.95]), 0.9025), lambda m: m > 1.0,
    ...     step=0.1, min_step=1e-4, max_step=0.3,
    ... )
    >>> reason
    'reached the end of the parameter range'
    >>> print(f"{min(pt.mu for pt in pts):.3f} {pts[-1].w[0]:.4f} {np.sqrt(pts[-1].mu):.4f}")
    0.001 1.0098 1.0098
    >>> bool(max(abs(pt.w[0] ** 2 - pt.mu) for pt in pts) < 1e-12)
    True
    >>> [i for i, pt in enumerate(pts) if "fold" in pt.events]
    [16]
    """

    def __init__(self, residual: ca.Function, *, tol: float = 1e-10, max_iter: int = 12):
        # the augmented system in the residual's own symbol type (SX or MX)
        sym: Any = ca.SX if residual.is_a("SXFunction") else ca.MX
        w = sym.sym("w", residual.size1_in(0))
        mu = sym.sym("mu")
        p = sym.sym("p", residual.size1_in(2), residual.size2_in(2))
        g = residual(w, mu, p)
        z = ca.vertcat(w, mu)
        self.n = residual.size1_in(0)
        zp = sym.sym("zp", self.n + 1)
        tw = sym.sym("tw", self.n + 1)  # weighted tangent
        aug = ca.vertcat(g, ca.dot(z - zp, tw))
        self._newton_fun = ca.Function("aug", [z, zp, tw, p], [aug, ca.jacobian(aug, z)])
        self._residual = residual
        self.tol = tol
        self.max_iter = max_iter

    def correct(self, z0: np.ndarray, tw: np.ndarray, p) -> tuple[np.ndarray, int, float]:
        """Newton from the prediction ``z0``; returns ``(z, iterations, residual)``."""
        import scipy.sparse.linalg as spla

        z = np.array(z0, float)
        res = math.inf
        for it in range(1, self.max_iter + 1):
            F, J = self._newton_fun(z, z0, tw, p)
            F = np.asarray(F).ravel()
            res = float(np.max(np.abs(F)))
            if not np.isfinite(res):
                return z, it, res
            dz = spla.spsolve(J.sparse().tocsc(), -F)
            if not np.all(np.isfinite(dz)):
                return z, it, math.inf
            z = z + dz
            if np.max(np.abs(dz)) < 1e-13 * (1 + np.max(np.abs(z))) or res < self.tol * 1e-3:
                F, _ = self._newton_fun(z, z0, tw, p)
                return z, it, float(np.max(np.abs(np.asarray(F))))
        F, _ = self._newton_fun(z, z0, tw, p)
        return z, self.max_iter, float(np.max(np.abs(np.asarray(F))))

    def follow(
        self,
        first: tuple[np.ndarray, float],
        second: tuple[np.ndarray, float],
        stop: Callable[[float], bool],
        *,
        p=None,
        step: float,
        min_step: float,
        max_step: float,
        max_points: int = 1000,
        weight: float | None = None,
        on_point: Callable[[BranchPoint], None] | None = None,
    ) -> tuple[list[BranchPoint], str]:
        """Follow the branch through two converged points until ``stop(mu)``.

        Returns the points (the two given first) and the reason it ended.
        """
        p = np.zeros((0, 1)) if p is None else p
        n = self.n
        wgt = np.full(n + 1, (1.0 / n) if weight is None else weight)
        wgt[-1] = 1.0
        pts = [
            BranchPoint(np.asarray(first[0], float), float(first[1]), 0.0, 0),
            BranchPoint(np.asarray(second[0], float), float(second[1]), 0.0, 0),
        ]
        z_prev = np.append(pts[0].w, pts[0].mu)
        z_cur = np.append(pts[1].w, pts[1].mu)
        pts[1].s = _wnorm(z_cur - z_prev, wgt)
        h = step
        reason = f"reached max_points = {max_points}"
        while len(pts) < max_points:
            sec = z_cur - z_prev
            t = sec / _wnorm(sec, wgt)
            pts[-1].tangent_mu = float(t[-1])
            z_new, iters, res, h = self._step(z_cur, t, h, min_step, wgt, p)
            if z_new is None:
                reason = (
                    f"no convergence with the step reduced below min_step = {min_step:g} "
                    f"after mu = {pts[-1].mu:.8g} (last residual {res:.3g})"
                )
                break
            pt = BranchPoint(
                z_new[:-1], float(z_new[-1]), pts[-1].s + _wnorm(z_new - z_cur, wgt), iters
            )
            new_t = (z_new - z_cur) / _wnorm(z_new - z_cur, wgt)
            pt.tangent_mu = float(new_t[-1])
            if np.sign(pt.tangent_mu) != np.sign(pts[-1].tangent_mu) and pts[-1].tangent_mu != 0:
                pt.events.append("fold")
            pts.append(pt)
            if on_point is not None:
                on_point(pt)
            z_prev, z_cur = z_cur, z_new
            h = min(max_step, h * 1.5) if iters <= 3 else (h * 0.7 if iters > 6 else h)
            if stop(pt.mu):
                reason = "reached the end of the parameter range"
                break
        return pts, reason

    def _step(self, z_cur, t, h: float, min_step: float, wgt, p):
        """Predict along the tangent ``t`` and correct, halving ``h`` until the
        corrector converges; ``z_new`` is None when ``h`` falls below ``min_step``.

        Returns ``(z_new, iterations, residual, h)``.
        """
        iters, res = 0, math.inf
        while h >= min_step:
            z_new, iters, res = self.correct(z_cur + h * t, wgt * t, p)
            if res < self.tol:
                return z_new, iters, res, h
            h *= 0.5
        return None, iters, res, h


def _wnorm(x, w) -> float:
    return float(np.sqrt(np.sum(w * x * x)))
