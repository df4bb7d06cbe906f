"""AL305 removed-servo-macro."""

from __future__ import annotations

import pytest

from airlint.findings import Severity
from airlint.model.era import old_era_marker
from airlint.rules.engine import lint_bytes
from tests.conftest import FIXTURES
from tests.rules.crosscheck import apply, codes_and_lines, line_of, lint


def test_removed_servo_macro() -> None:
    name = "wiring_removed_servo_macro.xml"
    found = lint(name)
    assert codes_and_lines(found) == [
        ("AL305", line_of(name, f"[SERVO_{servo}]")) for servo in ("FRONT", "RIGHT", "BACK", "LEFT")
    ] + [("AL305", line_of(name, "fs_landing"))]
    assert "use 3 to keep the old meaning" in found[3].message
    assert [f.fix.applicability for f in found if f.fix] == ["safe"] * 4 + ["unsafe"]
    data = (FIXTURES / name).read_bytes()
    for finding in reversed(found):
        data = apply(data, finding)
    assert b"commands[3]" in data and b"fs_landing.commands[0]" in data
    assert [f for f in lint_bytes(data, name).findings if f.code.startswith("AL3")] == []


def test_removed_servo_macro_is_a_warning_in_a_current_file() -> None:
    found = lint("AL305_removed_servo_macro_fail.xml")
    assert [f.code for f in found] == ["AL305"] * 5
    assert {f.severity for f in found} == {Severity.WARNING}
    assert "does not compile on Paparazzi since #3206" in found[0].message


def test_removed_servo_macro_is_info_in_a_file_of_an_older_era() -> None:
    # <subsystem>: a file of the era before Paparazzi v6, when SERVO_<name> compiled.
    found = lint("AL305_removed_servo_macro_old_era_fail.xml")
    assert [f.code for f in found] == ["AL305"] * 5
    assert {f.severity for f in found} == {Severity.INFO}
    assert "only compiles with Paparazzi before #3206" in found[0].message
    assert "(<subsystem>)" in found[0].message
    assert found[0].fix is not None  # the numeric index still keeps the meaning


@pytest.mark.parametrize(
    ("text", "marker"),
    [
        (b'<subsystem name="motor_mixing"/>', "<subsystem>"),
        (b'<load name="x.xml"/>', "<load name=...>"),
        (b'<define name="autopilot_motors_on" value="FALSE"/>', "autopilot_motors_on"),
        (b'value="fbw_motors_on"', "autopilot_motors_on"),
        (b'<module name="motor_mixing"/> autopilot_get_motors_on()', None),
    ],
)
def test_old_era_markers(text: bytes, marker: str | None) -> None:
    assert old_era_marker(text) == marker
