"""The solver step of the ``"numba"`` backend: the same scheme with fused kernels.

:meth:`nhswim.cfd.flow.solver.Solver.step` calls :func:`fast_step` when the
solver's ``backend`` is ``"numba"``.  The sequence of the step is that of the
NumPy reference (see :mod:`nhswim.cfd.flow.solver`), with its array passes fused:

1. the ghost layers (:meth:`BoundaryConditions.pad_u`, ``pad_v``: NumPy), the
   corner flux ``u v`` (one pass), then per velocity component one pass that
   forms convection, Laplacian, the Adams-Bashforth combination, the
   pressure gradient, the right-hand side and, when a body-force hook is set,
   the provisional velocity it is given;
2. the hook (unchanged interface) and its forcing added in one pass;
3. the boundary values at ``t^{n+1}`` (NumPy, boundary rows only);
4. the two Helmholtz solves and
5. the Poisson solve with :mod:`nhswim.cfd.backend.fast_poisson` (compiled Thomas,
   transform by cost), the divergence and the projection of both components
   in one pass each;
6. the pressure update with its area-weighted mean, and the Courant number
   of the new velocity, one pass each.

The results agree with the NumPy path to round-off: the stencils do the same
floating-point operations in the same order (the explicit terms agree bit for
bit), the elliptic solves differ by round-off, and so do the sums of the mean
pressure.
"""

from __future__ import annotations

import math

import numpy as np

from nhswim.cfd.backend import _kernels as K
from nhswim.cfd.backend.fast_poisson import apply_threads, make_fast_solver
from nhswim.cfd.errors import CFDBlowUp
from nhswim.cfd.flow._timers import _clock

__all__ = ["fast_step", "fast_courant", "fast_integrals", "FastParts"]

_EMPTY = np.empty((0, 0))


def _vec(a) -> np.ndarray:
    """A metric array flattened to a contiguous 1-D float array."""
    return np.ascontiguousarray(np.asarray(a, dtype=float).ravel())


class FastParts:
    """What the fast step of one solver keeps: 1-D metrics and the elliptic solvers.

    Parameters
    ----------
    sv : Solver
        The solver (its grid, boundary conditions, operators and method).
    """

    def __init__(self, sv) -> None:
        m = sv.m
        self.inv_dx_ext, self.inv_dy_ext = _vec(m.inv_dx_ext), _vec(m.inv_dy_ext)
        self.inv_hx, self.inv_hy = _vec(m.inv_hx), _vec(m.inv_hy)
        self.inv_dx, self.inv_dy = _vec(m.inv_dx), _vec(m.inv_dy)
        self.wx_lo, self.wx_hi = _vec(m.wx_lo), _vec(m.wx_hi)
        self.wy_lo, self.wy_hi = _vec(m.wy_lo), _vec(m.wy_hi)
        self.half_inv_dx = _vec(0.5 * sv._inv_dx)
        self.half_inv_dy = _vec(0.5 * sv._inv_dy)
        self.area = np.ascontiguousarray(m.area, dtype=float)
        self.area_sum = float(self.area.sum())
        method = sv._method
        self.poisson = make_fast_solver(*sv.opp, 0.0, method=method)
        self.helm_u = self.helm_v = None
        self._method = method
        self.dt_factored: float | None = None
        self.threads = None

    def factor(self, sv, dt: float) -> None:
        """(Re)build the Helmholtz solvers for this step size."""
        if dt == self.dt_factored:
            return
        shift = -2.0 / (sv.nu * dt)
        if self.helm_u is None:
            self.helm_u = make_fast_solver(*sv.opu, shift, method=self._method)
            self.helm_v = make_fast_solver(*sv.opv, shift, method=self._method)
        else:
            self.helm_u.set_shift(shift)
            self.helm_v.set_shift(shift)
        self.dt_factored = dt


def _parts(sv) -> FastParts:
    apply_threads()
    if sv._fast is None:
        sv._fast = FastParts(sv)
    return sv._fast


def fast_courant(sv, s, dt: float) -> tuple[float, tuple[float, float]]:
    """:meth:`Solver.courant` with the compiled kernel (the same result)."""
    fp = _parts(sv)
    nx = s.p.shape[0]
    rmax = np.empty(nx)
    rarg = np.empty(nx, dtype=np.int64)
    K.courant(s.u, s.v, fp.half_inv_dx, fp.half_inv_dy, rmax, rarg)
    i = int(np.argmax(rmax))
    cmax = float(rmax[i]) * dt
    if not math.isfinite(cmax):
        cmax = math.inf
    return cmax, (float(sv.grid.x.centres[i]), float(sv.grid.y.centres[int(rarg[i])]))


def fast_integrals(sv, s) -> tuple[float, float, float]:
    """``(kinetic energy, max |div u|, max speed)`` of :meth:`Solver.diagnostics`, one pass.

    The same quantities as the NumPy path, summed in another order (the
    kinetic energy agrees to round-off, the maxima exactly).
    """
    fp = _parts(sv)
    rows = np.empty((s.p.shape[0], 3))
    K.integrals(s.u, s.v, fp.inv_dx, fp.inv_dy, fp.area, rows)
    return (
        float(0.5 * rows[:, 0].sum()),
        float(rows[:, 1].max()),
        float(np.sqrt(rows[:, 2].max())),
    )


def fast_step(sv, s, dt: float, t0: tuple[float, float]):
    """One step of ``sv`` (a :class:`~nhswim.cfd.flow.solver.Solver`) on ``s``, in place.

    The same contract as :meth:`Solver.step`, with ``dt`` already chosen and
    ``t0`` the clocks at the start of the step.
    """
    tm = sv.timers
    fp = _parts(sv)
    m_bc, nu = sv.bc, sv.nu
    beta = 0.5 * nu * dt
    t_new = s.t + dt
    fp.factor(sv, dt)
    bc = m_bc

    # 1. explicit terms at t^n, fused per component
    up, vp = bc.pad_u(s.u), bc.pad_v(s.v)
    nx, ny = s.p.shape
    uv = np.empty((nx + 1, ny + 1))
    K.corner_flux(up, vp, fp.wy_lo, fp.wy_hi, fp.wx_lo, fp.wx_hi, uv)
    c = -1.0 / beta
    a1, a0 = (
        (1.0, 0.0) if s.hu_prev is None else (1.0 + 0.5 * dt / s.dt_prev, -0.5 * dt / s.dt_prev)
    )
    s1, s0, sg = -dt * a1 * c, -dt * a0 * c, -dt * c
    hook = sv.body_force is not None
    rhs_u, cu = np.empty_like(s.u), np.empty_like(s.u)
    rhs_v, cv = np.empty_like(s.v), np.empty_like(s.v)
    uhat = np.empty_like(s.u) if hook else _EMPTY
    vhat = np.empty_like(s.v) if hook else _EMPTY
    hu = s.hu_prev if s.hu_prev is not None else s.u
    hv = s.hv_prev if s.hv_prev is not None else s.v
    K.explicit_u(
        up,
        uv,
        s.u,
        hu,
        s.p,
        fp.inv_dx_ext,
        fp.inv_hx,
        fp.inv_hy,
        fp.inv_dy,
        s1,
        s0,
        c,
        sg,
        bc.periodic_x,
        beta,
        rhs_u,
        cu,
        uhat,
    )
    K.explicit_v(
        vp,
        uv,
        s.v,
        hv,
        s.p,
        fp.inv_hx,
        fp.inv_dx,
        fp.inv_dy_ext,
        fp.inv_hy,
        s1,
        s0,
        c,
        sg,
        bc.periodic_y,
        beta,
        rhs_v,
        cv,
        vhat,
    )
    del up, vp, uv
    t1 = _clock()

    # 2. body force on the explicit provisional velocity
    if hook:
        fu, fv = sv.body_force(t_new, dt, uhat, vhat)
        K.add_forcing(rhs_u, np.ascontiguousarray(fu), dt * c)
        K.add_forcing(rhs_v, np.ascontiguousarray(fv), dt * c)
        del uhat, vhat, fu, fv
    t1b = _clock()

    # 3. boundary values at t^{n+1}
    inflow = sv.inflow_at(t_new)
    u_star, v_star = np.empty_like(s.u), np.empty_like(s.v)
    u_star[0], u_star[-1] = s.u[0], s.u[-1]
    v_star[:, 0], v_star[:, -1] = s.v[:, 0], s.v[:, -1]
    bc.set_normal(u_star, v_star, inflow)
    if bc.east == "outflow":
        u_star[-2] = s.u[-2]
    bc.advance_outflow(sv.grid, u_star, v_star, dt, inflow)
    t2 = _clock()

    # 4. Crank-Nicolson predictor
    ru = rhs_u[sv.su]
    bc.implicit_terms_u(*sv.opu, u_star, ru, -1.0)
    fp.helm_u.solve(ru, out=u_star[sv.su])
    rv = rhs_v[:, sv.sv]
    bc.implicit_terms_v(*sv.opv, v_star, rv, -1.0)
    fp.helm_v.solve(rv, out=v_star[:, sv.sv])
    if bc.periodic_x:
        u_star[-1] = u_star[0]
    if bc.periodic_y:
        v_star[:, -1] = v_star[:, 0]
    del rhs_u, rhs_v, ru, rv
    t3 = _clock()

    # 5. projection
    div = np.empty((nx, ny))
    K.divergence(u_star, v_star, fp.inv_dx, fp.inv_dy, 1.0 / dt, div)
    t4 = _clock()
    phi = fp.poisson.solve(div)
    t5 = _clock()
    K.project(u_star, v_star, phi, fp.inv_hx, fp.inv_hy, -dt, bc.periodic_x, bc.periodic_y)

    # 6. pressure at t^{n+1/2}
    p = np.empty((nx, ny))
    rows = np.empty(nx)
    K.pressure_update(s.p, phi, div, beta, fp.area, p, rows)
    K.subtract(p, float(rows.sum() / fp.area_sum))

    s.u, s.v, s.p = u_star, v_star, p
    s.hu_prev, s.hv_prev = cu, cv
    s.t, s.step, s.dt_prev, s.inflow = t_new, s.step + 1, dt, inflow
    rmax = np.empty(nx)
    rarg = np.empty(nx, dtype=np.int64)
    K.courant(u_star, v_star, fp.half_inv_dx, fp.half_inv_dy, rmax, rarg)
    i = int(np.argmax(rmax))
    cmax = float(rmax[i]) * dt
    t6 = _clock()
    tm.add(
        [t0, t1, t1b, t2, t3, t4, t5, t6],
        ("explicit", "body", "rest", "helmholtz", "rest", "poisson", "rest"),
    )
    if not math.isfinite(cmax):
        loc = (float(sv.grid.x.centres[i]), float(sv.grid.y.centres[int(rarg[i])]))
        raise CFDBlowUp(s.step, s.t, loc, "non-finite velocity")
    if cmax > sv.cfl_max:
        loc = (float(sv.grid.x.centres[i]), float(sv.grid.y.centres[int(rarg[i])]))
        raise CFDBlowUp(
            s.step, s.t, loc, f"Courant number {cmax:.3g} above the limit {sv.cfl_max:g}"
        )
    return s
