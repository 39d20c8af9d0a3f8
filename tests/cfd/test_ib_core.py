"""Immersed-boundary core: shapes, fractions, forcing, kinematics."""

from __future__ import annotations

import math

import numpy as np
import pytest

from nhswim.cfd import BoundaryConditions, Grid, Solver, uniform_axis
from nhswim.cfd.immersed.ibm import ImmersedBoundary, smoothed_heaviside
from nhswim.cfd.immersed.motion import FreeMotion, PrescribedMotion
from nhswim.cfd.immersed.shapes import (
    Annulus,
    Body,
    Circle,
    NacaFoil,
    Plate,
    Union,
    shape_from_dict,
)


def test_analytic_distances():
    x = np.array([0.0, 1.0, 3.0, 0.5])
    y = np.array([0.0, 0.0, 4.0, 0.0])
    assert np.allclose(Circle(1.0).sdf(x, y), [-1.0, 0.0, 4.0, -0.5], atol=1e-15)
    assert np.allclose(Annulus(1.0, 2.0).sdf(x, y), [1.0, 0.0, 3.0, 0.5], atol=1e-15)
    p = Plate(2.0, 0.2)  # segment (0,0)-(2,0), radius 0.1
    assert np.allclose(
        p.sdf(np.array([-1.0, 1.0, 3.0]), np.array([0.0, 0.5, 0.0])), [0.9, 0.4, 0.9], atol=1e-15
    )
    u = Union(((Circle(0.5), (2.0, 0.0), 0.0), Circle(0.5)))
    assert np.allclose(u.sdf(np.array([1.0, 2.0]), np.array([0.0, 0.0])), [0.5, -0.5])


def test_naca_against_exact_polygon_and_closed_form_area():
    f = NacaFoil(0.5, 0.12)
    rng = np.random.default_rng(1)
    x = rng.uniform(-0.04, 0.54, 4000)
    y = rng.uniform(-0.07, 0.07, 4000)
    assert np.max(np.abs(f.sdf(x, y) - f.exact_sdf(x, y))) < 2e-5 * f.chord
    # section area: the thickness polynomial integrated by hand,
    # 10 t (0.2969 * 2/3 - 0.1260/2 - 0.3516/3 + 0.2843/4 - 0.1036/5) c^2
    exact = 10 * 0.12 * (0.2969 * 2 / 3 - 0.1260 / 2 - 0.3516 / 3 + 0.2843 / 4 - 0.1036 / 5) * 0.25
    assert f.area == pytest.approx(exact, rel=1e-6)
    # surface points have zero distance; half-thickness at 30 % chord is 0.06 c
    assert abs(f.sdf(np.array([0.15]), np.array([0.5 * 0.12 * 0.5 * 1.0012]))[0]) < 1e-4
    assert shape_from_dict(f.to_dict()) == f


def test_smoothed_heaviside_moments():
    d = np.linspace(-2, 2, 400001)
    chi = smoothed_heaviside(d, 1.0)
    step = (d < 0).astype(float)
    # same displaced volume as the sharp interface, monotone, symmetric
    assert abs(np.trapezoid(chi - step, d)) < 1e-5  # the sampled step's own error, h/2
    assert np.all(np.diff(chi) <= 0)
    assert np.allclose(chi + chi[::-1], 1.0)


def _box(n=64, lo=-2.0, hi=2.0):
    ax = uniform_axis(n, lo, hi)
    return Grid(ax, ax)


@pytest.mark.parametrize("shift", [0.0, 0.13, 0.37])
def test_solid_area_converges_and_does_not_jump(shift):
    areas = []
    for n in (32, 64, 128):
        g = _box(n)
        body = Body(Circle(0.6), PrescribedMotion(x=shift * 4 / n, y=0.21 * 4 / n))
        ib = ImmersedBoundary(g, [body])
        ib.update(0.0)
        p = ib.patches["body"]["u"]
        areas.append(float(np.sum(p.chi * p.vol)))
    err = np.abs(np.array(areas) / (math.pi * 0.36) - 1)
    # second order in h (the curvature term of a smoothed interface), independent of the shift
    orders = np.log2(err[:-1] / err[1:])
    assert np.all(np.abs(orders - 2.0) < 0.1), orders
    assert err[-1] < 4e-4


def test_forcing_blends_to_body_velocity():
    g = _box(40)
    motion = PrescribedMotion(x=lambda t: 0.3 * t, theta=lambda t: 0.5 * t)
    ib = ImmersedBoundary(g, [Body(Plate(1.0, 0.3, start=-0.5), motion)])
    uh, vh = np.full(g.u_shape, 2.0), np.full(g.v_shape, -1.0)
    dt = 0.01
    fu, fv = ib(1.0, dt, uh, vh)
    cu, cv = ib.solid_fraction()
    k = motion.kinematics(1.0)
    assert k.u == pytest.approx(0.3, abs=1e-9) and k.omega == pytest.approx(0.5, abs=1e-9)
    xu, yu = np.meshgrid(g.x.faces, g.y.centres, indexing="ij")
    ub = k.velocity(xu, yu)[0]
    new = uh + dt * fu
    assert np.allclose(new, (1 - cu) * uh + cu * ub, atol=1e-12)
    assert cu.max() == 1.0 and np.all(fu[cu == 0] == 0)
    assert np.all((cv >= 0) & (cv <= 1))


def test_body_near_boundary_is_refused():
    g = _box(32)
    ib = ImmersedBoundary(g, [Body(Circle(0.5), PrescribedMotion(x=1.45))])
    with pytest.raises(ValueError, match="domain boundary"):
        ib.update(0.0)


def test_prescribed_rates_and_free_motion_trapezoid():
    m = PrescribedMotion(x=lambda t: math.sin(2 * t), theta=lambda t: t**3)
    k = m.kinematics(0.4)
    assert k.u == pytest.approx(2 * math.cos(0.8), abs=1e-10)
    assert k.ax == pytest.approx(-4 * math.sin(0.8), abs=1e-7)
    assert k.alpha == pytest.approx(6 * 0.4, abs=1e-7)
    f = FreeMotion(mass=2.0, free=("x",), velocity=(1.0, 0.0), external_force=(4.0, 0.0))
    a = f.accelerations(0.0, f.kinematics(0.0), np.zeros(3))
    assert np.allclose(a, [2.0, 0.0, 0.0])
    f.set_trial(0.5, 0.5, a)
    f.commit()
    assert f.q[0] == pytest.approx(0.5 * (1.0 + 2.0) / 2) and f.qdot[0] == pytest.approx(2.0)
    with pytest.raises(ValueError, match="inertia"):
        FreeMotion(mass=1.0, free=("theta",))


def test_fixed_cylinder_zero_interior_velocity_in_a_stream():
    from nhswim.cfd.immersed.coupling import ImmersedFlow

    ax = uniform_axis(48, -3.0, 3.0)
    g = Grid(ax, uniform_axis(32, -2.0, 2.0))
    solver = Solver(g, BoundaryConditions(), 0.05, inflow=1.0)
    flow = ImmersedFlow(solver, [Body(Circle(0.5), name="c")])
    s = solver.state_from_functions(lambda x, y: 1 + 0 * x, lambda x, y: 0 * x)
    flow.advance(s, 1.0)
    xu, yu = np.meshgrid(g.x.faces, g.y.centres, indexing="ij")
    inside = np.hypot(xu, yu) < 0.3
    assert np.max(np.abs(s.u[inside])) < 0.05
    load = flow.loads["c"]
    assert load.fx > 0 and abs(load.fy) < 1e-8 * load.fx  # symmetric flow: no lift


def test_retraction_shrinks_the_solid_by_its_shift():
    # the fraction chi(d + r eps) moves the smoothed interface inward by r eps: the solid area
    # of a disc becomes pi (R - r eps)^2 up to the same second-order curvature term as r = 0
    g = _box(128)
    eps = 4 / 128  # width 1 on a uniform grid: one cell
    areas = {}
    for r in (0.0, 1.0):
        ib = ImmersedBoundary(g, [Body(Circle(0.6))], retraction=r)
        ib.update(0.0)
        p = ib.patches["body"]["u"]
        areas[r] = float(np.sum(p.chi * p.vol))
    shrink = areas[0.0] - areas[1.0]
    assert shrink == pytest.approx(math.pi * (0.6**2 - (0.6 - eps) ** 2), rel=2e-3)
    with pytest.raises(ValueError, match="retraction"):
        ImmersedBoundary(g, [Body(Circle(0.6))], retraction=2.0)
