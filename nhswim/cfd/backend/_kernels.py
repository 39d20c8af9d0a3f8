"""Compiled (Numba) kernels of the ``"numba"`` backend (imported only when Numba is).

Each kernel is one pass over a 2-D array that does what the NumPy
reference in :mod:`nhswim.cfd.flow.operators` and :mod:`nhswim.cfd.flow.solver` does in
a sequence of whole-array operations, in the same order of floating-point
operations where that costs nothing (so most values agree bit for bit; the
elliptic solves differ by round-off).  Rows (the first index) are shared out
between threads with ``prange``; no reduction spans threads except through
per-row partial results, so a result does not depend on the thread count.

No ``fastmath``: the operations are not reordered or contracted.
"""

from __future__ import annotations

import importlib
from collections.abc import Callable
from typing import Any

import numpy as np


def _missing_numba(*_args: Any, **_kwargs: Any) -> Callable[[Callable[..., Any]], Any]:
    """Stand-in for :func:`numba.njit` when Numba is missing: calls raise ImportError."""

    def decorate(func: Callable[..., Any]) -> Callable[..., Any]:
        def missing(*_a: Any, **_k: Any) -> Any:
            raise ImportError(f'{func.__name__} needs Numba: pip install "nhswim[fast]"')

        missing.__name__ = missing.__qualname__ = func.__name__
        missing.__doc__ = func.__doc__
        return missing

    return decorate


# imported by name so that Numba's typed overloads of ``njit`` (which do not
# take options as ``**kwargs``) do not stand between the kernels and mypy
try:
    _numba: Any = importlib.import_module("numba")
except ImportError:  # importable without Numba (docs, doctests); the kernels then refuse
    _numba = None

njit: Callable[..., Any] = _missing_numba if _numba is None else _numba.njit
prange: Callable[..., Any] = range if _numba is None else _numba.prange


_JIT = {"cache": True, "nogil": True}


@njit(parallel=True, **_JIT)
def corner_flux(up, vp, wy_lo, wy_hi, wx_lo, wx_hi, uv):  # pragma: no cover - compiled
    """``uv[i, j] = u(y-interpolated) * v(x-interpolated)`` at the cell corners."""
    n0, n1 = uv.shape
    for i in prange(n0):
        for j in range(n1):
            uy = up[i + 1, j] * wy_lo[j] + up[i + 1, j + 1] * wy_hi[j]
            vx = vp[i, j + 1] * wx_lo[i] + vp[i + 1, j + 1] * wx_hi[i]
            uv[i, j] = uy * vx


@njit(parallel=True, **_JIT)
def explicit_u(
    up,
    uv,
    u,
    hu_prev,
    p,
    inv_dx_ext,
    inv_hx,
    inv_hy,
    inv_dy,
    s1,
    s0,
    c,
    sg,
    periodic,
    beta,
    rhs,
    cu,
    uhat,
):  # pragma: no cover - compiled
    """Convection, Laplacian, AB2, pressure gradient of ``u`` in one pass.

    ``cu = div(u u)``; ``rhs = s1 cu + s0 hu_prev + c u - lap u + sg dp/dx``
    (the gradient on the unknown faces only); ``uhat = -beta rhs + beta lap``
    when ``uhat`` has rows (the provisional velocity for a body-force hook).
    """
    n0, n1 = u.shape
    want_hat = uhat.shape[0] > 0
    has_prev = s0 != 0.0
    for i in prange(n0):
        q = 0.25 * inv_hx[i]
        for j in range(n1):
            a = up[i + 1, j + 1] + up[i + 2, j + 1]
            b = up[i, j + 1] + up[i + 1, j + 1]
            conv = (a * a - b * b) * q + (uv[i, j + 1] - uv[i, j]) * inv_dy[j]
            u0 = up[i + 1, j + 1]
            fxh = (up[i + 2, j + 1] - u0) * inv_dx_ext[i + 1]
            fxl = (u0 - up[i, j + 1]) * inv_dx_ext[i]
            lap = (fxh - fxl) * inv_hx[i]
            fyh = (up[i + 1, j + 2] - u0) * inv_hy[j + 1]
            fyl = (u0 - up[i + 1, j]) * inv_hy[j]
            lap = lap + (fyh - fyl) * inv_dy[j]
            r = conv * s1
            if has_prev:
                r = r + hu_prev[i, j] * s0
            r = r + u[i, j] * c
            r = r - lap
            if 0 < i < n0 - 1:
                r = r + ((p[i, j] - p[i - 1, j]) * inv_hx[i]) * sg
            elif i == 0 and periodic:
                r = r + (sg * (p[0, j] - p[n0 - 2, j])) * inv_hx[0]
            rhs[i, j] = r
            cu[i, j] = conv
            if want_hat:
                uhat[i, j] = r * (-beta) + beta * lap


@njit(parallel=True, **_JIT)
def explicit_v(
    vp,
    uv,
    v,
    hv_prev,
    p,
    inv_hx,
    inv_dx,
    inv_dy_ext,
    inv_hy,
    s1,
    s0,
    c,
    sg,
    periodic,
    beta,
    rhs,
    cv,
    vhat,
):  # pragma: no cover - compiled
    """The same as :func:`explicit_u` for ``v`` (gradient along y)."""
    n0, n1 = v.shape
    want_hat = vhat.shape[0] > 0
    has_prev = s0 != 0.0
    for i in prange(n0):
        for j in range(n1):
            a = vp[i + 1, j + 2] + vp[i + 1, j + 1]
            b = vp[i + 1, j + 1] + vp[i + 1, j]
            conv = (a * a - b * b) * (0.25 * inv_hy[j]) + (uv[i + 1, j] - uv[i, j]) * inv_dx[i]
            v0 = vp[i + 1, j + 1]
            fxh = (vp[i + 2, j + 1] - v0) * inv_hx[i + 1]
            fxl = (v0 - vp[i, j + 1]) * inv_hx[i]
            lap = (fxh - fxl) * inv_dx[i]
            fyh = (vp[i + 1, j + 2] - v0) * inv_dy_ext[j + 1]
            fyl = (v0 - vp[i + 1, j]) * inv_dy_ext[j]
            lap = lap + (fyh - fyl) * inv_hy[j]
            r = conv * s1
            if has_prev:
                r = r + hv_prev[i, j] * s0
            r = r + v[i, j] * c
            r = r - lap
            if 0 < j < n1 - 1:
                r = r + ((p[i, j] - p[i, j - 1]) * inv_hy[j]) * sg
            elif j == 0 and periodic:
                r = r + (sg * (p[i, 0] - p[i, n1 - 2])) * inv_hy[0]
            rhs[i, j] = r
            cv[i, j] = conv
            if want_hat:
                vhat[i, j] = r * (-beta) + beta * lap


@njit(parallel=True, **_JIT)
def add_forcing(rhs, f, scale):  # pragma: no cover - compiled
    """``rhs += scale * f`` in place."""
    n0, n1 = rhs.shape
    for i in prange(n0):
        for j in range(n1):
            rhs[i, j] += scale * f[i, j]


@njit(parallel=True, **_JIT)
def divergence(u, v, inv_dx, inv_dy, scale, out):  # pragma: no cover - compiled
    """``out = ((u[i+1]-u[i]) / dx + (v[:, j+1]-v[:, j]) / dy) * scale``."""
    n0, n1 = out.shape
    for i in prange(n0):
        for j in range(n1):
            d = (u[i + 1, j] - u[i, j]) * inv_dx[i] + (v[i, j + 1] - v[i, j]) * inv_dy[j]
            out[i, j] = d * scale


@njit(parallel=True, **_JIT)
def project(u, v, phi, inv_hx, inv_hy, scale, per_x, per_y):  # pragma: no cover - compiled
    """``u += scale dphi/dx``, ``v += scale dphi/dy`` on the unknown faces, in place.

    Periodic duplicates (``u[-1]``, ``v[:, -1]``) are refreshed.
    """
    nx, ny = phi.shape
    for i in prange(nx + 1):
        if 0 < i < nx:
            for j in range(ny):
                u[i, j] += ((phi[i, j] - phi[i - 1, j]) * inv_hx[i]) * scale
        elif i == 0 and per_x:
            for j in range(ny):
                u[0, j] += scale * (phi[0, j] - phi[nx - 1, j]) * inv_hx[0]
        if i < nx:
            for j in range(1, ny):
                v[i, j] += ((phi[i, j] - phi[i, j - 1]) * inv_hy[j]) * scale
            if per_y:
                v[i, 0] += scale * (phi[i, 0] - phi[i, ny - 1]) * inv_hy[0]
                v[i, ny] = v[i, 0]
    if per_x:
        for j in range(ny):
            u[nx, j] = u[0, j]


@njit(parallel=True, **_JIT)
def pressure_update(p_old, phi, div, beta, area, p, rowsum):  # pragma: no cover - compiled
    """``p = p_old + phi - beta div``; ``rowsum[i] = sum_j area p`` (for the mean)."""
    n0, n1 = p.shape
    for i in prange(n0):
        acc = 0.0
        for j in range(n1):
            q = (p_old[i, j] + phi[i, j]) - beta * div[i, j]
            p[i, j] = q
            acc += area[i, j] * q
        rowsum[i] = acc


@njit(parallel=True, **_JIT)
def subtract(p, value):  # pragma: no cover - compiled
    """``p -= value`` in place."""
    n0, n1 = p.shape
    for i in prange(n0):
        for j in range(n1):
            p[i, j] -= value


@njit(parallel=True, **_JIT)
def courant(u, v, half_inv_dx, half_inv_dy, rowmax, rowarg):  # pragma: no cover - compiled
    """Per row ``i`` the largest ``|u_c|/dx + |v_c|/dy`` (cell centre) and its ``j``.

    A non-finite value is reported as ``inf`` at the first such ``j`` of the row.
    """
    n0 = u.shape[0] - 1
    n1 = u.shape[1]
    for i in prange(n0):
        best, arg = -1.0, 0
        for j in range(n1):
            c = (
                abs(u[i + 1, j] + u[i, j]) * half_inv_dx[i]
                + abs(v[i, j + 1] + v[i, j]) * half_inv_dy[j]
            )
            if not np.isfinite(c):
                best, arg = np.inf, j
                break
            if c > best:
                best, arg = c, j
        rowmax[i] = best
        rowarg[i] = arg


@njit(parallel=True, **_JIT)
def thomas(d, m, ibp, up, pin):  # pragma: no cover - compiled
    """Batched tridiagonal solve along the first axis of ``d`` (in place).

    Forward elimination ``d[j] -= m[j] d[j-1]``, then back substitution
    ``d[j] = (d[j] - up[j] d[j+1]) ibp[j]``; ``pin >= 0`` sets ``d[-1, pin] = 0``
    (the constant mode of a singular problem).  Columns are independent and
    are shared out between threads in blocks; within a block the rows are
    1-D slices, which the compiler vectorises.
    """
    n_t, n_k = d.shape
    block = 256
    nb = (n_k + block - 1) // block
    for b in prange(nb):
        k0 = b * block
        k1 = min(n_k, k0 + block)
        w = k1 - k0
        for j in range(1, n_t):
            dj, dm, mj = d[j, k0:k1], d[j - 1, k0:k1], m[j, k0:k1]
            for k in range(w):
                dj[k] = dj[k] - mj[k] * dm[k]
        if k0 <= pin < k1:
            d[n_t - 1, pin] = 0.0
        dl, il = d[n_t - 1, k0:k1], ibp[n_t - 1, k0:k1]
        for k in range(w):
            dl[k] = dl[k] * il[k]
        for j in range(n_t - 2, -1, -1):
            uj = up[j]
            dj, dp, ij = d[j, k0:k1], d[j + 1, k0:k1], ibp[j, k0:k1]
            for k in range(w):
                dj[k] = (dj[k] - dp[k] * uj) * ij[k]


@njit(parallel=True, **_JIT)
def cyclic_thomas(d, m, ibp, up, z, g, fac):  # pragma: no cover - compiled
    """Batched cyclic tridiagonal solve along the first axis of ``d`` (in place).

    Sherman-Morrison on top of :func:`thomas`: ``m, ibp, up`` are the Thomas
    factors of the tridiagonal part ``B`` (the corners folded into its first
    and last diagonal entries), ``z = B^-1 u`` the correction vectors, and
    per column ``g`` and ``fac`` such that the solution is ``y - fac (y_0 +
    g y_{n-1}) z`` with ``y = B^-1 d``.  Columns are shared out between
    threads in blocks, as in :func:`thomas`.
    """
    n_t, n_k = d.shape
    block = 256
    nb = (n_k + block - 1) // block
    for b in prange(nb):
        k0 = b * block
        k1 = min(n_k, k0 + block)
        w = k1 - k0
        for j in range(1, n_t):
            dj, dm, mj = d[j, k0:k1], d[j - 1, k0:k1], m[j, k0:k1]
            for k in range(w):
                dj[k] = dj[k] - mj[k] * dm[k]
        dl, il = d[n_t - 1, k0:k1], ibp[n_t - 1, k0:k1]
        for k in range(w):
            dl[k] = dl[k] * il[k]
        for j in range(n_t - 2, -1, -1):
            uj = up[j]
            dj, dp, ij = d[j, k0:k1], d[j + 1, k0:k1], ibp[j, k0:k1]
            for k in range(w):
                dj[k] = (dj[k] - dp[k] * uj) * ij[k]
        s = np.empty(w)
        for k in range(w):
            s[k] = (d[0, k0 + k] + g[k0 + k] * d[n_t - 1, k0 + k]) * fac[k0 + k]
        for j in range(n_t):
            dj, zj = d[j, k0:k1], z[j, k0:k1]
            for k in range(w):
                dj[k] = dj[k] - s[k] * zj[k]


@njit(parallel=True, **_JIT)
def fold(x, m, odd_len, even, odd):  # pragma: no cover - compiled
    """Even and odd parts along the last axis: ``x_k +/- x_{n-1-k}``, ``k < m``.

    For odd ``n`` the middle value goes to ``even[:, m]`` unchanged.
    """
    n0, n = x.shape
    for i in prange(n0):
        for k in range(m):
            a, b = x[i, k], x[i, n - 1 - k]
            even[i, k] = a + b
            odd[i, k] = a - b
        if odd_len:
            even[i, m] = x[i, m]


@njit(parallel=True, **_JIT)
def unfold(ye, yo, m, odd_len, x):  # pragma: no cover - compiled
    """Inverse of :func:`fold` after the scaled transforms: ``x_k = ye_k + yo_k``, ..."""
    n0, n = x.shape
    for i in prange(n0):
        for k in range(m):
            a, b = ye[i, k], yo[i, k]
            x[i, k] = a + b
            x[i, n - 1 - k] = a - b
        if odd_len:
            x[i, m] = ye[i, m]


@njit(parallel=True, **_JIT)
def jacobi(x, xn, r, lx, dx, ux, ly, dy, uy, shift):  # pragma: no cover - compiled
    """One Jacobi sweep of ``(D_x (+) D_y + shift) x = r`` into ``xn``.

    No periodic ends: ``lx[0] = ux[-1] = ly[0] = uy[-1] = 0`` (the missing
    neighbour rows are then multiplied by zero).
    """
    n0, n1 = x.shape
    for i in prange(n0):
        xm, xc, xp = x[max(i - 1, 0)], x[i], x[min(i + 1, n0 - 1)]
        ri, out = r[i], xn[i]
        a, b, di = lx[i], ux[i], dx[i] + shift
        if n1 == 1:
            out[0] = (ri[0] - a * xm[0] - b * xp[0]) / (di + dy[0])
            continue
        out[0] = (ri[0] - a * xm[0] - b * xp[0] - uy[0] * xc[1]) / (di + dy[0])
        for j in range(1, n1 - 1):
            out[j] = (ri[j] - a * xm[j] - b * xp[j] - ly[j] * xc[j - 1] - uy[j] * xc[j + 1]) / (
                di + dy[j]
            )
        j = n1 - 1
        out[j] = (ri[j] - a * xm[j] - b * xp[j] - ly[j] * xc[j - 1]) / (di + dy[j])


@njit(parallel=True, **_JIT)
def jacobi_start(r, dx, dy, shift, x):  # pragma: no cover - compiled
    """``x = r / diag`` (the first Jacobi iterate from zero)."""
    n0, n1 = x.shape
    for i in prange(n0):
        di, ri, xi = dx[i] + shift, r[i], x[i]
        for j in range(n1):
            xi[j] = ri[j] / (di + dy[j])


@njit(parallel=True, **_JIT)
def integrals(u, v, inv_dx, inv_dy, area, rows):  # pragma: no cover - compiled
    """Per row ``i``: ``sum area |u_c|^2``, ``max |div|``, ``max |u_c|^2`` into ``rows[:, 0:3]``."""
    n0 = u.shape[0] - 1
    n1 = u.shape[1]
    for i in prange(n0):
        ke, dmax, smax = 0.0, 0.0, 0.0
        for j in range(n1):
            uc = 0.5 * (u[i + 1, j] + u[i, j])
            vc = 0.5 * (v[i, j + 1] + v[i, j])
            sp2 = uc * uc + vc * vc
            ke += area[i, j] * sp2
            d = abs((u[i + 1, j] - u[i, j]) * inv_dx[i] + (v[i, j + 1] - v[i, j]) * inv_dy[j])
            if not d <= dmax:
                dmax = d
            if not sp2 <= smax:
                smax = sp2
        rows[i, 0] = ke
        rows[i, 1] = dmax
        rows[i, 2] = smax


@njit(parallel=True, **_JIT)
def weighted_rows(a, wx, wy, rows):  # pragma: no cover - compiled
    """``rows[i] = wx[i] * sum_j wy[j] a[i, j]`` (for a weighted mean)."""
    n0, n1 = a.shape
    for i in prange(n0):
        acc = 0.0
        ai = a[i]
        for j in range(n1):
            acc += wy[j] * ai[j]
        rows[i] = wx[i] * acc


@njit(parallel=True, **_JIT)
def shifted(a, value, out):  # pragma: no cover - compiled
    """``out = a - value``."""
    n0, n1 = a.shape
    for i in prange(n0):
        ai, oi = a[i], out[i]
        for j in range(n1):
            oi[j] = ai[j] - value


@njit(**_JIT)
def raster_band(
    xs,
    ys,
    wx,
    wy,
    i0,
    i1,
    j0,
    j1,
    px,
    py,
    c,
    s,
    box,
    pad,
    rx0,
    ry0,
    rh,
    tab,
    margin,
    width,
    retraction,
    out_i,
    out_j,
    out_chi,
    out_vol,
):  # pragma: no cover - compiled
    """Solid fractions of a rigidly placed, tabulated shape on the faces of a block.

    The compiled form of :meth:`nhswim.cfd.immersed.ibm.ImmersedBoundary._patch` for a
    shape whose signed distance is a bilinear raster (the NACA foil), in the
    same operations and order: body-frame coordinates ``xi = c dx + s dy``,
    ``eta = -s dx + c dy`` about the pivot ``(px, py)``; faces outside the
    body box widened by ``pad`` skipped; the distance interpolated on the
    raster (origin ``(rx0, ry0)``, spacing ``rh``), or outside it the box
    distance bounded below by ``margin``; ``chi`` the smoothed Heaviside of
    ``d + retraction eps`` with ``eps = width sqrt(vol)``.  Faces with
    ``chi > 0`` are written in row-major order (as ``np.nonzero`` gives them)
    into the ``out_*`` arrays.  Returns ``(count, eps_max)``, ``eps_max``
    the largest half-width of the faces inside the widened box (for the
    margin check).
    """
    nx, ny = tab.shape
    n = 0
    eps_max = 0.0
    for i in range(i0, i1):
        dx = xs[i] - px
        for j in range(j0, j1):
            dy = ys[j] - py
            xi = c * dx + s * dy
            eta = -s * dx + c * dy
            if not (
                xi > box[0] - pad
                and xi < box[1] + pad
                and eta > box[2] - pad
                and eta < box[3] + pad
            ):
                continue
            vol = wx[i] * wy[j]
            eps = width * np.sqrt(vol)
            if eps > eps_max:
                eps_max = eps
            fx = (xi - rx0) / rh
            fy = (eta - ry0) / rh
            if fx >= 0 and fx <= nx - 1 and fy >= 0 and fy <= ny - 1:
                ii = min(int(fx), nx - 2)
                jj = min(int(fy), ny - 2)
                tx, ty = fx - ii, fy - jj
                d = (1 - tx) * ((1 - ty) * tab[ii, jj] + ty * tab[ii, jj + 1]) + tx * (
                    (1 - ty) * tab[ii + 1, jj] + ty * tab[ii + 1, jj + 1]
                )
            else:
                ex = max(max(box[0] - xi, xi - box[1]), 0.0)
                ey = max(max(box[2] - eta, eta - box[3]), 0.0)
                d = max(np.hypot(ex, ey), margin)
            r = (d + retraction * eps) / eps
            if r >= 1.0:
                continue
            if r <= -1.0:
                chi = 1.0
            else:
                chi = 0.5 * (1.0 - r - np.sin(np.pi * r) / np.pi)
            if chi > 0.0:
                out_i[n] = i
                out_j[n] = j
                out_chi[n] = chi
                out_vol[n] = vol
                n += 1
    return n, eps_max
