"""Table 2 registry: names, viscosities derived from the table."""

from __future__ import annotations

import math

import pytest

from nhswim.cfd.slotcar.cases import (
    SLOTCAR_CASES,
    TABLE2,
    group_viscosity,
    parse_case_name,
    slotcar_case,
)


def test_every_row_is_a_case_and_names_parse():
    assert len(SLOTCAR_CASES) == 12  # 14 rows, case 2's baseline at three resolutions
    assert parse_case_name("case4_t10_a015_re3") == (4, 1.0, 0.15, 3)
    assert parse_case_name("case4_t05_a02_re3") == (4, 0.5, 0.2, 3)
    for bad in ("case5_t10_a02_re3", "case4_t1_a02_re3", "case4"):
        with pytest.raises(ValueError, match="pattern"):
            parse_case_name(bad)
    with pytest.raises(ValueError, match="is not one of"):
        slotcar_case("case9")


def test_group_viscosity_reproduces_each_rows_reynolds_and_strouhal():
    # with nu per group and the fixed A_m = L2 sin(0.2), every re3 row's printed St and
    # Re_L agree with U_s = Re_L nu to within the table's rounding and its ~3 % spread
    nu3 = group_viscosity(3)
    for r in TABLE2:
        case = slotcar_case(r.name)
        u_s = r.re_L * case["nu"]
        st = r.frequency * 2 * 0.333 * math.sin(0.2) / u_s
        tol = 0.05 if r.group == 3 else 1e-12  # groups 1, 2 have one row each
        assert st == pytest.approx(r.st, rel=tol), r
    assert 2.4e-5 < nu3 < 2.7e-5
    assert group_viscosity(1) > group_viscosity(2) > nu3


def test_aliases_and_fin_configs():
    c = slotcar_case("case2")
    assert c["name"] == "case2_t10_a02_re3"
    assert (c["fin_length"], c["fin_leading_edge"]) == (0.5, 0.12)
    assert [p["resolution"] for p in c["paper"]] == ["R1", "R2", "R3"]
    assert slotcar_case("case1")["fin_length"] == 1.0
