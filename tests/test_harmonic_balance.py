"""Harmonic balance: the paper's claims, convergence in H, residuals, failures.

Measured at Table 1 (see docs/harmonic_balance.rst and
benchmarks/hb_convergence.py): the one-harmonic answer is 2.2e-3 (relative)
from the simulated mean speed and its errors fall by factors of 6 to 1e4 per
added harmonic down to the integrator's own error (~1e-11).
"""

from __future__ import annotations

import math

import numpy as np
import pytest
import scipy.optimize

from nhswim import ConvergenceError, Params, SlotCarModel, simulate
from nhswim.steady._harmonic_balance import (
    _vector_from_table,
    default_samples,
    harmonic_balance,
)
from nhswim.steady._hb_system import _SYSTEMS

TIGHT = dict(periods=300, rtol=1e-12, atol=1e-14)


@pytest.fixture(scope="module")
def full():
    return SlotCarModel(Params.table1())


@pytest.fixture(scope="module")
def cubic(full):
    return full.truncated()


@pytest.fixture(scope="module")
def full_run(full):
    return simulate(full, **TIGHT)


@pytest.fixture(scope="module")
def cubic_run(cubic):
    return simulate(cubic, **TIGHT)


def theta1_error(hb, ss) -> float:
    return max(abs(hb.theta_c - ss.theta_c), abs(hb.theta_s - ss.theta_s))


# ------------------------------------------------------------------ the paper's claims
def test_one_harmonic_cubic_close_to_the_ode(cubic, full_run, cubic_run):
    hb = harmonic_balance(cubic)  # H = 1, v held: the paper's ansatz
    assert hb.harmonics == 1 and hb.hold_speed and hb.model_kind == "cubic"
    full_ss, cubic_ss = full_run.require_steady(), cubic_run.require_steady()
    # measured: 1.4e-3 from the full ODE, 2.2e-3 from the cubic ODE (the
    # one-harmonic error is larger than the cubic truncation's 7e-4)
    assert abs(hb.U_s / full_ss.U_s - 1) < 3e-3
    assert abs(hb.U_s / cubic_ss.U_s - 1) < 3e-3
    # first harmonic of theta: measured 1.4e-4 rad (of 0.075)
    assert theta1_error(hb, full_ss) < 3e-4
    assert theta1_error(hb, cubic_ss) < 3e-4
    assert abs(hb.theta_mean) < 1e-12  # symmetric stroke
    # the head lags: theta ~ -0.075 sin(omega t - 0.32)
    assert hb.theta_amplitude == pytest.approx(full_ss.theta_amplitude, rel=3e-3)
    assert hb.theta_phase == pytest.approx(full_ss.theta_phase, abs=3e-3)


def test_speed_grows_with_frequency_and_faster_than_linearly_with_amplitude():
    U_w = [
        harmonic_balance(SlotCarModel(Params.table1(omega=2 * math.pi * f)).truncated()).U_s
        for f in (0.5, 1.0, 1.5)
    ]
    assert U_w[0] > 0 and np.all(np.diff(U_w) > 0)
    U_a = {
        a: harmonic_balance(SlotCarModel(Params.table1(a=a)).truncated()).U_s
        for a in (0.1, 0.2, 0.4)
    }
    # measured ratios 2.48 and 2.31
    assert U_a[0.2] / U_a[0.1] > 2.2
    assert U_a[0.4] / U_a[0.2] > 2.1


# ------------------------------------------------------------------ convergence in H
@pytest.mark.parametrize("which", ["full", "cubic"])
def test_error_falls_with_harmonics(which, full, cubic, full_run, cubic_run):
    model, run = (full, full_run) if which == "full" else (cubic, cubic_run)
    ss = run.require_steady()
    errs_U, errs_th = [], []
    for H in (1, 2, 3, 4):
        hb = harmonic_balance(model, H)
        errs_U.append(abs(hb.U_s / ss.U_s - 1))
        errs_th.append(theta1_error(hb, ss))
    errs_U, errs_th = np.array(errs_U), np.array(errs_th)
    # measured factors per added harmonic: U_s 8e3, 6, 2e3 (full), 2e4, 12,
    # 4e3 (cubic); theta_1 9e3, 11, 1e3 (full), 1e4, 16, 190 (cubic). The
    # small middle step: theta has odd harmonics only, v even ones only.
    assert np.all(errs_U[1:] < errs_U[:-1] / 3), errs_U
    assert np.all(errs_th[1:] < errs_th[:-1] / 3), errs_th
    assert errs_U[0] > 1e-3 and errs_U[-1] < 1e-9


def test_fourier_coefficients_match_a_long_simulation(full, full_run):
    H = 6
    hb = harmonic_balance(full, H)
    assert not hb.hold_speed and hb.samples == default_samples(full, H, False)
    ref = _vector_from_table(full_run.fourier(H), H)
    # measured 2e-10: the run's own error (rtol 1e-12 over 300 strokes)
    assert np.max(np.abs(hb.as_vector() - ref)) < 1e-8
    tab = hb.coefficients
    assert list(tab.columns) == ["k", "v_cos", "v_sin", "theta_cos", "theta_sin"]
    assert tab["k"].tolist() == list(range(H + 1))
    # half-wave symmetry of the symmetric stroke: v has even harmonics only,
    # theta odd ones only
    odd, even = tab["k"] % 2 == 1, (tab["k"] % 2 == 0) & (tab["k"] > 0)
    assert np.max(np.abs(tab.loc[odd, ["v_cos", "v_sin"]].to_numpy())) < 1e-13
    assert np.max(np.abs(tab.loc[even, ["theta_cos", "theta_sin"]].to_numpy())) < 1e-13
    assert abs(tab["v_sin"].iloc[2]) > 1e-3  # the speed does oscillate at 2 omega


@pytest.mark.parametrize(("which", "H"), [("full", 3), ("cubic", 1), ("cubic", 4)])
def test_projected_residual_vanishes_independently_checked(which, H, full, cubic):
    model = full if which == "full" else cubic
    hb = harmonic_balance(model, H)
    # projected on a grid of our own, 1024 points per stroke, not the solver's
    # hb.samples (48 and 13 to 49 here): its projections are then the exact
    # Galerkin integrals to round-off, so this also checks that the solver's
    # sample count leaves no aliasing error above 1e-10
    assert hb.samples < 64
    N, w, T = 1024, model.params.omega, model.params.period
    t = np.arange(N) * (T / N)
    vec = hb.as_vector()
    n = 2 * H + 1
    k = np.arange(1, H + 1)[None, :]
    C, S = np.cos(k * w * t[:, None]), np.sin(k * w * t[:, None])

    def series(c):
        return c[0] + C @ c[1:n:2] + S @ c[2:n:2], w * (-S * k) @ c[1:n:2] + w * (C * k) @ c[2:n:2]

    v, vdot = series(vec[:n])
    th, thdot = series(vec[n:])
    frame = hb.evaluate(t)
    assert np.allclose(frame["v"], v, atol=1e-14) and np.allclose(frame["theta"], th, atol=1e-14)
    r_v = vdot - model.f(v, th, t)
    r_th = thdot - model.g(v, th, t)

    def project(r):
        return np.concatenate([[r.mean()], 2 * (r @ C).ravel() / N, 2 * (r @ S).ravel() / N])

    rv = project(r_v)[:1] if hb.hold_speed else project(r_v)
    assert np.max(np.abs(rv)) < 1e-10
    assert np.max(np.abs(project(r_th))) < 1e-10
    assert hb.max_residual <= 1e-12
    # the raw residual is not zero: the projection is what vanishes
    if hb.hold_speed:
        assert np.max(np.abs(r_v)) > 1e-3


# ------------------------------------------------------------------ the result object
def test_result_summary_matches_the_simulated_steady_state(full, full_run):
    hb = harmonic_balance(full, 6)
    ss = full_run.require_steady()
    for name in ("U_s", "theta_c", "theta_s", "theta_amplitude"):
        assert getattr(hb, name) == pytest.approx(getattr(ss, name), rel=1e-8, abs=1e-10), name
        # the steady-state record and the JSON summary carry the same values
        # against the simulation, not against the result's own attribute
        assert getattr(hb.steady_state, name) == pytest.approx(getattr(ss, name), rel=1e-8), name
        assert hb.summary()[name] == pytest.approx(getattr(ss, name), rel=1e-8), name
    # the simulation's peak is the largest of 64 samples, ours is refined
    assert ss.theta_peak <= hb.theta_peak < ss.theta_peak * (1 + 1e-3)
    fine = hb.evaluate(np.linspace(0, full.params.period, 20001))
    assert hb.theta_peak == pytest.approx(fine["theta"].abs().max(), rel=1e-8)
    assert hb.lambda_max == pytest.approx(fine["lambda"].max(), rel=1e-8)
    # the simulation's peak is a parabola through 64 samples (error ~1e-5 N)
    assert hb.lambda_max == pytest.approx(ss.lambda_max, rel=1e-5)
    assert hb.mean_thrust == pytest.approx(ss.mean_thrust, rel=1e-8)
    # massless tail: stroke-mean thrust balances the mean drag
    assert hb.mean_thrust == pytest.approx(hb.mean_drag, rel=1e-10)
    # amplitude and phase by a different algorithm: a nonlinear least-squares
    # fit of theta_0 + A sin(omega t + phase) to the simulation's last stroke
    # (64 regular samples; the higher harmonics are orthogonal to the fit's)
    last = full_run.frame.iloc[-65:-1]
    w = full.params.omega

    def misfit(p):
        return p[0] + p[1] * np.sin(w * last["t"].to_numpy() + p[2]) - last["theta"].to_numpy()

    # started from the samples' half range and the phase that puts sin's crest
    # at the largest sample
    th, i = last["theta"].to_numpy(), int(last["theta"].to_numpy().argmax())
    guess = [0.0, np.ptp(th) / 2, math.pi / 2 - w * last["t"].iloc[i]]
    fit = scipy.optimize.least_squares(misfit, guess, xtol=1e-15, ftol=1e-15).x
    phase = math.remainder(fit[2], 2 * math.pi)  # to [-pi, pi]
    assert fit[1] > 0 and abs(fit[0]) < 1e-12  # a symmetric stroke: no mean angle
    assert hb.theta_amplitude == pytest.approx(fit[1], rel=1e-8)
    assert hb.theta_phase == pytest.approx(phase, abs=1e-8)
    frame = hb.evaluate(np.linspace(0, 2 * full.params.period, 9))
    assert list(frame.columns) == ["t", "v", "theta", "phi", "lambda", "thrust"]
    assert np.allclose(frame["v"].iloc[:5], frame["v"].iloc[4:].to_numpy())  # periodic
    assert frame["lambda"].max() <= hb.lambda_max + 1e-12
    s = hb.summary()
    assert s["harmonics"] == 6 and s["model"] == "full"
    assert s["U_s"] == pytest.approx(ss.U_s, rel=1e-8)  # against the simulation
    assert hb.params == full.params and hb.status == "converged"


def test_warm_starts(full, full_run):
    first = harmonic_balance(full, 2)
    vec = first.as_vector()
    assert vec.shape == (10,)
    again = harmonic_balance(full, 2, initial=first)
    assert again.iterations <= 1
    assert np.allclose(again.as_vector(), vec, atol=1e-13)
    assert np.allclose(harmonic_balance(full, 2, initial=vec).as_vector(), vec, atol=1e-13)
    # across H, from a steady state or a simulation, on the Newton solver
    up = harmonic_balance(full, 4, initial=first, solver="newton")
    assert up.U_s == pytest.approx(harmonic_balance(full, 4).U_s, rel=1e-12)
    from_run = harmonic_balance(full, 1, initial=full_run)
    assert from_run.U_s == pytest.approx(harmonic_balance(full, 1).U_s, rel=1e-12)
    # IPOPT and Newton agree
    assert harmonic_balance(full, 3, solver="newton").as_vector() == pytest.approx(
        harmonic_balance(full, 3).as_vector(), abs=1e-13
    )


def test_system_is_compiled_once_per_structure():
    H = 2
    a = harmonic_balance(SlotCarModel(Params.table1(omega=5.0)).truncated(), H)
    n = len(_SYSTEMS)
    b = harmonic_balance(SlotCarModel(Params.table1(omega=5.5, a=0.25)).truncated(), H, initial=a)
    assert len(_SYSTEMS) == n  # a new model (new omega, a) reuses the compiled system
    assert b.U_s > a.U_s
    assert b.solve_time < 0.5


def test_holding_the_speed_is_what_limits_one_harmonic(cubic):
    hb = harmonic_balance(cubic, 3, hold_speed=True)
    tab = hb.coefficients
    assert np.all(tab[["v_cos", "v_sin"]].iloc[1:].to_numpy() == 0)
    assert hb.as_vector().shape == (14,)
    # more harmonics of theta alone barely move U_s (measured 1e-7) ...
    assert abs(hb.U_s / harmonic_balance(cubic, 1).U_s - 1) < 1e-6
    # ... the 2 omega oscillation of v is what the paper's ansatz misses
    # (measured 2.2e-3), and v has no first harmonic (H = 1 free = held)
    assert abs(hb.U_s / harmonic_balance(cubic, 3).U_s - 1) > 1e-3
    one_free = harmonic_balance(cubic, 1, hold_speed=False)
    assert one_free.U_s == pytest.approx(harmonic_balance(cubic, 1).U_s, rel=1e-12)


# ------------------------------------------------------------------ failures are loud
def test_convergence_error_when_ipopt_stops_early(full):
    poor = np.zeros(6)
    poor[0] = 3.0
    with pytest.raises(ConvergenceError) as info:
        harmonic_balance(full, 1, initial=poor, ipopt_options={"max_iter": 1})
    err = info.value
    assert err.status == "Maximum_Iterations_Exceeded"
    assert err.iterations == 1
    assert err.max_residual > 1e-6
    assert "harmonic balance" in str(err) and "H = 1" in str(err)
    with pytest.raises(ConvergenceError) as info:
        harmonic_balance(full, 1, initial=poor, solver="newton", ipopt_options={"max_iter": 1})
    assert info.value.max_residual > 1e-6


def test_a_tolerance_below_round_off_is_not_met(full):
    with pytest.raises(ConvergenceError):
        harmonic_balance(full, 1, tol=1e-30, ipopt_options={"max_iter": 5})


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        (dict(harmonics=0), r"harmonics = 0 .*integer >= 1"),
        (dict(harmonics=1.5), r"harmonics = 1.5 .*integer >= 1"),
        (dict(harmonics=3, samples=6), r"samples = 6 .*integer >= 7"),
        (dict(samples=2.5), r"samples = 2.5"),
        (dict(solver="kinsol"), r"solver = 'kinsol'.*ipopt"),
        (dict(tol=0.0), r"tol = 0.0 .*> 0"),
        (dict(initial=np.zeros(5)), r"initial: .*6 entries"),
        (dict(initial=np.full(6, np.nan)), r"initial: .*finite"),
        (dict(ipopt_options={"no_such_option": 1}), r"ipopt_options .*no_such_option"),
    ],
)
def test_bad_arguments(full, kwargs, match):
    with pytest.raises(ValueError, match=match):
        harmonic_balance(full, **kwargs)


@pytest.mark.parametrize(
    "kwargs, match",
    [
        # not numbers: float("2") and int(True) would read them as 2 and 1
        (dict(harmonics="2"), r"^harmonics must be an integer >= 1, got str '2'"),
        (dict(harmonics=True), r"^harmonics must be an integer >= 1, got bool True"),
        (dict(samples="64"), r"^samples must be an integer >= 3"),
        (dict(hold_speed="yes"), r"^hold_speed must be True or False"),
        (dict(initial="v"), r"^initial must be a sequence of real numbers"),
        (dict(initial={"U_s": "0.3"}), r"^initial\['U_s'\] must be a real number"),
    ],
)
def test_arguments_of_the_wrong_type(full, kwargs, match):
    with pytest.raises(TypeError, match=match):
        harmonic_balance(full, **kwargs)


def test_model_must_be_a_slot_car_model():
    with pytest.raises(TypeError, match="SlotCarModel"):
        harmonic_balance(Params.table1())
