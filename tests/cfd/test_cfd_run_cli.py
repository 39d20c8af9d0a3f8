"""Run control (checkpoints, bit-identical restart, blow-up) and the CLI."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time

import numpy as np
import pytest
from scipy.io import netcdf_file

from nhswim.cfd import CFDBlowUp, CheckpointError
from nhswim.cfd.runs.run import read_series, resume, run_case, run_status

OPTS = {"n": 16, "t_end": 1.0, "checkpoint_every": 7, "series_every": 3, "snapshot_interval": 0.25}


def _final(folder):
    meta = json.loads((folder / "checkpoints" / "latest.json").read_text())
    with np.load(folder / "checkpoints" / meta["file"], allow_pickle=False) as z:
        return {k: np.array(z[k]) for k in ("u", "v", "p", "hu_prev", "hv_prev")}, meta


def test_restart_is_bit_identical(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    run_case("taylor-green-box", a, progress=False, **OPTS)
    r = run_case("taylor-green-box", b, progress=False, max_steps=10, **OPTS)
    assert r["state"] == "stopped" and r["step"] == 10
    # simulate a kill after the step-7 checkpoint: roll back to it
    (b / "checkpoints" / "chk_00000010.npz").unlink()
    meta = json.loads((b / "checkpoints" / "latest.json").read_text())
    assert meta["step"] == 10
    # rebuild a pointer to step 7 the way the run wrote it
    import hashlib

    data = (b / "checkpoints" / "chk_00000007.npz").read_bytes()
    meta.update(file="chk_00000007.npz", step=7, sha256=hashlib.sha256(data).hexdigest())
    (b / "checkpoints" / "latest.json").write_text(json.dumps(meta))
    r = resume(b, progress=False)
    assert r["state"] == "finished"
    fa, ma = _final(a)
    fb, mb = _final(b)
    assert ma["step"] == mb["step"] and ma["t"] == mb["t"]
    for k in fa:
        assert np.array_equal(fa[k], fb[k]), k  # bitwise
    assert (a / "series.csv").read_bytes() == (b / "series.csv").read_bytes()
    sa = read_series(a)
    assert list(sa["step"]) == sorted(set(sa["step"]))
    assert sa["max_divergence"].max() < 1e-12


def test_killed_process_resumes_bit_identically(tmp_path):
    a, b = tmp_path / "a", tmp_path / "b"
    opts = {"n": 48, "t_end": 0.8, "checkpoint_every": 5, "series_every": 1}
    run_case("taylor-green-box", a, progress=False, **opts)
    code = (
        "import sys; from nhswim.cfd.runs.run import run_case; "
        f"run_case('taylor-green-box', sys.argv[1], progress=False, **{opts!r})"
    )
    proc = subprocess.Popen([sys.executable, "-c", code, str(b)])
    deadline = time.time() + 60
    while time.time() < deadline and not (b / "checkpoints" / "latest.json").exists():
        time.sleep(0.01)
    time.sleep(0.05)
    os.kill(proc.pid, signal.SIGKILL)
    proc.wait()
    resume(b, progress=False)
    fa, ma = _final(a)
    fb, mb = _final(b)
    assert ma["step"] == mb["step"]
    for k in fa:
        assert np.array_equal(fa[k], fb[k]), k
    assert (a / "series.csv").read_bytes() == (b / "series.csv").read_bytes()


def test_snapshots_and_status(tmp_path):
    run_case("taylor-green-box", tmp_path / "r", progress=False, **OPTS)
    snaps = sorted((tmp_path / "r" / "snapshots").glob("*.nc"))
    assert len(snaps) == 4
    with netcdf_file(snaps[-1], mmap=False) as nc:
        u = nc.variables["u"][0]  # (time, y, x)
        x = nc.variables["x"][:]
        y = nc.variables["y"][:]
        t = float(nc.time)
    assert u.shape == (16, 16)
    # cell-centred u of the decaying vortex
    ue = np.sin(x)[None, :] * np.cos(y)[:, None] * np.exp(-2 * 0.1 * t)
    assert np.abs(u - ue).max() < 0.02
    st = run_status(tmp_path / "r")
    assert st["state"] == "finished" and st["checkpoint"]["step"] == st["step"]


def test_resume_refuses_other_configuration_and_corrupt_checkpoint(tmp_path):
    f = tmp_path / "r"
    run_case("taylor-green-box", f, progress=False, **OPTS)
    with pytest.raises(ValueError, match="nu: checkpoint 0.1 vs requested 0.2"):
        resume(f, nu=0.2, progress=False)
    resume(f, t_end=1.2, progress=False)  # a longer run is allowed
    meta = json.loads((f / "checkpoints" / "latest.json").read_text())
    assert meta["t"] == pytest.approx(1.2)
    # with every kept checkpoint corrupt there is nothing to fall back to
    # (one corrupt checkpoint falls back to the previous: tests/cfd/test_run_faults.py)
    for path in (f / "checkpoints").glob("chk_*.npz"):
        data = bytearray(path.read_bytes())
        data[len(data) // 2] ^= 0xFF
        path.write_bytes(bytes(data))
    with pytest.raises(CheckpointError, match="SHA-256"):
        resume(f, progress=False)
    with pytest.raises(ValueError, match="already holds a run"):
        run_case("taylor-green-box", f, progress=False, **OPTS)


def test_blow_up_names_step_time_location_and_keeps_checkpoint(tmp_path):
    f = tmp_path / "r"
    # dt = 0.05 on 16^2 cells: the Courant number near the lid passes 0.8 at step 6
    with pytest.raises(CFDBlowUp) as info:
        run_case(
            "cavity", f, progress=False, n=16, dt=0.05, cfl_max=0.8, t_end=5.0, checkpoint_every=4
        )
    exc = info.value
    assert exc.step == 6 and exc.time == pytest.approx(0.3)
    assert exc.location[1] > 0.9  # next to the lid
    assert "step 6" in str(exc) and "t = 0.3" in str(exc) and "Courant" in str(exc)
    st = run_status(f)
    assert st["state"] == "blown-up" and st["step"] == 6
    assert st["checkpoint"]["step"] == 4  # the last good checkpoint is kept and valid
    resume(f, progress=False, max_steps=1)  # ... and loads (checksum verified)


def test_nan_blow_up_names_the_cell():
    from nhswim.cfd.runs.cases import build_case, case_config

    solver, s = build_case(case_config("taylor-green-box", n=16))
    s.u[5, 9] = np.nan
    with pytest.raises(CFDBlowUp, match="non-finite") as info:
        solver.step(s)
    x, y = info.value.location
    g = solver.grid
    assert abs(x - g.x.faces[5]) < 2 * g.x.widths.max()
    assert abs(y - g.y.centres[9]) < 2 * g.y.widths.max()


def _cli(argv, capsys):
    import argparse

    from nhswim.cfd import _cli

    class P(argparse.ArgumentParser):
        def error(self, message):
            self.exit(2, f"{self.prog}: error: {message}\n")

    parser = P(prog="nhswim")
    sub = parser.add_subparsers(dest="command", parser_class=P)
    _cli.register(sub)
    try:
        args = parser.parse_args(argv)
    except SystemExit as e:
        return int(e.code), capsys.readouterr()
    try:
        code = args.func(args)
    except ValueError as e:
        print(f"error: {e}", file=sys.stderr)
        code = 2
    return code, capsys.readouterr()


def _main(argv, capsys):
    """Through the package's own entry point, ``nhswim.cli.main``."""
    from nhswim.cli import main

    try:
        code = main(argv)
    except SystemExit as e:
        code = int(e.code)
    return code, capsys.readouterr()


def test_cli_verify_json_orders(capsys):
    code, out = _main(["cfd", "verify", "taylor-green", "--n", "16", "32", "--json"], capsys)
    assert code == 0
    res = json.loads(out.out)
    assert res["n"] == [16, 32]
    assert 1.8 <= res["order_u"][0] <= 2.2
    assert res["errors"][1]["err_u"] < res["errors"][0]["err_u"]
    # self-describing: velocity errors in L/T, pressure in L^2/T^2 (unit density), orders pure
    u = res["units"]
    assert u["errors[].err_u"] == "L/T" and u["errors[].err_p"] == "L^2/T^2"
    assert u["errors[].h"] == "L" and u["errors[].dt"] == "T" and u["order_u"] == "1"
    assert res["settings"]["n"] == [16, 32] and res["provenance"]["created"].endswith("+00:00")


def test_cli_bench_json(capsys):
    code, out = _main(
        ["cfd", "bench", "--nx", "96", "--ny", "48", "--steps", "2", "--json"], capsys
    )
    assert code == 0
    res = json.loads(out.out)
    assert res["cells"] == 96 * 48 and res["ns_per_cell_step"] > 0
    assert res["pressure_solver"] == "dct2"
    assert res["units"]["total"] == "s" and res["units"]["ns_per_cell_step"] == "ns"
    assert "casadi" in res["provenance"] and res["settings"]["steps"] == 2


def test_cli_run_status_resume(tmp_path, capsys):
    f = str(tmp_path / "r")
    code, _ = _main(
        ["cfd", "run", "taylor-green-box", f, "--n", "16", "--t-end", "0.5", "--max-steps", "3"],
        capsys,
    )
    assert code == 0
    code, out = _main(["cfd", "status", f, "--json"], capsys)
    st = json.loads(out.out)
    assert code == 0 and st["state"] == "stopped"
    assert st["units"]["t"] == "T" and st["units"]["config.nu"] == "L^2/T"
    code, out = _main(["cfd", "resume", f, "--json"], capsys)
    res = json.loads(out.out)
    assert code == 0 and res["state"] == "finished"
    # the run's configuration, split into physics and numerical settings
    assert res["parameters"]["case"] == "taylor-green-box" and res["settings"]["n"] == 16
    assert res["units"]["t"] == "T" and res["provenance"]["schema"] == "nhswim-output/1"


def test_cli_bad_options_exit_2(capsys, tmp_path):
    code, out = _main(["cfd", "verify", "cavity", "--n", "zero"], capsys)
    assert code == 2 and out.err.count("\n") == 1 and "error" in out.err
    code, out = _main(["cfd", "bench", "--nx", "10"], capsys)
    assert code == 2 and out.err.count("\n") == 1
    (tmp_path / "empty").mkdir()
    code, out = _main(["cfd", "status", str(tmp_path / "empty")], capsys)
    assert code == 2 and "holds no run" in out.err
    code, out = _main(["cfd", "status", str(tmp_path / "nothing")], capsys)
    assert code == 2 and "does not exist" in out.err


def test_run_folder_that_cannot_be_written_is_refused_before_computing(tmp_path):
    from nhswim.cfd.runs.run import run_case

    a_file = tmp_path / "a_file"
    a_file.write_text("not a folder")
    with pytest.raises(ValueError, match="is not a folder"):
        run_case("taylor-green", a_file, n=8, progress=False)
    with pytest.raises(ValueError, match="cannot be created"):
        run_case("taylor-green", a_file / "sub", n=8, progress=False)
    assert a_file.read_text() == "not a folder"


def test_cli_bench_bounds_are_the_grid_bounds(capsys):
    """The parser's --nx/--ny ranges are exactly where bench_grid builds a grid."""
    from nhswim.cfd import _cli
    from nhswim.cfd.backend import bench

    assert (_cli.MIN_BENCH_NX, _cli.MIN_BENCH_NY_STRETCHED, _cli.MAX_BENCH_NX) == (
        bench.MIN_BENCH_NX,
        bench.MIN_BENCH_NY_STRETCHED,
        bench.MAX_BENCH_N,
    )
    # the edges build; one cell beyond is refused with the field named
    for nx, ny, stretched in ((51, 16, False), (2000, 16, False), (64, 36, True), (64, 2000, True)):
        g = bench.bench_grid(nx, ny, stretched)
        assert g.shape == (nx, ny)
    for nx, ny, stretched, field in (
        (50, 16, False, "nx"),
        (2001, 16, False, "nx"),
        (64, 35, True, "ny"),
        (64, 2001, True, "ny"),
    ):
        with pytest.raises(ValueError, match=f"^{field} = "):
            bench.bench_grid(nx, ny, stretched)
    # through the CLI: one line, exit 2, the allowed range named
    code, out = _main(["cfd", "bench", "--nx", "16", "--ny", "16"], capsys)
    assert code == 2 and "[51, 2000]" in out.err and "Traceback" not in out.err
    code, out = _main(["cfd", "bench", "--nx", "64", "--ny", "20", "--stretched"], capsys)
    assert code == 2 and "ny = 20" in out.err and "[36, 2000]" in out.err


def test_a_folder_written_before_an_option_existed_resumes(tmp_path, monkeypatch):
    # an option added to the slot car after a folder was written compares as
    # its default on resume (its checkpoint does not name it), while a real
    # change is still refused
    from nhswim.cfd.slotcar import case as slotcar

    f = tmp_path / "old"
    run_case("case4", f, resolution="C0", max_periods=1, max_steps=3, progress=False)
    monkeypatch.setitem(slotcar.SLOTCAR_DEFAULTS, "future_option", 0.5)
    res = resume(f, max_steps=2, progress=False)
    assert res["step"] == 5
    with pytest.raises(ValueError, match="initial_speed: checkpoint 1.0 vs requested 0.5"):
        resume(f, initial_speed=0.5, progress=False)


def test_a_one_run_steady_verdict_points_to_the_bracket():
    from nhswim.cfd._cli import _one_run_hint

    steady = {"state": "steady", "swim": {"steady": True, "U_s_bound": 0.0038}}
    hint = _one_run_hint(steady, "run")
    assert hint is not None and hint.startswith("nhswim cfd run: U_s is steady by the one-run")
    assert "(bound 0.38 %)" in hint and "'nhswim cfd bracket'" in hint and "\n" not in hint
    # nothing to say of a run that ended otherwise, or of a case that does not swim
    assert _one_run_hint({"state": "finished", "swim": {"steady": False}}, "run") is None
    assert _one_run_hint({"state": "steady"}, "resume") is None
