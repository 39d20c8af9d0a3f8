"""Free rigid bodies: added mass against potential flow, coupling stability, restarts.

All runs are in a box ``[-6, 6]^2`` with free-slip walls and uniform cells
of ``h = 1/n`` in ``[-1, 1]^2`` (growing by at most 1.1 outside), fluid at
rest, ``nu = 1e-4`` (the response is inviscid over the few steps used).

Independent references (potential flow, per unit density and depth):

* circular cylinder of radius ``R`` translating: added mass ``pi R^2``;
* flat plate of chord ``c`` rotating about its centre: added moment of
  inertia ``pi c^4 / 128`` (``pi a^4 / 8`` with ``a = c/2``; Newman 1977,
  Marine Hydrodynamics, sec. 4.13; Brennen 1982, NCEL report CR 82.010,
  table 2).

The immersed boundary's added mass converges to these at first order in
``h`` (its smoothed interface acts as a body about one and a half cells
larger, see docs/cfd/free_bodies.rst), so the tests check the error at two
resolutions and its first-order decrease.
"""

from __future__ import annotations

import copy
import json
import math

import numpy as np
import pytest

from nhswim.cfd import BoundaryConditions, Grid, Solver, stretched_axis
from nhswim.cfd.errors import CFDBlowUp
from nhswim.cfd.immersed.coupling import (
    CouplingError,
    ExplicitCoupling,
    ImmersedFlow,
    SubIterations,
    make_coupling,
)
from nhswim.cfd.immersed.motion import FreeMotion
from nhswim.cfd.immersed.shapes import Body, Circle, Plate

R = 0.5
MA = math.pi * R**2  # potential-flow added mass of the cylinder
CHORD = 1.0
JA = math.pi * CHORD**4 / 128  # potential-flow added inertia of the plate about its centre


def _grid(per_d: int, half: float = 6.0, fine: float = 1.0) -> Grid:
    d = 1.0 / per_d
    n = round(2 * fine / d)
    n += 2 * math.ceil(math.log1p((half - fine) * 0.1 / (d * 1.1)) / math.log(1.1))
    ax = stretched_axis(n, -half, half, -fine, fine, d)
    return Grid(ax, ax)


def _setup(per_d, shape, motion, dt, coupling, interior="fields", half=6.0):
    sv = Solver(_grid(per_d, half), BoundaryConditions("slip", "slip", "slip", "slip"), 1e-4, dt=dt)
    flow = ImmersedFlow(sv, [Body(shape, motion, name="b")], coupling=coupling, interior=interior)
    s = sv.state_from_functions(lambda x, y: 0 * x, lambda x, y: 0 * x)
    return flow, s


def _cylinder(ratio, per_d, coupling, dt, steps, interior="fields"):
    """Accelerations of a free cylinder (x free) under F = 1, and the iterations per step."""
    mot = FreeMotion(mass=ratio * MA, free=("x",), external_force=(1.0, 0.0))
    flow, s = _setup(per_d, Circle(R), mot, dt, coupling, interior)
    acc, its = [], []
    for _ in range(steps):
        flow.step(s, dt)
        acc.append(mot.qddot[0])
        its.append(flow.iterations)
        if not abs(acc[-1]) < 1e3:
            raise CFDBlowUp(s.step, s.t, (0.0, 0.0), "diverging acceleration")
    return np.array(acc), its


@pytest.mark.parametrize("ratio", [0.5, 2.0])
def test_free_cylinder_initial_acceleration_has_potential_flow_added_mass(ratio):
    # mean acceleration over steps 5..20 (after the projection's few-step transient),
    # dt = h/10; its added mass F/a - m against pi R^2
    m = ratio * MA
    err = {}
    for per_d in (16, 32):
        acc, its = _cylinder(ratio, per_d, SubIterations(), 0.1 / per_d, 20)
        ma_eff = 1.0 / acc[4:].mean() - m
        err[per_d] = ma_eff / MA - 1.0
        assert np.mean(its) <= 3.0
    # measured: +0.30 (16 cells per D), +0.15 (32), for both density ratios
    assert 0 < err[32] < 0.2, err
    assert 1.6 < err[16] / err[32] < 2.5, err  # first order in h
    a = 1.0 / (m + MA)
    acc32 = 1.0 / (m + MA * (1 + err[32]))
    assert abs(acc32 / a - 1) < (0.1 if ratio < 1 else 0.06)


def test_explicit_unstable_for_a_light_body_where_subiterations_are_stable():
    dt, per_d = 0.01, 16
    ref = 1.0 / (1.1 * MA)
    # density ratio 0.1: far below the explicit limit (about 0.25 on this grid)
    with pytest.raises(CFDBlowUp):
        _cylinder(0.1, per_d, ExplicitCoupling(), dt, 60)
    acc, its = _cylinder(0.1, per_d, SubIterations(), dt, 60)
    assert np.all((acc[3:] > 0.4 * ref) & (acc[3:] < 1.2 * ref)), acc / ref
    assert np.max(np.abs(np.diff(acc[20:]))) < 0.02 * ref  # smooth, no growing oscillation
    assert np.mean(its) < 3.5
    # the interior momentum from the fields is what makes explicit work at ratio 0.5:
    # with the rigid-body interior (Uhlmann 2005) it fails below about 1.1
    with pytest.raises(CFDBlowUp):
        _cylinder(0.5, per_d, ExplicitCoupling(), dt, 60, interior="rigid")
    acc, _ = _cylinder(0.5, per_d, ExplicitCoupling(), dt, 60)
    ref = 1.0 / (1.5 * MA)
    assert np.all((acc[20:] > 0.6 * ref) & (acc[20:] < 1.1 * ref)), acc / ref


def test_added_mass_explicit_scheme_stable_for_a_light_body():
    dt, per_d = 0.01, 16
    acc, its = _cylinder(0.1, per_d, ExplicitCoupling(added_mass=1.5 * MA), dt, 100)
    ref = 1.0 / (1.1 * MA)
    assert its == [1] * 100
    assert np.all((acc[30:] > 0.4 * ref) & (acc[30:] < 1.2 * ref)), acc / ref


def test_free_plate_rotation_added_inertia():
    # plate of chord 1 (straight part 0.9, thickness 0.1) on a hinge at its centre,
    # inertia J = 2 J_a, external moment 1
    j = 2 * JA
    err = {}
    for per_d in (16, 32):
        dt = 0.1 / per_d
        mot = FreeMotion(inertia=j, free=("theta",), external_moment=1.0)
        flow, s = _setup(per_d, Plate(0.9, 0.1, start=-0.45), mot, dt, SubIterations())
        alpha = []
        for _ in range(20):
            flow.step(s, dt)
            alpha.append(mot.qddot[2])
        err[per_d] = (1.0 / np.mean(alpha[4:]) - j) / JA - 1.0
    # measured: see the docs table; the added inertia scales as chord^4, so the
    # effective thickening of the body by the smoothed interface counts four times
    assert 0 < err[32] < 0.45, err
    assert 1.5 < err[16] / err[32] < 2.6, err


def _restart_case(coupling):
    mot = FreeMotion(
        mass=0.6 * MA,
        inertia=0.05,
        free=("x", "y", "theta"),
        external_force=lambda t, k: (1.0, 0.3 * math.sin(5 * t)),
        external_moment=0.02,
    )
    flow, s = _setup(12, Plate(0.5, 0.2, start=-0.25), mot, 0.02, coupling, half=2.0)
    return flow, s, mot


@pytest.mark.parametrize("coupling", ["explicit", "subiterations"])
def test_resume_is_bit_identical(coupling):
    flow, s, mot = _restart_case(coupling)
    for _ in range(3):
        flow.step(s, 0.02)
    saved = copy.deepcopy(s)
    body = json.loads(json.dumps(mot.state_dict()))  # as a checkpoint stores it
    for _ in range(3):
        flow.step(s, 0.02)
    flow2, s2, mot2 = _restart_case(coupling)
    mot2.load_state(body)
    s2 = saved
    for _ in range(3):
        flow2.step(s2, 0.02)
    for name in ("u", "v", "p", "hu_prev", "hv_prev"):
        assert np.array_equal(getattr(s, name), getattr(s2, name)), name
    assert mot.state_dict() == mot2.state_dict()
    assert flow.loads["b"] == flow2.loads["b"]
    assert abs(mot.q[2]) > 1e-4 and abs(mot.q[0]) > 1e-4  # it did move


def test_step_leaves_the_accepted_iteration():
    flow, s, mot = _restart_case(SubIterations(tol=1e-12))
    flow.step(s, 0.02)
    before = copy.deepcopy(s)
    state = mot.state_dict()
    flow.step(s, 0.02)
    assert flow.iterations >= 2
    accepted = mot.qddot.copy()
    # replay the accepted accelerations with a bare flow step
    flow2, _, mot2 = _restart_case(SubIterations())
    mot2.load_state(state)
    mot2.set_trial(before.t + 0.02, 0.02, accepted)
    flow2._flow_step(before, 0.02)
    for name in ("u", "v", "p"):
        assert np.array_equal(getattr(s, name), getattr(before, name)), name
    assert flow.loads["b"] == flow2.loads["b"]
    # and the accepted accelerations solve the body's equations to the tolerance
    k = mot.kinematics(s.t)
    r = mot.accelerations(s.t, k, flow.loads["b"].vector) - accepted
    assert np.max(np.abs(r)) * 0.02 < 1e-12


def test_sub_iterations_report_non_convergence_and_leave_the_state():
    flow, s, mot = _restart_case(SubIterations(tol=1e-300, max_iter=2))
    before = copy.deepcopy(s)
    with pytest.raises(CouplingError, match="did not converge"):
        flow.step(s, 0.02)
    assert np.array_equal(s.u, before.u) and s.t == before.t
    assert mot.t == 0.0 and mot.kinematics(0.02).x == mot.q[0]


def test_control_volume_force_matches_the_load_on_the_free_cylinder():
    forces = pytest.importorskip("nhswim.cfd.immersed.loads")
    mot = FreeMotion(mass=0.5 * MA, free=("x",), external_force=(1.0, 0.0))
    flow, s = _setup(16, Circle(R), mot, 0.01, SubIterations())
    cv = forces.ControlVolume(flow, (-0.875, 0.875, -0.875, 0.875))
    gap = []
    for _ in range(15):
        rigid, cv_load = cv.step(s, 0.01)
        load = flow.loads["b"]
        scale = abs(load.fx)  # about 0.7
        # the field-interior load is the discrete momentum balance itself (measured 1e-14)
        assert abs(load.fx - cv_load.fx) < 1e-11 * scale
        assert abs(load.fy - cv_load.fy) < 1e-11 * scale
        gap.append(abs(rigid.fx - cv_load.fx) / scale)
    # the rigid-interior (Uhlmann) load lags while the body starts (measured 100 %, then 0.2 %)
    assert max(gap) > 0.5 and gap[-1] < 0.01


def test_bad_inputs_name_the_field():
    cases = [
        (lambda: FreeMotion(mass=-1.0, free=("x",)), "mass"),
        (lambda: FreeMotion(mass=1.0, free=("x",), inertia=None), None),
        (lambda: FreeMotion(inertia=0.0, free=("theta",)), "inertia"),
        (lambda: FreeMotion(mass=1.0, free=("z",)), "free"),
        (lambda: FreeMotion(mass=1.0, free="x"), "free"),
        (lambda: FreeMotion(mass=1.0, free=()), "free"),
        (lambda: FreeMotion(mass=1.0, position=(math.nan, 0.0)), "position"),
        (lambda: FreeMotion(mass=1.0, velocity=(1.0,)), "velocity"),
        (lambda: FreeMotion(mass=1.0, external_force=(1.0, 2.0, 3.0)), "external_force"),
        (
            lambda: FreeMotion(inertia=1.0, free=("theta",), external_moment="big"),
            "external_moment",
        ),
        (lambda: SubIterations(tol=0.0), "tol"),
        (lambda: SubIterations(max_iter=1), "max_iter"),
        (lambda: SubIterations(relaxation=1.5), "relaxation"),
        (lambda: ExplicitCoupling(added_mass=-1.0), "added_mass"),
        (lambda: ExplicitCoupling(added_mass=(1.0, 2.0)), "added_mass"),
        (lambda: make_coupling("implicit"), "coupling"),
        (lambda: make_coupling({"coupling": "subiterations", "tolerance": 1}), "coupling"),
        (lambda: FreeMotion(mass=1.0).load_state({"t": 0.0, "q": [0, 0]}), "qdot|q"),
    ]
    for build, field in cases:
        if field is None:
            build()  # inertia not needed when theta is not free
            continue
        with pytest.raises(ValueError, match=field):
            build()
    sv = Solver(_grid(8, 2.0), BoundaryConditions("slip", "slip", "slip", "slip"), 0.01, dt=0.1)
    with pytest.raises(ValueError, match="interior"):
        ImmersedFlow(sv, [], interior="exact")
    assert make_coupling(SubIterations(tol=1e-6).to_dict()) == SubIterations(tol=1e-6)
    assert make_coupling(ExplicitCoupling(added_mass=2.0).to_dict()).added_mass == (2.0,) * 3
