"""The Swimmer protocol: both models implement it, the solvers dispatch on its family."""

from __future__ import annotations

import numpy as np
import pytest

import nhswim
from nhswim import Params, SlotCarModel, harmonic_balance, periodic_orbit, simulate
from nhswim.integrate import simulate_chain
from nhswim.model import ChainModel, Swimmer, slot_car_spec
from nhswim.steady import chain_orbit


@pytest.fixture(scope="module")
def slot() -> SlotCarModel:
    return SlotCarModel(Params.table1())


@pytest.fixture(scope="module")
def chain() -> ChainModel:
    return ChainModel(slot_car_spec(Params.table1()))


class Toy:
    """The least a swimmer has: a one-state system of its own family."""

    family = "toy"
    kind = "full"
    state_names = ("x",)
    period = 1.0

    def rate(self, z, t):
        return np.array([1.0])

    def initial_state(self, values=None):
        return np.array([float((values or {}).get("x", 0.0))])

    def truncated(self, order=3):
        return self


class ChainLike:
    """Not a ChainModel: a swimmer of the chain family that hands everything to one."""

    def __init__(self, model: ChainModel):
        self._model = model

    def __getattr__(self, name):
        return getattr(self._model, name)


def test_both_models_are_swimmers_explicitly(slot, chain):
    assert nhswim.Swimmer is Swimmer
    for model in (slot, chain, slot.truncated(), chain.truncated()):
        assert isinstance(model, Swimmer)
    assert Swimmer in SlotCarModel.__mro__ and Swimmer in ChainModel.__mro__
    assert not isinstance(Params.table1(), Swimmer)


def test_the_protocol_members(slot, chain):
    p = slot.params
    assert (slot.family, slot.kind) == ("slot-car", "full")
    assert slot.state_names == ("x", "v", "theta")
    assert (chain.family, chain.kind) == ("chain", "full")
    assert chain.state_names == ("x", "theta", "x_dot")
    assert slot.truncated().kind == "cubic" and chain.truncated().kind == "cubic"
    assert slot.period == pytest.approx(2 * np.pi / p.omega, rel=1e-15)
    assert chain.period == pytest.approx(slot.period, rel=1e-15)
    z = slot.initial_state({"v": 0.4, "theta": 0.1})
    np.testing.assert_array_equal(z, [0.0, 0.4, 0.1])
    t = 0.3
    rate = slot.rate(z, t)
    assert rate.shape == (3,)
    assert rate[0] == 0.4  # dx/dt = v
    assert rate[1] == pytest.approx(float(slot.f(0.4, 0.1, t)), rel=1e-14)
    assert rate[2] == pytest.approx(float(slot.g(0.4, 0.1, t)), rel=1e-14)
    # the chain's state is (x, theta, x_dot): the same system, entries in another order
    zc = chain.initial_state({"x_dot": 0.4, "theta": 0.1})
    np.testing.assert_allclose(chain.rate(zc, t), rate[[0, 2, 1]], rtol=1e-13, atol=1e-15)
    with pytest.raises(KeyError, match="unknown state 'y'"):
        slot.initial_state({"y": 1.0})


def test_a_third_swimmer_satisfies_the_protocol_but_no_solver_takes_it():
    toy = Toy()
    assert isinstance(toy, Swimmer)
    for solve, wanted in (
        (simulate, "SlotCarModel \\(or a ChainModel\\)"),
        (simulate_chain, "ChainModel"),
        (periodic_orbit, "SlotCarModel"),
        (harmonic_balance, "SlotCarModel \\(or a ChainModel\\)"),
        (chain_orbit, "ChainModel"),
    ):
        with pytest.raises(TypeError) as info:
            solve(toy)
        assert str(info.value) == (
            f"model must be a {wanted.replace(chr(92), '')}, got Toy (a swimmer of family 'toy')"
        )


def test_wrong_models_are_refused_by_name(slot, chain):
    with pytest.raises(TypeError, match=r"^model must be a SlotCarModel \(or a ChainModel\), got"):
        simulate(Params.table1())
    with pytest.raises(TypeError, match=r"^model must be a ChainModel, got SlotCarModel$"):
        simulate_chain(slot)
    with pytest.raises(TypeError, match=r"^model must be a ChainModel, got SlotCarModel$"):
        chain_orbit(slot)
    with pytest.raises(TypeError, match=r"^model must be a SlotCarModel, got ChainModel$"):
        periodic_orbit(chain)
    with pytest.raises(TypeError, match=r"^model must be a SlotCarModel \(or a ChainModel\), got"):
        harmonic_balance(Params.table1())


def test_simulate_dispatches_on_the_family_not_the_class(chain):
    """A chain-family swimmer that is no ChainModel runs as the ChainModel it wraps."""
    like = ChainLike(chain)
    assert isinstance(like, Swimmer) and not isinstance(like, ChainModel)
    run = simulate(like, periods=4, samples_per_period=16)
    ref = simulate(chain, periods=4, samples_per_period=16)
    assert type(run) is type(ref)
    assert run.mean_speed == ref.mean_speed
    # m/s: the fourth stroke from rest, still well below the steady 0.568 m/s
    assert 0.2 < run.mean_speed < 0.3
