"""The steady speed bracketed by a run from below and one from above (``bracket_speed``)."""

from __future__ import annotations

import math

import pytest

from nhswim.cfd.runs import bracket as br
from nhswim.cfd.runs.bracket import bracket_speed


def _relaxing(limit: float, monkeypatch, calls: list):
    """Runs replaced by exact relaxations towards ``limit``, one per side."""

    def advance(case, folder, t_end, speed, warm, options):
        calls.append((folder.rsplit("/", 1)[-1], t_end, speed))
        n = round(t_end)  # T = 1 for the baseline rows
        # from below: a fast and a slow approach (a pause, then a drift), as seen in runs
        if speed < limit:
            u = limit - 0.02 * 0.5**n - 0.01 * 0.97**n
        else:
            u = limit + 0.03 * 0.9**n
        return {"t": t_end, "U_s": u, "U_s_limit": None}

    monkeypatch.setattr(br, "_advance", advance)


def test_the_bracket_closes_on_the_limit_and_bounds_its_distance(tmp_path, monkeypatch):
    calls: list = []
    _relaxing(0.2, monkeypatch, calls)
    b = bracket_speed("case4", tmp_path, below=0.15, above=0.25, tol=5e-3, chunk=5)
    # closed at the first multiple of 5 periods whose gap is within 0.5 %
    gaps = {
        n: abs((0.2 + 0.03 * 0.9**n) - (0.2 - 0.02 * 0.5**n - 0.01 * 0.97**n)) / 0.2
        for n in range(5, 400, 5)
    }
    first = min(n for n, g in gaps.items() if g <= 5e-3 * (1 + 1e-3))
    assert b["closed"] and not b["crossed"] and b["periods"] == first
    assert abs(b["U_s"] - 0.2) <= b["bound"] * 0.2 * (1 + 1e-9)  # the limit is within the bound
    assert [h["periods"] for h in b["history"]] == list(range(5, first + 1, 5))
    assert {c[0] for c in calls} == {"below", "above"} and calls[0][2] == 0.15


def test_an_open_bracket_says_so_and_a_crossing_is_reported(tmp_path, monkeypatch):
    calls: list = []
    _relaxing(0.2, monkeypatch, calls)
    b = bracket_speed("case4", tmp_path, below=0.15, above=0.25, tol=1e-4, chunk=2, max_periods=6)
    assert not b["closed"] and b["periods"] == 6 and b["bound"] > 1e-4

    def crossing(case, folder, t_end, speed, warm, options):
        return {"t": t_end, "U_s": 0.21 if speed < 0.2 else 0.2095, "U_s_limit": None}

    monkeypatch.setattr(br, "_advance", crossing)
    b = bracket_speed("case4", tmp_path / "x", below=0.15, above=0.25, tol=5e-3, chunk=1)
    assert b["closed"] and b["crossed"] and b["periods"] == 1


def test_two_real_runs_start_on_either_side_and_a_stopped_bracket_goes_on(tmp_path):
    opts = {"resolution": "C0", "chunk": 1}
    b = bracket_speed("case4", tmp_path, below=0.1, above=0.4, max_periods=1, **opts)
    lo, hi = b["history"][0]["U_below"], b["history"][0]["U_above"]
    assert lo < hi and not b["closed"]
    assert b["bound"] == pytest.approx((hi - lo) / (hi + lo), rel=1e-12)
    # called again with more periods it continues both folders from period 1
    b2 = bracket_speed("case4", tmp_path, below=0.1, above=0.4, max_periods=2, **opts)
    assert [h["periods"] for h in b2["history"]] == [2] and b2["periods"] == 2
    assert not math.isclose(b2["history"][0]["U_below"], lo)


@pytest.mark.parametrize(
    ("kwargs", "field"),
    [
        ({"below": 0.3, "above": 0.2}, "less than"),
        ({"below": 0.0, "above": 0.2}, "below"),
        ({"below": 0.1, "above": 0.2, "tol": 0.0}, "tol"),
        ({"below": 0.1, "above": 0.2, "chunk": 0}, "chunk"),
        ({"below": 0.1, "above": 0.2, "chunk": 5, "max_periods": 2}, "max_periods"),
        ({"below": 0.1, "above": 0.2, "initial_speed": 0.3}, "initial_speed"),
    ],
)
def test_bad_input_is_refused_by_name(tmp_path, kwargs, field):
    with pytest.raises(ValueError, match=field):
        bracket_speed("case4", tmp_path / "b", **kwargs)
    assert not (tmp_path / "b").exists()


def test_a_root_that_cannot_be_created_is_refused_by_name(tmp_path):
    blocker = tmp_path / "file"
    blocker.write_text("")
    with pytest.raises(ValueError, match="root = .* cannot be created"):
        bracket_speed("case4", blocker / "b", below=0.1, above=0.2, resolution="C0")


def test_the_command_line_runs_a_bracket_and_refuses_bad_input(tmp_path, capsys):
    import json

    from nhswim.cli import main

    root = str(tmp_path / "b")
    argv = ["cfd", "bracket", "case4", root, "--below", "0.1", "--above", "0.4"]
    small = ["--chunk", "1", "--max-periods", "1", "--resolution", "C0", "--no-progress"]
    assert main([*argv, *small, "--json"]) == 0
    out = json.loads(capsys.readouterr().out)
    assert out["periods"] == 1 and out["closed"] is False and len(out["history"]) == 1
    assert out["history"][0]["U_below"] < out["history"][0]["U_above"]
    for bad in (["--below", "0.5"], ["--tol", "0"], ["--jobs", "3"]):
        try:
            code = main([*argv, *small, *bad])
        except SystemExit as exc:  # argparse's own refusals
            code = exc.code
        err = capsys.readouterr().err
        assert code == 2 and len(err.strip().splitlines()) == 1 and "Traceback" not in err
