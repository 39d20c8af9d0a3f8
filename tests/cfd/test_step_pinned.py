"""A few steps of four small flows pinned bit for bit on each backend.

Each case is stepped five times; the SHA-256 digest of the bytes of the
state's arrays (``u``, ``v``, ``p`` and the Adams-Bashforth histories), the
time and the kinetic energy are compared with the values recorded on the
reference platform (Linux x86-64, the project's NumPy, SciPy and Numba)
with exact equality.  Any change to the operations of the step, or to their
order, changes the digest.  The cases cover the sides of the solver: inflow
and convective outflow on a grid stretched in both directions with the
adaptive step, the periodic Taylor-Green vortex, the lid-driven cavity on a
stretched grid, and a channel periodic in x with a body-force hook (the
digest includes the provisional velocities given to the hook).

The timers' split of a step into its stages is checked on both backends
too.  Run this file as a script to print the current values.
"""

from __future__ import annotations

import hashlib
from time import perf_counter_ns as time_ns

import numpy as np
import pytest

from nhswim.cfd import backend
from nhswim.cfd.backend import numba_available
from nhswim.cfd.flow.boundary import BoundaryConditions
from nhswim.cfd.flow.grid import Grid, stretched_axis, uniform_axis
from nhswim.cfd.flow.solver import Solver

STEPS = 5

#: ``(case, backend) -> (digest, t, kinetic energy)`` recorded on the reference platform.
PINNED = {
    ("cavity", "numpy"): (
        "bc76db44604a45da544be3f79008baa9ae46089f4df686d963e164ff2f33e5c8",
        "0x1.999999999999ap-5",
        "0x1.113fd4fe273fbp-8",
    ),
    ("cavity", "numba"): (
        "27bad14975794e90e9d675b70cc9d022e272d1078e97205ef667172430ba7628",
        "0x1.999999999999ap-5",
        "0x1.113fd4fe273fcp-8",
    ),
    ("channel", "numpy"): (
        "c13b48ea2031481c99d7b479f8e90d14ee3a055f0b77842aaa445cb695faed22",
        "0x1.7c8bd8cbe24dap-3",
        "0x1.00017094f5d1ap+4",
    ),
    ("channel", "numba"): (
        "884da52443a177efdc3c0fc986bd4e7507a725b5b977f4f396c19ab95621fa94",
        "0x1.7c8bd8cbe24dap-3",
        "0x1.00017094f5d1bp+4",
    ),
    ("forced_channel", "numpy"): (
        "d82f9abe0fa6b99c9d0e0d71d16f9a6d7d17c096b7979da92cc3ecddeb984312",
        "0x1.36f22a8f76622p-3",
        "0x1.18174616e5029p+1",
    ),
    ("forced_channel", "numba"): (
        "a7ab5a862be168b511399d7b9d09acd041e2dc9726192a2c9ad846dec4c55e0f",
        "0x1.36f22a8f76622p-3",
        "0x1.18174616e5029p+1",
    ),
    ("taylor_green", "numpy"): (
        "fe855eff23dd6a03cbfee05031a4c19db90dff50872bab7c7b6701a8bc48595c",
        "0x1.0000000000000p-2",
        "0x1.133f4eb14753bp+3",
    ),
    ("taylor_green", "numba"): (
        "a0f8b4188c5aec0b7de9c14acb1c0d65efd1a2bedfae8756ed458abafbe2b006",
        "0x1.0000000000000p-2",
        "0x1.133f4eb14753ap+3",
    ),
}


def _channel():
    grid = Grid(
        stretched_axis(40, -2.0, 6.0, 0.0, 1.0, 0.1), stretched_axis(36, -2.0, 2.0, -0.5, 0.5, 0.08)
    )
    sv = Solver(grid, BoundaryConditions("inflow", "outflow", "slip", "slip"), 1e-3, inflow=1.0)
    s = sv.state_from_functions(
        lambda x, y: 1.0 + 0.3 * np.exp(-(x**2 + y**2) / 0.1) * y,
        lambda x, y: -0.3 * np.exp(-(x**2 + y**2) / 0.1) * x,
    )
    return sv, s, None


def _taylor_green():
    ax = uniform_axis(16, 0.0, 2 * np.pi, periodic=True)
    bc = BoundaryConditions("periodic", "periodic", "periodic", "periodic")
    sv = Solver(Grid(ax, ax), bc, nu=0.1, dt=0.05)
    s = sv.state_from_functions(
        lambda x, y: np.sin(x) * np.cos(y), lambda x, y: -np.cos(x) * np.sin(y)
    )
    return sv, s, None


def _cavity():
    ax = stretched_axis(24, 0.0, 1.0, 0.3, 0.7, 0.035)
    ay = stretched_axis(20, 0.0, 1.0, 0.7, 1.0, 0.03)
    bc = BoundaryConditions("wall", "wall", "wall", "wall", wall_velocity=(0.0, 0.0, 0.0, 1.0))
    sv = Solver(Grid(ax, ay), bc, nu=0.01, dt=0.01)
    return sv, sv.state_from_functions(lambda x, y: 0 * x, lambda x, y: 0 * x), None


def _forced_channel():
    ax = uniform_axis(32, 0.0, 4.0, periodic=True)
    ay = stretched_axis(24, -1.0, 1.0, -0.3, 0.3, 0.07)
    bc = BoundaryConditions("periodic", "periodic", "wall", "wall")
    grid = Grid(ax, ay)
    xu, yu = np.meshgrid(grid.x.faces, grid.y.centres, indexing="ij")
    xv, yv = np.meshgrid(grid.x.centres, grid.y.faces, indexing="ij")
    block_u = ((np.abs(xu - 2.0) < 0.3) & (np.abs(yu) < 0.2)).astype(float)
    block_v = ((np.abs(xv - 2.0) < 0.3) & (np.abs(yv) < 0.2)).astype(float)
    seen = []

    def hook(t_new, dt, uh, vh):
        seen.append((uh.copy(), vh.copy()))
        return 0.5 - block_u * uh / dt, -block_v * vh / dt + 0.1 * np.sin(t_new)

    sv = Solver(grid, bc, nu=0.02, body_force=hook, cfl=0.5, dt_max=0.05)
    s = sv.state_from_functions(
        lambda x, y: 1.0 - y**2, lambda x, y: 0.05 * np.sin(np.pi * x / 2) * (1 - y**2)
    )
    return sv, s, seen


CASES = {
    "channel": _channel,
    "taylor_green": _taylor_green,
    "cavity": _cavity,
    "forced_channel": _forced_channel,
}


def run(case: str, name: str) -> tuple[str, float, float]:
    """Digest, time and kinetic energy after ``STEPS`` steps of ``case`` on backend ``name``."""
    old = backend.get_backend()
    backend.set_backend(name)
    try:
        sv, s, seen = CASES[case]()
        assert sv.backend == name
        for _ in range(STEPS):
            sv.step(s)
        h = hashlib.sha256()
        for a in (s.u, s.v, s.p, s.hu_prev, s.hv_prev):
            h.update(np.ascontiguousarray(a).tobytes())
        for uh, vh in seen or ():
            h.update(np.ascontiguousarray(uh).tobytes())
            h.update(np.ascontiguousarray(vh).tobytes())
        return h.hexdigest(), s.t, sv.diagnostics(s)["kinetic_energy"]
    finally:
        backend.set_backend(old)


BACKENDS = ["numpy"] + (["numba"] if numba_available() else [])


@pytest.mark.parametrize("name", BACKENDS)
@pytest.mark.parametrize("case", sorted(CASES))
def test_five_steps_give_the_pinned_numbers(case, name):
    digest, t, ke = run(case, name)
    want = PINNED[case, name]
    assert (t, ke) == (float.fromhex(want[1]), float.fromhex(want[2]))
    assert digest == want[0]


@pytest.mark.parametrize("name", BACKENDS)
def test_the_timers_split_each_step_into_its_stages(name):
    import time

    from nhswim.cfd.errors import CFDBlowUp
    from nhswim.cfd.flow.solver import STAGES

    old = backend.get_backend()
    backend.set_backend(name)
    try:
        sv, s, _ = _forced_channel()
        sv.step(s)
        tm = sv.timers
        tm.reset()
        w0 = time.perf_counter()
        for _ in range(3):
            sv.step(s)
        wall = time.perf_counter() - w0
        parts = [getattr(tm, k) for k in STAGES]
        assert tm.steps == 3 and min(parts) > 0.0 and sorted(tm.cpu) == sorted(STAGES)
        assert sum(parts) <= wall and min(tm.cpu.values()) >= 0.0
        sv.body_force, sv.cfl_max = None, 1e-6
        body = tm.body
        with pytest.raises(CFDBlowUp, match="Courant number .* above the limit 1e-06"):
            sv.step(s)
        assert tm.steps == 4 and tm.body == body  # checked after the step: counted

        def failing(*args):
            raise RuntimeError("hook")

        sv.body_force = failing
        with pytest.raises(RuntimeError, match="hook"):
            sv.step(s)
        assert tm.steps == 4  # a step that did not finish is not counted
    finally:
        backend.set_backend(old)


def test_a_timed_stage_costs_microseconds():
    from nhswim.cfd.flow._timers import _Timers

    tm, best = _Timers(), float("inf")
    for _ in range(20):
        t0 = time_ns()
        with tm.step():
            for _ in range(100):
                with tm("poisson"):
                    pass
        best = min(best, (time_ns() - t0) / 100)
    assert best < 20e3  # ns per stage; measured about 1e3
    assert tm.steps == 20 and tm.poisson > 0.0


if __name__ == "__main__":  # pragma: no cover - prints the values to pin
    for c in sorted(CASES):
        for b in BACKENDS:
            d, t, ke = run(c, b)
            print(f"    ({c!r}, {b!r}): ({d!r}, {t.hex()!r}, {ke.hex()!r}),")
