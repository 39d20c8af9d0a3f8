"""Cases with immersed bodies: configuration, run folders, bit-identical restart, CLI."""

from __future__ import annotations

import importlib.util
import json
import math

import numpy as np
import pytest
from scipy.io import netcdf_file

from nhswim.cfd.immersed.config import ImmersedCase, body_config, motion_from_config
from nhswim.cfd.runs.cases import build_case, case_config
from nhswim.cfd.runs.run import read_series, resume, run_case, run_status
from nhswim.cfd.verification.cylinder import cylinder_grid

HAVE_ARROW = importlib.util.find_spec("pyarrow") is not None


def _main(argv, capsys):
    """Exit status and captured output of ``nhswim argv``."""
    from nhswim.cli import main

    try:
        code = main(argv)
    except SystemExit as e:
        code = int(e.code)
    return code, capsys.readouterr()


def _final(folder):
    meta = json.loads((folder / "checkpoints" / "latest.json").read_text())
    with np.load(folder / "checkpoints" / meta["file"], allow_pickle=False) as z:
        return {k: np.array(z[k]) for k in ("u", "v", "p", "hu_prev", "hv_prev")}, meta


def _body_state(folder):
    meta = json.loads((folder / "checkpoints" / "latest.json").read_text())
    with np.load(folder / "checkpoints" / meta["file"], allow_pickle=False) as z:
        return json.loads(str(z["bodies"]))


def _stop_and_resume(tmp_path, case, **opts):
    """An uninterrupted run and one stopped at a checkpoint and resumed: must be identical."""
    a, b = tmp_path / "a", tmp_path / "b"
    run_case(case, a, progress=False, **opts)
    r = run_case(case, b, progress=False, max_steps=10, **opts)
    assert r["state"] == "stopped" and r["step"] == 10
    assert run_status(b)["checkpoint"]["step"] == 10
    r = resume(b, progress=False)
    assert r["state"] == "finished"
    fa, ma = _final(a)
    fb, mb = _final(b)
    assert ma["step"] == mb["step"] and ma["t"] == mb["t"]
    for k in fa:
        assert np.array_equal(fa[k], fb[k]), k  # bitwise
    assert (a / "series.csv").read_bytes() == (b / "series.csv").read_bytes()
    assert _body_state(a) == _body_state(b)
    return a


def test_moving_body_restart_is_bit_identical(tmp_path):
    kc = 5.0
    a = _stop_and_resume(
        tmp_path,
        "oscillating-cylinder",
        resolution=8,
        kc=kc,
        t_end=1.0,
        checkpoint_every=7,
        series_every=2,
        snapshot_interval=0.5,
    )
    s = read_series(a)
    # the recorded placement is the prescribed x(t) = -(KC/2 pi) sin(2 pi t/KC), exactly
    amp = kc / (2 * math.pi)
    assert np.abs(s["cylinder_x"] + amp * np.sin(2 * math.pi * s["t"] / kc)).max() < 1e-12
    assert np.abs(s["cylinder_u"] + np.cos(2 * math.pi * s["t"] / kc)).max() < 1e-12
    assert np.allclose(s["cylinder_cd"], 2 * s["cylinder_fx"], rtol=1e-14)  # U = D = 1
    assert s["max_divergence"].max() < 1e-11
    # the snapshot's solid fraction holds the disc's area pi/4 (0.9 % off at 8 cells per D)
    g = cylinder_grid(8)
    snaps = sorted((a / "snapshots").glob("*.nc"))
    assert len(snaps) == 2
    for snap in snaps:
        with netcdf_file(snap, mmap=False) as nc:
            chi = np.array(nc.variables["solid_fraction"][0]).T  # (time, y, x)
            t = float(nc.time)
        assert 0.0 <= chi.min() and chi.max() <= 1.0
        solid = chi * np.outer(g.x.widths, g.y.widths)
        assert solid.sum() == pytest.approx(math.pi / 4, rel=0.015)
        xc = (solid * g.x.centres[:, None]).sum() / solid.sum()  # centroid: the cylinder's x
        assert xc == pytest.approx(-amp * math.sin(2 * math.pi * t / kc), abs=0.02)


@pytest.mark.parametrize("coupling", ["explicit", "subiterations"])
def test_free_body_restart_is_bit_identical(tmp_path, coupling):
    # a cylinder of density ratio 2 pulled along x by a constant force in fluid at rest
    mass, force, dt = 2 * math.pi / 4, 0.5, 0.025
    motion = {"kind": "free", "mass": mass, "free": ["x"], "external_force": [force, 0.0]}
    a = _stop_and_resume(
        tmp_path,
        "cylinder",
        resolution=8,
        inflow=0.0,
        motion=motion,
        coupling=coupling,
        dt=dt,
        t_end=0.5,
        checkpoint_every=7,
        series_every=1,
    )
    st = _body_state(a)
    assert set(st["free"]) == {"cylinder"} and set(st["loads"]) == {"cylinder"}
    s = read_series(a)
    iters = s["coupling_iterations"]
    assert iters.min() >= 1 and iters.max() == 1 if coupling == "explicit" else iters.max() >= 2
    # initial acceleration against potential flow, F / (m + rho pi R^2): the viscous
    # history force and the smoothed (slightly larger) body lower it, by 10-20 % here
    acc = np.diff(s["cylinder_u"].to_numpy()[3:12]) / dt
    assert acc.mean() == pytest.approx(force / (mass + math.pi / 4), rel=0.2)
    assert (s["cylinder_y"] == 0).all() and (s["cylinder_theta"] == 0).all()


def test_cylinder_case_series_and_status(tmp_path):
    f = tmp_path / "c"
    run_case("cylinder", f, progress=False, re=100, resolution=8, t_end=4.5, series_every=2)
    s = read_series(f)
    for col in (
        "cylinder_fx",
        "cylinder_fy",
        "cylinder_moment",
        "cylinder_cd",
        "cylinder_cl",
        "cylinder_cm",
        "cylinder_theta",
        "cylinder_omega",
    ):
        assert col in s.columns, col
    # the start-up spin: Omega(t) = 2 kick sin^2(pi (t - 2) / 2) on [2, 4], exactly
    om = (
        2
        * 0.25
        * np.where((s["t"] > 2) & (s["t"] < 4), np.sin(math.pi * (s["t"] - 2) / 2) ** 2, 0.0)
    )
    assert np.abs(s["cylinder_omega"] - om).max() < 1e-12
    assert s["cylinder_omega"].max() > 0.4  # the pulse was met
    assert s["cylinder_theta"].iloc[-1] == pytest.approx(0.25 * 2.0, rel=1e-12)
    assert s["cylinder_cd"].iloc[-1] > 0.5  # a stream pushes downstream
    st = run_status(f)
    assert st["state"] == "finished" and "cylinder_cd" in st["last"]
    cfg = json.loads((f / "config.json").read_text())
    assert cfg["bodies"][0]["motion"]["kind"] == "spin_pulse" and cfg["nu"] == 0.01


def test_body_configuration_validation():
    cfg = case_config("cylinder", resolution="coarse", kick=0.0)
    assert cfg["bodies"][0]["motion"] == {"kind": "fixed", "position": [0.0, 0.0], "theta": 0.0}
    assert case_config("cylinder", **{k: v for k, v in cfg.items() if k != "case"}) == cfg
    with pytest.raises(ValueError, match="resolution = 'huge' is not one of"):
        case_config("cylinder", resolution="huge")
    with pytest.raises(ValueError, match=r"resolution = 4 .*\[8, 200\]"):
        case_config("cylinder", resolution=4)
    with pytest.raises(ValueError, match="kick must be 0 when a motion is given"):
        case_config("cylinder", kick=0.5, motion={"kind": "towed", "velocity": [-1, 0]})
    with pytest.raises(ValueError, match="cannot be set"):
        case_config("cylinder", bodies=[{"name": "x", "shape": {"shape": "circle", "radius": 1}}])
    with pytest.raises(ValueError, match=r"kc = -1 is not in the allowed range \(0, 50\]"):
        case_config("oscillating-cylinder", kc=-1)
    with pytest.raises(ValueError, match=r"motion.kind = 'wobble' is not one of"):
        case_config("cylinder", motion={"kind": "wobble"})
    with pytest.raises(ValueError, match=r"motion.mass = None is not a number"):
        case_config("cylinder", motion={"kind": "free", "free": ["x"]})
    with pytest.raises(ValueError, match=r"bodies\[0\]: keys \['colour'\] are not valid"):
        case_config(
            "channel",
            bodies=[{"name": "b", "shape": {"shape": "circle", "radius": 0.1}, "colour": "red"}],
        )
    with pytest.raises(ValueError, match="option 'kc' is not valid for case 'cylinder'"):
        case_config("cylinder", kc=5)
    # a channel may carry bodies of its own, and then steps through the immersed boundary
    foil = {
        "name": "fin",
        "shape": {"shape": "naca", "chord": 0.3, "thickness": 0.12, "margin": 0.1, "raster": 100},
        "motion": {"kind": "rotating", "position": [1.0, 0.0], "omega": 0.5},
    }
    stepper, s = build_case(case_config("channel", n=32, length=3.0, bodies=[foil]))
    assert isinstance(stepper, ImmersedCase)
    stepper.step(s)
    d = stepper.diagnostics(s)
    assert math.isfinite(d["fin_fx"]) and "fin_cd" not in d
    assert d["fin_theta"] == pytest.approx(0.5 * s.t, rel=1e-14)


def test_prescribed_motions_rates_match_their_positions():
    """Exact rates of every prescribed kind against differences of the positions."""
    kinds = [
        {"kind": "towed", "position": [1.0, 2.0], "velocity": [-1.0, 0.5]},
        {
            "kind": "harmonic",
            "position": [0.5, -0.2],
            "theta": 0.1,
            "amplitude": [0.3, 0.2, 0.4],
            "frequency": [0.7, 1.3, 0.5],
            "phase": [0.1, 2.0, -1],
        },
        {"kind": "rotating", "theta": 0.3, "omega": -2.0},
        {"kind": "spin_pulse", "omega": 0.6, "start": 0.5, "duration": 1.5},
    ]
    h = 1e-4
    for d in kinds:
        m = motion_from_config(d)
        for t in (0.2, 0.9, 1.3):
            k, kp, km = m.kinematics(t), m.kinematics(t + h), m.kinematics(t - h)
            assert np.allclose(k.qdot, (kp.q - km.q) / (2 * h), atol=1e-6), d["kind"]
            assert np.allclose(k.qddot, (kp.qdot - km.qdot) / (2 * h), atol=1e-6), d["kind"]
    assert (
        body_config({"name": "c", "shape": {"shape": "circle", "radius": 0.5}})["motion"]["kind"]
        == "fixed"
    )


@pytest.mark.skipif(HAVE_ARROW, reason="checks the message shown without pyarrow")
def test_parquet_without_pyarrow_is_refused_with_a_clear_message(tmp_path):
    with pytest.raises(ValueError, match="series_parquet = True needs pyarrow"):
        run_case(
            "cylinder", tmp_path / "p", progress=False, resolution=8, t_end=0.1, series_parquet=True
        )
    assert not (tmp_path / "p").exists()


@pytest.mark.skipif(not HAVE_ARROW, reason="pyarrow is not installed")
def test_parquet_series_equals_csv(tmp_path):  # pragma: no cover - needs pyarrow
    import pandas as pd

    f = tmp_path / "p"
    run_case("cylinder", f, progress=False, resolution=8, t_end=0.3, series_parquet=True)
    pd.testing.assert_frame_equal(pd.read_parquet(f / "series.parquet"), read_series(f))


def test_cli_run_body_cases(tmp_path, capsys):
    f = str(tmp_path / "c")
    code, out = _main(
        [
            "cfd",
            "run",
            "cylinder",
            f,
            "--re",
            "100",
            "--resolution",
            "8",
            "--t-end",
            "0.3",
            "--json",
        ],
        capsys,
    )
    assert code == 0, out.err
    assert json.loads(out.out)["state"] == "finished"
    s = read_series(f)
    assert "cylinder_cd" in s.columns
    f = str(tmp_path / "o")
    code, out = _main(
        [
            "cfd",
            "run",
            "oscillating-cylinder",
            f,
            "--kc",
            "4",
            "--resolution",
            "8",
            "--t-end",
            "0.2",
            "--json",
        ],
        capsys,
    )
    assert code == 0, out.err
    assert json.loads((tmp_path / "o" / "config.json").read_text())["kc"] == 4.0
    cfg = tmp_path / "opts.json"
    cfg.write_text(json.dumps({"amplitude": 0.2, "resolution": 8, "t_end": 0.2}))
    code, out = _main(
        ["cfd", "run", "pitching-plate", str(tmp_path / "p"), "--options", str(cfg)], capsys
    )
    assert code == 0, out.err
    assert read_series(tmp_path / "p")["plate_theta"].abs().max() <= 0.2


@pytest.mark.parametrize(
    "argv, words",
    [
        (["--re", "-3"], ["--re", "(0, 10000]"]),
        (["--re", "abc"], ["--re"]),
        (["--re", "100", "--resolution", "huge"], ["--resolution", "coarse", "[8, 200]"]),
        (["--re", "100", "--resolution", "3"], ["--resolution", "[8, 200]"]),
        (["--re", "100", "--cycles", "1"], ["--cycles", "[2, 1000]"]),
        (["--re", "100", "--t-max", "-1"], ["--t-max", "(0, 1000000]"]),
        (["--n", "32"], ["--n", "does not apply"]),
    ],
)
def test_cli_verify_cylinder_bad_options_exit_2(argv, words, capsys):
    code, out = _main(["cfd", "verify", "cylinder", *argv, "--json"], capsys)
    assert code == 2 and out.err.count("\n") == 1 and "Traceback" not in out.err
    for w in words:
        assert w in out.err, (w, out.err)


def test_cli_bad_body_options_exit_2(tmp_path, capsys):
    code, out = _main(
        ["cfd", "run", "oscillating-cylinder", str(tmp_path / "o"), "--kc", "0"], capsys
    )
    assert code == 2 and out.err.count("\n") == 1 and "kc" in out.err
    code, out = _main(["cfd", "verify", "taylor-green", "--resolution", "coarse"], capsys)
    assert code == 2 and out.err.count("\n") == 1 and "--resolution" in out.err


@pytest.mark.skipif(
    importlib.util.find_spec("nhswim.cfd.verification.immersed") is None,
    reason="nhswim.cfd.verification.immersed is not there yet",
)
def test_cli_verify_cylinder_runs(capsys):
    code, out = _main(
        [
            "cfd",
            "verify",
            "cylinder",
            "--re",
            "100",
            "--resolution",
            "8",
            "--cycles",
            "2",
            "--t-max",
            "2",
            "--json",
        ],
        capsys,
    )
    assert code == 0, out.err
    res = json.loads(out.out)
    for k in ("strouhal", "cd_mean", "cl_amplitude", "grid", "cells_per_diameter"):
        assert k in res, k
    assert res["cells_per_diameter"] == 8
    # after 2 D/U from an impulsive start the drag is the start-up one, well above the
    # steady value at Re = 100 (about 1.3-1.4 in 2-D): a number, positive, of order one
    assert 0.5 < res["cd_mean"] < 5.0


def test_every_cfd_option_has_help():
    from nhswim.cli import build_parser

    parser = build_parser()
    cfd = next(a for a in parser._subparsers._group_actions[0].choices.items() if a[0] == "cfd")[1]
    subs = cfd._subparsers._group_actions[0].choices
    assert {"verify", "run", "resume", "status", "bench"} <= set(subs)
    for name, sub in subs.items():
        for action in sub._actions:
            if action.dest != "help":
                assert action.help, f"nhswim cfd {name}: {action.dest} has no help text"


def test_cli_bench_ib_json(capsys):
    code, out = _main(
        [
            "cfd",
            "bench",
            "--nx",
            "96",
            "--ny",
            "48",
            "--stretched",
            "--ib",
            "--steps",
            "1",
            "--json",
        ],
        capsys,
    )
    assert code == 0, out.err
    res = json.loads(out.out)
    assert res["cells"] == 96 * 48 and res["forced_faces"] > 50
    for clock in ("wall", "cpu"):
        t = res[clock]
        assert t["ib"] == pytest.approx(t["fractions"] + t["forcing"] + t["loads"], rel=1e-9)
        assert 0 < t["ib_fraction"] < 1 and t["step_with_body"] > t["ib"]
    code, out = _main(["cfd", "bench", "--nx", "96", "--ny", "48", "--ib", "--baseline"], capsys)
    assert code == 2 and out.err.count("\n") == 1
