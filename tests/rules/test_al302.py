"""AL302 motor-index-invalid."""

from __future__ import annotations

from airlint.findings import Severity
from tests.rules.crosscheck import codes_and_lines, line_of, lint


def test_motor_index_invalid_and_unused() -> None:
    name = "wiring_motor_index_invalid.xml"
    found = lint(name)
    assert codes_and_lines(found) == [
        ("AL308", line_of(name, "<command_laws>")),
        ("AL302", line_of(name, "commands[4]")),
        ("AL302", line_of(name, '<set servo="M2"')),
    ]
    assert found[0].severity == Severity.WARNING
    assert "2 (MOTOR_BACK_RIGHT), 3 (MOTOR_BACK_LEFT)" in found[0].message
    assert "beyond NB_MOTOR 4" in found[1].message
    assert "drives servo M2 and also servo M1" in found[2].message


def test_servo_idx_and_driver_no_macros_resolve() -> None:
    assert lint("wiring_servo_idx_macro.xml") == []
