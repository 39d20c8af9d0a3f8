"""Bad arguments of the public entry points: named errors, raised before any work.

The cases are those found by fuzzing the Python API (issue 10, part 5). Each
call fails in its argument checks, so none integrates or solves anything.
"""

import math

import numpy as np
import pytest

from nhswim import (
    IDASOptions,
    NhswimError,
    Params,
    SlotCarModel,
    SolverOptionError,
    harmonic_balance,
    periodic_orbit,
    simulate,
)
from nhswim._checks import check_size, integer
from nhswim.integrate._arguments import MAX_PERIODS, MAX_SAMPLES, check_sampling


@pytest.fixture(scope="module")
def model():
    return SlotCarModel(Params.table1())


# ----------------------------------------------------------------- simulate
@pytest.mark.parametrize(
    "kwargs, error, match",
    [
        (dict(periods=math.nan), ValueError, r"^periods = nan is out of range: .*integer >= 1"),
        (dict(periods=math.inf), ValueError, r"^periods = inf is out of range"),
        (dict(periods=None), TypeError, r"^periods must be an integer >= 1, got NoneType"),
        (dict(periods=True), TypeError, r"^periods must be an integer >= 1, got bool"),
        (dict(periods="4"), TypeError, r"^periods must be an integer >= 1, got str '4'"),
        (dict(periods=2.5), ValueError, r"^periods = 2.5 is out of range"),
        (dict(periods=np.array(3)), TypeError, r"^periods must be an integer"),
        (dict(samples_per_period=7), ValueError, r"^samples_per_period = 7 .*>= 8"),
        (dict(samples_per_period=64.5), ValueError, r"^samples_per_period = 64.5"),
        (dict(steady_tol="1e-7"), TypeError, r"^steady_tol must be a real number"),
        (dict(steady_tol=2.0), ValueError, r"^steady_tol = 2.0 .*> 0 and < 1"),
        (dict(initial="v"), TypeError, r"^initial must be a mapping of state names"),
        (dict(initial={"v": "0.1"}), TypeError, r"^initial\['v'\] must be a real number"),
        (dict(initial={"v": math.nan}), ValueError, r"^initial\['v'\] = nan"),
        (dict(initial={"u": 0.1}), ValueError, r"^initial: unknown state 'u'"),
        (dict(t_eval=[0.5, 0.2]), ValueError, r"^t_eval must be strictly increasing"),
        (dict(t_eval=[0.5, 0.5]), ValueError, r"^t_eval must be strictly increasing"),
        (dict(t_eval="0.5"), TypeError, r"^t_eval must be a one-dimensional"),
        (dict(t_eval=[0.1, "0.5"]), TypeError, r"^t_eval must be a real number"),
        (dict(t_eval=[[0.1, 0.2]]), TypeError, r"^t_eval must be a real number .*got list"),
        (dict(t_eval=np.zeros((1, 2))), TypeError, r"^t_eval must be a one-dimensional"),
        (dict(t_eval=0.5), TypeError, r"^t_eval must be a one-dimensional"),
        (dict(t_eval=[0.1, math.nan]), ValueError, r"^t_eval must be a non-empty .*finite"),
        (dict(t_eval=[0.1, 3.0]), ValueError, r"^t_eval spans \[0.1, 3\] s"),
        (dict(atol=1e-300), ValueError, r"^atol = 1e-300 is out of range: must be >= 1e-30"),
        (dict(atol="1e-12"), TypeError, r"^atol must be a real number"),
        (dict(rtol=True), TypeError, r"^rtol must be a real number"),
        (dict(options={"rtol": 1e-8}), TypeError, r"^options must be an IDASOptions"),
        (dict(periods=10**9), ValueError, r"^periods = 1e\+09 strokes .*allow_large=True"),
        (dict(allow_large="yes"), TypeError, r"^allow_large must be True or False"),
    ],
)
def test_simulate_names_the_bad_argument(model, kwargs, error, match):
    kw = {"periods": 2, **kwargs}
    with pytest.raises(error, match=match):
        simulate(model, **kw)


def test_simulate_accepts_numpy_integers_and_integral_floats(model):
    a = simulate(model, periods=np.int64(2), samples_per_period=np.int32(16))
    b = simulate(model, periods=2.0, samples_per_period=16.0)
    assert len(a.frame) == len(b.frame) == 2 * 16 + 1
    assert np.array_equal(a.frame["v"], b.frame["v"])


def test_the_size_bounds_of_a_run():
    # periods * samples_per_period above 4e6 is refused at any period count
    n = MAX_SAMPLES // 1000 + 8
    with pytest.raises(ValueError, match=r"periods \* samples_per_period = .* GB of output"):
        check_sampling(1000, n, 1e-7, False)
    assert check_sampling(1000, n, 1e-7, True) == (1000, n, 1e-7)
    assert check_sampling(MAX_PERIODS, 8, 1e-7, False)[0] == MAX_PERIODS
    with pytest.raises(ValueError, match=r"^periods = 100001 strokes .*about 100 s"):
        check_sampling(MAX_PERIODS + 1, 8, 1e-7, False)


def test_idas_options_range():
    assert IDASOptions(atol=1e-30).atol == 1e-30
    with pytest.raises(ValueError, match="atol = 1e-31"):
        IDASOptions(atol=1e-31)
    with pytest.raises(TypeError, match="^max_order must be an integer 1 to 5"):
        IDASOptions(max_order=True)
    with pytest.raises(ValueError, match="^max_steps = 2.5"):
        IDASOptions(max_steps=2.5)


# ------------------------------------------------------------ periodic_orbit
@pytest.mark.parametrize(
    "kwargs, error, match",
    [
        (dict(elements=math.nan), ValueError, r"^elements = nan is out of range: .*>= 4"),
        (dict(elements=True), TypeError, r"^elements must be an integer >= 4"),
        (dict(tol=0.0), ValueError, r"^tol = 0.0 is out of range: must be 1e-14 to 0.01"),
        (dict(tol="1e-8"), TypeError, r"^tol must be a real number"),
        (dict(solver="x"), ValueError, r"^solver = 'x': allowed values are 'auto'"),
        (dict(solver_options={"max_iter": 3}), ValueError, r"^solver_options = .* need solver="),
        (dict(initial=np.zeros(7)), ValueError, r"^initial has 7 entries"),
        (dict(elements="40"), TypeError, r"^elements must be an integer >= 4, got str"),
        (dict(elements=12.5), ValueError, r"^elements = 12.5"),
        (dict(degree=True), TypeError, r"^degree must be an integer 1 to 9, got bool"),
        (dict(degree=math.inf), ValueError, r"^degree = inf is out of range: .*1 to 9"),
        (dict(degree=10), ValueError, r"^degree = 10 is out of range"),
        (dict(harmonics=0), ValueError, r"^harmonics = 0 is out of range: .*1 to 64"),
        (dict(harmonics="8"), TypeError, r"^harmonics must be an integer"),
        (dict(initial="v"), TypeError, r"^initial must be a sequence of real numbers"),
        (dict(initial=np.full(400, np.nan)), ValueError, r"^initial: entry 0 = nan"),
        (dict(verify="no"), TypeError, r"^verify must be True or False"),
        (dict(solver_options=[("max_iter", 3)]), TypeError, r"^solver_options must be a mapping"),
        (
            dict(elements=10**6),
            ValueError,
            r"^elements \* degree = 4e\+06 collocation points is above the bound of 10000 "
            r".*pass allow_large=True",
        ),
    ],
)
def test_periodic_orbit_names_the_bad_argument(model, kwargs, error, match):
    with pytest.raises(error, match=match):
        periodic_orbit(model, **kwargs)


@pytest.mark.parametrize(
    "solver, options, option, reason",
    [
        ("ipopt", {"foo_bar": 1}, "foo_bar", "No such IPOPT option: foo_bar"),
        # IPOPT prints why it refuses a value; the message carries it
        ("ipopt", {"max_iter": -3}, "max_iter", 'Setting: "-3" is not a valid setting'),
        ("ipopt", {"max_iter": "x"}, "max_iter", "type mismatch"),
        ("newton", {"bogus": 1}, "bogus", "Unknown option: bogus"),
        ("newton", {"max_iter": 5, "linear_solver": 3}, "linear_solver", "Illegal type"),
    ],
)
def test_rejected_solver_options_are_named(model, solver, options, option, reason):
    with pytest.raises(SolverOptionError) as info:
        periodic_orbit(model, elements=12, solver=solver, solver_options=options)
    err = info.value
    assert isinstance(err, ValueError) and isinstance(err, NhswimError)
    assert err.option == option and err.solver == solver and err.argument == "solver_options"
    assert reason in err.reason
    assert str(err).startswith(f"solver_options {{{option!r}: {options[option]!r}}} rejected")


# ---------------------------------------------------------- harmonic_balance
@pytest.mark.parametrize(
    "kwargs, error, match",
    [
        (dict(harmonics=math.nan), ValueError, r"^harmonics = nan is out of range"),
        (dict(harmonics=None), TypeError, r"^harmonics must be an integer >= 1"),
        (dict(samples=math.inf), ValueError, r"^samples = inf is out of range: .*>= 3"),
        (dict(tol="1e-12"), TypeError, r"^tol must be a real number"),
        (dict(initial={"U_s": 0.3, "speed": 1}), ValueError, r"^initial: unknown entry 'speed'"),
        (dict(ipopt_options="max_iter=3"), TypeError, r"^ipopt_options must be a mapping"),
        # the bounds: 200 harmonics with the full model's 3200 default samples;
        # a 1-harmonic system of 10^7 samples
        (dict(harmonics=200), ValueError, r"^harmonics \* samples = 640000 is above the bound"),
        (dict(samples=10**7), ValueError, r"^harmonics \* samples = 1e\+07 .*allow_large=True"),
    ],
)
def test_harmonic_balance_names_the_bad_argument(model, kwargs, error, match):
    with pytest.raises(error, match=match):
        harmonic_balance(model, **kwargs)


def test_harmonic_balance_wraps_ipopt_refusals(model):
    with pytest.raises(SolverOptionError, match=r"^ipopt_options \{'max_iter': 'x'\}") as info:
        harmonic_balance(model, 1, ipopt_options={"max_iter": "x"})
    assert info.value.option == "max_iter"


# ----------------------------------------------------------- the validators
@pytest.mark.parametrize(
    "value, expected",
    [(4, 4), (4.0, 4), (np.int8(4), 4), (np.uint64(4), 4), (np.float32(4.0), 4), (10**30, 10**30)],
)
def test_integer_accepts_integral_numbers(value, expected):
    n = integer("n", value, 1)
    assert n == expected and type(n) is int


def test_check_size_says_how_to_pass_the_bound():
    check_size("n", 10, 10, unit="items", cost="1 s", allow_large=False)
    check_size("n", 11, 10, unit="items", cost="1 s", allow_large=True)
    with pytest.raises(ValueError, match=r"^n = 11 items is above the bound of 10 \(1 s\); pass"):
        check_size("n", 11, 10, unit="items", cost="1 s", allow_large=False)


@pytest.mark.parametrize("value", [np.True_, np.False_, True, False])
def test_a_flag_takes_python_and_numpy_booleans(value):
    from nhswim._checks import flag

    assert flag("hold_speed", value) is bool(value)


@pytest.mark.parametrize("value", [1, 0.0, "yes", None, np.int64(1)])
def test_a_flag_refuses_what_is_not_a_boolean(value):
    from nhswim._checks import flag

    with pytest.raises(TypeError, match=r"^hold_speed must be True or False"):
        flag("hold_speed", value)
