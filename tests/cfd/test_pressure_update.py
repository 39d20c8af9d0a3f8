"""The fractional-step pressure update ``p + phi - beta L_p phi`` against a hand-derived value.

A fluid at rest under a conservative body force ``f = -G q`` (``G`` the
discrete gradient of a cell-centred field ``q``) stays at rest and carries the
hydrostatic pressure ``p = -q``. On a uniform doubly periodic grid the discrete
operators commute (``L_u G = G L_p``, ``D G = L_p``), so one step of the scheme
from ``u = 0, p = 0`` gives, with ``beta = nu dt / 2``::

    u* = -dt (I - beta L_u)^-1 G q = -dt G (I - beta L_p)^-1 q
    phi = -(I - beta L_p)^-1 q            (from L_p phi = D u* / dt)
    u^{n+1} = u* - dt G phi = 0
    p^{n+1/2} = phi - beta L_p phi = -q   (mean removed)

exactly, to round-off. Without the viscous correction ``-beta L_p phi`` the
pressure would be ``-(I - beta L_p)^-1 q``: for a single Fourier mode of
wavenumber ``k`` this is ``1 / (1 + beta k_h^2)`` of the right amplitude
(``k_h`` the modified wavenumber of the 5-point Laplacian): 49 % and 16 % low
for the two modes of ``q`` chosen here.
"""

from __future__ import annotations

import numpy as np
import pytest

from nhswim.cfd.flow.boundary import BoundaryConditions
from nhswim.cfd.flow.grid import Grid, uniform_axis
from nhswim.cfd.flow.solver import FlowState, Solver

N = 16  # cells per side of the unit periodic square
NU = 0.2  # kinematic viscosity, L^2/T
DT = 0.05  # time step, T
KX, KY = 2 * np.pi, 4 * np.pi  # wavenumbers of q, 1/L


def _q(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """The force potential (kinematic pressure units, ``L^2/T^2``), mean zero."""
    return np.cos(KX * x) * np.sin(KY * y) + 0.5 * np.sin(KX * x)


@pytest.mark.parametrize("backend", ["numpy", "numba"])
def test_hydrostatic_pressure_after_one_step(backend):
    grid = Grid(uniform_axis(N, 0.0, 1.0, periodic=True), uniform_axis(N, 0.0, 1.0, periodic=True))
    bc = BoundaryConditions("periodic", "periodic", "periodic", "periodic")
    h = 1.0 / N
    xc, yc = np.meshgrid(grid.x.centres, grid.y.centres, indexing="ij")
    q = _q(xc, yc)
    # -G q by hand: u-faces i sit between cells i-1 and i (face nx repeats face 0)
    fu = np.empty(grid.u_shape)
    fu[:-1] = -(q - np.roll(q, 1, axis=0)) / h
    fu[-1] = fu[0]
    fv = np.empty(grid.v_shape)
    fv[:, :-1] = -(q - np.roll(q, 1, axis=1)) / h
    fv[:, -1] = fv[:, 0]

    solver = Solver(grid, bc, NU, dt=DT, body_force=lambda t, dt, uh, vh: (fu, fv))
    try:
        solver.backend = backend
    except ImportError as exc:  # numba not installed
        pytest.skip(f"backend {backend!r} unavailable: {exc}")
    s = FlowState(np.zeros(grid.u_shape), np.zeros(grid.v_shape), np.zeros(grid.shape))
    solver.step(s)

    expected = -(q - q.mean())
    assert np.max(np.abs(s.u)) < 1e-12 and np.max(np.abs(s.v)) < 1e-12  # stays at rest
    np.testing.assert_allclose(s.p, expected, rtol=0, atol=1e-11)

    # the check is sensitive: without -beta L_p phi each mode would be scaled by
    # 1/(1 + beta k_h^2) (k_h: 5-point modified wavenumbers), i.e. 49 % and 16 % low
    beta = 0.5 * NU * DT
    kx2, ky2 = ((2 * np.sin(k * h / 2) / h) ** 2 for k in (KX, KY))
    assert 1 - 1 / (1 + beta * (kx2 + ky2)) == pytest.approx(0.486, abs=1e-3)
    assert 1 - 1 / (1 + beta * kx2) == pytest.approx(0.163, abs=1e-3)
