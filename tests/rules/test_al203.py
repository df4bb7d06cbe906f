"""AL203 inconsistent-yaw: no layout of identical rotors gives the table."""

from __future__ import annotations

from dataclasses import replace

import pytest

from airlint.findings import Finding, Severity
from airlint.math import mixmath as mm
from airlint.math.geometry import COAXIAL_LAYOUTS
from airlint.rules.linting import lint_bytes
from tests.conftest import FIXTURES
from tests.rules.mixing import QUAD_X, airframe, codes, findings

X8 = COAXIAL_LAYOUTS["X8"]


def findings_of(fixture: str) -> list[Finding]:
    """Every finding on a fixture (no layout declared)."""
    return lint_bytes((FIXTURES / fixture).read_bytes(), fixture).findings


def test_hand_tuned_yaw() -> None:
    data = (FIXTURES / "AL203_inconsistent_yaw_fail.xml").read_bytes()
    found = [f for f in lint_bytes(data, "x.xml").findings if f.code == "AL203"]
    assert len(found) == 1


def test_uniform_yaw_passes() -> None:
    assert codes(findings(QUAD_X)) == []


def test_the_entries_at_fault_are_named_on_their_array() -> None:
    # a quadshot-style "transpose" table: roll halved on the back pair, yaw uniform
    columns = [[256, -256, -128, 128], [-256, -256, 256, 256], [256, -256, 256, -256], [256] * 4]
    data = airframe(columns)
    found = [f for f in lint_bytes(data, "t.xml").findings if f.code == "AL203"]
    assert len(found) == 1
    roll_line = next(n for n, line in enumerate(data.splitlines(), 1) if b"ROLL_COEF" in line)
    assert found[0].line == roll_line
    assert "ROLL_COEF [0] +64, [1] -64, [2] +64, [3] -64" in found[0].message
    assert "YAW_COEF" not in found[0].message


def test_yaw_left_to_a_subset_of_rotors_is_not_a_fault() -> None:
    # twelve rotors in two rows; the outer pair of each row takes no yaw, the rest balance it
    roll = [95, 61, 26, -26, -61, -95, -95, -61, -26, 26, 61, 95]
    pitch = [252] * 6 + [-252] * 6
    yaw = [0, -256, 256, -256, 256, 0, 0, -256, 256, -256, 256, 0]
    assert codes(findings([roll, pitch, yaw, [256] * 12])) == []


def test_coaxial_thrust_factors_are_reported_once_at_info() -> None:
    # an X8 whose lower rotors give 0.8 of the thrust, from `airlint mix` (4dof), no sidecar
    found = findings_of("AL203_coaxial_x8_4dof_info.xml")
    assert [(f.code, f.severity) for f in found] == [("AL203", Severity.INFO)]
    assert found[0].message.startswith(
        "motors 4-7 give 0.80 of their coaxial partners' thrust (motors 0-3): "
    )
    assert "declare `thrust = 0.80` for them in AL203_coaxial_x8_4dof_info.geometry.toml" in (
        found[0].message
    )
    assert "uniform THRUST_COEF" not in found[0].message


def test_coaxial_thrust_factors_from_a_uniform_thrust_column() -> None:
    # a Y6 whose lower rotors give 0.75 of the thrust, from `airlint mix --model 3dof`
    found = findings_of("AL203_coaxial_y6_3dof_info.xml")
    assert [(f.code, f.severity) for f in found] == [("AL203", Severity.INFO)]
    message = found[0].message
    assert message.startswith("motors 3-5 give 0.75 of their coaxial partners' thrust (motors 0-2)")
    assert "with a uniform THRUST_COEF, read so that each pair shares one position" in message


@pytest.mark.parametrize("model", ["4dof", "3dof"])
def test_coaxial_pairs_with_different_factors_are_grouped(model: str) -> None:
    factors = [1, 1, 1, 1, 0.8, 0.8, 0.75, 0.75]
    g = replace(X8, rotors=tuple(replace(r, thrust=t) for r, t in zip(X8.rotors, factors)))
    found = lint_bytes(airframe(mm.table_for(g, "paparazzi", 256, model).columns), "x8.xml")
    assert [(f.code, f.severity) for f in found.findings] == [("AL203", Severity.INFO)]
    assert found.findings[0].message.startswith(
        "motors 4, 5 give 0.80 of their coaxial partners' thrust (motors 0, 1); "
        "motors 6, 7 give 0.75 of their coaxial partners' thrust (motors 2, 3): "
    )
    assert "declare their `thrust` factors in x8.geometry.toml" in found.findings[0].message


def test_one_weaker_rotor() -> None:
    factors = [1, 1, 1, 1, 0.8, 1, 1, 1]
    g = replace(X8, rotors=tuple(replace(r, thrust=t) for r, t in zip(X8.rotors, factors)))
    found = lint_bytes(airframe(mm.table_for(g, "paparazzi", 256, "4dof").columns), "x8.xml")
    assert [f.message.split(":")[0] for f in found.findings] == [
        "motor 4 gives 0.80 of its coaxial partner's thrust (motor 0)"
    ]
    assert "`thrust = 0.80` for it in" in found.findings[0].message


def test_a_typo_in_a_coaxial_weighted_table_is_one_warning() -> None:
    # the X8 with weaker lower rotors, YAW_COEF[5] of the wrong sign: no coaxial factors explain
    # it, and its yaw column does not sum to zero, which AL202 reports, naming the column; AL203
    # and AL207 do not also say that no layout gives the table
    found = findings_of("AL203_coaxial_typo.xml")
    assert [(f.code, f.severity) for f in found] == [("AL202", Severity.WARNING)]
    assert "YAW_COEF sums to" in found[0].message


def test_identical_coaxial_rotors_report_nothing() -> None:
    assert codes(findings(mm.table_for(X8, "paparazzi", 256, "4dof").columns)) == []
