"""Harmonic balance of chain swimmers, against the collocation orbit and the slot car's own.

The reference is :func:`nhswim.steady.chain_orbit` on its default mesh (40
elements of degree 4). Its own discretisation error in the states is about
2e-9 on the three-link chain, 6e-10 on the slot car and 1.3e-9 on the
turning free head (measured against 80 elements of degree 6), and 1e-14 in
the mean speed, so the balance's errors fall geometrically with H until
they reach those floors (``benchmarks/chain_hb_convergence.py`` prints the
whole table).
"""

from __future__ import annotations

import numpy as np
import pytest

from nhswim import ConvergenceError, Params, SlotCarModel, harmonic_balance
from nhswim.model import (
    ChainModel,
    ChainSpec,
    Fin,
    Joint,
    Link,
    LinkDrag,
    load_swimmer,
    slot_car_spec,
)
from nhswim.steady import ChainHarmonicBalanceResult, chain_orbit

LADDER = (2, 4, 8)


def turning(bias: float = 0.2) -> ChainModel:
    return ChainModel(
        ChainSpec(
            links=[Link(0.667, 5.0, 1.25), Link(0.333, 0.1, 0.002)],
            joints=[Joint(amplitude=0.3, bias=bias)],
            fins=[Fin(1)],
            drags=[LinkDrag(0, 1.0, 1.5, "axial", rotational=0.5)],
            head="free",
        )
    )


MODELS = {
    "three-link": lambda: ChainModel(load_swimmer("three-link")),
    "slotcar": lambda: ChainModel(slot_car_spec(Params.table1())),
    "turning": turning,
}


@pytest.fixture(scope="module")
def three_link() -> ChainModel:
    return MODELS["three-link"]()


def _errors(model: ChainModel) -> list[tuple[float, float, float]]:
    orbit = chain_orbit(model)
    frame = orbit.sample(64)
    out, prev = [], None
    for H in LADDER:
        hb = harmonic_balance(model, H, initial=prev)
        prev = hb
        assert isinstance(hb, ChainHarmonicBalanceResult) and hb.status == "converged"
        assert hb.samples == max(32, 16 * H) and hb.max_residual <= 1e-12
        Z = hb.states(frame["t"].to_numpy())
        state = max(np.max(np.abs(frame[n].to_numpy() - Z[i])) for i, n in enumerate(hb.names))
        out.append(
            (
                abs(hb.mean_speed - orbit.mean_speed),
                abs(hb.heading_change - orbit.heading_change),
                float(state),
            )
        )
    return out


# Measured errors at H = 2, 4, 8 (mean speed m/s; states in rad, m/s):
#   three-link: speed 2.2e-5, 1.0e-8, 1.4e-14; states 3.5e-4, 3.4e-6, 2.6e-9
#   slotcar:    speed 1.5e-7, 1.8e-11, 3.1e-14; states 3.2e-5, 6.7e-8, 5.9e-10
#   turning:    speed 5.9e-7, 2.6e-10, 1.8e-14; states 4.8e-4, 1.7e-6, 1.3e-9;
#               heading change 3.0e-6, 8.6e-11, 2.2e-15 rad
# Asserted: each doubling of H divides the speed error by at least 100 and the
# state error by at least 10, until the floors 1e-12 m/s and 5e-9 (the
# orbit's own error, with a margin of 2 to 8).
@pytest.mark.parametrize("name", list(MODELS))
def test_the_balance_converges_geometrically_to_the_collocation_orbit(name):
    errs = _errors(MODELS[name]())
    speed = [e[0] for e in errs]
    state = [e[2] for e in errs]
    assert speed[0] < 5e-5 and state[0] < 1e-3
    for k in (1, 2):
        assert speed[k] < max(speed[k - 1] / 100, 1e-12), speed
        assert state[k] < max(state[k - 1] / 10, 5e-9), state
    assert speed[2] < 1e-12 and state[2] < 5e-9
    delta = [e[1] for e in errs]
    if name == "turning":  # a relative periodic stroke: the heading drifts
        assert delta[0] < 1e-5 and delta[1] < delta[0] / 100 and delta[2] < 1e-12
    else:
        assert delta == [0.0, 0.0, 0.0]


@pytest.mark.parametrize("H", [1, 2, 4, 8])
def test_the_slot_car_as_a_chain_is_the_slot_cars_own_balance(H):
    """Same equations in the same variables ((theta, x_dot) against (v, theta)), the
    same N: the coefficients agree to round-off (measured 1.4e-17; asserted 1e-14).
    The slot car's speed is left free (hold_speed=False), as a chain's always is, and
    both are solved by Newton (IPOPT stops once the residual is below 1e-12)."""
    chain = harmonic_balance(ChainModel(slot_car_spec(Params.table1())), H)
    slot = harmonic_balance(
        SlotCarModel(Params.table1()), H, hold_speed=False, samples=chain.samples, solver="newton"
    )
    a, b = chain.coefficients, slot.coefficients
    for mine, theirs in (("x_dot", "v"), ("theta", "theta")):
        for part in ("cos", "sin"):
            np.testing.assert_allclose(
                a[f"{mine}_{part}"], b[f"{theirs}_{part}"], rtol=0, atol=1e-14
            )
    assert chain.mean_speed == pytest.approx(slot.U_s, abs=1e-14)
    # the stroke means on the fine grid: the thrust is the slot car's (N)
    assert chain.efficiency.mean_thrust == pytest.approx(slot.mean_thrust, abs=1e-12)


def test_samples_warm_starts_and_the_result(three_link):
    base = harmonic_balance(three_link, 4)
    # aliasing: twice the default samples changes no coefficient (measured 1.4e-17)
    twice = harmonic_balance(three_link, 4, samples=2 * base.samples, initial=base)
    np.testing.assert_allclose(twice.as_vector(), base.as_vector(), rtol=0, atol=1e-14)
    # N = 2H + 1 is plain collocation at the samples: it aliases (5.6e-6 here) but converges
    exact = harmonic_balance(three_link, 4, samples=9, initial=base)
    assert exact.samples == 9 and 1e-8 < np.max(np.abs(exact.as_vector() - base.as_vector())) < 1e-4
    # warm starts: another H (padded), an orbit, a vector: the same solution (1e-14)
    orbit = chain_orbit(three_link)
    cold = harmonic_balance(three_link, 8)
    for initial in (base, orbit, cold.as_vector()):
        warm = harmonic_balance(three_link, 8, initial=initial, solver="newton")
        np.testing.assert_allclose(warm.as_vector(), cold.as_vector(), rtol=0, atol=1e-14)
    ipopt = harmonic_balance(three_link, 8, initial=base, solver="ipopt")
    assert ipopt.solver == "ipopt"
    np.testing.assert_allclose(ipopt.as_vector(), cold.as_vector(), rtol=0, atol=1e-12)
    # the result: the waveform, its forces, the stroke means against the orbit's
    frame = cold.evaluate()
    assert list(frame.columns) == ["t", "theta", "x_dot", "thrust", "power_in", "lambda_fin"]
    assert len(frame) == 128 and frame.t.iloc[-1] < cold.period
    assert frame.x_dot.iloc[0] == pytest.approx(cold.coefficients.x_dot_cos.sum(), abs=1e-14)
    assert cold.mean_speed == pytest.approx(cold.coefficients.x_dot_cos[0], abs=1e-15)
    e, eo = cold.efficiency, orbit.efficiency
    assert e.mean_input_power == pytest.approx(eo.mean_input_power, abs=1e-12)  # W; 5e-14
    assert e.mean_thrust == pytest.approx(eo.mean_thrust, abs=1e-12)  # N; 3e-14
    summary = cold.summary()
    assert summary["harmonics"] == 8 and summary["residual"] == cold.max_residual
    assert summary["U_s"] == cold.U_s and summary["swimmer"] == "three-link"
    assert cold.as_vector().size == 2 * 17 and cold.fourier is cold.coefficients


def test_the_cubic_chain_converges_to_its_own_orbit(three_link):
    cubic = three_link.truncated()
    orbit = chain_orbit(cubic)
    # measured 3.5e-6, 1.5e-11, 3.3e-14 m/s at H = 2, 4, 8
    errs = [abs(harmonic_balance(cubic, H).mean_speed - orbit.mean_speed) for H in LADDER]
    assert errs[0] < 1e-5 and errs[1] < errs[0] / 1e4 and errs[2] < 1e-12


@pytest.mark.parametrize(
    "kwargs, error, match",
    [
        (dict(harmonics=0), ValueError, r"^harmonics = 0 is out of range: must be an integer >= 1"),
        (dict(harmonics="4"), TypeError, r"^harmonics must be an integer"),
        (dict(samples=8), ValueError, r"^samples = 8 is out of range: must be an integer >= 9"),
        (dict(hold_speed=True), ValueError, r"^hold_speed = True: a chain's states all carry"),
        (dict(solver="lm"), ValueError, r"^solver = 'lm' is not allowed for a chain"),
        (dict(tol=2.0), ValueError, r"^tol = 2.0 is out of range: must be > 0 and < 1"),
        (
            dict(ipopt_options={"max_iter": 3}),
            ValueError,
            r"need solver='ipopt' or solver='newton'",
        ),
        (dict(initial=np.zeros(5)), ValueError, r"^initial: .* must have 18 entries"),
        (dict(initial={"U_s": 1.0}), TypeError, r"^initial must be a chain's"),
        (dict(initial=[np.nan] * 18), ValueError, r"^initial: entry 0 = nan"),
        # 40 harmonics of 640 samples of 2 states: 51,200 > 40,000
        (dict(harmonics=40), ValueError, r"^harmonics \* samples \* states = 51200 is above"),
    ],
)
def test_bad_input_is_named(three_link, kwargs, error, match):
    args = {"harmonics": 4, **kwargs}
    with pytest.raises(error, match=match):
        harmonic_balance(three_link, **args)


def test_a_free_head_with_a_world_x_drag_balances_to_its_periodic_orbit():
    # no rotation invariance: the stroke does not turn, its start heading is free
    world_x = ChainSpec(
        links=[Link(0.667, 5.0, 1.25), Link(0.1665, 0.2, 0.002), Link(0.1665)],
        joints=[Joint(amplitude=0.2), Joint(amplitude=0.2, phase=-1.0)],
        fins=[Fin(2)],
        drags=[LinkDrag(0, 1.0, 1.5, "x", rotational=0.3), LinkDrag(1, 0.8, 1, "axial")],
        head="free",
    )
    model = ChainModel(world_x)
    orbit = chain_orbit(model)
    errors = []
    for H in (2, 4, 12):
        hb = harmonic_balance(model, H)
        assert abs(hb.heading_change) < 1e-15
        errors.append(abs(hb.mean_speed - orbit.mean_speed) / orbit.mean_speed)
    assert errors[0] > 10 * errors[1] and errors[2] < 1e-8, errors


def test_chains_the_balance_does_not_cover_are_refused():
    with pytest.raises(ValueError, match="has no driven joint, so no stroke"):
        harmonic_balance(ChainModel(load_swimmer("sleigh")), 2)
    other = harmonic_balance(turning(), 2)
    with pytest.raises(ValueError, match="^initial: a balance of another swimmer"):
        harmonic_balance(MODELS["three-link"](), 2, initial=other)


def test_a_balance_that_does_not_converge_fails_loudly(three_link):
    # one Newton step from rest: the residual stays at 0.7 (rad/s, m/s^2)
    with pytest.raises(ConvergenceError) as info:
        harmonic_balance(
            three_link, 4, initial=np.zeros(18), solver="newton", ipopt_options={"max_iter": 1}
        )
    err = info.value
    assert err.iterations == 1 and err.max_residual > 0.1
    assert str(err).startswith("harmonic balance (H = 4, chain 'three-link', full) did not")
    # from a wild guess neither Newton nor IPOPT (its fallback) converges
    with pytest.raises(ConvergenceError, match="did not converge"):
        harmonic_balance(three_link, 4, initial=np.full(18, 50.0))
