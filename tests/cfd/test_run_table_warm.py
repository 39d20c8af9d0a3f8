"""A run table whose rows start from their neighbours (``run_table(warm_from=...)``)."""

from __future__ import annotations

import json
from concurrent.futures import ThreadPoolExecutor

import pytest

from nhswim.cfd.runs.run import read_series, run_status
from nhswim.cfd.runs.table import TABLE2_WARM_FROM, run_table, scaled_speeds
from nhswim.cfd.slotcar.cases import SLOTCAR_CASES

OPTS = {"resolution": "C0", "max_periods": 1}
BASE, A03 = "case4_t10_a02_re3", "case4_t10_a03_re3"


def test_every_table2_row_has_a_chain_of_neighbours_back_to_case2():
    for case in SLOTCAR_CASES:
        seen, c = [case], case
        while c in TABLE2_WARM_FROM:
            c = TABLE2_WARM_FROM[c]
            assert c not in seen and c in SLOTCAR_CASES
            seen.append(c)
        assert c == "case2_t10_a02_re3"


def test_a_row_starts_from_its_source_once_that_has_ended(tmp_path):
    rule = scaled_speeds({BASE: 0.2, A03: 0.3})
    # the dependent first: the table must still run the source before it
    ser = run_table(
        [A03, "case4"], tmp_path / "ser", warm_from={A03: BASE}, warm_speed=rule, **OPTS
    )
    assert [r["case"] for r in ser] == [A03, BASE]
    assert all(r["state"] == "finished" for r in ser)
    cfg = json.loads((tmp_path / "ser" / A03 / "config.json").read_text())
    src = run_status(tmp_path / "ser" / BASE)["swim"]
    assert cfg["warm_start"]["folder"] == str((tmp_path / "ser" / BASE).resolve())
    u = src["U_s_limit"] if src.get("U_s_limit") is not None else src["U_s"]
    assert cfg["warm_start"]["U_start"] == pytest.approx(1.5 * u, rel=1e-12)
    # on two threads: the same runs, bit for bit
    with ThreadPoolExecutor(2) as ex:
        par = run_table(
            [A03, "case4"],
            tmp_path / "par",
            executor=ex,
            warm_from={A03: BASE},
            warm_speed=rule,
            **OPTS,
        )
    assert [r["case"] for r in par] == [A03, BASE]
    for c in (A03, BASE):
        assert read_series(tmp_path / "par" / c).equals(read_series(tmp_path / "ser" / c))
    # a source already ended under the root serves a later table
    run_table(["case4_t10_a04_re3"], tmp_path / "ser", warm_from={"case4_t10_a04_re3": A03}, **OPTS)
    cfg = json.loads((tmp_path / "ser" / "case4_t10_a04_re3" / "config.json").read_text())
    assert cfg["warm_start"]["case"] == A03


def test_cycles_and_missing_sources_are_refused_before_anything_runs(tmp_path):
    with pytest.raises(ValueError, match="cycle"):
        run_table([BASE, A03], tmp_path / "a", warm_from={BASE: A03, A03: BASE}, **OPTS)
    with pytest.raises(ValueError, match="has not ended"):
        run_table([A03], tmp_path / "a", warm_from={A03: BASE}, **OPTS)
    with pytest.raises(ValueError, match="itself"):
        run_table([A03], tmp_path / "a", warm_from={A03: A03}, **OPTS)
    assert not (tmp_path / "a").exists()
    with pytest.raises(ValueError, match="estimates"):
        scaled_speeds({BASE: 0.0})
