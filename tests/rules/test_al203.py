"""AL203 inconsistent-yaw: no layout of identical rotors gives the table."""

from __future__ import annotations

from airlint.rules.engine import lint_bytes
from tests.conftest import FIXTURES
from tests.rules.mixing import QUAD_X, airframe, codes, findings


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
