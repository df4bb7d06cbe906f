"""AL307 undeclared-servo."""

from __future__ import annotations

from tests.rules.crosscheck import codes_and_lines, line_of, lint


def test_undeclared_servo() -> None:
    name = "wiring_undeclared_servo.xml"
    found = lint(name)
    assert codes_and_lines(found) == [
        ("AL307", line_of(name, 'servo="front"')),
        ("AL307", line_of(name, 'servo="LEFTT"')),
    ]
    assert "case-sensitive: 'FRONT'" in found[0].message


def test_command_laws_before_servos() -> None:
    name = "wiring_laws_before_servos.xml"
    found = lint(name)
    assert codes_and_lines(found) == [("AL307", line_of(name, "<command_laws>"))]
