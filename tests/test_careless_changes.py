"""Tests that catch careless changes the rest of the suite let through.

Issue 10, part 9: deliberate bugs that the suite missed. Each test here
compares with an independent expected value: a simulation against harmonic
balance, a hand-made table, a rule recomputed from its definition, the
convergence of Newton's method from a good predictor.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from nhswim import Params, SlotCarModel, harmonic_balance, simulate


# ------------------------------------------------ 1. the harmonic-balance table
@pytest.fixture(scope="module")
def hb_and_run():
    """Harmonic balance (H = 4, speed free) and a tightly integrated run to
    steady state at the same parameters (Table 1 with drag 3: the head angle's
    first harmonic has ``theta_c = 0.0118``, ``theta_s = -0.0677`` rad, so a
    swap of the two columns is a change of 0.08 rad)."""
    model = SlotCarModel(Params.table1(drag=3.0))
    hb = harmonic_balance(model, 4)
    run = simulate(model, periods=80, rtol=1e-11, atol=1e-13, steady_tol=1e-9)
    assert run.steady
    return hb, run


#: Agreement of HB (H = 4) with the run, column by column: measured 2.6e-11
#: rad for theta and 1.8e-9 m/s for v (the v columns carry the fifth
#: harmonic's truncation error, the theta columns the integrator's).
THETA_TOL = 1e-9  # rad
V_TOL = 2e-8  # m/s


def test_hb_table_theta_columns_match_its_first_harmonic(hb_and_run):
    hb, _ = hb_and_run
    table = hb.coefficients
    assert list(table.columns) == ["k", "v_cos", "v_sin", "theta_cos", "theta_sin"]
    assert table["k"].tolist() == [0, 1, 2, 3, 4]
    row = table.set_index("k").loc[1]
    assert row["theta_cos"] == pytest.approx(hb.theta_c, rel=1e-14)
    assert row["theta_sin"] == pytest.approx(hb.theta_s, rel=1e-14)
    assert table["theta_cos"].iloc[0] == pytest.approx(hb.theta_mean, abs=1e-15)
    assert table["v_cos"].iloc[0] == pytest.approx(hb.U_s, rel=1e-14)
    # the two columns differ by far more than the tolerances below
    assert abs(hb.theta_c - hb.theta_s) > 0.05


@pytest.mark.parametrize("column", ["theta_cos", "theta_sin", "v_cos", "v_sin"])
def test_hb_table_matches_a_simulation_column_by_column(hb_and_run, column):
    hb, run = hb_and_run
    tol = THETA_TOL if column.startswith("theta") else V_TOL
    sim = run.fourier(4)
    # the harmonics k = 1..4 (row 0 holds the means, in the cos columns)
    got = hb.coefficients[column].to_numpy()
    want = sim[column].to_numpy()
    assert np.max(np.abs(got - want)) < tol, (column, got, want)


def test_hb_table_series_is_the_simulated_head_angle(hb_and_run):
    # independent of both Fourier routines: the series of the table's theta
    # columns, summed here, against the integrated theta on the last stroke
    hb, run = hb_and_run
    omega = hb.params.omega
    n = 64  # simulate's default samples_per_period
    last = run.frame.iloc[-(n + 1) : -1]
    t, theta = last["t"].to_numpy(), last["theta"].to_numpy()
    series = np.zeros_like(t)
    for _, row in hb.coefficients.iterrows():
        k = row["k"]
        series += row["theta_cos"] * np.cos(k * omega * t) + row["theta_sin"] * np.sin(
            k * omega * t
        )
    # measured 5.3e-8 rad: the harmonics above H = 4 that the table omits
    assert np.max(np.abs(series - theta)) < 2e-7
    # and the result's own first harmonic against the run's
    assert hb.theta_c == pytest.approx(run.theta_c, abs=THETA_TOL)
    assert hb.theta_s == pytest.approx(run.theta_s, abs=THETA_TOL)


# ------------------------------------------------------ 2. Params bad values
@pytest.mark.parametrize(
    "overrides, field, allowed",
    [
        ({"J1": 0.0}, "J1", "must be > 0"),
        ({"J1": -1.0}, "J1", "must be > 0"),
        ({"l1": 0.0}, "l1", "must be > 0"),
        ({"l1": -0.1}, "l1", "must be > 0"),
        # l2 > l1, so that l1 cos(a) + l2 stays > 0 at a >= pi: only the
        # range of a can refuse these
        ({"a": math.pi, "l1": 0.1, "l2": 0.3}, "a", "must be >= 0 and < 3.14159"),
        ({"a": 4.0, "l1": 0.1, "l2": 0.3}, "a", "must be >= 0 and < 3.14159"),
        ({"a": -0.1}, "a", "must be >= 0 and < 3.14159"),
        ({"drag": -1e-3}, "drag", "must be >= 0"),
        ({"drag": -1.0}, "drag", "must be >= 0"),
    ],
)
def test_params_bad_values_name_the_field_and_range(overrides, field, allowed):
    with pytest.raises(ValueError, match=rf"^{field} = .* is out of range") as info:
        Params.table1(**overrides)
    assert allowed in str(info.value)


@pytest.mark.parametrize(
    "overrides",
    [
        {"a": math.pi - 1e-6, "l1": 0.1, "l2": 0.3},
        {"a": 0.0},
        {"drag": 0.0},
        {"J1": 1e-12},
        {"l1": 1e-6},
    ],
)
def test_params_edges_of_the_ranges_are_accepted(overrides):
    p = Params.table1(**overrides)
    assert all(getattr(p, k) == v for k, v in overrides.items())


# ------------------------------------------------ 3. periods_to_steady
def _first_steady_stroke(change: np.ndarray, tol: float) -> int | None:
    """The first stroke (1-based) from which every stroke-to-stroke change
    is below ``tol``; written here from the definition, stroke by stroke."""
    first = None
    for stroke, c in enumerate(change, start=1):
        if c < tol:
            if first is None:
                first = stroke
        else:
            first = None
    return first


# the changes fall by a factor 0.62 per stroke here; these tolerances lie
# between two strokes' changes (measured: strokes 24 and 25 have 1.29e-5 and
# 8.0e-6, strokes 34 and 35 1.14e-7 and 7.1e-8)
@pytest.mark.parametrize("steady_tol", [1e-5, 9e-8])
def test_periods_to_steady_is_the_first_stroke_below_the_tolerance(steady_tol):
    model = SlotCarModel(Params.table1(drag=3.0))
    run = simulate(model, periods=60, steady_tol=steady_tol)
    n = 64  # samples_per_period
    cycle = run.cycle
    assert cycle["period"].tolist() == list(range(1, 61))
    # the change table recomputed from the samples: relative changes of the
    # stroke's mean speed and of the section (v, theta) at the stroke's end
    v, th = run.frame["v"].to_numpy(), run.frame["theta"].to_numpy()
    U = v[: 60 * n].reshape(60, n).mean(axis=1)
    v_end, th_end = v[n::n], th[n::n]
    change = np.full(60, np.inf)
    for k in range(1, 60):
        change[k] = max(
            abs(U[k] - U[k - 1]) / abs(U[k]),
            abs(v_end[k] - v_end[k - 1]) / abs(U[k]),
            abs(th_end[k] - th_end[k - 1]) / model.params.a,
        )
    big = change > 1e-12  # below, round-off decides
    np.testing.assert_allclose(cycle["change"].to_numpy()[big], change[big], rtol=1e-9)
    expected = _first_steady_stroke(change, steady_tol)
    assert expected is not None and 5 < expected < 55
    # not a borderline case: the stroke before is clearly above the
    # tolerance, the stroke itself clearly below
    assert change[expected - 2] > 1.1 * steady_tol and change[expected - 1] < steady_tol / 1.1
    assert run.steady and run.periods_to_steady == expected


def test_periods_to_steady_on_a_hand_made_change_table():
    from nhswim.integrate._simulate import _steadiness

    inf = math.inf
    cases = [
        # (changes of strokes 1, 2, ..., expected steady flag, stroke)
        ([inf, 0.5, 1e-8, 1e-9], True, 3),
        ([inf, 1e-8, 1e-9, 1e-9], True, 2),
        ([inf, 0.5, 1e-8, 0.2, 1e-8, 1e-9], True, 5),  # dips, leaves, settles
        ([inf, 0.5, 0.1, 1e-8], True, 4),
        ([inf, 0.5, 1e-8, 0.2], False, None),  # the last stroke is above
        ([inf], False, None),
        ([inf, 1e-7], False, None),  # equal to the tolerance is not below
    ]
    for change, steady, stroke in cases:
        table = pd.DataFrame({"period": np.arange(1, len(change) + 1), "change": change})
        assert _steadiness(table, 1e-7) == (steady, stroke), change
        assert _first_steady_stroke(np.array(change), 1e-7) == stroke


# ------------------------------------------------ 4. the continuation predictor
def test_grid_predictor_is_exact_on_polynomials():
    # Lagrange extrapolation through the last n + 1 points is exact for a
    # polynomial of degree n: the guesses of degrees 4, 3, 2, 1, then the
    # last point, for w(p) = (p^4, p^3, p^2, p, 1) at p = 1, 1.5, 2.5, 3, 4
    from nhswim.steady._continuation import _predictions

    def w(p: float) -> np.ndarray:
        return np.array([p**4, p**3, p**2, p, 1.0])

    history = [(p, w(p)) for p in (1.0, 1.5, 2.5, 3.0, 4.0)]
    guesses = list(_predictions(history, 5.0))
    assert len(guesses) == 5
    exact = w(5.0)
    # degree n reproduces the entries of degree <= n exactly
    for guess, degree in zip(guesses[:4], (4, 3, 2, 1), strict=True):
        np.testing.assert_allclose(guess[4 - degree :], exact[4 - degree :], rtol=1e-12)
    # the secant (degree 1) through p = 3 and 4 on p^2: 16 + 9 = 25 -> 16 + 7 = 23
    assert guesses[3][2] == pytest.approx(23.0, rel=1e-12)
    np.testing.assert_array_equal(guesses[4], w(4.0))  # the last point itself
    # with two points only: the secant, then the last point
    two = list(_predictions(history[:2], 2.0))
    assert len(two) == 2 and two[0][3] == pytest.approx(2.0, rel=1e-12)


def test_grid_continuation_needs_one_newton_step_per_point():
    # On a smooth 20-point omega branch the quartic predictor lands so close
    # (residual ~1e-9) that one Newton step reaches round-off: 2 residual
    # evaluations per point once 5 points are known. Measured: 4, 4, 3, 3,
    # then 2 at every point (mean 2.3); the last point as predictor costs 4
    # at every point, a secant only 3.
    from nhswim import continuation

    model = SlotCarModel(Params.table1(drag=3.0))
    df = continuation(model, "omega", np.linspace(4.0, 9.0, 20))
    assert (df["status"] == "converged").all() and (df["solver"] == "newton").all()
    it = df["iterations"].to_numpy()
    assert np.all(it[5:] <= 2), it
    assert it.mean() <= 2.5, it


def test_arclength_secant_predictor_keeps_the_corrections_short():
    # Pseudo-arclength along a smooth amplitude branch: with the secant of
    # the last two points as predictor the corrector needs about 3 residual
    # evaluations per point and the adaptive step reaches a = 0.45 in 22
    # points (measured: mean 2.95). Predicting from the wrong point (the
    # midpoint of the last two) takes 30 points; a secant that keeps an old
    # point, 3.7 evaluations per point; an unnormalised secant never gets
    # there.
    from nhswim import continuation

    model = SlotCarModel(Params.table1(drag=3.0))
    br = continuation(model, "a", start=0.1, stop=0.45, arclength=True)
    assert br["a"].iloc[-1] == pytest.approx(0.45, abs=1e-12)
    it = br["iterations"].to_numpy()[2:]  # the two starting points are solved apart
    assert len(br) <= 25, len(br)
    assert it.mean() <= 3.2, it
