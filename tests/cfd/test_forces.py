"""Loads on immersed bodies: control-volume balance against the Uhlmann load, chordwise
distribution, added mass of an accelerating cylinder."""

from __future__ import annotations

import math

import numpy as np
import pytest

from nhswim.cfd import BoundaryConditions, Grid, Solver
from nhswim.cfd.flow.grid import stretched_axis, uniform_axis
from nhswim.cfd.immersed.coupling import ImmersedFlow
from nhswim.cfd.immersed.ibm import ImmersedBoundary, Patch
from nhswim.cfd.immersed.loads import ControlVolume, centre_of_pressure, chord_distribution
from nhswim.cfd.immersed.motion import PrescribedMotion
from nhswim.cfd.immersed.shapes import Body, Circle, NacaFoil, Plate, Union


def _axis(lo, hi, flo, fhi, d, ratio=1.1):
    """Stretched axis: uniform spacing ``d`` on ``[flo, fhi]``, growth about ``ratio`` outside."""
    n = round((fhi - flo) / d)
    for length in (flo - lo, hi - fhi):
        n += math.ceil(math.log1p(length * (ratio - 1) / (d * ratio)) / math.log(ratio))
    return stretched_axis(n, lo, hi, flo, fhi, d)


def _in_body_defect(p1, p0, u0, v0, u1, v1, dt):
    """``sum chi a_b dV - (1/dt)[sum chi u dV]^{n+1}_n`` and its moment about the origin.

    By the discrete momentum balance this is the Uhlmann load minus the
    control-volume load, computed here from the fractions and velocities alone.
    """
    out = np.zeros(3)
    for p, (uu, vv), sign in ((p0, (u0, v0), 1.0), (p1, (u1, v1), -1.0)):
        pu, pv = p["u"], p["v"]
        mu = pu.chi * pu.vol * uu[pu.i, pu.j]
        mv = pv.chi * pv.vol * vv[pv.i, pv.j]
        out += sign * np.array([mu.sum(), mv.sum(), mv @ pv.x - mu @ pu.y]) / dt
    pu, pv = p1["u"], p1["v"]
    au, av = pu.chi * pu.vol * pu.accel, pv.chi * pv.vol * pv.accel
    return out + np.array([au.sum(), av.sum(), av @ pv.x - au @ pu.y])


# ---- (a) chordwise distribution on synthetic loads ------------------------------------------
def _synthetic_ib(origin, angle, s, fn, ft):
    """An ImmersedBoundary whose per-face loads are ``fn n + ft t`` at chord positions ``s``."""
    ib = ImmersedBoundary(
        Grid(uniform_axis(8, -4, 4), uniform_axis(8, -4, 4)), [Body(Plate(1.0, 0.1), name="fin")]
    )
    c, sn = math.cos(angle), math.sin(angle)
    x = origin[0] + s * c - 0.01 * sn
    y = origin[1] + s * sn + 0.01 * c
    load_x, load_y = -sn * fn + c * ft, c * fn + sn * ft
    one, zero = np.ones_like(s), np.zeros_like(s)
    idx = np.arange(s.size)
    ib.patches = {
        "fin": {
            "u": Patch(idx, idx, x, y, one, one, zero, zero, force=-load_x),
            "v": Patch(idx, idx, x, y, one, one, zero, zero, force=-load_y),
        }
    }
    ib.t = 1.5
    return ib


@pytest.mark.parametrize("angle", [0.0, 0.7, -2.0])
def test_chord_distribution_uniform_and_linear(angle):
    length, n = 2.0, 40
    h = length / n
    s = (np.arange(n) + 0.5) * h  # face positions: midpoints of a uniform partition
    origin = (0.3, -0.2)
    edges = np.linspace(0.0, length, 5)
    # uniform normal load 2 per unit chord, tangential 0.5, plus three faces beyond the edges
    s_all = np.concatenate([s, [-0.1, length + 0.05, length + 0.2]])
    fn = np.concatenate([np.full(n, 2.0 * h), [1.0, 1.0, 1.0]])
    ft = np.concatenate([np.full(n, 0.5 * h), [0.0, 0.0, 0.0]])
    r = chord_distribution(_synthetic_ib(origin, angle, s_all, fn, ft), "fin", origin, angle, edges)
    assert np.allclose(r.f_n, 2.0, rtol=1e-12) and np.allclose(r.f_t, 0.5, rtol=1e-12)
    assert r.F_n == pytest.approx(2.0 * length, rel=1e-12)
    assert r.F_t == pytest.approx(0.5 * length, rel=1e-12)
    assert r.L_cp == pytest.approx(length / 2, rel=1e-12)
    assert r.outside == 6  # 3 u and 3 v faces
    assert r.outside_load[0] == pytest.approx(3.0, rel=1e-12)
    assert np.allclose(r.s, 0.5 * (edges[1:] + edges[:-1]))
    # linear f_n = 3 s: F_n = 3 L^2/2 exactly (midpoint rule), moment 3 (L^3/3 - L h^2/12)
    r = chord_distribution(
        _synthetic_ib(origin, angle, s, 3.0 * s * h, 0 * s), "fin", origin, angle, edges
    )
    assert r.F_n == pytest.approx(1.5 * length**2, rel=1e-12)
    assert r.moment == pytest.approx(3.0 * (length**3 / 3 - length * h**2 / 12), rel=1e-12)
    assert r.L_cp == pytest.approx(2 * length / 3 - h**2 / (6 * length), rel=1e-12)
    assert np.allclose(r.f_n, 3.0 * r.s, rtol=1e-12)  # bin mean of a linear load
    assert r.outside == 0 and abs(r.F_t) < 1e-12
    # the per-step form: the same centre of pressure without the bins
    ib = _synthetic_ib(origin, angle, s, 3.0 * s * h, 0 * s)
    assert centre_of_pressure(ib, "fin", origin, angle, (0.0, length)) == pytest.approx(
        2 * length / 3 - h**2 / (6 * length), rel=1e-12
    )
    ib = _synthetic_ib(origin, angle, s_all, fn, ft)  # faces beyond the range are left out
    assert centre_of_pressure(ib, "fin", origin, angle, (0.0, length)) == pytest.approx(
        length / 2, rel=1e-12
    )
    with pytest.raises(ValueError, match="name"):
        centre_of_pressure(ib, "tail", origin, angle, (0.0, length))


def test_chord_distribution_rejects_bad_input():
    ib = _synthetic_ib((0, 0), 0.0, np.array([0.5]), np.array([1.0]), np.array([0.0]))
    with pytest.raises(ValueError, match="edges"):
        chord_distribution(ib, "fin", (0, 0), 0.0, [1.0, 0.5])
    with pytest.raises(ValueError, match="name"):
        chord_distribution(ib, "tail", (0, 0), 0.0, [0.0, 1.0])


# ---- (b) steady rotating cylinder, Re = 20: both loads and three boxes -----------------------
def test_steady_rotating_cylinder_cv_matches_uhlmann_and_box_size():
    d = 0.1  # 10 cells per diameter
    g = Grid(_axis(-6, 14, -1, 3, d), _axis(-6, 6, -1, 1, d))
    sv = Solver(g, BoundaryConditions(), 1 / 20, inflow=1.0, cfl=0.5)
    om = 1.0  # surface speed 0.5 U: drag, lift and torque all non-zero
    mot = PrescribedMotion(theta=lambda t: om * t, rates=lambda t: (0, 0, om, 0, 0, 0))
    flow = ImmersedFlow(sv, [Body(Circle(0.5), mot, name="cylinder")])
    s = sv.state_from_functions(lambda x, y: 1 + 0 * x, lambda x, y: 0 * x)
    boxes = [(-1.0, 1.0, -1.0, 1.0), (-1.5, 2.5, -1.5, 1.5), (-3.0, 6.0, -3.0, 3.0)]
    cvs = [ControlVolume(flow, b) for b in boxes[:2]]  # the largest reaches stretched cells
    while s.t < 10.0:
        if s.step == 5:  # a box created mid-run, without the flux history
            cvs.append(ControlVolume(flow, boxes[2]))
        u0, v0, p0 = s.u.copy(), s.v.copy(), flow.ib.fractions(s.t)["cylinder"]
        for c in cvs[1:]:
            c.begin(s)
        ibl, first = cvs[0].step(s)
        loads = [first] + [c.end(s) for c in cvs[1:]]
        if s.step == 6:  # its first step: force exact, moment from the stored convection term
            assert np.allclose(loads[2].vector[:2], loads[1].vector[:2], rtol=0, atol=1e-11)
            assert abs(loads[2].moment - loads[1].moment) < 2e-3 * abs(loads[1].moment)
    ib = ibl.vector
    scale = np.abs(ib)
    assert np.all(scale > 0.1)  # drag ~1.14, lift ~-0.68, torque ~-0.18 (per rho and depth)
    defect = _in_body_defect(flow.ib.patches["cylinder"], p0, u0, v0, s.u, s.v, s.dt_prev)
    for ld in loads:
        # the discrete balance: Uhlmann - CV = in-body defect, to round-off (measured <= 3e-12)
        assert np.all(np.abs(ib - ld.vector - defect) < 1e-10 * scale)
        # nearly steady at t = 10: the loads agree to the in-body momentum rate (measured 3e-5)
        assert np.all(np.abs(ld.vector - ib) < 1e-4 * scale)
    # box independence (uniform and stretched cells): measured 2e-12 relative
    spread = np.ptp([ld.vector for ld in loads], axis=0)
    assert np.all(spread < 1e-10 * scale)
    parts = sum(np.array(v) for v in cvs[0].terms.values())
    assert np.allclose(parts, loads[0].vector, rtol=1e-13, atol=1e-15)
    assert flow.ib.timers["calls"] == s.step and flow.ib.timers["fractions"] > 0


# ---- (c) cylinder accelerated from rest: potential-flow added mass ---------------------------
def _accelerated_force(per_d: int, t_end: float = 0.05, a: float = 1.0):
    d = 1.0 / per_d
    g = Grid(_axis(-8, 8, -1, 1, d), _axis(-8, 8, -1, 1, d))
    bc = BoundaryConditions(west="slip", east="slip", south="slip", north="slip")
    dt = 0.00125
    sv = Solver(g, bc, 1e-4, dt=dt)
    mot = PrescribedMotion(x=lambda t: 0.5 * a * t * t, rates=lambda t: (a * t, 0, 0, a, 0, 0))
    flow = ImmersedFlow(sv, [Body(Circle(0.5), mot, name="cylinder")])
    s = sv.state_from_functions(lambda x, y: 0 * x, lambda x, y: 0 * x)
    cv = ControlVolume(flow, (-0.9, 0.9, -0.9, 0.9))
    for _ in range(round(t_end / dt)):
        ibl, cvl = cv.step(s, dt)
    return ibl, cvl


def test_accelerated_cylinder_added_mass():
    ref = -math.pi * 0.25 * 1.0  # -rho pi R^2 a, potential flow (e.g. Batchelor 1967, sec. 6.4)
    (ib16, cv16), (ib32, cv32) = _accelerated_force(16), _accelerated_force(32)
    for ibl, cvl in ((ib16, cv16), (ib32, cv32)):
        assert abs(ibl.fx - cvl.fx) < 2e-3 * abs(ref)  # measured 1.0e-3, 0.5e-3
        assert abs(ibl.fy) < 1e-10 and abs(cvl.fy) < 1e-10
    for f16, f32 in ((ib16.fx, ib32.fx), (cv16.fx, cv32.fx)):
        e16, e32 = f16 / ref - 1, f32 / ref - 1  # measured 0.40, 0.20: the diffuse interface
        assert 1.7 < e16 / e32 < 2.3  # first order in the cell size
        assert abs((2 * f32 - f16) / ref - 1) < 0.02  # Richardson: measured 1.009


# ---- validation ---------------------------------------------------------------------------------
def _small_flow(shape=None):
    g = Grid(uniform_axis(40, -2, 2), uniform_axis(40, -2, 2))
    sv = Solver(g, BoundaryConditions(), 0.05, inflow=1.0)
    flow = ImmersedFlow(sv, [Body(shape or Circle(0.5), name="b")])
    return flow, sv.state_from_functions(lambda x, y: 1 + 0 * x, lambda x, y: 0 * x)


def test_control_volume_rejects_bad_boxes():
    flow, s = _small_flow()
    with pytest.raises(ValueError, match="box x0"):
        ControlVolume(flow, (-1.95, 1.0, -1.0, 1.0))  # within 2 cells of the west side
    with pytest.raises(ValueError, match="box x0.*cuts body"):
        ControlVolume(flow, (-0.45, 1.0, -1.0, 1.0))  # inside the smoothing band
    with pytest.raises(ValueError, match="no body"):
        ControlVolume(flow, (1.0, 1.5, -1.0, 1.0))
    with pytest.raises(ValueError, match="box"):
        ControlVolume(flow, (1.0, -1.0, -1.0, 1.0))
    with pytest.raises(ValueError, match="about"):
        ControlVolume(flow, (-1.0, 1.0, -1.0, 1.0), about=(0.0, math.nan))
    cv = ControlVolume(flow, (-1.0, 1.0, -1.0, 1.0))
    assert cv.box == pytest.approx((-1.0, 1.0, -1.0, 1.0))
    flow.step(s, 0.01)
    with pytest.raises(ValueError, match="begin"):
        cv.end(s)


def test_margin_narrower_than_the_band_is_refused():
    foil = NacaFoil(1.0, margin=0.02)
    with pytest.raises(ValueError, match="margin"):  # every cell (0.1) is wider than 0.02
        _small_flow(Union((foil, Circle(0.3))))
    # finest cells fine enough, but the foil sits where they are coarse: refused at the update
    g = Grid(_axis(-4, 4, 2.0, 3.0, 0.01, ratio=1.15), _axis(-2, 2, -0.5, 0.5, 0.01))
    ib = ImmersedBoundary(g, [Body(foil, name="fin")])
    with pytest.raises(ValueError, match="margin"):
        ib.update(0.0)
