"""A slot-car run started from a neighbouring case's checkpoint (``run_case(warm_start=...)``)."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from nhswim.cfd.runs._checkpoint import load_checkpoint as _load_checkpoint
from nhswim.cfd.runs._warm import warm_start as _warm_start
from nhswim.cfd.runs.cases import build_case
from nhswim.cfd.runs.run import read_series, resume, run_case
from nhswim.cfd.slotcar.case import period_step

OPTS = {"resolution": "C0", "progress": False}


@pytest.fixture(scope="module")
def source(tmp_path_factory) -> Path:
    """One period of case 4 (T = 1), finished at t_end = T."""
    folder = tmp_path_factory.mktemp("warm") / "src"
    res = run_case("case4", folder, max_periods=1, **OPTS)
    assert res["state"] == "finished"
    return folder


def test_steps_land_on_period_ends():
    t, ends = 0.0, []
    while t < 20.0 - 1e-9:
        t += period_step(t, 0.0137, 2.0)
        if abs(t / 2.0 - round(t / 2.0)) < 1e-12:
            ends.append(round(t / 2.0))
    assert ends == [1, 2, 3, 4, 5, 6, 7, 8, 9, 10]  # every end reached, none twice
    assert period_step(1.99, 0.02, 2.0) == pytest.approx(0.01)
    assert period_step(1.975, 0.02, 2.0) == pytest.approx(0.0125)  # not a sliver


def test_warm_start_takes_the_source_fields_and_body_state(source, tmp_path):
    ck, src_cfg, body = _load_checkpoint(source)
    assert ck.t == pytest.approx(1.0, abs=1e-12)
    opts = {**OPTS, "max_periods": 1}
    run_case("case4_t10_a03_re3", tmp_path / "w", warm_start=source, max_steps=1, **opts)
    cfg = json.loads((tmp_path / "w" / "config.json").read_text())
    ws = cfg["warm_start"]
    assert ws["case"] == "case4_t10_a02_re3" and ws["periods"] == 1 and ws["step"] == ck.step
    assert ws["folder"] == str(source.resolve()) and ws["t"] == ck.t
    assert ws["U"] == body["flow"]["rotation"]["speed"]
    # the state the run starts from: the source's fields and body, the clock at 0
    s, b, _ = _warm_start(source, tmp_path / "w", cfg)
    assert s.t == 0.0 and s.step == 0 and s.inflow == ck.inflow and s.dt_prev == ck.dt_prev
    for k in ("u", "v", "p", "hu_prev", "hv_prev"):
        assert np.array_equal(getattr(s, k), getattr(ck, k))
    assert b["periods"] == [] and b["samples"] == [] and b["flow"]["rotation"]["t"] == 0.0
    rot, src_rot = b["flow"]["rotation"], body["flow"]["rotation"]
    assert {k: rot[k] for k in ("theta", "omega", "speed")} == {
        k: src_rot[k] for k in ("theta", "omega", "speed")
    }
    # its first step from that state is the run's first row
    case, _ = build_case(cfg)
    case.load_state(b)
    assert case.flow.rotation.speed == ws["U"]
    case.step(s, case.choose_dt(s))
    row = read_series(tmp_path / "w").iloc[0]
    assert row["step"] == 1 and row["U"] == case.flow.rotation.speed
    assert row["t"] == s.t and row["kinetic_energy"] == case.diagnostics(s)["kinetic_energy"]
    # not the run from rest: that starts at U = 1
    assert abs(row["U"] - 1.0) > 0.1


def test_warm_started_folder_resumes_bit_identically(source, tmp_path):
    opts = {**OPTS, "max_periods": 1, "checkpoint_every": 1000, "warm_start": source}
    run_case("case4_t10_a03_re3", tmp_path / "a", max_steps=6, **opts)
    run_case("case4_t10_a03_re3", tmp_path / "b", max_steps=3, **opts)
    resume(tmp_path / "b", progress=False, max_steps=3)
    sa, sb = read_series(tmp_path / "a"), read_series(tmp_path / "b")
    assert len(sa) == 6 and sa.equals(sb)
    (a, cfg_a, body_a), (b, cfg_b, body_b) = (
        _load_checkpoint(tmp_path / "a"),
        _load_checkpoint(tmp_path / "b"),
    )
    for k in ("u", "v", "p", "hu_prev", "hv_prev"):
        assert np.array_equal(getattr(a, k), getattr(b, k))
    assert body_a == body_b and cfg_a["warm_start"] == cfg_b["warm_start"]


def _cli(argv, capsys):
    from nhswim.cli import main

    try:
        code = main(argv)
    except SystemExit as exc:  # argparse errors
        code = exc.code
    return code, capsys.readouterr().err


def test_cli_refuses_other_resolutions_other_folders_and_other_phases(source, tmp_path, capsys):
    new = str(tmp_path / "new")
    run = ["cfd", "run", "case4_t10_a03_re3", "--max-periods", "1", "--no-progress"]
    code, err = _cli([*run, "--resolution", "coarse", "--from", str(source), new], capsys)
    assert code == 2 and len(err.strip().splitlines()) == 1 and "Traceback" not in err
    assert "'C0'" in err and "'coarse'" in err and "interpolation" in err
    # the same resolution in a wider far field is another grid too
    code, err = _cli(
        [*run, "--resolution", "C0", "--domain-scale", "1.5", "--from", str(source), new], capsys
    )
    assert code == 2 and len(err.strip().splitlines()) == 1 and "domain_scale" in err
    assert "interpolation" in err
    # not a slot-car run folder
    run_case("taylor-green", tmp_path / "tg", n=16, nu=0.1, t_end=0.1, progress=False)
    code, err = _cli([*run, "--resolution", "C0", "--from", str(tmp_path / "tg"), new], capsys)
    assert code == 2 and len(err.strip().splitlines()) == 1 and "not a slot-car run" in err
    # a checkpoint between period ends
    run_case("case4", tmp_path / "mid", max_steps=2, max_periods=1, **OPTS)
    code, err = _cli([*run, "--resolution", "C0", "--from", str(tmp_path / "mid"), new], capsys)
    assert code == 2 and len(err.strip().splitlines()) == 1 and "end of a period" in err
    assert not (tmp_path / "new" / "config.json").exists()


def test_a_warm_speed_shifts_the_source_flow_to_the_new_speed(source, tmp_path):
    ck, _, body = _load_checkpoint(source)
    u_src = body["flow"]["rotation"]["speed"]
    opts = {**OPTS, "max_periods": 1}
    run_case("case4", tmp_path / "w", warm_start=source, warm_speed=0.5, max_steps=1, **opts)
    cfg = json.loads((tmp_path / "w" / "config.json").read_text())
    assert cfg["warm_start"]["U"] == u_src and cfg["warm_start"]["U_start"] == 0.5
    s, b, _ = _warm_start(source, tmp_path / "w", cfg, speed=0.5)
    # a uniform change of the oncoming flow: every u face by the same amount
    assert np.array_equal(s.u, ck.u + (0.5 - u_src))
    assert np.array_equal(s.v, ck.v) and np.array_equal(s.p, ck.p)
    assert s.inflow == 0.5 and b["flow"]["rotation"]["speed"] == 0.5
    assert s.hu_prev is None and s.hv_prev is None and s.dt_prev == 0.0
    # the first step starts from it: the speed moves by one step's acceleration only
    row = read_series(tmp_path / "w").iloc[0]
    assert abs(row["U"] - 0.5) < 0.01 * abs(0.5 - u_src)
    # the source's own speed is the plain warm start, histories kept
    s0, _, _ = _warm_start(source, tmp_path / "w", cfg)
    s1, _, _ = _warm_start(source, tmp_path / "w", cfg, speed=u_src)
    assert np.array_equal(s1.u, s0.u) and np.array_equal(s1.hu_prev, s0.hu_prev)


def test_a_warm_speed_without_a_warm_start_or_out_of_range_is_refused(source, tmp_path, capsys):
    with pytest.raises(ValueError, match="warm_speed applies to a warm start only"):
        run_case("case4", tmp_path / "a", warm_speed=0.5, **OPTS)
    with pytest.raises(ValueError, match=r"warm_speed = 0 is not in the allowed range \(0, 10\]"):
        run_case("case4", tmp_path / "a", warm_start=source, warm_speed=0, **OPTS)
    run = ["cfd", "run", "case4", "--resolution", "C0", "--no-progress", str(tmp_path / "b")]
    code, err = _cli([*run, "--warm-speed", "0.5"], capsys)
    assert code == 2 and len(err.strip().splitlines()) == 1 and "warm start" in err
    code, err = _cli([*run, "--warm-speed", "11", "--from", str(source)], capsys)
    assert code == 2 and len(err.strip().splitlines()) == 1 and "--warm-speed" in err
    assert not (tmp_path / "a").exists() and not (tmp_path / "b" / "config.json").exists()
