"""The FFT path of the elliptic solvers along uniform periodic directions.

Every FFT solve is compared with a sparse direct solve of the assembled
operator and with the dense eigenvector path (``method="eig"``, the method
before the FFT path) on small grids of odd and even sizes, periodic along x
only, y only and both, for the Poisson problem (zero-mean right-hand side;
the free constant removed before comparing) and for a Helmholtz problem
with the shift ``-250``.  Tolerance: ``1e-12`` of the largest value of the
solution.  The Taylor-Green vortex keeps its observed second order in space
on both backends.
"""

from __future__ import annotations

import numpy as np
import pytest
import scipy.sparse.linalg as spla

from nhswim.cfd import backend
from nhswim.cfd.backend import numba_available
from nhswim.cfd.flow.grid import uniform_axis
from nhswim.cfd.flow.operators import Op1D, centre_operator, face_operator
from nhswim.cfd.flow.poisson import assemble, make_solver, periodic_eigenvalues

needs_numba = pytest.mark.skipif(not numba_available(), reason="needs nhswim[fast] (numba)")

#: largest difference allowed, relative to the largest value of the solution
TOL = 1e-12
SIZES = [(8, 10), (9, 7), (15, 16), (12, 25)]
LAYOUTS = ["x", "y", "both"]
SHIFTS = [0.0, -250.0]


@pytest.fixture
def restore_backend():
    yield
    backend.set_backend(None)


def _ops(layout: str, nx: int, ny: int, wall: str) -> tuple[Op1D, Op1D]:
    """Operators periodic along x, y or both; ``wall`` is the end kind of the other axis."""
    px, py = layout in ("x", "both"), layout in ("y", "both")
    ax = uniform_axis(nx, 0.0, 2.0, periodic=px)
    ay = uniform_axis(ny, -0.5, 0.8, periodic=py)
    opx = centre_operator(ax, "periodic", "periodic") if px else centre_operator(ax, wall, wall)
    opy = face_operator(ay) if py else centre_operator(ay, wall, wall)
    return opx, opy


def _problem(opx: Op1D, opy: Op1D, shift: float, seed: int = 3):
    """A right-hand side (zero weighted mean for the singular problem) and the direct solution."""
    rng = np.random.default_rng(seed)
    shape = (opx.n, opy.n)
    r = rng.standard_normal(shape)
    singular = opx.singular and opy.singular and shift == 0.0
    w = np.outer(opx.weights, opy.weights)
    if singular:
        r -= (w * r).sum() / w.sum()
    a = assemble(opx, opy, shift).tolil()
    b = r.ravel().copy()
    if singular:  # x_last = 0 fixes the free constant
        a[-1, :] = 0.0
        a[-1, -1] = 1.0
        b[-1] = 0.0
    x = spla.spsolve(a.tocsc(), b).reshape(shape)
    if singular:
        x -= (w * x).sum() / w.sum()
    return r, x, singular, w


def _gap(x: np.ndarray, ref: np.ndarray, singular: bool, w: np.ndarray) -> float:
    if singular:
        x = x - (w * x).sum() / w.sum()
    return float(np.abs(x - ref).max() / np.abs(ref).max())


def test_periodic_eigenvalues_are_those_of_the_dense_operator():
    for n in (7, 8):
        op = centre_operator(uniform_axis(n, 0.0, 3.0, periodic=True), "periodic", "periodic")
        full = np.sort(periodic_eigenvalues(op, half=False))
        dense = np.sort(np.linalg.eigvalsh(op.dense()))
        assert np.abs(full - dense).max() < 1e-12 * np.abs(dense).max()
        half = periodic_eigenvalues(op)
        assert half.size == n // 2 + 1 and half[0] == 0.0
        assert np.array_equal(half, periodic_eigenvalues(op, half=False)[: n // 2 + 1])


@pytest.mark.parametrize("shape", SIZES)
@pytest.mark.parametrize("layout", LAYOUTS)
@pytest.mark.parametrize("shift", SHIFTS)
def test_numpy_fft_solve_agrees_with_direct_and_dense_solves(shape, layout, shift):
    wall = "neumann" if shift == 0.0 else "dirichlet_ghost"
    opx, opy = _ops(layout, *shape, wall)
    r, ref, singular, w = _problem(opx, opy, shift)
    fft = make_solver(opx, opy, shift)
    eig = make_solver(opx, opy, shift, method="eig")
    assert fft.name == "fft" and eig.name == "eig", (fft.describe(), eig.describe())
    r_kept = r.copy()
    x = fft.solve(r)
    assert np.array_equal(r, r_kept)  # the right-hand side is not modified
    assert _gap(x, ref, singular, w) < TOL
    assert _gap(eig.solve(r), ref, singular, w) < TOL
    if singular and layout == "both":  # the zero mode is dropped: zero mean
        assert abs(x.mean()) < 1e-15 * np.abs(x).max()


@needs_numba
@pytest.mark.parametrize("shape", SIZES)
@pytest.mark.parametrize("layout", LAYOUTS)
@pytest.mark.parametrize("shift", SHIFTS)
def test_numba_fft_solve_agrees_with_direct_solve(shape, layout, shift):
    from nhswim.cfd.backend.fast_poisson import FastPeriodicSolver, make_fast_solver

    wall = "neumann" if shift == 0.0 else "dirichlet_ghost"
    opx, opy = _ops(layout, *shape, wall)
    r, ref, singular, w = _problem(opx, opy, shift)
    sol = make_fast_solver(opx, opy, shift)
    assert sol.name == "fft", sol.describe()
    out = np.full(sol.shape, np.nan)
    assert sol.solve(r, out) is out
    assert _gap(out, ref, singular, w) < TOL
    if layout == "both":
        assert isinstance(sol, FastPeriodicSolver) and "cyclic Thomas" in sol.describe()
        diag = FastPeriodicSolver(opx, opy, shift, along_x="fft")
        assert "diagonal" in diag.describe()
        assert _gap(diag.solve(r), ref, singular, w) < TOL
        # the same transforms as the numpy backend's solver
        assert np.array_equal(diag.solve(r), make_solver(opx, opy, shift).solve(r))
    assert make_fast_solver(opx, opy, shift, method="eig").name == "eig"


@needs_numba
@pytest.mark.parametrize("shift", [0.0, -37.0, -4.0e4])
def test_cyclic_thomas_agrees_with_the_2d_fft_on_a_fine_grid(shift):
    """256 x 256: the near-singular modes of the Poisson problem at round-off."""
    from nhswim.cfd.backend.fast_poisson import FastPeriodicSolver

    op = centre_operator(uniform_axis(256, 0.0, 2 * np.pi, periodic=True), "periodic", "periodic")
    r = np.random.default_rng(5).standard_normal((256, 256))
    r -= r.mean()
    a = FastPeriodicSolver(op, op, shift).solve(r)
    b = FastPeriodicSolver(op, op, shift, along_x="fft").solve(r)
    assert np.abs(a - b).max() < 1e-12 * np.abs(b).max()


def test_taylor_green_solvers_use_the_fft():
    from nhswim.cfd import build_case, case_config

    solver, _ = build_case(case_config("taylor-green", n=16))
    assert solver.poisson.name == "fft"
    assert solver.poisson.describe().startswith("real FFT along x and y")
    solver, _ = build_case(case_config("taylor-green", n=16, pressure_solver="eig"))
    assert solver.poisson.name == "eig"


@pytest.mark.parametrize("name", ["numpy", pytest.param("numba", marks=needs_numba)])
def test_taylor_green_second_order_in_space_with_the_fft(restore_backend, name):
    """Observed orders 2 +/- 0.05; the FFT and the dense path give the same errors."""
    from nhswim.cfd.verification.flows import taylor_green_errors, taylor_green_space

    backend.set_backend(name)
    res = taylor_green_space((16, 32, 64))
    for key in ("order_u", "order_l2"):
        assert all(abs(o - 2.0) < 0.05 for o in res[key]), (key, res[key])
    assert all(r["max_divergence"] < 1e-12 for r in res["runs"])
    dense = taylor_green_errors(32, pressure_solver="eig")
    assert res["runs"][1]["err_l2"] == pytest.approx(dense["err_l2"], rel=1e-9)
