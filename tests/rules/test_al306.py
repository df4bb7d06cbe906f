"""AL306 servo-range-order."""

from __future__ import annotations

from tests.rules.crosscheck import codes_and_lines, line_of, lint


def test_servo_range_order() -> None:
    name = "AL306_servo_range_fail.xml"
    found = lint(name)
    assert codes_and_lines(found) == [
        ("AL306", line_of(name, '<servo name="FRONT"')),
        ("AL306", line_of(name, '<servo name="BACK"')),
    ]
    assert "min 1000, neutral 1900, max 1900" in found[0].message


def test_motors_idling_near_min_pass() -> None:
    # RIGHT fully reversed and the CAMERA (not a motor) stay as in the failing fixture.
    assert lint("AL306_servo_range_pass.xml") == []
