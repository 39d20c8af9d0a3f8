"""Moving bodies: Galilean invariance, Dütsch et al. (1998), forcing vs control volume, pitching.

Small versions of the cases of ``benchmarks/cfd_ib_moving.py``; the
tolerances follow from the measurements on the page ``docs/cfd/ib_moving.rst``
(coarse grids here, so the bands are the coarse-grid errors found there).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from nhswim.cfd.verification import moving as vm


def test_morison_projection_recovers_coefficients():
    # a force made of exactly the two Morison terms, over two whole periods
    omega, cd, ci = 2 * math.pi / 5.0, 2.09, 1.45
    t = np.linspace(5.0, 15.0, 4001)
    u = -np.cos(omega * t)
    a = omega * np.sin(omega * t)
    f = -0.5 * cd * np.abs(u) * u - ci * math.pi / 4 * a
    got = vm.morison_coefficients(t, f, u, a, omega=omega)
    assert got == pytest.approx((cd, ci), abs=2e-5)


def test_cycle_statistics_and_cell_average():
    t = np.linspace(0.0, 3.0, 3001)[1:]
    q = (1.0 + 0.5 * np.floor(t - 1e-12)) * np.sin(2 * np.pi * t)
    st = vm.cycle_statistics(t, q, 1.0)
    assert st["amplitude"] == pytest.approx([1.0, 1.5, 2.0], rel=1e-5)
    assert np.allclose(st["mean"], 0.0, atol=2e-3)
    ripple = 1.0 + 0.1 * np.cos(2 * np.pi * np.arange(200) / 5)  # period: one cell crossing
    avg = vm.cell_average(ripple, per_d=16, dt=1 / 80)
    assert np.allclose(avg[np.isfinite(avg)], 1.0, atol=1e-12)


def test_galilean_towed_cylinder_matches_fixed_one():
    # Re = 100, 16 cells per D, impulsive start, t <= 3 D/U.  Measured: the
    # cell-averaged towed drag is within 0.012 of the fixed one over
    # 1.5 <= t <= 3 (the grid-refinement change 16 -> 24 cells per D is 0.06
    # there); the towed history carries a cell-crossing ripple of up to 0.10
    # (the fixed one 5e-4), and the control-volume drag the same mean.
    r = vm.galilean_check(100.0, 16, 3.0, control_volume=True)
    assert r["max_diff_late"] < 0.025
    assert r["noise_fixed"] < 2e-3
    assert r["noise_towed"] < 0.15
    t = np.array(r["t"])
    late = t > 1.5
    cv = vm.cell_average(np.array(r["cd_towed_cv"]), 16, r["dt"])[late]
    ib = vm.cell_average(np.array(r["cd_towed"]), 16, r["dt"])[late]
    ok = np.isfinite(cv)
    assert np.max(np.abs(cv[ok] - ib[ok])) < 0.01
    # and the steady-looking drag is the known start-up value (Re = 100, t = 3: ~1.5)
    assert 1.4 < r["cd_end_towed"] < 1.65


def test_dutsch_oscillating_cylinder_coefficients():
    # Dütsch et al. (1998): C_d = 2.09, C_i = 1.45 at Re = 100, KC = 5.  On 16 cells
    # per D the second period gives C_d = 2.42, C_i = 1.49 (the drag converges
    # from above with refinement, see the docs); the inertia coefficient is
    # also near the Stokes-Wang value 1 + 4/sqrt(pi beta) = 1.50 (beta = 20).
    r = vm.oscillating_cylinder(16, 2, control_volume=True)
    assert abs(r["ci_last"] - vm.DUTSCH_1998["ci"]) < 0.1
    assert 0.0 < r["cd_last"] - vm.DUTSCH_1998["cd"] < 0.45
    assert r["morison_rms"] < 0.12  # force history close to the Morison form
    assert r["cl_max"] < 1e-6  # symmetric flow at KC = 5 (no transverse force)
    # the control-volume force gives C_d lower by 0.034 and C_i within 0.005 here
    assert abs(r["ci_cv"] - r["ci_last"]) < 0.01 and abs(r["cd_cv"] - r["cd_last"]) < 0.05


def test_accelerating_cylinder_forcing_matches_control_volume():
    # measured on 16 cells per D: |F_IB - F_CV| <= 1.1 % of the added-mass force
    # during and after the acceleration (outside the 10 steps after a start);
    # the force drops by 1.21 times the potential added-mass force when the
    # acceleration stops (1 in potential flow; the boundary layer adds to it).
    r = vm.accelerating_cylinder(16)
    assert r["max_diff_accel"] < 0.03
    assert r["max_diff_steady"] < 0.03
    for key in ("jump_over_added_ib", "jump_over_added_cv"):
        assert 1.0 < r[key] < 1.35


def test_pitching_plate_pressure_and_moment_stay_bounded_and_periodic():
    # free stream 0.5 c/T, Re_c = 500, theta = 0.3 sin(2 pi t), 24 cells per chord.
    # Measured: cycle 2 -> 3 changes of the moment amplitude and of max |p| of
    # 2.5 % and 2.7 %, falling below 0.3 % by cycle 10; max |p| 2.2.
    r = vm.pitching_plate(24, 3, speed=0.5)
    st = r["cycle"]
    assert r["moment_change"][-1] < 0.05
    assert r["p_max_change"][-1] < 0.05
    assert max(st["p_max"]["max_abs"][1:]) < 3.0
    assert max(st["p_inside"]["max_abs"][1:]) < 3.0
    assert abs(st["moment"]["mean"][-1]) < 0.05 * st["moment"]["amplitude"][-1]


def test_pitching_plate_at_rest_added_inertia():
    # in fluid at rest the moment is mostly the added moment of inertia:
    # thin-plate potential flow 9 pi b^4 / 8 about the leading edge (b = c/2);
    # measured 1.10 times it over the third cycle (thickness and viscosity add).
    r = vm.pitching_plate(24, 3, speed=0.0)
    ratio = r["moment_inertia"] / r["added_inertia_potential"]
    assert 1.0 < ratio < 1.3
    assert max(r["cycle"]["p_max"]["max_abs"][1:]) < 4.0


def test_bad_input_names_the_field():
    with pytest.raises(ValueError, match="per_d"):
        vm.galilean_check(100.0, 4, 1.0)
    with pytest.raises(ValueError, match="half"):
        vm.oscillating_cylinder(16, 1, half=3.0)
    with pytest.raises(ValueError, match="speed"):
        vm.pitching_plate(24, 3, speed=-1.0)
    with pytest.raises(ValueError, match="cycles"):
        vm.pitching_plate(24, 1)
    with pytest.raises(ValueError, match="spacing"):
        vm.box_grid((-1, 1, -1, 1), (-0.5, 0.5, -0.5, 0.5), 0.0)
    for run in (
        vm.galilean_check,
        vm.oscillating_cylinder,
        vm.accelerating_cylinder,
        vm.pitching_plate,
    ):
        with pytest.raises(
            ValueError, match=r"^forcing = 'blunt' is not one of \('diffuse', 'sharp'\)"
        ):
            run(forcing="blunt")
    with pytest.raises(ValueError, match="forcing"):
        vm.towed_cylinder_setup(100.0, 8, 1.0, 0.01, forcing="blunt")


def test_forcing_reaches_the_immersed_flow():
    for forcing in ("diffuse", "sharp"):
        _, flow, _ = vm.towed_cylinder_setup(100.0, 8, 1.0, 0.01, forcing=forcing)
        assert flow.ib.forcing == forcing
    _, flow, _ = vm.towed_cylinder_setup(100.0, 8, 1.0, 0.01)
    assert flow.ib.forcing == "diffuse"
