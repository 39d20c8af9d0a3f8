"""Immersed-boundary verification on cylinders (small versions of docs/cfd/ib_verification.rst).

Tolerances come from the full study (benchmarks/cfd_ib_verification.py) and
the published values quoted beside each assertion.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from nhswim.cfd.verification.immersed import (
    CYLINDER_REFERENCES,
    run_cylinder,
    shedding_statistics,
    spin_pulse,
    taylor_couette,
    taylor_couette_convergence,
    taylor_couette_exact,
    taylor_couette_torque,
)


def test_taylor_couette_exact_solution_satisfies_its_boundary_conditions():
    r1, r2, w, nu = 0.5, 1.0, 2.0, 0.1
    assert taylor_couette_exact(np.array([r1]), r1, r2, w)[0] == pytest.approx(w * r1)
    assert taylor_couette_exact(np.array([r2]), r1, r2, w)[0] == pytest.approx(0.0, abs=1e-15)
    # torque = 2 pi r1 * r1 * wall shear stress nu r d(u/r)/dr at r1, by differences
    r = np.array([r1 - 1e-6, r1 + 1e-6])
    om = taylor_couette_exact(r, r1, r2, w) / r
    tau = nu * r1 * (om[1] - om[0]) / 2e-6
    assert taylor_couette_torque(nu, w, r1, r2) == pytest.approx(
        2 * math.pi * r1**2 * tau, rel=1e-6
    )


def test_taylor_couette_first_order_at_fixed_fourier_number():
    # dt = h^2/nu: measured torque errors -23.1 %, -12.4 %, -6.4 %, -3.3 % on
    # 32..256 cells (orders 0.90, 0.95, 0.97); profile RMS error likewise first order
    res = taylor_couette_convergence((32, 64), fourier=1.0)
    a, b = res["runs"]
    assert -0.27 < a["torque_error"] < -0.19 and -0.15 < b["torque_error"] < -0.10
    assert 0.75 < res["order_torque"][0] < 1.15
    assert 0.6 < res["order_profile_rms"][0] < 1.3
    assert b["profile_rms_error"] < 0.06
    # steady: the inner and outer torques balance (all the inner cylinder's
    # torque reaches the ring), and the state no longer changes
    assert abs(b["torque_outer"] + b["torque"]) < 0.01 * abs(b["torque_exact"])
    assert abs(b["torque_drift"]) < 1e-4


def test_taylor_couette_error_depends_on_the_time_step():
    # the steady state of the forcing is a penalisation with permeability
    # ~ dt (1 - chi)/chi: at fixed h the torque error moves with nu dt / h^2
    # (measured on 32 cells: -9.8 % at 0.25, +3.8 % at 0.0625)
    big = taylor_couette(32, fourier=0.25)
    small = taylor_couette(32, fourier=0.0625)
    assert -0.12 < big["torque_error"] < -0.08
    assert 0.02 < small["torque_error"] < 0.06


def test_shedding_statistics_of_a_synthetic_signal():
    t = np.arange(0.0, 130.0, 0.01)
    f = 0.165
    cl = 0.34 * np.sin(2 * math.pi * f * t)
    cd = 1.35 + 0.012 * np.sin(4 * math.pi * f * t)
    s = shedding_statistics(t, cd, cl, 10)
    assert s["strouhal"] == pytest.approx(f, rel=1e-5)
    assert s["cl_amplitude"] == pytest.approx(0.34, rel=1e-3)
    assert s["cd_mean"] == pytest.approx(1.35, abs=1e-5)
    assert s["cd_amplitude"] == pytest.approx(0.012, rel=1e-3)
    assert shedding_statistics(t[:100], cd[:100], cl[:100], 10) is None


def test_spin_pulse_rates_are_the_derivatives_of_its_angle():
    m = spin_pulse(0.5, 2.0, 2.0)
    for t in (1.0, 2.3, 3.0, 3.9, 5.0):
        k = m.kinematics(t)
        h = 1e-5
        dth = (m.kinematics(t + h).theta - m.kinematics(t - h).theta) / (2 * h)
        assert k.omega == pytest.approx(dth, abs=1e-8)
    assert m.kinematics(3.0).omega == pytest.approx(0.5)
    assert m.kinematics(5.0).omega == 0.0


def test_steady_cylinder_re40_drag_on_the_coarse_grid():
    # 16 cells per diameter, run to t = 20 D/U (1.608; the full study runs to
    # a steady state: 1.590, 1.1 % below).  Dennis & Chang (1970) give 1.522
    # unbounded; the domain (inflow 10 D upstream: 1.533 with 20 D upstream
    # and 120 D wide) and the first-order forcing put the coarse value 4-6 %
    # above it: band +-8 %.
    r = run_cylinder(40.0, "coarse", t_max=20.0)
    dc = next(x for x in CYLINDER_REFERENCES[40] if x["source"].startswith("Dennis"))
    assert abs(r["cd_mean"] / dc["cd"] - 1) < 0.08, r["cd_mean"]
    assert r["cl_amplitude"] < 1e-8  # symmetric flow
    assert r["recirculation_length"] > 1.0  # a wake bubble exists (2.25 D when steady)


def test_drag_hardly_depends_on_the_sub_cell_position():
    # Re 40, 16 cells per diameter, t = 10, centre on a grid corner and moved
    # half a cell diagonally (to a cell centre, the largest change in the full
    # study, where C_D varies smoothly by 0.28 % over k/10 of a cell, against
    # 0.51 % between 16 and 24 cells per diameter and 1.1 % per factor 2 in dt)
    cds = [run_cylinder(40.0, "coarse", t_max=10.0, shift=(k, k))["cd_mean"] for k in (0.0, 0.5)]
    assert abs(cds[1] - cds[0]) / cds[0] < 4e-3, cds
