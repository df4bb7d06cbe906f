"""AL308 motor-index-unused."""

from __future__ import annotations

from tests.rules.crosscheck import codes_and_lines, line_of, lint


def test_motor_index_unused() -> None:
    name = "AL308_motor_index_unused_fail.xml"
    found = lint(name)
    assert codes_and_lines(found) == [("AL308", line_of(name, "<command_laws>"))]
    assert "index 5 (MOTOR_LEFT) of NB_MOTOR 6 drives no servo" in found[0].message


def test_every_motor_index_driving_a_servo_passes() -> None:
    assert lint("AL308_motor_index_unused_pass.xml") == []
