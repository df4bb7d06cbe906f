"""AL306 servo-range-order."""

from __future__ import annotations

from tests.rules.crosscheck import codes_and_lines, line_of, lint


def test_servo_range_order() -> None:
    name = "wiring_servo_range.xml"
    found = lint(name)
    assert codes_and_lines(found) == [
        ("AL306", line_of(name, '<servo name="FRONT"')),
        ("AL306", line_of(name, '<servo name="BACK"')),
    ]
    assert "min 1000, neutral 1900, max 1900" in found[0].message
