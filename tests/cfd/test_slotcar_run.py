"""A Table 2 case on a tiny grid: configuration, stepping, outputs, resume state."""

from __future__ import annotations

import json
import math

import numpy as np
import pandas as pd
import pytest

from nhswim.cfd.slotcar.case import build_slotcar, is_slotcar_case, slotcar_config


def test_config_validation_names_the_field():
    cfg = slotcar_config("case4", resolution="C0", max_periods=3)
    assert cfg["case"] == "case4_t10_a02_re3" and cfg["t_end"] == 3.0
    assert cfg["nu"] == pytest.approx(2.566e-5, rel=1e-3)
    assert slotcar_config("case4_t20_a02_re3", t_end=7.0)["t_end"] == 7.0
    for bad, match in (
        ({"resolution": "R9"}, "resolution"),
        ({"max_periods": 0}, "max_periods"),
        ({"t_end": -1.0}, "t_end"),
        ({"force_tol": -1.0}, "force_tol"),
        ({"speed": 1.0}, "speed"),
        ({"initial_speed": math.nan}, "initial_speed"),
        ({"forcing": "ghost"}, "forcing"),
    ):
        with pytest.raises(ValueError, match=match):
            slotcar_config("case4", **bad)
    assert is_slotcar_case("case2_t10_a02_re3") and not is_slotcar_case("cylinder")
    # the fin's forcing is an option; run folders written without the key keep the diffuse one
    assert slotcar_config("case4")["forcing"] == "diffuse"
    sharp, _ = build_slotcar(slotcar_config("case4", resolution="C0", forcing="sharp"))
    old = {k: v for k, v in slotcar_config("case4", resolution="C0").items() if k != "forcing"}
    assert sharp.flow.ib.forcing == "sharp" and build_slotcar(old)[0].flow.ib.forcing == "diffuse"


def test_two_periods_on_the_tiniest_grid_and_the_state_round_trip():
    cfg = slotcar_config("case4_t10_a03_re3", resolution="C0", max_periods=2)
    case, s = build_slotcar(cfg)
    rows = []
    while s.t < 1.0:
        case.step(s)
        rows.append(case.diagnostics(s))
    d = case.state_dict()
    case2, s2 = build_slotcar(cfg)
    case2.load_state(d)
    assert case2.flow.rotation.speed == case.flow.rotation.speed
    assert case2._periods == case._periods
    while s.t < 2.0:
        case.step(s)
        rows.append(case.diagnostics(s))
    df = pd.DataFrame(rows)
    assert df["U"].iloc[-1] < 1.0  # drag slows the swimmer from the initial 1 L/T
    assert np.isfinite(df[["fx", "fy", "moment", "F_n", "L_cp"]].to_numpy()).all()
    res = case.analyse(df)
    assert len(res["periods"]) == 2 and res["aoa"]["instant"].nunique() == 10
    assert not res["swim"]["steady"]
    assert res["numbers"]["Re_L"] == pytest.approx(res["numbers"]["U_s"] / cfg["nu"])


def test_run_folder_resume_is_bit_identical(tmp_path):
    from nhswim.cfd.runs._checkpoint import load_checkpoint as _load_checkpoint
    from nhswim.cfd.runs.run import read_series, resume, run_case, run_status

    opts = {"resolution": "C0", "max_periods": 2, "checkpoint_every": 1000, "progress": False}
    run_case("case4", tmp_path / "a", max_steps=40, **opts)
    run_case("case4", tmp_path / "b", max_steps=20, **opts)
    resume(tmp_path / "b", progress=False, max_steps=20)
    sa, sb = read_series(tmp_path / "a"), read_series(tmp_path / "b")
    assert len(sa) == 40 and sa.equals(sb)
    (a, _, body_a), (b, _, body_b) = (
        _load_checkpoint(tmp_path / "a"),
        _load_checkpoint(tmp_path / "b"),
    )
    for k in ("u", "v", "p", "hu_prev", "hv_prev"):
        assert np.array_equal(getattr(a, k), getattr(b, k))
    assert body_a == body_b
    st = run_status(tmp_path / "b")
    assert st["state"] == "stopped" and st["config"]["series_every"] == 1


def _cli(argv, capsys):
    import json

    from nhswim.cli import main

    try:
        code = main(argv)
    except SystemExit as exc:  # argparse errors
        code = exc.code
    out = capsys.readouterr()
    return code, out.out, out.err, json.loads(out.out) if code == 0 and "--json" in argv else None


def test_cli_runs_a_table2_case_and_reports_swim_numbers(tmp_path, capsys):
    folder = str(tmp_path / "run")
    code, _, _, res = _cli(
        [
            "cfd",
            "run",
            "case4_t10_a03_re3",
            folder,
            "--resolution",
            "C0",
            "--max-periods",
            "1",
            "--initial-speed",
            "0.5",
            "--json",
        ],
        capsys,
    )
    assert code == 0 and res["state"] == "finished" and res["swim"]["periods_run"] == 1
    code, _, _, st = _cli(["cfd", "status", folder, "--json"], capsys)
    nums = st["swim_summary"]["numbers"]
    assert code == 0 and set(nums) >= {"U_s", "Re_L", "St", "St_fixed_Am"}
    # a = 0.3: the stated definition and the fixed-excursion convention differ by sin ratio
    assert nums["St"] / nums["St_fixed_Am"] == pytest.approx(math.sin(0.3) / math.sin(0.2))
    # swim.json describes itself: speeds in L/T, angles in rad, the Table 2 row, versions
    swim = json.loads((tmp_path / "run" / "swim.json").read_text())
    assert swim["units"]["numbers.U_s"] == "L/T" and swim["units"]["numbers.St"] == "1"
    assert swim["units"]["numbers.theta_amplitude"] == "rad"
    assert swim["parameters"]["amplitude"] == pytest.approx(0.3)
    assert swim["settings"]["resolution"] == "C0" and swim["provenance"]["nhswim"]
    for bad in (
        ["--resolution", "R9"],
        ["--re", "100"],
        ["--max-periods", "0"],
        ["--initial-speed", "-1"],
    ):
        code, _, err, _ = _cli(["cfd", "run", "case4", str(tmp_path / "x"), *bad], capsys)
        assert code == 2 and "Traceback" not in err and len(err.strip().splitlines()) == 1


def test_subiterated_slot_car_resumes_bit_identically_and_agrees_with_explicit(tmp_path):
    from nhswim.cfd.runs._checkpoint import load_checkpoint as _load_checkpoint
    from nhswim.cfd.runs.run import read_series, resume, run_case

    opts = {
        "resolution": "C0",
        "max_periods": 1,
        "checkpoint_every": 1000,
        "progress": False,
        "coupling": "subiterations",
    }
    run_case("case4", tmp_path / "a", max_steps=30, **opts)
    run_case("case4", tmp_path / "b", max_steps=15, **opts)
    resume(tmp_path / "b", progress=False, max_steps=15)
    sa, sb = read_series(tmp_path / "a"), read_series(tmp_path / "b")
    assert sa.equals(sb) and (sa["iterations"] >= 2).all()
    (a, _, body_a), (b, _, body_b) = (_load_checkpoint(tmp_path / k) for k in ("a", "b"))
    assert np.array_equal(a.u, b.u) and body_a == body_b
    # the weak coupling lags the start-up impulse by one step (its first step sees no load,
    # measured dU = 0.024), then its trajectory closes in on the strong one's (0.0016 at step 30)
    opts["coupling"] = "explicit"
    run_case("case4", tmp_path / "c", max_steps=30, **opts)
    sc = read_series(tmp_path / "c")
    du = np.abs(sc["U"] - sa["U"]).to_numpy()
    assert du[-10:].max() < 3e-3 < du[0]
    assert np.max(np.abs(sc["theta"] - sa["theta"])) < 0.1 * np.max(np.abs(sa["theta"]))


def test_fin_load_agrees_with_a_control_volume_around_the_fin():
    # the load that drives the slot car (forcing plus the fields' interior momentum) against
    # an independent momentum balance on a box around the fin: convective and pressure and
    # viscous fluxes through its faces and the change of the fluid momentum inside
    from nhswim.cfd.immersed.loads import ControlVolume

    case, s = build_slotcar(slotcar_config("case4", resolution="C0", max_periods=1))
    for _ in range(5):
        case.step(s)
    cv = ControlVolume(case.flow.flow, (0.2, 1.0, -0.3, 0.3), about=(0.0, 0.0))
    worst = 0.0
    for _ in range(20):
        cv.begin(s)
        case.step(s)
        box = cv.end(s)
        ld = case.flow.load  # about the anchor
        scale = max(abs(ld.fx), abs(ld.fy))
        worst = max(
            worst,
            abs(box.fx - ld.fx) / scale,
            abs(box.fy - ld.fy) / scale,
            abs(box.moment - ld.moment) / max(abs(ld.moment), 1e-3 * scale),
        )
    assert worst < 1e-9  # measured 8e-11 relative


def test_case_table_on_an_executor_equals_the_serial_runs(tmp_path):
    from concurrent.futures import ThreadPoolExecutor

    from nhswim.cfd.runs.run import read_series
    from nhswim.cfd.runs.table import run_table

    opts = {"resolution": "C0", "max_periods": 1, "max_steps": 6}
    with ThreadPoolExecutor(2) as ex:
        par = run_table(["case4", "case2"], tmp_path / "par", executor=ex, **opts)
    ser = run_table(["case4", "case2"], tmp_path / "ser", **opts)
    assert [r["case"] for r in par] == ["case4_t10_a02_re3", "case2_t10_a02_re3"]
    assert all(r["state"] == "stopped" and r["step"] == 6 for r in par + ser)
    for c in ("case4_t10_a02_re3", "case2_t10_a02_re3"):
        assert read_series(tmp_path / "par" / c).equals(read_series(tmp_path / "ser" / c))
    with pytest.raises(ValueError, match="case"):
        run_table(["case4", "nocase"], tmp_path / "bad", **opts)
