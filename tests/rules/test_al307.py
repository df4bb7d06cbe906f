"""AL307 undeclared-servo."""

from __future__ import annotations

import pytest

from tests.rules.crosscheck import codes_and_lines, line_of, lint


def test_undeclared_servo() -> None:
    name = "AL307_undeclared_servo_fail.xml"
    found = lint(name)
    assert codes_and_lines(found) == [
        ("AL307", line_of(name, 'servo="front"')),
        ("AL307", line_of(name, 'servo="LEFTT"')),
    ]
    assert "case-sensitive: 'FRONT'" in found[0].message


def test_command_laws_before_servos() -> None:
    name = "AL307_laws_before_servos_fail.xml"
    found = lint(name)
    assert codes_and_lines(found) == [("AL307", line_of(name, "<command_laws>"))]


@pytest.mark.parametrize(
    "name", ["AL307_undeclared_servo_pass.xml", "AL307_laws_before_servos_pass.xml"]
)
def test_declared_servos_pass(name: str) -> None:
    assert lint(name) == []
