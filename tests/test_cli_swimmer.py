"""``--swimmer NAME|FILE`` on the command line, and swimmer files."""

import json

import pytest

from nhswim.cli import main
from nhswim.model import load_swimmer, parse_swimmer
from nhswim.model._swimmer_file import BUILTIN_SWIMMERS

THREE_LINK = """
name = "mine"
head = "slot"
omega = 6.283185307179586

[[links]]
name = "head"
length = 0.667
mass = 5.0
inertia = 1.25

[[links]]
length = 0.1665

[[links]]
length = 0.1665

[[joints]]
amplitude = 0.2

[[joints]]
amplitude = 0.2
phase = -0.5

[[fins]]
link = 2

[[drags]]
coefficient = 1.0
direction = "x"
"""


def _json(capsys, argv):
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def test_periodic_swimmer_slotcar_is_todays_default(capsys):
    ref = _json(capsys, ["periodic", "--json"])
    out = _json(capsys, ["periodic", "--swimmer", "slotcar", "--json"])
    assert out["U_s"] == pytest.approx(ref["U_s"], rel=1e-11)
    assert out["mean_thrust"] == pytest.approx(ref["mean_thrust"], rel=1e-10)
    assert out["turning_per_stroke"] == 0.0
    a = _json(capsys, ["periodic", "--a", "0.3", "--model", "cubic", "--json"])
    b = _json(
        capsys, ["periodic", "--swimmer", "slotcar", "--a", "0.3", "--model", "cubic", "--json"]
    )
    assert b["U_s"] == pytest.approx(a["U_s"], rel=1e-10)


def test_swimmer_file_equals_the_builtin_three_link(tmp_path, capsys):
    path = tmp_path / "mine.toml"
    path.write_text(THREE_LINK)
    spec = load_swimmer(path)
    assert spec.replace(name="three-link") == BUILTIN_SWIMMERS["three-link"]()
    a = _json(capsys, ["periodic", "--swimmer", str(path), "--json"])
    b = _json(capsys, ["periodic", "--swimmer", "three-link", "--json"])
    assert a["mean_speed"] == b["mean_speed"]
    for key in ("froude_efficiency", "cost_of_transport", "mean_input_power", "max_fin_force"):
        assert key in a


def test_simulate_sleigh_and_sweep_three_link(capsys):
    out = _json(
        capsys,
        ["simulate", "--swimmer", "sleigh", "--periods", "3", "--initial", "y_dot=0.45", "--json"],
    )
    assert out["head"] == "free" and out["turning_per_stroke"] > 0.1
    doc = _json(
        capsys,
        [
            "sweep",
            "--swimmer",
            "three-link",
            "--a-range",
            "0.2",
            "0.2",
            "1",
            "--omega-range",
            "6",
            "7",
            "2",
            "--json",
        ],
    )
    rows = doc["rows"]
    assert doc["units"]["rows[].mean_speed"] == "m/s" and doc["settings"]["solver"] == "ipopt"
    assert len(rows) == 2 and rows[1]["mean_speed"] > rows[0]["mean_speed"] > 0


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (("amplitude = 0.2\n\n[[joints]]", "amplitude = 9.0\n\n[[joints]]"), "joints[0].amplitude"),
        (("length = 0.667", "lenght = 0.667"), "links[0].lenght: unknown key"),
        (("link = 2", "link = 5"), "fins[0].link"),
        (('direction = "x"', 'direction = "z"'), "drags[0].direction"),
        (("omega = 6.283185307179586", "omega = -1"), "omega"),
        (("mass = 5.0", 'mass = "heavy"'), "links[0].mass"),
    ],
)
def test_malformed_swimmer_file_names_the_field(tmp_path, capsys, edit, message):
    text = THREE_LINK.replace(*edit, 1)
    assert text != THREE_LINK
    with pytest.raises(ValueError, match=message.replace("[", r"\[").replace("]", r"\]")):
        parse_swimmer(text)
    path = tmp_path / "bad.toml"
    path.write_text(text)
    assert main(["periodic", "--swimmer", str(path)]) == 2
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and message.split(":")[0] in err


def test_swimmer_usage_errors(capsys):
    assert main(["periodic", "--swimmer", "no-such-swimmer"]) == 2
    assert "neither a built-in" in capsys.readouterr().err
    assert main(["periodic", "--swimmer", "three-link", "--m1", "2"]) == 2
    assert "--m1" in capsys.readouterr().err
    assert main(["periodic", "--swimmer", "sleigh"]) == 2
    assert "no driven joint" in capsys.readouterr().err


def test_periodic_out_writes_256_regular_samples_for_a_swimmer_too(tmp_path, capsys):
    import numpy as np
    import pandas as pd

    from nhswim import Params, SlotCarModel, periodic_orbit

    path = tmp_path / "orbit.csv"
    assert main(["periodic", "--swimmer", "slotcar", "--out", str(path)]) == 0
    capsys.readouterr()
    frame = pd.read_csv(path)
    T = 2 * np.pi / Params.table1().omega
    assert len(frame) == 256 and np.allclose(np.diff(frame["t"]), T / 256, rtol=1e-12)
    # the slot car as a chain: its forward speed is the slot car's on the same mesh
    ref = periodic_orbit(SlotCarModel(Params.table1()), elements=40).evaluate(frame["t"])
    assert np.allclose(frame["x_dot"], ref["v"], rtol=0, atol=1e-9)


def _variant(text: str, old: str, new: str) -> str:
    assert old in text
    return text.replace(old, new, 1)


@pytest.mark.parametrize(
    "text, key",
    [
        (_variant(THREE_LINK, "link = 2", "link = inf"), "fins[0].link = inf"),
        (_variant(THREE_LINK, "link = 2", "link = nan"), "fins[0].link = nan"),
        (_variant(THREE_LINK, "link = 2", "link = 1.5"), "fins[0].link = 1.5"),
        (_variant(THREE_LINK, 'direction = "x"', 'direction = "x"\nlink = inf'), "drags[0].link"),
        (
            _variant(THREE_LINK, 'head = "slot"', 'head = "slot"\ndependent = ["bogus"]'),
            "dependent = ['bogus']: give distinct free coordinates",
        ),
        (
            _variant(
                _variant(THREE_LINK, 'head = "slot"', 'head = "free"'),
                "mass = 5.0\ninertia = 1.25\n",
                "",
            ),
            "links: a free swimmer needs a mass or an inertia",
        ),
    ],
)
def test_a_file_that_is_no_swimmer_is_refused_in_one_line(tmp_path, capsys, text, key):
    path = tmp_path / "bad.toml"
    path.write_text(text)
    assert main(["periodic", "--swimmer", str(path)]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and key in err[0] and "Traceback" not in err[0], err
    with pytest.raises(ValueError, match=key.replace("[", r"\[").replace("]", r"\]")):
        parse_swimmer(text)


def test_a_file_of_many_links_needs_allow_large(tmp_path, capsys):
    n = 40
    text = 'head = "slot"\n' + "".join(
        "[[links]]\nlength = 0.1\nmass = 0.1\ninertia = 0.001\n" for _ in range(n)
    )
    text += "".join("[[joints]]\namplitude = 0.1\n" for _ in range(n - 1))
    text += f"[[fins]]\nlink = {n - 1}\n"
    path = tmp_path / "long.toml"
    path.write_text(text)
    assert main(["periodic", "--swimmer", str(path)]) == 2
    err = capsys.readouterr().err
    assert "40 links are above the bound of 32" in err and "--allow-large" in err
    assert len(parse_swimmer(text, allow_large=True).links) == n  # parsed, not derived


def test_a_file_named_like_a_builtin_is_not_silently_shadowed(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    (tmp_path / "sleigh").write_text(THREE_LINK)
    with pytest.warns(UserWarning, match=r"the built-in 'sleigh' is used.*\./sleigh"):
        spec = load_swimmer("sleigh")
    assert spec == BUILTIN_SWIMMERS["sleigh"]()
    assert load_swimmer("./sleigh").name == "mine"
    assert main(["simulate", "--swimmer", "sleigh", "--periods", "2"]) == 0
    err = capsys.readouterr().err.strip().splitlines()
    assert err == [
        "nhswim: warning: swimmer 'sleigh': the built-in 'sleigh' is used, not the file "
        "'sleigh' in this folder; write ./sleigh for the file"
    ]


def test_calibrate_a_swimmer_file(tmp_path, capsys):
    """``calibrate --swimmer FILE``: the drag found is the library's, and the
    file's chain swims at the target with it (1e-8)."""
    from nhswim import calibrate_drag
    from nhswim.model import ChainModel
    from nhswim.steady import chain_orbit

    path = tmp_path / "mine.toml"
    path.write_text(THREE_LINK)
    doc = _json(capsys, ["calibrate", "--swimmer", str(path), "--target-speed", "0.9", "--json"])
    out = doc["outputs"] if "outputs" in doc else doc
    cal = calibrate_drag(ChainModel(load_swimmer(str(path))), 0.9)
    assert out["drag"] == pytest.approx(cal.drag, rel=1e-12)
    assert abs(chain_orbit(ChainModel(cal.params)).mean_speed / 0.9 - 1) < 1e-8


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--swimmer", "sleigh", "--target-speed", "0.5"], "no driven joint"),
        (["--swimmer", "nosuch.toml", "--target-speed", "0.5"], "neither a built-in"),
        (["--swimmer", "three-link", "--target-speed", "0.9", "--m1", "3"], "--m1: not an option"),
        (
            ["--swimmer", "three-link", "--target-speed", "50", "--drag-range", "0.5", "2"],
            "target_speed = 50 m/s is out of range",
        ),
    ],
)
def test_calibrate_swimmer_bad_input_is_one_line_exit_2(capsys, argv, message):
    assert main(["calibrate", *argv]) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1


def test_hb_swimmer_json_is_the_library_balance(tmp_path, capsys):
    """``hb --swimmer``: the described document of the chain's balance, from a file too."""
    from nhswim import harmonic_balance
    from nhswim.model import ChainModel

    path = tmp_path / "mine.toml"
    path.write_text(THREE_LINK)
    doc = _json(capsys, ["hb", "--swimmer", str(path), "--harmonics", "4", "--json"])
    lib = harmonic_balance(ChainModel(load_swimmer("three-link")), 4)
    assert doc["mean_speed"] == pytest.approx(lib.mean_speed, abs=1e-15)
    assert doc["harmonics"] == 4 and doc["samples"] == 64 and doc["status"] == "converged"
    assert doc["units"]["mean_speed"] == "m/s" and doc["settings"]["swimmer"] == str(path)
    assert doc["parameters"]["gait"]["a1"] == 0.2 and "provenance" in doc
    # the slot car as a chain: the slot car's own balance with the speed free (1e-14 m/s)
    slot = _json(capsys, ["hb", "--harmonics", "2", "--free-speed", "--json"])
    chain = _json(capsys, ["hb", "--swimmer", "slotcar", "--harmonics", "2", "--json"])
    assert chain["U_s"] == pytest.approx(slot["U_s"], abs=1e-14)
    assert main(["hb", "--swimmer", "three-link", "--a", "0.25"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("nhswim hb: swimmer three-link (slot head, full), H = 1")


@pytest.mark.parametrize(
    "argv, message",
    [
        (["--swimmer", "sleigh"], "no driven joint"),
        (["--swimmer", "nosuch.toml"], "neither a built-in"),
        (["--swimmer", "three-link", "--m1", "3"], "--m1: not an option"),
        (["--swimmer", "three-link", "--harmonics", "40"], "add --allow-large"),
    ],
)
def test_hb_swimmer_bad_input_is_one_line_exit_2(capsys, argv, message):
    assert main(["hb", *argv]) == 2
    err = capsys.readouterr().err
    assert message in err and len(err.strip().splitlines()) == 1
