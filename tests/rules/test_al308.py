"""AL308 motor-index-unused."""

from __future__ import annotations

from tests.rules.crosscheck import codes_and_lines, line_of, lint


def test_motor_index_unused() -> None:
    name = "wiring_motor_index_unused.xml"
    found = lint(name)
    assert codes_and_lines(found) == [("AL308", line_of(name, "<command_laws>"))]
    assert "index 5 (MOTOR_LEFT) of NB_MOTOR 6 drives no servo" in found[0].message
