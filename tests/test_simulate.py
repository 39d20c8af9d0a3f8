"""IDAS simulation: physics checks, convergence, steady state and failures."""

import math

import casadi as ca
import numpy as np
import pytest

from nhswim import IntegrationError, Params, SlotCarModel, SteadyStateNotReached, simulate


@pytest.fixture(scope="module")
def baseline():
    model = SlotCarModel(Params.table1())
    return model, simulate(model, periods=120, energy=True)


def test_jacobian_is_finite_at_rest():
    # the drag's derivative at v = 0 is 0, not NaN (IDAS starts from rest)
    model = SlotCarModel(Params.table1())
    J = ca.Function("J", [model._t, model.state], [ca.jacobian(model.rhs, model.state)])
    for t in (0.0, 0.13, 0.5):
        jac = np.asarray(J(t, [0.0, 0.0, 0.0]))
        assert np.all(np.isfinite(jac))
    dD = ca.Function("dD", [model._v], [ca.jacobian(model._num["P_drag"], model._v)])
    assert float(dD(0.0)) == 0.0


def test_swims_head_first_and_thrust_balances_drag(baseline):
    model, res = baseline
    assert res.steady and res.periods_to_steady < 120
    assert res.U_s > 0.3  # towards +x, the head's direction
    assert res.mean_thrust > 0
    # at steady state the stroke-averaged thrust equals the mean drag
    assert res.mean_thrust == pytest.approx(res.mean_drag, rel=1e-7)
    df = res.frame
    assert list(df.columns[:8]) == ["t", "x", "v", "theta", "phi", "phidot", "lambda", "thrust"]
    assert np.allclose(
        df["thrust"], df["lambda"] * np.sin(df["theta"] + df["phi"]), rtol=1e-12, atol=1e-14
    )


def test_thrust_doubles_the_stroke_frequency(baseline):
    model, res = baseline
    n = 64
    last = res.frame.iloc[-(n + 1) : -1]
    spec = np.abs(np.fft.rfft(last["thrust"].to_numpy())) / n
    # the stroke frequency is bin 1; the thrust oscillates at bin 2
    assert spec[2] > 20 * spec[1]
    assert spec[2] > 20 * spec[3]
    # two thrust peaks per stroke
    y = last["thrust"].to_numpy()
    peaks = np.sum((y > np.roll(y, 1)) & (y > np.roll(y, -1)))
    assert peaks == 2


def test_power_balance_along_the_trajectory(baseline):
    model, res = baseline
    df = res.frame
    # massless tail: dT/dt = -D v - lambda l2 phidot; integrated form
    dT = df["T"] - df["T"].iloc[0]
    work = df["W_drag"] + df["W_in"]
    scale = np.max(np.abs(df["W_in"]))
    assert np.max(np.abs(dT - work)) < 1e-7 * scale
    # and the imposed motion's power is -lambda l2 phidot for the massless tail
    p_in = model.input_power(df["v"], df["theta"], df["t"])
    assert np.allclose(p_in, -df["lambda"] * model.params.l2 * df["phidot"], rtol=1e-10, atol=1e-12)


def test_power_balance_with_a_massive_tail():
    model = SlotCarModel(Params.table1(m2=0.6, J2=0.02, drag=2.0))
    res = simulate(model, periods=10, energy=True, rtol=1e-11, atol=1e-13)
    df = res.frame
    dT = df["T"] - df["T"].iloc[0]
    work = df["W_drag"] + df["W_in"]
    assert np.max(np.abs(dT - work)) < 1e-7 * np.max(np.abs(df["W_in"]))
    # for a massive tail the joint torque is not -lambda l2: the tail's own inertia counts
    p_in = model.input_power(df["v"], df["theta"], df["t"])
    assert np.max(np.abs(p_in + df["lambda"] * model.params.l2 * df["phidot"])) > 1e-2


def test_converges_as_tolerances_tighten():
    model = SlotCarModel(Params.table1(drag=3.0))
    ref = simulate(model, periods=60, rtol=1e-13, atol=1e-15).require_steady().U_s
    errs = [
        abs(simulate(model, periods=60, rtol=r, atol=r * 1e-2).last_stroke().U_s - ref)
        for r in (1e-5, 1e-7, 1e-9)
    ]
    assert errs[0] > errs[1] > errs[2]
    assert errs[2] < 1e-8 * ref
    assert errs[0] < 1e-3 * ref


def test_full_and_cubic_agree_at_small_amplitude_only():
    diffs = []
    for a in (0.05, 0.4):
        model = SlotCarModel(Params.table1(a=a, drag=3.0))
        U_full = simulate(model, periods=80).require_steady().U_s
        U_cubic = simulate(model.truncated(), periods=80).require_steady().U_s
        diffs.append(abs(U_full - U_cubic) / U_full)
    assert diffs[0] < 2e-4
    assert diffs[1] > 20 * diffs[0]


def test_not_steady_reports_no_steady_values():
    model = SlotCarModel(Params.table1())
    res = simulate(model, periods=5)
    assert not res.steady and res.periods_to_steady is None
    assert math.isnan(res.U_s) and math.isnan(res.lambda_max)
    assert res.summary()["U_s"] is None
    # the unconverged value is still there, labelled: the mean of the last
    # stroke's 64 samples, i.e. the distance swum (x from the integrator) over
    # T less the rectangle rule's end correction (v_end - v_start) / (2 n) of a
    # speed that still grows (the remainder is O(h^2): 6e-7 relative here)
    T, df = model.params.period, res.frame
    dx, dv = (df[c].iloc[-1] - df[c].iloc[-65] for c in ("x", "v"))
    assert df["t"].iloc[-1] - df["t"].iloc[-65] == pytest.approx(T, rel=1e-14)
    assert res.last_stroke().U_s == pytest.approx(dx / T - dv / (2 * 64), rel=5e-6)
    with pytest.raises(SteadyStateNotReached, match="run more periods"):
        res.require_steady()


def test_t_eval_and_initial_state():
    model = SlotCarModel(Params.table1())
    t = [0.05, 1.3, 2.5, 9.99]
    res = simulate(model, periods=10, t_eval=t, initial={"v": 0.2, "theta": 0.05})
    assert np.allclose(res.frame["t"], t)
    ref = simulate(model, periods=10, initial={"v": 0.2, "theta": 0.05}, samples_per_period=80)
    row = ref.frame.set_index("t").loc[2.5]
    assert res.frame["v"].iloc[2] == pytest.approx(row["v"], rel=1e-7)


def test_idas_failure_is_loud():
    model = SlotCarModel(Params.table1())
    from nhswim import IDASOptions

    with pytest.raises(IntegrationError) as info:
        simulate(model, periods=50, options=IDASOptions(max_steps=20))
    err = info.value
    assert 0 <= err.t_reached < 50
    assert "IDA_TOO_MUCH_WORK" in str(err) and "t =" in str(err)


@pytest.mark.parametrize(
    "kwargs, text",
    [
        (dict(periods=0), "periods = 0"),
        (dict(periods=2.5), "periods = 2.5"),
        (dict(samples_per_period=4), "samples_per_period"),
        (dict(rtol=0.0), "rtol"),
        (dict(steady_tol=2.0), "steady_tol"),
        (dict(initial={"y": 1.0}), "unknown state 'y'"),
        (dict(initial={"v": float("nan")}), "initial"),
        (dict(t_eval=[-1.0]), "t_eval"),
        (dict(periods=2, t_eval=[3.0]), "t_eval"),
    ],
)
def test_bad_arguments(kwargs, text):
    model = SlotCarModel(Params.table1())
    with pytest.raises(ValueError, match=text):
        simulate(model, **kwargs)


def test_fourier_of_the_last_stroke(baseline):
    model, res = baseline
    tab = res.fourier(3)
    assert list(tab.columns) == ["k", "v_cos", "v_sin", "theta_cos", "theta_sin"]
    # independently, by NumPy's FFT of the last stroke's 64 samples: the stroke
    # starts at t = 119 T, a whole number of periods, so with X_k = sum_j y_j
    # exp(-2 pi i j k / n): y_cos[k] = 2 Re(X_k) / n, y_sin[k] = -2 Im(X_k) / n
    # (to 1e-12: the table's cos(k omega t) at t ~ 120 T carry round-off ~ 1e-13)
    last = res.frame.iloc[-65:-1]
    n = len(last)
    assert last["t"].iloc[0] == pytest.approx(119 * model.params.period, rel=1e-14)
    for name in ("v", "theta"):
        X = np.fft.rfft(last[name].to_numpy())[:4]
        scale = np.where(np.arange(4) == 0, 1.0, 2.0) / n
        np.testing.assert_allclose(tab[f"{name}_cos"], scale * X.real, rtol=0, atol=1e-12)
        np.testing.assert_allclose(tab[f"{name}_sin"], -scale * X.imag, rtol=0, atol=1e-12)
    # the mean speed is the distance swum over the stroke, from the integrated x
    dx = res.frame["x"].iloc[-1] - res.frame["x"].iloc[-65]
    assert tab["v_cos"][0] == pytest.approx(dx / model.params.period, rel=1e-8)
    assert res.U_s == pytest.approx(dx / model.params.period, rel=1e-8)
    # theta_c, theta_s are the first harmonic of this table
    assert (res.theta_c, res.theta_s) == pytest.approx(
        (tab["theta_cos"][1], tab["theta_sin"][1]), rel=1e-12
    )
    # the head angle has odd harmonics only, the speed even ones (stroke symmetry)
    assert abs(tab["theta_cos"][2]) < 1e-9 and abs(tab["v_cos"][1]) < 1e-9
    with pytest.raises(ValueError, match="harmonics = 40"):
        res.fourier(40)
