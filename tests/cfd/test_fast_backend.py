"""The compiled ("numba") backend against the NumPy reference and exact solutions.

Tolerances: one step agrees to round-off, ``1e-12`` of the largest value;
after 300 steps of the slot car (C0) the velocity fields agree to ``1e-10`` of
their largest value and the speed and the fin's force to ``1e-12`` relative
(measured: 7e-12 and 5e-14; the differences grow slowly with the steps
because the flow amplifies round-off).  The elliptic solvers are checked
against the assembled sparse operator, the Taylor-Green vortex against its
exact solution on both backends.
"""

from __future__ import annotations

import numpy as np
import pytest

from nhswim.cfd import backend
from nhswim.cfd.backend import numba_available

needs_numba = pytest.mark.skipif(not numba_available(), reason="needs nhswim[fast] (numba)")


@pytest.fixture
def restore_backend():
    yield
    backend.set_backend(None)


def test_backend_setting_names_the_allowed_values(restore_backend, monkeypatch):
    from nhswim.cfd.backend.bench import _solver, bench_grid

    assert backend.set_backend("numpy") == "numpy" == backend.get_backend()
    with pytest.raises(ValueError, match="backend"):
        backend.set_backend("cuda")
    monkeypatch.setenv("NHSWIM_CFD_BACKEND", "fortran")
    with pytest.raises(ValueError, match="NHSWIM_CFD_BACKEND"):
        backend.set_backend(None)
    monkeypatch.setenv("NHSWIM_CFD_BACKEND", "auto")
    assert backend.set_backend(None) == ("numba" if numba_available() else "numpy")
    sv, _ = _solver(bench_grid(96, 64, False), "auto")
    with pytest.raises(ValueError, match="backend"):
        sv.backend = "gpu"
    with pytest.raises(ValueError, match="threads"):
        backend.set_threads(0)
    assert backend.set_threads(1) == 1
    backend.set_threads(None)


def _ops(kind: str):
    from nhswim.cfd.flow.grid import stretched_axis, uniform_axis
    from nhswim.cfd.flow.operators import centre_operator, face_operator

    ax = stretched_axis(60, -4.0, 12.0, 0.0, 1.0, 0.1)
    if kind == "uniform":
        ay = uniform_axis(48, -4.0, 4.0)
    elif kind == "symmetric":
        ay = stretched_axis(50, -8.0, 8.0, -0.5, 0.5, 0.1)
    else:
        ay = stretched_axis(47, -4.0, 4.0, -0.3, 0.7, 0.1)
    return [
        (centre_operator(ax, "neumann", "neumann"), centre_operator(ay, "neumann", "neumann")),
        (face_operator(ax), centre_operator(ay, "neumann", "dirichlet_ghost")),
        (centre_operator(ax, "dirichlet_ghost", "neumann"), face_operator(ay)),
    ]


@needs_numba
@pytest.mark.parametrize("kind", ["uniform", "symmetric", "stretched"])
@pytest.mark.parametrize("shift", [0.0, -3.0e2, -3.0e6])
def test_fast_elliptic_solvers_solve_the_assembled_system(kind, shift):
    from nhswim.cfd.backend.fast_poisson import make_fast_solver, mirror_symmetric
    from nhswim.cfd.flow.poisson import assemble

    rng = np.random.default_rng(7)
    for opx, opy in _ops(kind):
        sol = make_fast_solver(opx, opy, shift)
        a = assemble(opx, opy, shift)
        x_true = rng.standard_normal(sol.shape)
        if opx.singular and opy.singular and shift == 0.0:
            x_true -= (np.outer(opx.weights, opy.weights) * x_true).sum() / (
                opx.weights.sum() * opy.weights.sum()
            )
        r = (a @ x_true.ravel()).reshape(sol.shape)
        x = sol.solve(r)
        # a well-conditioned Helmholtz problem: x to round-off; Poisson: residual
        res = np.abs(a @ x.ravel() - r.ravel()).max() / np.abs(r).max()
        assert res < 1e-11, (kind, shift, sol.describe(), res)
        if shift == -3.0e6:
            assert sol.name == "jacobi"
            assert np.abs(x - x_true).max() < 1e-14 * np.abs(x_true).max() * 10
        if kind != "uniform" and sol.name != "jacobi":  # the y axis is the shorter one
            assert (sol.name == "eig-sym") == mirror_symmetric(opy), sol.describe()
        if kind == "symmetric" and opy.ends[0] == opy.ends[1]:
            assert mirror_symmetric(opy)


def _bench(backend_name: str, steps: int):
    from nhswim.cfd.backend.bench import _solver, bench_grid

    backend.set_backend(backend_name)
    sv, s = _solver(bench_grid(96, 64, True), "auto")
    for _ in range(steps):
        sv.step(s)
    return sv, s


@needs_numba
def test_one_step_agrees_to_round_off_and_the_explicit_terms_exactly(restore_backend):
    _, a = _bench("numpy", 1)
    sv, b = _bench("numba", 1)
    assert sv.backend == "numba" and sv._fast is not None
    # the convection terms of the first step come from the same u^0: identical
    assert np.array_equal(a.hu_prev, b.hu_prev) and np.array_equal(a.hv_prev, b.hv_prev)
    for k in ("u", "v"):
        x, y = getattr(a, k), getattr(b, k)
        assert np.abs(x - y).max() <= 1e-12 * np.abs(x).max()
    assert np.abs(a.p - b.p).max() <= 1e-10 * np.abs(a.p).max()
    assert sv.diagnostics(b)["max_divergence"] < 1e-12


@needs_numba
def test_slot_car_300_steps_agree_on_both_backends(restore_backend):
    from nhswim.cfd.slotcar.case import build_slotcar, slotcar_config

    out = {}
    for name in ("numpy", "numba"):
        backend.set_backend(name)
        case, s = build_slotcar(slotcar_config("case4_t10_a02_re3", resolution="C0"))
        rows = []
        for _ in range(300):
            case.step(s)
            rows.append((s.dt_prev, case.flow.rotation.speed, case.flow.load.fx))
        out[name] = (s, np.array(rows), case.diagnostics(s))
    (sa, ra, da), (sb, rb, db) = out["numpy"], out["numba"]
    assert np.array_equal(ra[:, 0], rb[:, 0])  # the same adaptive time steps
    for k in ("u", "v"):
        x, y = getattr(sa, k), getattr(sb, k)
        assert np.abs(x - y).max() <= 1e-10 * np.abs(x).max(), k
    assert np.abs(ra[:, 1] - rb[:, 1]).max() <= 1e-12 * np.abs(ra[:, 1]).max()
    assert np.abs(ra[:, 2] - rb[:, 2]).max() <= 1e-12 * np.abs(ra[:, 2]).max()
    for key in ("kinetic_energy", "U", "L_cp"):
        assert db[key] == pytest.approx(da[key], rel=1e-10)


@needs_numba
@pytest.mark.parametrize("retraction", [0.0, 0.7])
def test_compiled_fin_fractions_equal_the_numpy_ones(restore_backend, retraction):
    """The compiled band update gives the NumPy path's faces and, to round-off, fractions."""
    from nhswim.cfd.flow.grid import slot_car_grid
    from nhswim.cfd.immersed.ibm import ImmersedBoundary
    from nhswim.cfd.slotcar.geometry import FinMotion, RotationState, SlotCarGeometry

    grid = slot_car_grid("coarse")
    geo = SlotCarGeometry(fin_length=0.5, fin_leading_edge=0.5)
    motion = FinMotion(geo, RotationState(0.05, 0.3, 0.2), amplitude=0.2, period=1.0)
    fin = motion.fin(margin=0.05)
    ib = ImmersedBoundary(grid, [fin], retraction=retraction)
    for t in (0.0, 0.13, 0.37, 0.81):
        ib.backend = "numpy"
        ref = ib.fractions(t)["fin"]
        ib.backend = "numba"
        new = ib.fractions(t)["fin"]
        for c in ("u", "v"):
            a, b = ref[c], new[c]
            assert a.chi.size > 20
            assert np.array_equal(a.i, b.i) and np.array_equal(a.j, b.j)
            assert np.abs(a.chi - b.chi).max() <= 1e-14
            assert np.array_equal(a.vol, b.vol) and np.array_equal(a.target, b.target)


@needs_numba
@pytest.mark.parametrize("box", [False, True])
def test_taylor_green_on_both_backends(restore_backend, box):
    from nhswim.cfd.verification.flows import taylor_green_errors

    res = {}
    for name in ("numpy", "numba"):
        backend.set_backend(name)
        res[name] = taylor_green_errors(32, box=box, return_state=True)
    a, b = res["numpy"], res["numba"]
    assert b["solver"].backend == "numba"
    # the exact solution: the same discretisation error on both (max error at n = 32)
    assert b["err_u"] < 1e-3 and b["err_u"] == pytest.approx(a["err_u"], rel=1e-8)
    assert b["max_divergence"] < 1e-12
    assert np.abs(a["state"].u - b["state"].u).max() < 1e-12


@needs_numba
def test_resume_is_bit_identical_on_the_numba_backend(tmp_path, restore_backend):
    from nhswim.cfd.runs._checkpoint import load_checkpoint as _load_checkpoint
    from nhswim.cfd.runs.run import read_series, resume, run_case

    backend.set_backend("numba")
    opts = {"resolution": "C0", "max_periods": 2, "checkpoint_every": 1000, "progress": False}
    run_case("case4", tmp_path / "a", max_steps=30, **opts)
    run_case("case4", tmp_path / "b", max_steps=15, **opts)
    resume(tmp_path / "b", progress=False, max_steps=15)
    sa, sb = read_series(tmp_path / "a"), read_series(tmp_path / "b")
    assert len(sa) == 30 and sa.equals(sb)
    (a, _, body_a), (b, _, body_b) = (
        _load_checkpoint(tmp_path / "a"),
        _load_checkpoint(tmp_path / "b"),
    )
    for k in ("u", "v", "p", "hu_prev", "hv_prev"):
        assert np.array_equal(getattr(a, k), getattr(b, k))
    assert body_a == body_b
