"""Orthogonal collocation on finite elements: nodes, matrices and interpolation.

On each element the state is the Lagrange polynomial through its start and
the ``degree`` collocation points (Gauss--Legendre or Gauss--Radau nodes of
:func:`casadi.collocation_points`). The matrices below turn that polynomial
into the collocation equations, the end-of-element value and quadratures;
:func:`condensed_newton_step` is the Newton step of a periodic collocation
system, element by element; the helpers at the end sample an orbit
problem's polynomials (dense output, quadrature, the equations' defect
between nodes).
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field
from typing import Any

import casadi as ca
import numpy as np
from numpy.polynomial import polynomial as P

__all__ = ["CollocationScheme"]


@dataclass(frozen=True)
class CollocationScheme:
    """Collocation nodes and matrices on the unit interval.

    Parameters
    ----------
    degree : int
        Number of collocation points per element (1 to 9).
    scheme : {"legendre", "radau"}
        Gauss--Legendre points (order ``2 degree`` at the element ends) or
        Gauss--Radau points (order ``2 degree - 1``, last point at the end).

    Attributes
    ----------
    tau : numpy.ndarray
        ``degree + 1`` nodes: 0 and the collocation points.
    C : numpy.ndarray
        ``C[r, j]``: derivative of the ``r``-th Lagrange basis at node ``j``
        (``j >= 1``): ``x'(tau_j) = sum_r C[r, j] x_r``.
    D : numpy.ndarray
        Basis values at 1 (end of the element).
    B : numpy.ndarray
        Quadrature weights ``int_0^1 L_r``.

    See Also
    --------
    nhswim.periodic_orbit : Its ``degree`` and ``scheme`` choose the scheme.
    nhswim.steady.ChainOrbitProblem : The chain swimmer's collocation system.

    Examples
    --------
    Two Gauss--Legendre points on ``[0, 1]`` are ``1/2 -+ sqrt(3)/6``;
    two Gauss--Radau points are ``1/3`` and ``1``. With three Legendre
    points the quadrature weights are Gauss's ``5/18, 8/18, 5/18`` (the
    start node gets none), and every column of ``C`` differentiates a
    constant to zero.

    >>> import numpy as np
    >>> from nhswim.steady import CollocationScheme
    >>> np.round(CollocationScheme(2, "legendre").tau, 6)
    array([0.      , 0.211325, 0.788675])
    >>> np.round([0.5 - np.sqrt(3) / 6, 0.5 + np.sqrt(3) / 6], 6)
    array([0.211325, 0.788675])
    >>> radau = CollocationScheme(2, "radau")
    >>> np.round(radau.tau, 6), radau.order
    (array([0.      , 0.333333, 1.      ]), 3)
    >>> gauss = CollocationScheme(3)
    >>> np.round(gauss.B * 18, 6), gauss.order
    (array([0., 5., 8., 5.]), 6)
    >>> bool(np.allclose(gauss.C.sum(axis=0), 0.0, atol=1e-14))
    True
    """

    degree: int = 4
    scheme: str = "legendre"
    tau: np.ndarray = field(init=False, repr=False, compare=False)
    C: np.ndarray = field(init=False, repr=False, compare=False)
    D: np.ndarray = field(init=False, repr=False, compare=False)
    B: np.ndarray = field(init=False, repr=False, compare=False)
    _dcoef: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self):
        if int(self.degree) != self.degree or not 1 <= self.degree <= 9:
            raise ValueError(f"degree = {self.degree!r} is out of range: must be an integer 1 to 9")
        if self.scheme not in ("legendre", "radau"):
            raise ValueError(f"scheme = {self.scheme!r}: allowed values are 'legendre' and 'radau'")
        tau, C, D, B, dcoef = _matrices(int(self.degree), self.scheme)
        object.__setattr__(self, "tau", tau)
        object.__setattr__(self, "C", C)
        object.__setattr__(self, "D", D)
        object.__setattr__(self, "B", B)
        object.__setattr__(self, "_dcoef", dcoef)

    @property
    def order(self) -> int:
        """Order of accuracy at the element ends."""
        return 2 * self.degree if self.scheme == "legendre" else 2 * self.degree - 1

    def basis_derivative_at(self, s) -> np.ndarray:
        """Derivatives of the Lagrange basis (per unit local time); shape ``(len(s), d + 1)``."""
        s = np.atleast_1d(np.asarray(s, float))
        powers = s[:, None] ** np.arange(self._dcoef.shape[1] - 1, -1, -1)[None, :]
        return powers @ self._dcoef.T

    def basis_at(self, s) -> np.ndarray:
        """Lagrange basis values at local times ``s`` in [0, 1]; shape ``(len(s), degree + 1)``."""
        s = np.atleast_1d(np.asarray(s, float))
        tau = self.tau
        out = np.ones((s.size, tau.size))
        for r in range(tau.size):
            for q in range(tau.size):
                if q != r:
                    out[:, r] *= (s - tau[q]) / (tau[r] - tau[q])
        return out


@functools.lru_cache(maxsize=64)
def _matrices(degree: int, scheme: str):
    """Nodes, derivative, end-value and quadrature matrices (computed once per
    ``degree`` and ``scheme``; read-only arrays shared by equal schemes)."""
    tau = np.array([0.0] + list(ca.collocation_points(degree, scheme)))
    n = len(tau)
    # barycentric weights; C[r, j] = L_r'(tau_j) = (lam_r / lam_j) / (tau_j - tau_r) off
    # the diagonal, and the diagonal by the negative sum (each column of C
    # then differentiates a constant to exactly zero: without it the
    # round-off of the row sums biases fine meshes of high degree, like
    # 1e-14 / (element length))
    diff = tau[:, None] - tau[None, :]
    np.fill_diagonal(diff, 1.0)
    lam = 1.0 / np.prod(diff, axis=1)
    C = np.zeros((n, n))
    for j in range(n):
        for r in range(n):
            if r != j:
                C[r, j] = (lam[r] / lam[j]) / (tau[j] - tau[r])
        C[j, j] = -(np.sum(C[:, j]) - C[j, j])
    # end values and integrals of the basis by the product formula
    D = np.array([lam[r] * np.prod(np.delete(1.0 - tau, r)) for r in range(n)])
    xg, wg = np.polynomial.legendre.leggauss(n)
    xg = 0.5 * (xg + 1.0)
    B = np.array(
        [
            0.5 * np.sum(wg * lam[r] * np.prod(xg[:, None] - np.delete(tau, r)[None], 1))
            for r in range(n)
        ]
    )
    dcoef = np.zeros((n, n - 1))
    for r in range(n):
        others = np.delete(tau, r)
        basis = P.polyfromroots(others) / np.prod(tau[r] - others)
        dcoef[r, :] = P.polyder(basis)[::-1]
    for arr in (tau, C, D, B, dcoef):
        arr.flags.writeable = False
    return tau, C, D, B, dcoef


def condensed_newton_step(scheme: CollocationScheme, h: float, r_col, e, jac):
    """Newton step of a periodic collocation system by condensing the elements.

    The unknowns are the element starts ``X_k`` (``m`` states each) and the
    collocation states ``C_kj``; the equations are the collocation
    conditions ``sum_r C[r, j] x_r - h F(x_j) = 0`` and the continuity
    ``X_{k+1} - sum_r D_r x_r = 0`` (``X_K = X_0``: periodicity). Each
    element's linearised collocation conditions give its states as
    ``dC_k = a_k + B_k dX_k``, so the continuity becomes the element map
    ``dX_{k+1} = M_k dX_k + c_k`` and periodicity the ``m x m`` system
    ``(I - M_{K-1} ... M_0) dX_0 = q``. This is the Newton step of the whole
    system, exactly, at the cost of ``K`` small dense solves.

    Parameters
    ----------
    scheme : CollocationScheme
    h : float
        Element length in the time of the right-hand side ``F``.
    r_col : numpy.ndarray
        Collocation residuals, shape ``(K, d, m)``.
    e : numpy.ndarray
        Continuity residuals ``X_{k+1} - x_k(1)``, shape ``(K, m)``.
    jac : numpy.ndarray
        ``dF/dx`` at the collocation points, shape ``(K, d, m, m)``.

    Returns
    -------
    dX : numpy.ndarray
        Steps of the element starts, ``(K, m)``.
    dC : numpy.ndarray
        Steps of the collocation states, ``(K, d, m)``.
    monodromy : numpy.ndarray
        ``M_{K-1} ... M_0``: the linearised one-period map of the
        collocation equations (the monodromy matrix), ``(m, m)``.
    """
    K, d, m = r_col.shape
    GC, mGX, D1, D0 = _element_blocks(scheme, h, jac)
    rhs = np.empty((K, d * m, m + 1))
    np.negative(r_col.reshape(K, d * m), out=rhs[:, :, 0])
    rhs[:, :, 1:] = mGX
    # per element: a_k (column 0) and B_k (the others), then D-weighted sums of both
    sol = _stacked_solve(GC, rhs).reshape(K, d, m * (m + 1))
    Ds = (D1 @ sol).reshape(K, m, m + 1)
    M = Ds[:, :, 1:]
    M[:, range(m), range(m)] += D0
    c = Ds[:, :, 0] - e
    P, dX = _periodic_recursion(M, c)
    sol4 = sol.reshape(K, d, m, m + 1)
    dC = sol4[..., 0] + (sol4[..., 1:] @ dX[:, None, :, None])[..., 0]
    return dX, dC, P


def element_maps_product(scheme: CollocationScheme, h: float, jac) -> np.ndarray:
    """``M_{K-1} ... M_0`` of :func:`condensed_newton_step` alone (the monodromy)."""
    K, d, m, _ = jac.shape
    GC, mGX, D1, D0 = _element_blocks(scheme, h, jac)
    B = _stacked_solve(GC, np.broadcast_to(mGX, (K, d * m, m))).reshape(K, d, m * m)
    M = (D1 @ B).reshape(K, m, m)
    M[:, range(m), range(m)] += D0
    return _periodic_recursion(M, None)[0]


def _periodic_recursion(M, c):
    """``P = M_{K-1} ... M_0`` and the periodic solution of ``x_{k+1} = M_k x_k + c_k``.

    Returns ``(P, x)`` (``x`` None when ``c`` is None). The recursion runs on
    Python floats for two states (a loop over NumPy 2 x 2 products costs
    several times more), on arrays otherwise.
    """
    K, m, _ = M.shape
    if m != 2:
        P = np.eye(m)
        q = np.zeros(m)
        for k in range(K):
            P = M[k] @ P
            if c is not None:
                q = M[k] @ q + c[k]
        if c is None:
            return P, None
        x = np.empty((K, m))
        x[0] = np.linalg.solve(np.eye(m) - P, q)
        for k in range(K - 1):
            x[k + 1] = M[k] @ x[k] + c[k]
        return P, x
    p00, p01, p10, p11 = 1.0, 0.0, 0.0, 1.0
    Ml = M.reshape(K, 4).tolist()
    if c is None:
        for a, b, cc, d in Ml:
            p00, p01, p10, p11 = (
                a * p00 + b * p10,
                a * p01 + b * p11,
                cc * p00 + d * p10,
                cc * p01 + d * p11,
            )
        return np.array([[p00, p01], [p10, p11]]), None
    q0 = q1 = 0.0
    cl = c.tolist()
    for (a, b, cc, d), (c0, c1) in zip(Ml, cl, strict=True):
        p00, p01, p10, p11 = (
            a * p00 + b * p10,
            a * p01 + b * p11,
            cc * p00 + d * p10,
            cc * p01 + d * p11,
        )
        q0, q1 = a * q0 + b * q1 + c0, cc * q0 + d * q1 + c1
    P = np.array([[p00, p01], [p10, p11]])
    a, b, cc, d = 1.0 - p00, -p01, -p10, 1.0 - p11
    det = a * d - b * cc
    if det == 0.0 or not math.isfinite(det):
        raise np.linalg.LinAlgError("I - monodromy is singular")
    x0, x1 = (d * q0 - b * q1) / det, (a * q1 - cc * q0) / det
    xs = [x0, x1]
    for (a, b, cc, d), (c0, c1) in zip(Ml[:-1], cl, strict=False):
        x0, x1 = a * x0 + b * x1 + c0, cc * x0 + d * x1 + c1
        xs += (x0, x1)
    return P, np.array(xs).reshape(K, 2)


def _element_blocks(scheme: CollocationScheme, h: float, jac):
    """Jacobians of each element's collocation conditions by its states ``(K, dm, dm)``;
    minus their Jacobian by its start ``(dm, m)`` (the same for every element); the
    end-value weights ``D[1:]`` and ``D[0]``."""
    K, d, m, _ = jac.shape
    tiled, mGX, scatter, D1, D0 = _block_pattern(scheme, m, K)
    # the constant part, less h dF/dx placed on the block diagonal (a 0/1 matrix)
    GC = tiled - (h * jac.reshape(K, d * m * m)) @ scatter
    return GC.reshape(K, d * m, d * m), mGX, D1, D0


@functools.lru_cache(maxsize=64)
def _block_pattern(scheme: CollocationScheme, m: int, K: int):
    """The constant parts of :func:`_element_blocks` (cached per scheme, states, elements)."""
    d = scheme.degree
    eye = np.eye(m)
    base = np.kron(scheme.C[1:, 1:].T, eye)
    GX = np.kron(scheme.C[0, 1:][:, None], eye)
    j, a, b = np.meshgrid(np.arange(d), np.arange(m), np.arange(m), indexing="ij")
    rows, cols = (j * m + a).ravel(), (j * m + b).ravel()
    scatter = np.zeros((d * m * m, (d * m) ** 2))
    scatter[np.arange(d * m * m), rows * (d * m) + cols] = 1.0
    tiled = np.tile(base.ravel(), (K, 1))
    mGX = -GX
    D1 = np.array(scheme.D[1:])
    for arr in (tiled, mGX, scatter, D1):
        arr.flags.writeable = False
    return tiled, mGX, scatter, D1, float(scheme.D[0])


try:
    # the gufunc behind numpy.linalg.solve, without its wrapper's checks (a third
    # of the time on a stack of small systems); a singular block gives NaN, not
    # an error: the callers test their results for finiteness
    from numpy.linalg import _umath_linalg

    _stacked_solve_ufunc: Any = _umath_linalg.solve
except (ImportError, AttributeError):  # pragma: no cover - a numpy without it
    _stacked_solve_ufunc = None


def _stacked_solve(A, b):
    """``numpy.linalg.solve`` of a stack of float systems (NaN where one is singular)."""
    if _stacked_solve_ufunc is None:  # pragma: no cover
        return np.linalg.solve(A, b)
    with np.errstate(all="ignore"):
        return _stacked_solve_ufunc(A, b, signature="dd->d")


# ----------------------------------------------------------------------------
# What the orbit problems share: the eigenvalues of a monodromy matrix, the
# scaled defect of the equations of motion between the nodes and Fourier
# coefficients by a quadrature rule.


def _ode_defect(x, slope, f, g, T: float) -> float:
    """Scaled residual of the equations of motion between the collocation nodes."""
    scale = np.maximum(np.max(np.abs(x), axis=1), 1e-12)
    res = np.abs(slope - np.vstack([f, g])) * T / scale[:, None]
    return float(np.max(res))


def _eigvals(M: np.ndarray) -> np.ndarray:
    """Eigenvalues of a matrix (2 x 2 in closed form, ascending real part)."""
    if M.shape != (2, 2):
        return np.linalg.eigvals(M)
    tr, det = M[0, 0] + M[1, 1], M[0, 0] * M[1, 1] - M[0, 1] * M[1, 0]
    disc = complex(0.25 * tr * tr - det)
    root = disc**0.5
    mu = np.array([0.5 * tr - root, 0.5 * tr + root])
    return mu.real if disc.real >= 0 else mu


def _quadrature_fourier(s, wts, v, th, harmonics: int, rows=None) -> dict:
    """Fourier coefficients of ``v`` and ``theta`` by the orbit's quadrature rule
    (``rows``: the weighted cosine and sine rows of :func:`_fourier_rows`)."""
    cos, sin = rows if rows is not None else _fourier_rows(s, wts, harmonics)
    kk = np.arange(harmonics + 1)
    return {
        "k": kk,
        "v_cos": cos @ v,
        "v_sin": sin @ v,
        "theta_cos": cos @ th,
        "theta_sin": sin @ th,
    }


def _fourier_rows(s, wts, harmonics: int):
    """Weighted cosine and sine rows of the quadrature."""
    kk = np.arange(harmonics + 1)[:, None]
    scale = np.where(kk == 0, 1.0, 2.0)
    cos = scale * np.cos(2 * math.pi * kk * s) * wts
    sin = scale * np.sin(2 * math.pi * kk * s) * wts
    return cos, sin
