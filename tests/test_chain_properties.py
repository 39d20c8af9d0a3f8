"""Two properties of the chain swimmer that nothing else pins.

* The drag power of drag laws with normal and rotational parts: equal to an
  independent NumPy evaluation from the links' kinematics, and closing the
  power balance of a steady stroke (input power + drag power = 0), as it does
  for a plain x drag.
* An optimal gait's objective: the speed or cost of transport of the orbit it
  returns equals that of an independent orbit solve at the returned gait, and
  the optimum beats its neighbours (at the same speed for the cost of
  transport, each neighbour's speed matched by a root find).
"""

import math

import numpy as np
import pytest
from scipy.optimize import brentq

from nhswim.integrate import simulate_chain
from nhswim.model import ChainModel, ChainSpec, Fin, Joint, Link, LinkDrag
from nhswim.steady import chain_orbit, optimal_gait

LENGTHS = (0.667, 0.1665, 0.1665)
DRAGS = (
    LinkDrag(0, 1.0, 1.5, "x", rotational=0.3),
    LinkDrag(1, 0.8, 1, "axial", normal=1.5, rotational=0.05),
    LinkDrag(2, 0.5, 2, "axial", normal=0.7),
)


def spec(drags=DRAGS, head="slot"):
    return ChainSpec(
        links=[Link(LENGTHS[0], 5.0, 1.25), Link(LENGTHS[1], 0.2, 0.002), Link(LENGTHS[2])],
        joints=[Joint(amplitude=0.2), Joint(amplitude=0.2, phase=-1.0)],
        fins=[Fin(2)],
        drags=list(drags),
        head=head,
    )


def _law(u, b, p):
    return b * np.abs(u) ** p * np.sign(u)


def _kinematics(model, out):
    """Driven angles and their rates, and the head's rates, from the outputs."""
    names = model.free_names
    rates = out["coordinate_rates"]
    xd = rates[names.index("x")]
    yd = rates[names.index("y")] if "y" in names else np.zeros_like(xd)
    thd = rates[names.index("theta")]
    phi, phid = out["phi_driven"], out["phidot_driven"]
    return phi, phid, xd, yd, thd


def test_drag_power_with_normal_and_rotational_parts_by_hand():
    model = ChainModel(spec())
    rng = np.random.default_rng(3)
    n = 7
    Z = rng.normal(scale=0.3, size=(len(model.state_names), n))
    t = rng.uniform(0, 1, n)
    out = model.outputs(Z, t)
    phi, phid, xd, yd, thd = _kinematics(model, out)
    theta = Z[model.index("theta")]
    psi = [theta, theta + phi[0], theta + phi[0] + phi[1]]
    psid = [thd, thd + phid[0], thd + phid[0] + phid[1]]
    h = [length / 2 for length in LENGTHS]

    def n_(a):
        return np.array([-np.sin(a), np.cos(a)])

    vel = [np.array([xd, yd])]
    vel.append(vel[0] - h[0] * psid[0] * n_(psi[0]) - h[1] * psid[1] * n_(psi[1]))
    vel.append(vel[1] - h[1] * psid[1] * n_(psi[1]) - h[2] * psid[2] * n_(psi[2]))
    power = np.zeros(n)
    for d in DRAGS:
        v, a = vel[d.link], psi[d.link]
        if d.direction == "x":
            force = np.array([-_law(v[0], d.coefficient, d.exponent), np.zeros(n)])
        else:
            e, nrm = np.array([np.cos(a), np.sin(a)]), n_(a)
            force = -_law((v * e).sum(0), d.coefficient, d.exponent) * e
            force = force - d.normal * (v * nrm).sum(0) * nrm
        power += (force * v).sum(0) - d.rotational * psid[d.link] ** 2
    assert np.allclose(out["P_drag"][0], power, rtol=1e-12, atol=1e-14)


@pytest.mark.parametrize("head", ["slot", "free"])
def test_normal_and_rotational_drag_close_the_power_balance(head):
    with_parts = chain_orbit(ChainModel(spec(head=head)), elements=24)
    e = with_parts.efficiency
    # over a steady stroke the kinetic energy returns: the actuation's work is
    # what all the drag laws dissipate (the fin is ideal, no dampers)
    assert e.mean_input_power > 0
    assert e.mean_input_power == pytest.approx(-e.mean_drag_power, rel=1e-9)
    # the normal and rotational parts matter here (not a balance of x drag alone)
    plain = [LinkDrag(d.link, d.coefficient, d.exponent, d.direction) for d in DRAGS]
    without = chain_orbit(ChainModel(spec(plain, head=head)), elements=24).efficiency
    assert abs(e.mean_drag_power / without.mean_drag_power - 1) > 0.05


@pytest.fixture(scope="module")
def swimmer():
    return ChainModel(spec())


def _orbit_at(model, changes, initial=None):
    g = model.gait.copy()
    for name, value in changes.items():
        g[model.gait_names.index(name)] = value
    return chain_orbit(model, gait=g, initial=initial, elements=16)


def test_the_fastest_phase_is_the_speed_of_its_orbit_and_beats_its_neighbours(swimmer):
    best = optimal_gait(swimmer, vary=("phase2",), elements=16)
    again = _orbit_at(swimmer, best.gait)
    assert best.orbit.mean_speed == pytest.approx(again.mean_speed, rel=1e-9)
    ph = best.gait["phase2"]
    for delta in (-0.05, 0.05):
        near = _orbit_at(swimmer, {"phase2": ph + delta}, initial=again)
        assert near.mean_speed < best.orbit.mean_speed


def test_the_cheapest_gait_at_a_speed_beats_its_neighbours_at_that_speed(swimmer):
    start = chain_orbit(swimmer, elements=16)
    target = start.mean_speed
    res = optimal_gait(
        swimmer, vary=("a1", "phase2"), objective="cot", speed=target, start=start, elements=16
    )
    again = _orbit_at(swimmer, res.gait)
    cot = res.orbit.efficiency.cost_of_transport
    assert again.mean_speed == pytest.approx(target, rel=1e-8)
    assert again.efficiency.cost_of_transport == pytest.approx(cot, rel=1e-8)
    # cost of transport = mean input power / mean speed, from the orbit's own means
    eff = again.efficiency
    assert eff.cost_of_transport == pytest.approx(eff.mean_input_power / eff.mean_speed, rel=1e-12)
    for delta in (-0.1, 0.1):
        phase = res.gait["phase2"] + delta

        def gap(a1, ph=phase):
            return _orbit_at(swimmer, {"a1": a1, "phase2": ph}, initial=again).mean_speed - target

        lo, hi = 0.5 * res.gait["a1"], min(1.5 * res.gait["a1"], 1.0)
        a1 = brentq(gap, lo, hi, xtol=1e-12)
        near = _orbit_at(swimmer, {"a1": a1, "phase2": phase}, initial=again)
        assert near.mean_speed == pytest.approx(target, rel=1e-9)
        assert near.efficiency.cost_of_transport > cot * (1 + 1e-9)
    assert math.isfinite(cot) and cot > 0


def test_a_turning_run_has_the_mean_thrust_of_its_orbit():
    from nhswim.integrate import simulate_chain

    turning = ChainSpec(
        links=[Link(0.667, 5.0, 1.25), Link(0.333, 0.1, 0.002)],
        joints=[Joint(amplitude=0.3, bias=0.25)],
        fins=[Fin(1)],
        drags=[LinkDrag(0, 1.0, 1.5, "axial", rotational=0.5)],
        head="free",
    )
    model = ChainModel(turning)
    orbit = chain_orbit(model)
    assert abs(orbit.heading_change) > 1e-3  # the stroke turns
    X0, _, _ = orbit.problem.unpack(orbit.w)
    start = dict(zip(orbit.problem.names, X0[:, 0], strict=True))
    # a run started on the orbit: its last stroke is the orbit's stroke
    run = simulate_chain(model, periods=2, initial=start, rtol=1e-12, atol=1e-14)
    e, ref = run.efficiency, orbit.efficiency
    assert e.mean_speed == pytest.approx(ref.mean_speed, rel=1e-8)
    # the force along the travel direction does not repeat on a turning stroke;
    # integrated like the orbit's (not by the periodic rectangle rule) it agrees
    assert e.mean_thrust == pytest.approx(ref.mean_thrust, rel=1e-6)
    assert e.mean_input_power == pytest.approx(ref.mean_input_power, rel=1e-8)


def test_a_free_head_with_a_world_x_drag_has_the_periodic_stroke_a_long_run_reaches():
    # the drag along the world x axis breaks the rotation invariance: the steady
    # stroke does not turn, and its heading is whatever the dynamics choose
    model = ChainModel(spec(head="free"))
    orbit = chain_orbit(model, elements=24)
    assert abs(orbit.heading_change) < 1e-15 and orbit.floquet_multipliers.size == 3
    run = simulate_chain(model, periods=300, rtol=1e-10, atol=1e-12)
    assert run.steady and abs(run.turning_rate) < 1e-8
    X0 = orbit.problem.unpack(orbit.w)[0][:, 0]
    end = run.frame.iloc[-1]  # t = 300 T, the stroke's phase zero
    for i, name in enumerate(orbit.problem.names):
        assert X0[i] == pytest.approx(end[name], abs=1e-6), name
    assert X0[orbit.problem.i_theta] == pytest.approx(-1.5292, abs=1e-3)  # far from zero
    assert orbit.mean_speed == pytest.approx(run.mean_speed, rel=1e-6)
