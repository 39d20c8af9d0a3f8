"""Elliptic solvers of the ``"numba"`` backend, with the transform chosen by cost.

The same separable problems as :mod:`nhswim.cfd.flow.poisson`,
``(D_x (+) D_y + shift) x = r``, solved by the same method (a transform that
diagonalises one direction, tridiagonal solves along the other), with three
changes:

* the batched tridiagonal (Thomas) sweeps are compiled loops
  (:func:`nhswim.cfd.backend._kernels.thomas`) instead of a Python loop over grid
  lines;
* the direction that is transformed, and how, is chosen by an estimated
  cost per unknown (:data:`COST_NS`, measured on the development machine;
  see the performance page), not only by the kind of the grid: a fast
  DCT/DST where a direction is uniform, else dense eigenvectors along the
  cheaper direction; where that direction is mirror-symmetric (a stretched
  axis refined symmetrically about its middle, as the slot car's y axis) its
  eigenvectors are even or odd, and the dense transform splits into two
  half-size ones (half the arithmetic, :class:`_EigTransform`);
* for a Helmholtz problem (``shift < 0``) whose Jacobi iteration contracts
  fast enough (``rho``, the largest ratio of off-diagonal to diagonal row
  sum, small: short time steps, as at high Reynolds number), a fixed number
  of Jacobi sweeps, ``ceil(53 ln 2 / -ln rho)``, which brings the error
  below ``2^-53`` of the solution's largest value, replaces the transforms
  when the estimate says it is cheaper.  The count depends only on the
  operator and the shift, so a step is reproducible bit for bit.

A uniform periodic direction is transformed by a real FFT (``"fft"``): the
complex modes are swept by the same compiled Thomas kernel, as pairs of real
columns.  A doubly periodic uniform problem is diagonal in the 2-D Fourier
modes (:class:`FastPeriodicSolver`: a real FFT along y, an in-place complex
FFT along x, one multiply, the inverse transforms).

Every choice solves the same linear system; the results agree with those of
:mod:`nhswim.cfd.flow.poisson` to round-off.  Doubly periodic problems that are not
FFT-friendly (or with ``method="eig"``), and the ``splu``/``spsolve``
methods, use :mod:`nhswim.cfd.flow.poisson` unchanged.
"""

from __future__ import annotations

import math
import os

import numpy as np
import scipy.fft as sfft

from nhswim.cfd.backend import _kernels as K
from nhswim.cfd.backend import get_threads
from nhswim.cfd.flow.operators import Op1D
from nhswim.cfd.flow.poisson import (
    _fft_friendly,
    _periodic_fft,
    make_solver,
    periodic_eigenvalues,
    periodic_fft_solve,
    periodic_inverse_eigenvalues,
)

__all__ = [
    "FastSeparableSolver",
    "FastPeriodicSolver",
    "make_fast_solver",
    "COST_NS",
    "mirror_symmetric",
    "measure_costs",
    "transform_costs",
]

#: Estimated cost per unknown (ns) of the parts of a solve, single thread, on the
#: 2-core development machine (measured with ``benchmarks/cfd_bench.py --costs``):
#: ``fma`` one multiply-add of a dense transform (BLAS GEMM), ``fft`` one DCT/DST
#: per ``log2(n)``, ``fft_slow`` the factor for lengths with a prime factor
#: above 13, ``pass`` one streaming pass (copy, fold), ``thomas`` both sweeps,
#: ``jacobi`` one sweep.
COST_NS = {"fma": 0.032, "fft": 0.39, "fft_slow": 5.0, "pass": 0.5, "thomas": 1.7, "jacobi": 1.0}

_FFT = {
    "dct2": (sfft.dct, sfft.idct, 2),
    "dst2": (sfft.dst, sfft.idst, 2),
    "dst1": (sfft.dst, sfft.idst, 1),
}


def apply_threads() -> int:
    """Give Numba and the BLAS the thread count of :func:`nhswim.cfd.backend.get_threads`.

    Returns the count.  The BLAS limit needs threadpoolctl (part of the
    ``nhswim[fast]`` extra; see :func:`_limit_blas`).

    ``OMP_WAIT_POLICY`` defaults to ``PASSIVE`` (unless set) before Numba's
    OpenMP runtime starts: its workers then sleep between the many short
    parallel regions of a step instead of spinning, which on a machine with
    busy cores was measured to make a step 30 times slower (the runtime reads
    the variable once, at its first parallel region, so this is done before
    the first kernel call whatever the thread count).
    """
    os.environ.setdefault("OMP_WAIT_POLICY", "PASSIVE")
    n = get_threads()
    import numba

    n = min(n, numba.config.NUMBA_NUM_THREADS)  # type: ignore[attr-defined]  # set at run time
    if numba.get_num_threads() != n:
        numba.set_num_threads(n)
    if _BLAS["threads"] != n:
        _limit_blas(n)
    return n


_BLAS: dict = {"threads": None, "limited": False}


def _limit_blas(n: int) -> None:
    """Limit the BLAS (the dense transforms' GEMM) to ``n`` threads, with threadpoolctl.

    Without it the BLAS library keeps its own thread count (all cores by
    default), so a dense transform may use more cores than the setting and
    a process's CPU time counts its threads' spinning.  threadpoolctl comes
    with the ``nhswim[fast]`` extra; without it the BLAS is left alone.
    """
    _BLAS["threads"] = n
    try:
        from threadpoolctl import threadpool_limits
    except ImportError:  # pragma: no cover - the extra installs it
        return
    threadpool_limits(limits=n, user_api="blas")
    _BLAS["limited"] = True


def mirror_symmetric(op: Op1D, rtol: float = 1e-11) -> bool:
    """True when reversing the nodes maps ``op`` onto itself (to ``rtol``).

    Then every eigenvector is even or odd about the middle.
    """
    if op.periodic or op.ends[0] != op.ends[1]:
        return False
    w = op.weights
    scale = float(np.max(np.abs(op.diag)))
    return bool(
        np.allclose(w, w[::-1], rtol=rtol, atol=0.0)
        and np.allclose(op.diag, op.diag[::-1], rtol=0.0, atol=rtol * scale)
        and np.allclose(op.lower[1:], op.upper[:-1][::-1], rtol=0.0, atol=rtol * scale)
    )


def _sym_matrix(op: Op1D) -> tuple[np.ndarray, np.ndarray]:
    """``S = W^1/2 D W^-1/2`` (symmetric) and ``s = sqrt(w)``."""
    s = np.sqrt(op.weights)
    t = op.dense() * op.weights[:, None]
    t = 0.5 * (t + t.T)
    return t / s[:, None] / s[None, :], s


class _EigTransform:
    """Dense eigenvector transform along the last axis, split by parity when symmetric.

    Forward ``x_hat = Q^T W^1/2 x``, inverse ``x = W^-1/2 Q x_hat``, with the
    weights folded into the matrices.  With ``split`` the modes are ordered
    even first, then odd, and each half is one GEMM of half the length.
    """

    def __init__(self, op: Op1D, split: bool) -> None:
        sym, s = _sym_matrix(op)
        n = op.n
        self.n, self.split = n, split
        if not split:
            lam, q = np.linalg.eigh(sym)
            self.lam = lam
            self.fwd = np.ascontiguousarray(s[:, None] * q)
            self.inv = np.ascontiguousarray(q.T / s[None, :])
            return
        m, odd = n // 2, n % 2 == 1
        j = np.eye(n)[::-1]
        sym = 0.5 * (sym + j @ sym @ j)  # exact mirror symmetry (it holds to rtol)
        s = 0.5 * (s + s[::-1])
        me = m + odd
        pe = np.zeros((n, me))
        po = np.zeros((n, m))
        r2 = 1.0 / math.sqrt(2.0)
        for k in range(m):
            pe[k, k] = pe[n - 1 - k, k] = r2
            po[k, k], po[n - 1 - k, k] = r2, -r2
        if odd:
            pe[m, m] = 1.0
        le, he = np.linalg.eigh(pe.T @ sym @ pe)
        lo, ho = np.linalg.eigh(po.T @ sym @ po)
        self.lam = np.concatenate([le, lo])
        ce = s[:me] * r2
        if odd:
            ce[m] = s[m]
        self.fwd_e = np.ascontiguousarray(ce[:, None] * he)
        self.fwd_o = np.ascontiguousarray((s[:m] * r2)[:, None] * ho)
        ge = r2 / s[:me]
        if odd:
            ge[m] = 1.0 / s[m]
        self.inv_e = np.ascontiguousarray(he.T * ge[None, :])
        self.inv_o = np.ascontiguousarray(ho.T * (r2 / s[:m])[None, :])
        self.m, self.me, self.odd = m, me, odd

    def forward(self, a: np.ndarray, out: np.ndarray) -> None:
        """``out = transform of a`` along the last axis (``out`` contiguous)."""
        if not self.split:
            np.matmul(a, self.fwd, out=out)
            return
        n0 = a.shape[0]
        e = np.empty((n0, self.me))
        o = np.empty((n0, self.m))
        K.fold(np.ascontiguousarray(a), self.m, self.odd, e, o)
        out[:, : self.me] = e @ self.fwd_e
        out[:, self.me :] = o @ self.fwd_o

    def inverse(self, d: np.ndarray, out: np.ndarray) -> None:
        """``out = inverse transform of d`` along the last axis (``out`` contiguous)."""
        if not self.split:
            np.matmul(d, self.inv, out=out)
            return
        ye = d[:, : self.me] @ self.inv_e
        yo = d[:, self.me :] @ self.inv_o
        K.unfold(ye, yo, self.m, self.odd, out)


class FastSeparableSolver:
    """Transform along one direction, compiled Thomas along the other (or Jacobi).

    Parameters
    ----------
    opx, opy : Op1D
        Operators along x and y (not both periodic).
    shift : float
        Diagonal shift ``sigma`` (1/length^2): 0 for Poisson, ``-2/(nu dt)``
        for the Crank-Nicolson Helmholtz problems.
    force_eig : bool
        Dense eigenvectors even where a fast transform applies.
    allow_jacobi : bool
        Let :meth:`set_shift` pick Jacobi sweeps when they are estimated cheaper.
    choice : str, optional
        Force one candidate of :attr:`costs` (``"eig/x"``, ``"dct2/y"``, ...,
        or ``"jacobi"``) instead of the cheapest (for measuring them).

    Attributes
    ----------
    name : str
        ``"dct2"``, ``"dst2"``, ``"dst1"``, ``"fft"`` (a uniform periodic
        direction), ``"eig"`` or ``"eig-sym"`` (the transform), with
        ``"jacobi"`` while the shift makes Jacobi the choice.
    costs : dict
        Estimated ns per unknown of each candidate (``"<kind>/<axis>"``, ``"jacobi"``).
    """

    def __init__(
        self,
        opx: Op1D,
        opy: Op1D,
        shift: float = 0.0,
        *,
        force_eig: bool = False,
        allow_jacobi: bool = True,
        choice: str | None = None,
    ) -> None:
        if opx.periodic and opy.periodic:
            raise ValueError("doubly periodic problems use nhswim.cfd.flow.poisson")
        self.opx, self.opy = opx, opy
        self.shape = (opx.n, opy.n)
        self.singular = opx.singular and opy.singular
        self.allow_jacobi = bool(allow_jacobi)
        ops = (opx, opy)
        cand = {}
        for a, op in enumerate(ops):
            if ops[1 - a].periodic:
                continue  # the periodic direction must be the transformed one
            kind = None if force_eig or op.periodic else op.fast_kind
            if op.periodic and not force_eig and _periodic_fft(op):
                kind = "fft"  # a real FFT; its n // 2 + 1 complex modes are n + 2 reals
            if kind is not None:
                slow = 1.0 if _fft_friendly(op) else COST_NS["fft_slow"]
                cost = 2 * COST_NS["fft"] * math.log2(max(op.n, 2)) * slow
            else:
                sym = mirror_symmetric(op)
                kind = "eig-sym" if sym else "eig"
                n_eff = op.n / 2 if sym else op.n
                cost = 2 * n_eff * COST_NS["fma"] + (4 if sym else 0) * COST_NS["pass"]
            cand[(kind, a)] = cost + COST_NS["thomas"] + COST_NS["pass"]
        self.choice = choice
        if choice is not None and choice != "jacobi":
            named = {f"{k}/{'xy'[a]}": (k, a) for k, a in cand}
            if choice not in named:
                raise ValueError(f"choice = {choice!r} is not one of {sorted(named)} or jacobi")
            kind, self.k_axis = named[choice]
        else:
            (kind, self.k_axis), _ = min(cand.items(), key=lambda kv: (kv[1], kv[0][1]))
        self.t_axis = 1 - self.k_axis
        self.kind = kind
        self.costs = {f"{k}/{'xy'[a]}": c for (k, a), c in cand.items()}
        op_k = ops[self.k_axis]
        if kind == "fft":
            self._tr = None
            self._lam = periodic_eigenvalues(op_k)
        elif kind in _FFT:
            self._tr = None
            self._lam = op_k.fast_eigenvalues()
        else:
            self._tr = _EigTransform(op_k, kind == "eig-sym")
            self._lam = self._tr.lam
        self._jac: int | None = None  # Jacobi sweeps when they are the method
        self._buf: tuple[np.ndarray, np.ndarray] | None = None
        self.shift: float | None = None  # set by set_shift below
        self.set_shift(shift)

    @property
    def name(self) -> str:
        """The method in use (see the class attributes)."""
        return "jacobi" if self._jac is not None else self.kind

    def _jacobi_sweeps(self, shift: float) -> int | None:
        """Jacobi sweeps for an error below ``2^-53`` of the solution, or None.

        Each sweep contracts the error by ``rho`` at least (largest-value
        norm), so ``k`` sweeps from zero with ``rho^k <= 2^-53`` suffice.
        """
        ox, oy = self.opx, self.opy
        if shift >= 0.0 or ox.periodic or oy.periodic:
            return None
        off = (np.abs(ox.lower) + np.abs(ox.upper))[:, None] + (
            np.abs(oy.lower) + np.abs(oy.upper)
        )[None, :]
        dia = np.abs(ox.diag[:, None] + oy.diag[None, :] + shift)
        rho = float(np.max(off / dia))
        if not rho < 0.5:
            return None
        return max(1, math.ceil(53.0 * math.log(2.0) / -math.log(rho)))

    def set_shift(self, shift: float) -> None:
        """Refactorise for a new ``shift`` (tridiagonal factors only) and re-choose Jacobi."""
        shift = float(shift)
        if shift == self.shift:
            return
        self.shift = shift
        sweeps = self._jacobi_sweeps(shift) if self.allow_jacobi else None
        self.costs.pop("jacobi", None)
        if sweeps is not None:
            self.costs["jacobi"] = sweeps * COST_NS["jacobi"]
        direct = min(v for k, v in self.costs.items() if k != "jacobi")
        if self.choice == "jacobi" and sweeps is None:
            raise ValueError("choice = 'jacobi' needs a contracting Jacobi iteration (shift < 0)")
        if (
            sweeps is not None
            and self.choice in (None, "jacobi")
            and (self.choice == "jacobi" or sweeps * COST_NS["jacobi"] < direct)
        ):
            self._jac = sweeps
            ox, oy = self.opx, self.opy
            self._jop = (ox.lower, ox.diag, ox.upper, oy.lower, oy.diag, oy.upper)
            return
        self._jac = None
        lam = self._lam + shift
        op_t = self.opy if self.t_axis == 1 else self.opx
        lo, di, up = op_t.lower, op_t.diag, op_t.upper
        n_t, n_k = op_t.n, lam.size
        mm = np.zeros((n_t, n_k))
        ibp = np.empty((n_t, n_k))
        bp = di[0] + lam
        ibp[0] = 1.0 / bp
        with np.errstate(divide="ignore"):
            for j in range(1, n_t):
                mm[j] = lo[j] / bp
                bp = di[j] + lam - mm[j] * up[j - 1]
                ibp[j] = 1.0 / bp
        self._pin = -1
        if self.singular and shift == 0.0:
            k0 = int(np.argmin(np.abs(lam)))
            ibp[-1, k0] = 1.0
            self._pin = k0
        if self.kind == "fft":
            # complex modes as (real, imaginary) column pairs: the same factors twice; the
            # pinned mode is the constant (k = 0), whose imaginary part is zero
            mm, ibp = np.repeat(mm, 2, axis=1), np.repeat(ibp, 2, axis=1)
            if self._pin >= 0:
                self._pin *= 2
        self._m, self._ibp = mm, ibp
        self._up = np.ascontiguousarray(up, dtype=float)

    def solve(self, rhs: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """Solve ``(D_x (+) D_y + shift) x = rhs``; into ``out`` when given (``rhs`` kept)."""
        if rhs.shape != self.shape:
            raise ValueError(f"rhs shape {rhs.shape} does not match solver shape {self.shape}")
        apply_threads()
        if out is None:
            out = np.empty(self.shape)
        if self._jac is not None:
            lx, dx, ux, ly, dy, uy = self._jop
            n = self._jac
            if self._buf is None:
                self._buf = (np.empty(self.shape), np.empty(self.shape))
            a, b = self._buf
            if n % 2 == 0:
                a, b = b, a  # so that the last sweep lands in ``out``
            x = out if n == 1 else a
            K.jacobi_start(rhs, dx, dy, self.shift, x)
            for k in range(1, n):
                xn = out if k == n - 1 else (b if x is a else a)
                K.jacobi(x, xn, rhs, lx, dx, ux, ly, dy, uy, self.shift)
                x = xn
            return out
        if self.singular and self.shift == 0.0:
            rhs = self._compatible(rhs)
        work = rhs if self.k_axis == 1 else rhs.T
        n_t, n_k = work.shape
        if self.kind == "fft":
            d = np.ascontiguousarray(sfft.rfft(work, axis=-1, workers=get_threads()))
            K.thomas(d.view(np.float64), self._m, self._ibp, self._up, self._pin)
            x = sfft.irfft(d, n=n_k, axis=-1, workers=get_threads(), overwrite_x=True)
            out[...] = x if self.k_axis == 1 else x.T
            return out
        if self._tr is None:
            fwd, inv, typ = _FFT[self.kind]
            d = np.ascontiguousarray(
                fwd(work, type=typ, axis=-1, norm="ortho", workers=get_threads())
            )
        else:
            d = np.empty((n_t, n_k))
            self._tr.forward(work, d)
        K.thomas(d, self._m, self._ibp, self._up, self._pin)
        if self._tr is None:
            x = inv(d, type=typ, axis=-1, norm="ortho", workers=get_threads(), overwrite_x=True)
        else:
            x = np.empty((n_t, n_k))
            self._tr.inverse(d, x)
        out[...] = x if self.k_axis == 1 else x.T
        return out

    def _compatible(self, rhs: np.ndarray) -> np.ndarray:
        """``rhs`` less its area-weighted mean (a new array; two compiled passes)."""
        wx, wy = self.opx.weights, self.opy.weights
        rows = np.empty(rhs.shape[0])
        K.weighted_rows(rhs, wx, wy, rows)
        out = np.empty(rhs.shape)
        K.shifted(rhs, float(rows.sum() / (wx.sum() * wy.sum())), out)
        return out

    def describe(self) -> str:
        """Human-readable account of the method."""
        ax = "xy"
        if self._jac is not None:
            return f"{self._jac} Jacobi sweeps (error below 2^-53 of the solution)"
        how = {
            "eig": "dense eigenvectors",
            "eig-sym": "dense even/odd eigenvectors",
            "fft": "real FFT",
        }.get(self.kind, f"fast {self.kind.upper()}")
        return (
            f"{how} along {ax[self.k_axis]}, compiled batched Thomas along "
            f"{ax[self.t_axis]} (chosen by estimated cost)"
        )


class FastPeriodicSolver:
    """Doubly periodic uniform problem: real FFT along y, cyclic Thomas (or FFT) along x.

    Parameters
    ----------
    opx, opy : Op1D
        Uniform periodic operators along x and y (constant coefficients
        and weights) whose lengths have no prime factor above 13.
    shift : float
        Diagonal shift ``sigma`` (1/length^2): 0 for Poisson (the zero mode,
        the free constant, is dropped: the solution has zero mean),
        ``-2/(nu dt)`` for the Crank-Nicolson Helmholtz problems.
    along_x : str
        ``"thomas"`` (the default): each of the ``ny // 2 + 1`` complex modes
        of the real FFT along y is a cyclic tridiagonal system along x, solved
        by the compiled Thomas sweeps with a Sherman-Morrison correction
        (:func:`nhswim.cfd.backend._kernels.cyclic_thomas`); ``"fft"``: an in-place
        complex FFT along x and a diagonal solve, the method of
        :class:`nhswim.cfd.flow.poisson.SeparableSolver`.

    Attributes
    ----------
    name : str
        ``"fft"``.
    shape : tuple of int
        ``(opx.n, opy.n)``.

    Notes
    -----
    The cyclic sweeps cost about a third of the two complex FFTs along x
    they replace (the performance page has the measured step).  The
    Sherman-Morrison form ``A = B + u v^T`` takes ``u = (gamma, 0, ..., 0,
    alpha)``, ``v = (1, 0, ..., 0, beta/gamma)`` with ``gamma = -A_00``, so
    ``B`` stays diagonally dominant.  The singular mode of the Poisson
    problem (``k_y = 0``) is solved by a 1-D real FFT along x instead (its
    cyclic system is singular), with its zero mode dropped.  A positive
    shift (not used by the solver) takes ``along_x="fft"``.  The transforms
    run on :func:`nhswim.cfd.backend.get_threads` threads of :mod:`scipy.fft`.
    """

    name = "fft"

    def __init__(
        self, opx: Op1D, opy: Op1D, shift: float = 0.0, *, along_x: str = "thomas"
    ) -> None:
        if not (_periodic_fft(opx) and _periodic_fft(opy)):
            raise ValueError("FastPeriodicSolver needs uniform periodic operators along x and y")
        if along_x not in ("thomas", "fft"):
            raise ValueError(f"along_x = {along_x!r} is not one of ('thomas', 'fft')")
        self.opx, self.opy = opx, opy
        self.shape = (opx.n, opy.n)
        self.singular = True
        self.along_x = along_x
        self.shift: float | None = None  # set by set_shift below
        self.set_shift(shift)

    def set_shift(self, shift: float) -> None:
        """New factors (or reciprocal eigenvalues) for a new ``shift`` (1/length^2)."""
        shift = float(shift)
        if shift == self.shift:
            return
        self.shift = shift
        pin = shift == 0.0
        self._thomas = self.along_x == "thomas" and shift <= 0.0
        if not self._thomas:
            self._inv_lam = periodic_inverse_eigenvalues(self.opx, self.opy, shift, pin)
            return
        ox = self.opx
        lo, di, up = ox.lower, ox.diag, ox.upper
        beta, alpha = float(lo[0]), float(up[-1])  # the corners A[0, n-1] and A[n-1, 0]
        lam = periodic_eigenvalues(self.opy) + shift
        gamma = -(di[0] + lam)
        bb = di[:, None] + lam[None, :]
        bb[0] -= gamma
        bb[-1] -= alpha * beta / gamma
        n, nk = bb.shape
        mm = np.zeros((n, nk))
        ibp = np.empty((n, nk))
        bp = bb[0]
        ibp[0] = 1.0 / bp
        for j in range(1, n):  # Thomas factors of B, vectorised over the modes
            mm[j] = lo[j] / bp
            bp = bb[j] - mm[j] * up[j - 1]
            ibp[j] = 1.0 / bp
        z = np.zeros((n, nk))  # z = B^-1 u
        z[0] = gamma
        z[-1] += alpha
        for j in range(1, n):
            z[j] -= mm[j] * z[j - 1]
        z[-1] *= ibp[-1]
        for j in range(n - 2, -1, -1):
            z[j] = (z[j] - up[j] * z[j + 1]) * ibp[j]
        g = beta / gamma
        den = 1.0 + z[0] + g * z[-1]
        if pin:
            den[0] = np.inf  # the singular mode: solved by a 1-D FFT along x instead
            inv = periodic_eigenvalues(ox)
            inv[0] = np.inf
            self._inv_lamx = 1.0 / inv
        fac = 1.0 / den
        rep = lambda a: np.ascontiguousarray(np.repeat(a, 2, axis=-1))  # noqa: E731
        self._m, self._ibp, self._z = rep(mm), rep(ibp), rep(z)
        self._g, self._fac = rep(g), rep(fac)
        self._up = np.ascontiguousarray(up, dtype=float)

    def solve(self, rhs: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        """Solve ``(D_x (+) D_y + shift) x = rhs``; into ``out`` when given (``rhs`` kept)."""
        if rhs.shape != self.shape:
            raise ValueError(f"rhs shape {rhs.shape} does not match solver shape {self.shape}")
        apply_threads()
        threads = get_threads()
        if not self._thomas:
            x = periodic_fft_solve(rhs, self._inv_lam, threads)
        else:
            nx, ny = self.shape
            d = np.ascontiguousarray(sfft.rfft(rhs, axis=1, workers=threads))
            pin = self.shift == 0.0
            if pin:
                c0 = d[:, 0].real.copy()
            K.cyclic_thomas(
                d.view(np.float64), self._m, self._ibp, self._up, self._z, self._g, self._fac
            )
            if pin:
                d[:, 0] = sfft.irfft(sfft.rfft(c0) * self._inv_lamx, n=nx)
            x = sfft.irfft(d, n=ny, axis=1, workers=threads, overwrite_x=True)
        if out is None:
            return x
        out[...] = x
        return out

    def describe(self) -> str:
        """Human-readable account of the method."""
        if self._thomas:
            return "real FFT along y, compiled cyclic Thomas along x (doubly periodic)"
        return "real FFT along x and y (doubly periodic), diagonal solve"


class _Wrapped:
    """A :mod:`nhswim.cfd.flow.poisson` solver behind the ``solve(rhs, out)`` interface."""

    def __init__(self, inner) -> None:
        self.inner = inner
        self.name, self.shape = inner.name, inner.shape

    def set_shift(self, shift: float) -> None:
        self.inner.set_shift(shift)

    def solve(self, rhs: np.ndarray, out: np.ndarray | None = None) -> np.ndarray:
        x = self.inner.solve(rhs)
        if out is None:
            return x
        out[...] = x
        return out

    def describe(self) -> str:
        return self.inner.describe()


def make_fast_solver(opx: Op1D, opy: Op1D, shift: float = 0.0, method: str = "auto"):
    """Elliptic solver of the numba backend (see the module notes).

    ``method`` as in :func:`nhswim.cfd.flow.poisson.make_solver`; ``"splu"``,
    ``"spsolve"`` and doubly periodic problems that are not FFT-friendly (or
    with ``method="eig"``) get that module's solvers; a doubly periodic
    uniform problem with ``"auto"`` gets a :class:`FastPeriodicSolver`.
    """
    if (
        method == "auto"
        and opx.periodic
        and opy.periodic
        and _periodic_fft(opx)
        and _periodic_fft(opy)
    ):
        return FastPeriodicSolver(opx, opy, shift)
    if method in ("splu", "spsolve") or (opx.periodic and opy.periodic):
        return _Wrapped(make_solver(opx, opy, shift, method=method))
    if method not in ("auto", "eig"):
        raise ValueError(f"pressure_solver = {method!r} is not one of auto, eig, splu, spsolve")
    return FastSeparableSolver(opx, opy, shift, force_eig=(method == "eig"))


def measure_costs(n_t: int = 640, n_k: int = 625, repeats: int = 5) -> dict[str, float]:
    """Measure the entries of :data:`COST_NS` (ns per unknown, CPU time, best of ``repeats``).

    On an ``n_t x n_k`` array: one GEMM with an ``n_k x n_k`` matrix (per
    multiply-add), one DCT-II along the last axis (per ``log2 n_k``), one copy,
    both Thomas sweeps, one Jacobi sweep.
    """
    import time

    apply_threads()
    rng = np.random.default_rng(0)
    a = rng.random((n_t, n_k))
    q = rng.random((n_k, n_k))
    m, ibp = 0.1 * rng.random((n_t, n_k)), rng.random((n_t, n_k))
    up = 0.1 * rng.random(n_t)
    lx, ux, ly, uy = (0.1 * rng.random(n) for n in (n_t, n_t, n_k, n_k))
    lx[0] = ux[-1] = ly[0] = uy[-1] = 0.0
    dx, dy = -lx - ux, -ly - uy
    out = np.empty_like(a)
    d = a.copy()
    threads = get_threads()
    tasks = {
        "fma": (lambda: np.matmul(a, q, out=out), n_k),
        "fft": (
            lambda: sfft.dct(a, type=2, axis=-1, norm="ortho", workers=threads),
            math.log2(n_k),
        ),
        "pass": (lambda: np.copyto(out, a), 1.0),
        "thomas": (lambda: K.thomas(d, m, ibp, up, -1), 1.0),
        "jacobi": (lambda: K.jacobi(a, out, d, lx, dx, ux, ly, dy, uy, -50.0), 1.0),
    }
    res = {}
    for name, (func, per) in tasks.items():
        func()
        best = math.inf
        for _ in range(repeats):
            c0 = time.process_time()
            func()
            best = min(best, time.process_time() - c0)
        res[name] = 1e9 * best / (n_t * n_k) / per
    return res


def transform_costs(opx: Op1D, opy: Op1D, shift: float = 0.0, repeats: int = 5) -> list[dict]:
    """Estimated and measured cost of every candidate method of one problem.

    Returns
    -------
    list of dict
        One per candidate: ``choice``, ``estimated_ns`` and ``measured_ns``
        (CPU time per unknown and solve, best of ``repeats``), ``chosen``
        (the one :class:`FastSeparableSolver` picks by estimate).
    """
    import time

    auto = FastSeparableSolver(opx, opy, shift)
    rhs = np.random.default_rng(0).standard_normal(auto.shape)
    out = np.empty(auto.shape)
    rows = []
    for choice, est in auto.costs.items():
        sol = FastSeparableSolver(opx, opy, shift, choice=choice)
        sol.solve(rhs, out)
        best = math.inf
        for _ in range(repeats):
            c0 = time.process_time()
            sol.solve(rhs, out)
            best = min(best, time.process_time() - c0)
        rows.append(
            {
                "choice": choice,
                "estimated_ns": est,
                "measured_ns": 1e9 * best / rhs.size,
                "chosen": choice
                == ("jacobi" if auto.name == "jacobi" else f"{auto.kind}/{'xy'[auto.k_axis]}"),
            }
        )
    return rows
