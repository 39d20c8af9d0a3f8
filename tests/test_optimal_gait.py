"""Optimal gaits in one NLP, against a brute-force grid of orbit solves."""

import numpy as np
import pytest

from nhswim.model import ChainModel, ChainSpec, Fin, Joint, Link, LinkDrag
from nhswim.steady import chain_orbit, optimal_gait


@pytest.fixture(scope="module")
def three_link():
    spec = ChainSpec(
        links=[Link(0.667, 5.0, 1.25), Link(0.1665), Link(0.1665)],
        joints=[Joint(amplitude=0.2), Joint(amplitude=0.2, phase=0.0)],
        fins=[Fin(2)],
        drags=[LinkDrag(0, 1.0, 1.5, "x")],
    )
    return ChainModel(spec)


def test_optimal_phase_lag_beats_every_grid_point(three_link):
    m = three_link
    in_phase = chain_orbit(m)
    best = optimal_gait(m, vary=("phase2",), start=in_phase)
    # brute force: orbits on a grid of phase lags, each warm-started from the last
    k = m.gait_names.index("phase2")
    phases = np.linspace(-0.6, 0.6, 13)
    speeds, prev = [], in_phase
    for ph in phases:
        g = m.gait.copy()
        g[k] = ph
        prev = chain_orbit(m, gait=g, initial=prev)
        speeds.append(prev.mean_speed)
    speeds = np.array(speeds)
    assert best.orbit.mean_speed >= speeds.max() - 1e-12
    # the vertex of the parabola through the three best grid points
    i = int(np.argmax(speeds))
    c = np.polyfit(phases[i - 1 : i + 2], speeds[i - 1 : i + 2], 2)
    assert best.gait["phase2"] == pytest.approx(-c[1] / (2 * c[0]), abs=5e-3)
    assert best.speed_gain > 1.0 and best.orbit.mean_speed == pytest.approx(speeds.max(), rel=1e-4)


def test_bad_optimal_gait_arguments(three_link):
    with pytest.raises(ValueError, match="vary"):
        optimal_gait(three_link, vary=("phase7",))
    with pytest.raises(ValueError, match="speed"):
        optimal_gait(three_link, vary=("phase2",), objective="cot")
    with pytest.raises(ValueError, match="omega"):
        optimal_gait(three_link, vary=("omega",))


def test_least_cost_of_transport_at_a_given_speed(three_link):
    m = three_link
    start = chain_orbit(m)
    res = optimal_gait(
        m, vary=("a1", "a2", "phase2"), objective="cot", speed=start.mean_speed, start=start
    )
    assert res.status == "converged" and res.objective == "cot"
    eff, eff0 = res.orbit.efficiency, start.efficiency
    # the speed constraint holds and the optimum is no worse than the start, a feasible point
    assert eff.mean_speed == pytest.approx(start.mean_speed, rel=1e-9)
    assert eff.cost_of_transport <= eff0.cost_of_transport + 1e-12
    # independent check on the optimum: the stroke's power balance (input = drag dissipation)
    assert eff.mean_input_power == pytest.approx(-eff.mean_drag_power, rel=1e-8)
