"""The model-CFD validation pipeline on synthetic run folders written from the model.

References: a run folder written from the model's own orbit must give back
amplitude ratio 1, phase difference 0 and RMS difference 0 with the drag it
was written with (a consistency check of reading, phase alignment and
calibration); known shifts and scalings of the curves give known metrics;
and the frame mapping between the halves is checked with the CFD's own
kinematics (its zero angle-of-attack point and its moment about the anchor)
against the model's equations of motion.
"""

import json
import math

import numpy as np
import pandas as pd
import pytest

from nhswim import Params, SlotCarModel
from nhswim.cli import main
from nhswim.model._drag import drag_force_numpy
from nhswim.steady import periodic_orbit
from nhswim.validation import (
    compare_run,
    first_harmonic,
    read_run,
    validate,
    waveform_metrics,
    write_synthetic_run,
)

DRAG = 0.01


@pytest.fixture(scope="module")
def synthetic(tmp_path_factory):
    folder = tmp_path_factory.mktemp("runs") / "case4_t10_a02_re3"
    info = write_synthetic_run(folder, drag=DRAG)
    return folder, info


def test_pipeline_finds_the_model_again(synthetic):
    folder, info = synthetic
    table = validate([folder])
    assert len(table) == 1
    r = table.iloc[0]
    assert r["calibration_error"] < 1e-8
    assert r["drag"] == pytest.approx(DRAG, rel=1e-6)
    assert r["U_s_model"] == pytest.approx(info["U_s"], rel=1e-8)
    for q in ("theta", "F_n"):
        assert r[f"{q}_amplitude_ratio"] == pytest.approx(1.0, abs=1e-8)
        assert abs(r[f"{q}_phase_difference"]) < 1e-8
        assert r[f"{q}_rms"] < 1e-8


def test_phase_alignment_and_signs_of_the_metrics(synthetic, tmp_path):
    """A CFD lagging by 5 % of a period: the model leads by +0.1 pi; F_n doubled."""
    folder, _ = synthetic
    for name in ("config.json", "swim.json", "phase.csv"):
        (tmp_path / name).write_bytes((folder / name).read_bytes())
    ph = pd.read_csv(tmp_path / "phase.csv")
    ph["theta"] = np.roll(ph["theta"].to_numpy(), 10)  # cfd(s) = model(s - 0.05)
    ph["F_n"] = 2.0 * ph["F_n"]
    ph.to_csv(tmp_path / "phase.csv", index=False, float_format="%.12g")
    r = compare_run(tmp_path).row
    assert r["theta_phase_difference"] == pytest.approx(2 * math.pi * 0.05, abs=1e-8)
    assert r["theta_amplitude_ratio"] == pytest.approx(1.0, abs=1e-8)
    assert r["F_n_amplitude_ratio"] == pytest.approx(0.5, abs=1e-10)
    assert abs(r["F_n_phase_difference"]) < 1e-8
    # model m against 2 m: rms(m) / (2 A(m))
    m = ph["F_n"].to_numpy() / 2
    assert r["F_n_rms"] == pytest.approx(np.sqrt(np.mean(m**2)) / np.ptp(m), rel=1e-8)


def test_knife_edge_off_centre_is_found_from_an_unfinished_series(tmp_path):
    """Only series.csv (a run under way): L_NH from the CFD's analysis, model re-placed."""
    info = write_synthetic_run(tmp_path, drag=DRAG, fin_position=0.7, series_periods=3)
    (tmp_path / "phase.csv").unlink()
    (tmp_path / "swim.json").unlink()
    run = read_run(tmp_path)
    assert run.source == "series.csv" and not run.steady
    assert run.number("L_NH_mean_over_L2") == pytest.approx(0.7, abs=1e-6)
    mid = compare_run(run).row
    moved = compare_run(run, fin_position="measured").row
    assert moved["variant"] == "measured NH"
    assert moved["drag"] == pytest.approx(DRAG, rel=1e-3)
    # linear interpolation of 100 steps per period: errors O((2 pi / 100)^2)
    for q in ("theta", "F_n"):
        assert moved[f"{q}_amplitude_ratio"] == pytest.approx(1.0, abs=2e-3)
        assert abs(moved[f"{q}_phase_difference"]) < 2e-3
        assert moved[f"{q}_rms"] < 3e-3
    assert abs(mid["theta_amplitude_ratio"] - 1.0) > 0.05  # the wrong knife edge shows
    assert info["U_s"] == pytest.approx(run.U_s, rel=1e-3)


@pytest.mark.parametrize("fin_position", [0.5, 0.7])
def test_frame_mapping_with_the_cfd_kinematics(fin_position):
    """Model orbit through the CFD's own geometry: zero-AOA point, thrust and moment.

    The CFD frame is the model's turned by 180 degrees: theta and phi keep their
    sign, the far field moves at +U past the anchor, and the fin-normal load
    F_n n2 with n2 = (-sin psi, cos psi) is the model's lambda. Then the CFD's
    zero angle-of-attack point is the model's knife edge, the thrust of the
    normal load, F_n sin(psi) = -(F_n n2)_x, balances m1 vdot + D, and its
    moment about the anchor is J1 thetaddot of the model.
    """
    from nhswim.cfd import FinMotion, RotationState, SlotCarGeometry, zero_aoa_location

    p = Params.cfd_matched(drag=DRAG)
    model = SlotCarModel(p, fin_position=fin_position)
    orbit = periodic_orbit(model, floquet=None)
    geo = SlotCarGeometry()
    d = fin_position * geo.L2
    h = 1e-5
    for t in np.linspace(0.0, 1.0, 7, endpoint=False):
        ev = orbit.evaluate([t]).iloc[0]
        v, th, lam = float(ev["v"]), float(ev["theta"]), float(ev["lambda"])
        thd = float(model.g(v, th, t))
        rot = RotationState(theta=th, omega=thd, speed=v)
        k = FinMotion(geo, rot, p.a, p.period).kinematics(t)
        assert zero_aoa_location(k, v) == pytest.approx(d, rel=1e-9)
        psi = k.theta
        n2 = np.array([-math.sin(psi), math.cos(psi)])
        force = lam * n2  # the CFD's normal load on the fin
        vdot = float(model.f(v, th, t))
        assert -force[0] == pytest.approx(
            p.m1 * vdot + float(drag_force_numpy(np.array(v), p.drag)), rel=1e-9, abs=1e-12
        )
        x, y = k.to_grid(np.array([d]), np.array([0.0]))
        moment = float(x[0]) * force[1] - float(y[0]) * force[0]
        # thetaddot along the orbit by a central difference of g
        fp_, gp = vdot, thd
        thdd = (
            float(model.g(v + h * fp_, th + h * gp, t + h))
            - float(model.g(v - h * fp_, th - h * gp, t - h))
        ) / (2 * h)
        assert moment == pytest.approx(p.J1 * thdd, rel=1e-6, abs=1e-10)


def test_first_harmonic_and_metrics_on_analytic_curves():
    s = np.arange(64) / 64
    assert first_harmonic(np.cos(2 * np.pi * s), s) == pytest.approx(1.0)
    assert first_harmonic(np.sin(2 * np.pi * s), s) == pytest.approx(-1j)
    cfd = np.cos(2 * np.pi * s)
    model = 0.8 * np.cos(2 * np.pi * (s + 0.1))  # leads by a tenth of a period
    m = waveform_metrics(model, cfd, s)
    assert m["amplitude_ratio"] == pytest.approx(0.8)
    assert m["phase_difference"] == pytest.approx(0.2 * np.pi)
    # |0.8 e^{i 0.2 pi} - 1| / sqrt(2) over the amplitude 1
    assert m["rms"] == pytest.approx(abs(0.8 * np.exp(0.2j * np.pi) - 1) / np.sqrt(2))
    with pytest.raises(ValueError, match="amplitude"):
        waveform_metrics(model, np.zeros_like(s), s)


def test_bad_run_folders(tmp_path, synthetic):
    with pytest.raises(ValueError, match="does not exist"):
        read_run(tmp_path / "nope")
    with pytest.raises(ValueError, match="no config.json"):
        read_run(tmp_path)
    (tmp_path / "config.json").write_text(json.dumps({"case": "cylinder"}))
    with pytest.raises(ValueError, match="no Table 2 case"):
        read_run(tmp_path)
    (tmp_path / "config.json").write_text(json.dumps({"case": "case4_t10_a02_re3"}))
    with pytest.raises(ValueError, match="no complete period"):
        read_run(tmp_path)
    pd.DataFrame({"t": [0.0, 0.01], "U": [0.2, 0.2], "fx": [0.0, 0.0]}).to_csv(
        tmp_path / "series.csv", index=False
    )
    with pytest.raises(ValueError, match="no complete period"):
        read_run(tmp_path)
    folder, _ = synthetic
    (tmp_path / "swim.json").write_bytes((folder / "swim.json").read_bytes())
    pd.read_csv(folder / "phase.csv").drop(columns="F_n").to_csv(
        tmp_path / "phase.csv", index=False
    )
    with pytest.raises(ValueError, match="F_n"):
        read_run(tmp_path)
    with pytest.raises(ValueError, match="speed"):
        compare_run(folder, speed="fast")
    with pytest.raises(ValueError, match="fin_position"):
        compare_run(folder, fin_position="somewhere")


def test_cli(synthetic, tmp_path, capsys):
    folder, _ = synthetic
    assert main(["validate", str(folder), "--json"]) == 0
    doc = json.loads(capsys.readouterr().out)
    rows = doc["rows"]
    assert doc["units"]["rows[].U_s_cfd"] == "L/T" and doc["units"]["rows[].theta_rms"].startswith(
        "1"
    )
    assert len(rows) == 1 and rows[0]["case"] == "case4_t10_a02_re3"
    assert rows[0]["theta_amplitude_ratio"] == pytest.approx(1.0, abs=1e-8)
    assert main(["validate", str(folder), str(tmp_path)]) == 2
    err = capsys.readouterr().err
    assert err.count("\n") == 1 and "no config.json" in err
