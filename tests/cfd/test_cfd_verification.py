"""Taylor-Green orders of accuracy, cavity against Ghia et al., mass conservation."""

from __future__ import annotations

import numpy as np
import pytest

from nhswim.cfd.runs.cases import build_case, case_config
from nhswim.cfd.verification.flows import (
    cavity_errors,
    ghia_profiles,
    taylor_green_space,
    taylor_green_time,
)


@pytest.mark.parametrize("box", [False, True])
def test_taylor_green_second_order_in_space(box):
    res = taylor_green_space((16, 32, 64), box=box)
    for key in ("order_u", "order_l2"):
        assert all(1.8 <= o <= 2.2 for o in res[key]), (key, res[key])
    assert 1.7 <= res["order_p"][-1] <= 2.3, res["order_p"]
    assert res["runs"][-1]["err_u"] < 2e-4  # max error, unit-amplitude vortex, t = 1
    assert all(r["max_divergence"] < 1e-12 for r in res["runs"])


@pytest.mark.parametrize("box", [False, True])
def test_taylor_green_second_order_in_time(box):
    res = taylor_green_time((0.2, 0.1, 0.05), n=32, box=box)
    assert all(1.8 <= o <= 2.2 for o in res["order"]), res["order"]
    if not box:  # against the exact semi-discrete solution
        assert res["errors"][-1] < 2e-6


def test_ghia_data_extrema():
    gu, gv = ghia_profiles()
    assert len(gu) == 17 and len(gv) == 17
    i = gu["Re100"].idxmin()
    assert gu.loc[i, "Re100"] == -0.21090 and gu.loc[i, "y"] == 0.4531
    i = gu["Re1000"].idxmin()
    assert gu.loc[i, "Re1000"] == -0.38289 and gu.loc[i, "y"] == 0.1719
    assert gv["Re1000"].min() == -0.51550 and gv["Re1000"].max() == 0.37095


def test_cavity_re100_matches_ghia():
    r = cavity_errors(100, 32)
    assert r["u_max_error"] < 0.005, r
    assert r["v_max_error"] < 0.015, r
    assert r["u_min"] == pytest.approx(-0.2109, abs=0.003)
    assert r["max_divergence"] < 1e-12


def test_cavity_re1000_matches_ghia():
    r = cavity_errors(1000, 48, t_end=40.0, stretch=0.6)
    assert r["u_max_error"] < 0.015, r
    assert r["v_max_error"] < 0.025, r
    assert r["u_min"] == pytest.approx(-0.383, abs=0.015)


def test_channel_mass_conservation_and_divergence():
    """Time-dependent inflow, convective outflow: net flux and divergence at round-off."""
    solver, s = build_case(case_config("channel", n=24, t_end=1.0, length=3.0))
    worst_div, worst_flux, inflows = 0.0, 0.0, []
    for _ in range(40):
        solver.step(s)
        d = solver.diagnostics(s)
        worst_div = max(worst_div, d["max_divergence"])
        worst_flux = max(worst_flux, abs(d["net_flux"]))
        inflows.append(d["inflow"])
    assert worst_div < 1e-11
    assert worst_flux < 1e-12
    assert np.ptp(inflows) > 0.1  # the inflow did change
    assert s.u[0, 3] == pytest.approx(solver.inflow_at(s.t), abs=1e-15)


def test_outflow_does_not_reflect_a_vortex():
    """A vortex leaving a short channel vs. the same flow in a long one (reference)."""
    short_cfg = case_config("channel", n=24, length=2.0, inflow_amplitude=0.0, nu=0.002)
    long_cfg = case_config("channel", n=24, length=4.0, inflow_amplitude=0.0, nu=0.002)
    (ss, s1), (sl, s2) = build_case(short_cfg), build_case(long_cfg)
    ss.advance(s1, 1.6)
    sl.advance(s2, 1.6)  # vortex core started at x = 0.8, now near x = 2.4: out of the short one
    nx = s1.u.shape[0] - 1
    swirl = np.abs(s2.v).max()
    upstream = np.abs(s1.u[: nx // 2] - s2.u[: nx // 2]).max()  # upstream half
    everywhere = np.abs(s1.u[:nx] - s2.u[:nx]).max()
    assert upstream < 2e-3 * swirl, (upstream, swirl)  # measured 3e-4 of the swirl
    assert everywhere < 2e-2 * swirl, (everywhere, swirl)  # measured 1.1e-2 at the outflow


def test_inflow_history_is_an_input():
    hist = [[0.0, 1.0], [0.5, 1.5], [1.0, 0.5]]
    solver, s = build_case(case_config("channel", n=16, length=2.0, inflow_history=hist))
    solver.advance(s, 0.75)
    assert s.inflow == pytest.approx(1.0)  # halfway between 1.5 and 0.5
    assert np.allclose(s.u[0], 1.0)
    d = solver.diagnostics(s)
    assert abs(d["net_flux"]) < 1e-13 and d["max_divergence"] < 1e-11
    solver.set_inflow(0.8)  # the coupling sets U before each step
    solver.step(s)
    assert np.allclose(s.u[0], 0.8)
    with pytest.raises(ValueError, match="inflow_history"):
        case_config("channel", inflow_history=[[0.0, 1.0], [0.0, 2.0]])


def test_slot_car_resolution_builds():
    solver, s = build_case(case_config("channel", resolution="C0", nu=1e-3))
    assert solver.grid.shape == (160, 112)
    solver.step(s)
    assert solver.diagnostics(s)["max_divergence"] < 1e-10


def test_body_force_hook_accelerates_the_flow():
    """A uniform force density g on the periodic square: the mean velocity grows as g t."""
    calls = []

    def force(t_new, dt, u_hat, v_hat):
        calls.append((t_new, u_hat.shape, v_hat.shape))
        return np.full_like(u_hat, 0.5), np.zeros_like(v_hat)

    solver, s = build_case(case_config("taylor-green", n=16))
    solver.body_force = force
    solver.advance(s, 0.5)
    g = solver.grid
    assert calls and calls[0][1] == g.u_shape and calls[0][2] == g.v_shape
    mean_u = (s.u[:-1] * g.cell_areas).sum() / g.cell_areas.sum()
    assert mean_u == pytest.approx(0.5 * 0.5, rel=1e-12)
    assert solver.diagnostics(s)["max_divergence"] < 1e-12
