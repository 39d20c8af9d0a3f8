"""Grids, 1-D operators and the separable Poisson/Helmholtz solvers."""

from __future__ import annotations

import math

import numpy as np
import pytest

from nhswim.cfd import (
    RESOLUTIONS,
    BoundaryConditions,
    Grid,
    centre_operator,
    face_operator,
    make_solver,
    mapped_axis,
    slot_car_grid,
    stretched_axis,
    uniform_axis,
)
from nhswim.cfd.flow.operators import GridMetrics, laplacian_u, laplacian_v
from nhswim.cfd.flow.poisson import assemble


def test_stretched_axis_has_fine_region_and_smooth_growth():
    ax = stretched_axis(300, -4.0, 12.0, 0.0, 1.0, 0.01)
    assert ax.n == 300
    assert ax.lo == -4.0 and ax.hi == 12.0
    inside = (ax.centres > 0.0) & (ax.centres < 1.0)
    assert np.allclose(ax.widths[inside], 0.01, rtol=1e-9)
    assert ax.max_ratio < 1.06


@pytest.mark.parametrize(
    "name, nx, ny, dmin",
    [("R1", 1000, 700, 0.0012), ("R2", 1600, 1100, 0.0007), ("R3", 2000, 1500, 0.0003)],
)
def test_paper_resolutions(name, nx, ny, dmin):
    res = RESOLUTIONS[name]
    g = res.build()
    assert g.shape == (nx, ny)
    assert g.min_spacing == pytest.approx(dmin, rel=0.01)
    assert max(g.x.max_ratio, g.y.max_ratio) < 1.05


def test_reference_resolves_the_fin_of_every_table2_row():
    # 133 cells per fin chord (0.1665 L) in a box that holds every row's fin
    # over the stroke, with a smooth growth to the domain of the other grids
    from nhswim.cfd import SLOTCAR_CASES
    from nhswim.cfd.slotcar.cases import slotcar_case

    res = RESOLUTIONS["reference"]
    g = res.build()
    assert g.shape == (550, 443) and g.min_spacing == pytest.approx(0.00125, rel=1e-9)
    assert 0.1665 / g.min_spacing == pytest.approx(133.2, abs=0.1)
    assert max(g.x.max_ratio, g.y.max_ratio) < 1.09
    x0, x1, y0, y1 = res.fine
    for name in SLOTCAR_CASES:
        r = slotcar_case(name)
        # the fin spans s in [L_LE, L_LE + L_f] L2 from the joint at x = L1/2;
        # a stroke of amplitude a (and the body angle, below 0.1 rad) sweeps it
        s0 = r["fin_leading_edge"] * 0.333
        s1 = s0 + r["fin_length"] * 0.333
        reach = math.sin(r["amplitude"] + 0.1) * s1
        assert x0 < 0.333 * math.cos(0.1) + s0 * math.cos(r["amplitude"] + 0.1) - 0.02
        assert 0.333 + s1 + 0.1 < x1 and reach + 0.015 < y1 and y0 < -reach - 0.015


@pytest.mark.parametrize("name", ["medium", "reference"])
@pytest.mark.parametrize("scale", [1.5, 2.0])
def test_a_widened_resolution_changes_only_the_far_field(name, scale):
    # a domain study's grids: the fine box's faces are the same to round-off,
    # the far field is scale times as far and grows no faster
    base = RESOLUTIONS[name]
    wide = base.widened(scale)
    g0, g = base.build(), wide.build()
    assert wide.domain == tuple(scale * v for v in base.domain)
    for a0, a, (lo, hi) in ((g0.x, g.x, base.fine[:2]), (g0.y, g.y, base.fine[2:])):
        f0 = a0.faces[(a0.faces >= lo - 1e-12) & (a0.faces <= hi + 1e-12)]
        f = a.faces[(a.faces >= lo - 1e-12) & (a.faces <= hi + 1e-12)]
        assert f.shape == f0.shape and np.allclose(f, f0, rtol=0, atol=1e-12)
        assert a.max_ratio <= a0.max_ratio + 1e-12
        # the fewest cells that keep it: one cell fewer grows faster
        assert a.n > a0.n
        fewer = stretched_axis(a.n - 1, a.lo, a.hi, lo, hi, base.d_min)
        assert fewer.max_ratio > a0.max_ratio
        assert a.lo == pytest.approx(scale * a0.lo) and a.hi == pytest.approx(scale * a0.hi)
    assert base.widened(1.0) is base
    with pytest.raises(ValueError, match="scale"):
        base.widened(0.9)


def test_fine_halves_medium_in_the_same_box():
    med, fine = RESOLUTIONS["medium"].build(), RESOLUTIONS["fine"].build()
    assert fine.min_spacing == pytest.approx(0.5 * med.min_spacing, rel=1e-9)
    assert RESOLUTIONS["fine"].fine == RESOLUTIONS["medium"].fine
    # the far field keeps about medium's largest cell (within 12 %): only the box is refined
    for a, b in ((fine.x, med.x), (fine.y, med.y)):
        assert a.widths.max() == pytest.approx(b.widths.max(), rel=0.12)
        assert a.max_ratio < 1.05


def test_bad_inputs_name_the_field():
    with pytest.raises(ValueError, match="d_min"):
        stretched_axis(100, 0, 1, 0.2, 0.4, 0.5)
    with pytest.raises(ValueError, match="growth ratio"):
        stretched_axis(30, -100, 100, 0, 1, 0.05)
    with pytest.raises(ValueError, match="strength"):
        mapped_axis(10, 0, 1, 1.5)
    with pytest.raises(ValueError, match="resolution"):
        slot_car_grid("R9")
    with pytest.raises(ValueError, match="boundary east"):
        BoundaryConditions(east="inflow")


AXES = {
    "uniform": uniform_axis(12, 0.0, 1.3),
    "stretched": mapped_axis(14, 0.0, 1.0, 0.5),
    "periodic": uniform_axis(10, 0.0, 2.0, periodic=True),
}


def _ops(axis, ends):
    if axis.periodic:
        return centre_operator(axis, "periodic", "periodic")
    return centre_operator(axis, *ends)


@pytest.mark.parametrize("ax_name", list(AXES))
@pytest.mark.parametrize("ay_name", list(AXES))
@pytest.mark.parametrize("method", ["auto", "eig", "splu"])
def test_poisson_solvers_solve_the_assembled_system(ax_name, ay_name, method):
    rng = np.random.default_rng(0)
    opx = _ops(AXES[ax_name], ("neumann", "neumann"))
    opy = _ops(AXES[ay_name], ("neumann", "neumann"))
    solver = make_solver(opx, opy, 0.0, method)
    a = assemble(opx, opy).toarray()
    r = rng.standard_normal(solver.shape)
    w = np.outer(opx.weights, opy.weights)
    r -= (w * r).sum() / w.sum()  # compatible right-hand side
    x = solver.solve(r)
    assert np.abs(a @ x.ravel() - r.ravel()).max() < 1e-11 * np.abs(r).max() * np.abs(a).max()


@pytest.mark.parametrize(
    "ends", [("dirichlet_ghost", "dirichlet_ghost"), ("neumann", "dirichlet_ghost")]
)
@pytest.mark.parametrize("stretched", [False, True])
def test_helmholtz_solvers(ends, stretched):
    rng = np.random.default_rng(1)
    ax = mapped_axis(16, 0, 1, 0.4) if stretched else uniform_axis(16, 0, 1)
    ay = mapped_axis(11, 0, 2, 0.3) if stretched else uniform_axis(11, 0, 2)
    for opx, opy in (
        (face_operator(ax), centre_operator(ay, *ends)),
        (centre_operator(ax, *ends), face_operator(ay)),
    ):
        solver = make_solver(opx, opy, -250.0)
        a = assemble(opx, opy, -250.0).toarray()
        r = rng.standard_normal(solver.shape)
        x = solver.solve(r)
        assert np.abs(a @ x.ravel() - r.ravel()).max() < 1e-12 * np.abs(r).max() * 250
        solver.set_shift(-30.0)  # refactorised for a new time step
        a = assemble(opx, opy, -30.0).toarray()
        assert np.abs(a @ solver.solve(r).ravel() - r.ravel()).max() < 1e-11


def test_fast_transform_chosen_for_uniform_direction():
    gx, gy = mapped_axis(20, 0, 1, 0.5), uniform_axis(12, 0, 1)
    bc = BoundaryConditions("inflow", "outflow", "slip", "slip")
    g = Grid(gx, gy)
    assert make_solver(*bc.operators_p(g)).name == "dct2"
    assert make_solver(*bc.operators_u(g), -10.0).name == "dct2"
    assert make_solver(*bc.operators_v(g), -10.0).name == "dst1"
    g2 = Grid(gx, mapped_axis(12, 0, 1, 0.3))
    assert make_solver(*bc.operators_p(g2)).name == "eig"


def test_padded_laplacian_matches_the_implicit_operator():
    """The explicit (ghost-cell) Laplacian and the solver's operator are the same matrix."""
    rng = np.random.default_rng(2)
    g = Grid(mapped_axis(9, 0, 1, 0.4), mapped_axis(7, 0, 2, 0.3))
    bc = BoundaryConditions("inflow", "outflow", "wall", "slip", wall_velocity=(0, 0, 0.7, 0))
    m = GridMetrics(g)
    u = rng.standard_normal(g.u_shape)
    v = rng.standard_normal(g.v_shape)
    v[:, 0] = v[:, -1] = 0.0
    opx, opy = bc.operators_u(g)
    lap = laplacian_u(m, bc.pad_u(u))[1:-1]
    b = np.zeros_like(lap)
    bc.implicit_terms_u(opx, opy, u, b, 1.0)
    direct = (assemble(opx, opy) @ u[1:-1].ravel()).reshape(lap.shape) + b
    assert np.abs(lap - direct).max() < 1e-10 * np.abs(lap).max()
    opx, opy = bc.operators_v(g)
    lap = laplacian_v(m, bc.pad_v(v))[:, 1:-1]
    b = np.zeros_like(lap)
    bc.implicit_terms_v(opx, opy, v, b, 1.0)
    direct = (assemble(opx, opy) @ v[:, 1:-1].ravel()).reshape(lap.shape) + b
    assert np.abs(lap - direct).max() < 1e-10 * np.abs(lap).max()


def test_solver_rejects_bad_parameters():
    from nhswim.cfd import Solver

    g = Grid(uniform_axis(8, 0, 1), uniform_axis(8, 0, 1))
    bc = BoundaryConditions("wall", "wall", "wall", "wall")
    with pytest.raises(ValueError, match=r"nu = -1 is not in the allowed range \(0, inf\)"):
        Solver(g, bc, -1)
    with pytest.raises(ValueError, match="cfl = 2"):
        Solver(g, bc, 0.1, cfl=2)
    with pytest.raises(ValueError, match="periodic"):
        Solver(g, BoundaryConditions(*["periodic"] * 4), 0.1)
    with pytest.raises(ValueError, match="pressure_solver"):
        Solver(g, bc, 0.1, pressure_solver="amg")
