"""The ``nhswim simulate`` command line."""

import json
import math

import pandas as pd
import pytest

from nhswim.cli import main


def test_simulate_json_summary(capsys):
    assert main(["simulate", "--periods", "120", "--drag", "3", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["steady"] is True and out["model"] == "full"
    assert out["params"]["drag"] == 3.0
    assert 0.2 < out["U_s"] < 0.4


def test_simulate_writes_csv_plot_and_folder(tmp_path, capsys):
    csv, png, folder = tmp_path / "run.csv", tmp_path / "run.png", tmp_path / "out"
    rc = main(
        [
            "simulate",
            "--periods",
            "8",
            "--model",
            "cubic",
            "--a",
            "0.1",
            "--out",
            str(csv),
            "--plot",
            str(png),
            "--out-dir",
            str(folder),
        ]
    )
    assert rc == 0
    text = capsys.readouterr().out
    assert "NOT steady" in text  # 8 strokes from rest are not enough, and it says so
    df = pd.read_csv(csv)
    assert list(df.columns) == ["t", "x", "v", "theta", "phi", "phidot", "lambda", "thrust"]
    assert len(df) == 8 * 64 + 1
    assert png.stat().st_size > 10_000
    summary = json.loads((folder / "summary.json").read_text())
    assert summary["U_s"] is None and summary["model"] == "cubic"
    assert summary["params"]["a"] == 0.1 and summary["periods"] == 8
    # the run starts from rest at x = 0 and ends after 8 periods 2 pi / omega
    omega = summary["params"]["omega"]
    assert (df["t"].iloc[0], df["x"].iloc[0], df["v"].iloc[0]) == (0.0, 0.0, 0.0)
    assert df["t"].iloc[-1] == pytest.approx(8 * 2 * math.pi / omega, rel=1e-14)
    # the folder holds the same samples as --out and a real plot
    pd.testing.assert_frame_equal(pd.read_csv(folder / "simulation.csv"), df)
    assert (folder / "overview.png").read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert (folder / "overview.png").stat().st_size > 10_000


@pytest.mark.parametrize(
    "argv, text",
    [
        (
            ["simulate", "--a", "5"],
            "argument --a: 5 is out of range: must be a number in [0, 3.14159)",
        ),
        (["simulate", "--m1", "-1"], "argument --m1: -1 is out of range"),
        (["simulate", "--periods", "0"], "argument --periods: 0 is out of range"),
        (["simulate", "--periods", "x"], "argument --periods: 'x' is not an integer"),
        (["simulate", "--model", "quartic"], "invalid choice"),
        (["simulate", "--bogus"], "unrecognized arguments"),
    ],
)
def test_bad_options_exit_2_with_one_line(argv, text, capsys):
    with pytest.raises(SystemExit) as info:
        rc = main(argv)
        raise SystemExit(rc)
    assert info.value.code == 2
    err = capsys.readouterr().err.strip()
    assert text in err
    assert len(err.splitlines()) == 1, err
    assert "Traceback" not in err


def test_help_explains_every_parameter(capsys):
    with pytest.raises(SystemExit):
        main(["simulate", "--help"])
    out = capsys.readouterr().out
    for name in ("--m1", "--J1", "--l1", "--m2", "--J2", "--l2", "--a", "--omega", "--drag"):
        assert name in out
    assert "kg m^2" in out and "rad/s" in out


def test_periodic_json(capsys):
    assert main(["periodic", "--drag", "3", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["stable"] is True and out["status"] == "converged"
    assert out["periodicity_error"] < 1e-8
    assert 0.2 < out["U_s"] < 0.4


def test_sweep_writes_csv_and_rejects_bad_ranges(tmp_path, capsys):
    out = tmp_path / "map.csv"
    assert (
        main(
            [
                "sweep",
                "--a-range",
                "0.1",
                "0.2",
                "2",
                "--omega-range",
                "5",
                "6",
                "2",
                "--out",
                str(out),
                "--quiet",
            ]
        )
        == 0
    )
    df = pd.read_csv(out)
    assert len(df) == 4 and list(df.columns[:3]) == ["a", "omega", "U_s"]
    assert "4 points written" in capsys.readouterr().out
    with pytest.raises(SystemExit, match="2"):
        main(["sweep", "--omega-range", "5", "6", "0"])
    assert "--omega-range: N 0 is out of range" in capsys.readouterr().err
    assert main(["sweep", "--out", str(tmp_path / "map.xlsx")]) == 2


def test_calibrate(capsys):
    assert main(["calibrate", "--target-speed", "0.5", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["relative_error"] < 1e-8 and out["drag"] > 1.0
    assert main(["calibrate", "--target-speed", "100", "--drag-range", "0.1", "10"]) == 2
    err = capsys.readouterr().err.strip()
    assert "out of range" in err and len(err.splitlines()) == 1


def test_hb_json(capsys):
    assert main(["hb", "--model", "cubic", "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["model"] == "cubic" and out["harmonics"] == 1 and out["hold_speed"] is True
    assert out["U_s"] == pytest.approx(0.5672, rel=1e-3)
    with pytest.raises(SystemExit, match="2"):
        main(["hb", "--harmonics", "0"])
    assert "--harmonics: 0 is out of range" in capsys.readouterr().err
