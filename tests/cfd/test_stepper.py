"""The stepper contract: every stepper of a case is a Stepper, and the run loop uses only it.

The run loop is driven by a stepper of this file (a counting wrapper of a bare
solver with a stopping rule, checkpoint state and outputs of its own), so its
use of ``finished``, ``swim_status``, ``state_dict``/``load_state`` and
``finalize`` is checked against what that stepper did; the body state of a
free body is checked by stepping a restored copy against the original.
"""

from __future__ import annotations

import copy
import dataclasses
import json
import math

import numpy as np
import pytest
from scipy.io import netcdf_file

import nhswim.cfd
from nhswim.cfd.errors import CheckpointError
from nhswim.cfd.flow.boundary import BoundaryConditions
from nhswim.cfd.flow.grid import Grid, uniform_axis
from nhswim.cfd.flow.solver import FlowState, Solver
from nhswim.cfd.immersed.config import ImmersedCase, body_from_config
from nhswim.cfd.immersed.coupling import ImmersedFlow
from nhswim.cfd.runs import run as run_module
from nhswim.cfd.runs._checkpoint import load_checkpoint
from nhswim.cfd.runs.cases import build_case, case_config
from nhswim.cfd.runs.run import resume, run_case, run_status, write_snapshot
from nhswim.cfd.runs.stepper import Stepper
from nhswim.cfd.slotcar.case import SlotCarCase, build_slotcar, slotcar_config

DISC = {"name": "disc", "shape": {"shape": "circle", "radius": 0.3}}
FREE_DISC = {
    **DISC,
    "motion": {"kind": "free", "mass": 0.5, "free": ["x", "y"], "external_force": [0.2, 0.1]},
}


def _small_solver(inflow: float = 1.0) -> Solver:
    grid = Grid(uniform_axis(24, -1.5, 1.5), uniform_axis(16, -1.0, 1.0))
    return Solver(grid, BoundaryConditions(), nu=0.05, inflow=inflow, dt=0.02)


def _uniform(solver: Solver, u0: float = 1.0) -> FlowState:
    return solver.state_from_functions(lambda x, y: u0 + 0 * x, lambda x, y: 0 * x)


def _steppers() -> dict:
    bare, s_bare = build_case(case_config("taylor-green", n=16, nu=0.1))
    sv = _small_solver()
    flow = ImmersedFlow(sv, [body_from_config(DISC)])
    sv2 = _small_solver()
    case = ImmersedCase(sv2, [DISC])
    car, s_car = build_slotcar(slotcar_config("case4", resolution="C0", max_periods=1))
    return {
        "Solver": (bare, s_bare),
        "ImmersedFlow": (flow, _uniform(sv)),
        "ImmersedCase": (case, _uniform(sv2)),
        "SlotCarCase": (car, s_car),
    }


@pytest.fixture(scope="module")
def steppers():
    return _steppers()


@pytest.mark.parametrize("name", ["Solver", "ImmersedFlow", "ImmersedCase", "SlotCarCase"])
def test_each_stepper_satisfies_the_protocol(steppers, name):
    stepper, s = steppers[name]
    assert type(stepper).__name__ == name
    assert isinstance(stepper, Stepper)
    assert isinstance(stepper.solver, Solver)
    assert stepper.grid is stepper.solver.grid and stepper.bc is stepper.solver.bc
    if name != "Solver":  # the wrappers say what they are; the flow core is structural
        assert Stepper in type(stepper).__mro__
        assert stepper.solver is not stepper
    else:
        assert stepper.solver is stepper
    # the optional parts are answered, never probed
    assert stepper.finished(s) is False
    assert isinstance(stepper.progress_text(), str)
    assert isinstance(stepper.state_dict(), dict)
    chi = stepper.solid_fraction(s.t)
    assert (chi is None) == (name == "Solver")
    if chi is not None:
        assert chi.shape == stepper.grid.shape and 0 <= chi.min() and chi.max() <= 1
    st = stepper.swim_status()
    assert (st is None) == (name != "SlotCarCase")


def test_wrappers_forward_nothing_implicitly(steppers):
    # attributes of the solver are reached through ``solver``, not forwarded
    for name in ("ImmersedCase", "SlotCarCase"):
        stepper, _ = steppers[name]
        assert "__getattr__" not in vars(type(stepper))
        with pytest.raises(AttributeError):
            _ = stepper.nu
        assert stepper.solver.nu > 0


def test_bare_solver_defaults(tmp_path, steppers):
    solver, s = steppers["Solver"]
    assert solver.state_dict() == {}
    solver.load_state({})
    with pytest.raises(ValueError, match="carries no state"):
        solver.load_state({"loads": {}})
    assert solver.swim_status() is None and solver.progress_text() == ""
    assert solver.finalize(tmp_path, None) is None
    assert list(tmp_path.iterdir()) == []  # wrote nothing


def test_protocol_needs_the_required_members():
    class NoDiagnostics(Stepper):
        solver = grid = bc = None

        def choose_dt(self, s):
            return 0.1

        def step(self, s, dt=None):
            return s

    with pytest.raises(TypeError, match="diagnostics"):
        NoDiagnostics()

    class Structural:  # no base class: checked member by member
        def step(self, s, dt=None):
            return s

    assert not isinstance(Structural(), Stepper)


def test_stepper_is_exported_and_documented():
    assert nhswim.cfd.Stepper is Stepper and "Stepper" in nhswim.cfd.__all__


def test_immersed_flow_diagnostics_and_snapshot(tmp_path):
    sv = _small_solver()
    flow = ImmersedFlow(sv, [body_from_config(FREE_DISC)])
    s = _uniform(sv)
    d0 = flow.diagnostics(s)
    assert math.isnan(d0["disc_fx"])  # no step yet: no load
    flow.step(s)
    d = flow.diagnostics(s)
    assert d["disc_fx"] == flow.loads["disc"].fx and d["coupling_iterations"] == 1
    assert {k: d[k] for k in sv.diagnostics(s)} == sv.diagnostics(s)
    path = write_snapshot(tmp_path / "snap.nc", flow, s)
    with netcdf_file(path, mmap=False) as nc:
        area = float(nc.variables["solid_fraction"][0].sum()) * sv.grid.x.widths[0] ** 2
    assert area == pytest.approx(math.pi * 0.3**2, rel=0.05)
    path = write_snapshot(tmp_path / "bare.nc", _small_solver(), _uniform(sv))
    with netcdf_file(path, mmap=False) as nc:
        assert "solid_fraction" not in nc.variables


@pytest.mark.parametrize("kind", ["flow", "case"])
def test_free_body_state_round_trips_bit_identically(kind):
    """Restored from ``state_dict`` (through JSON), a copy steps exactly as the original."""

    def make():
        sv = _small_solver()
        if kind == "flow":
            return ImmersedFlow(sv, [body_from_config(FREE_DISC)]), _uniform(sv)
        return ImmersedCase(sv, [FREE_DISC]), _uniform(sv)

    a, s = make()
    for _ in range(4):
        a.step(s)
    saved = json.loads(json.dumps(a.state_dict()))
    assert set(saved) == {"loads", "free", "iterations"} and set(saved["free"]) == {"disc"}
    b, _ = make()
    b.load_state(saved)
    assert json.loads(json.dumps(b.state_dict())) == saved
    s_b = dataclasses.replace(s, **{k: copy.deepcopy(getattr(s, k)) for k in FlowState.ARRAYS})
    for _ in range(3):
        a.step(s)
        b.step(s_b)
    for k in ("u", "v", "p"):
        assert np.array_equal(getattr(s, k), getattr(s_b, k)), k
    assert a.state_dict() == b.state_dict()
    with pytest.raises(ValueError, match="no state of free body"):
        b.load_state({**saved, "free": {}})
    with pytest.raises(ValueError, match="do not match"):
        b.load_state({**saved, "loads": {"other": saved["loads"]["disc"]}})


class CountingStepper(Stepper):
    """A bare solver that stops after ``stop_after`` steps and keeps its count in checkpoints."""

    def __init__(self, solver: Solver, stop_after: int) -> None:
        self._solver, self.stop_after = solver, stop_after
        self.count, self.loaded, self.finalized = 0, None, []

    @property
    def solver(self) -> Solver:
        return self._solver

    @property
    def grid(self) -> Grid:
        return self._solver.grid

    @property
    def bc(self) -> BoundaryConditions:
        return self._solver.bc

    def choose_dt(self, s):
        return self._solver.choose_dt(s)

    def step(self, s, dt=None):
        self.count += 1
        return self._solver.step(s, dt)

    def diagnostics(self, s):
        return {**self._solver.diagnostics(s), "count": self.count}

    def state_dict(self):
        return {"count": self.count}

    def load_state(self, d):
        self.loaded = dict(d)
        self.count = int(d["count"])

    def finished(self, s):
        return self.count >= self.stop_after

    def swim_status(self):
        steady = self.finished(None)
        return {"steady": steady, "period": 1 if steady else None, "periods_run": 0, "U": 0.5}

    def finalize(self, folder, series):
        self.finalized.append(len(series))
        (folder / "mine.json").write_text(json.dumps({"rows": len(series)}))
        return {"rows": len(series)}


@pytest.fixture
def counting(monkeypatch):
    """``build_case`` of the run loop returns a CountingStepper around the case's solver."""
    made = []

    def build(cfg):
        solver, s = build_case(cfg)
        made.append(CountingStepper(solver, stop_after=3))
        return made[-1], s

    monkeypatch.setattr(run_module, "build_case", build)
    return made


def test_run_loop_uses_the_protocol(tmp_path, counting):
    folder = tmp_path / "r"
    opts = {"n": 16, "nu": 0.1, "t_end": 10.0, "series_every": 1, "progress": False}
    res = run_case("taylor-green", folder, **opts)
    (stepper,) = counting
    # stopped by ``finished`` long before t_end; the status carries ``swim_status``
    assert res["state"] == "steady" and res["step"] == 3 and res["t"] < 10.0
    assert res["swim"] == {"steady": True, "steady_from_period": 1, "periods_run": 0, "U": 0.5}
    assert run_status(folder)["swim"]["steady"] is True
    # its diagnostics are the series; ``finalize`` saw the whole series once
    assert run_module.read_series(folder)["count"].tolist() == [1, 2, 3]
    assert stepper.finalized == [3] and json.loads((folder / "mine.json").read_text()) == {
        "rows": 3
    }
    # its state_dict is the checkpoint's extra state, handed back by load_state on resume
    assert load_checkpoint(folder)[2] == {"count": 3}
    res = resume(folder, progress=False)
    assert counting[-1].loaded == {"count": 3}
    assert res["state"] == "steady" and res["step"] == 3  # already finished: no step


def test_bare_solver_checkpoint_has_no_extra_state_and_a_stateful_stepper_refuses_it(
    tmp_path, monkeypatch
):
    folder = tmp_path / "r"
    run_case("taylor-green", folder, n=16, nu=0.1, t_end=0.5, max_steps=2, progress=False)
    assert load_checkpoint(folder)[2] is None  # a bare solver: nothing extra
    monkeypatch.setattr(
        run_module, "build_case", lambda cfg: (CountingStepper(build_case(cfg)[0], 99), None)
    )
    with pytest.raises(CheckpointError, match="no body state"):
        resume(folder, progress=False)


def test_slotcar_case_is_driven_through_the_protocol(steppers):
    car, s = steppers["SlotCarCase"]
    assert isinstance(car, SlotCarCase) and car.solver is car.flow.solver
    st = car.swim_status()
    assert st["steady"] is False and st["periods_run"] == 0 and st["U"] == 1.0
    assert car.progress_text().startswith("periods=0")
