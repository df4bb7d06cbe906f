"""AL201 uncontrollable-table: rank < 3."""

from __future__ import annotations

from tests.rules.mixing import QUAD_X, codes, findings


def test_all_zero_yaw_is_named() -> None:
    found = findings([QUAD_X[0], QUAD_X[1], [0, 0, 0, 0], QUAD_X[3]])
    assert codes(found) == ["AL201"]
    assert "YAW_COEF is all zero" in found[0].message and "rank 2 < 3" in found[0].message


def test_dependent_columns() -> None:
    found = [f for f in findings([QUAD_X[0], QUAD_X[0], QUAD_X[2], QUAD_X[3]]) if f.code == "AL201"]
    assert len(found) == 1 and "linearly dependent" in found[0].message


def test_an_axis_driven_outside_the_mixer_is_not_judged() -> None:
    laws = '    <set servo="TAIL" value="@YAW"/>\n'
    assert codes(findings([QUAD_X[0], QUAD_X[1], [0, 0, 0, 0], QUAD_X[3]], laws=laws)) == []


def test_a_full_table_passes() -> None:
    assert codes(findings(QUAD_X)) == []
