"""AL404 indi-contradicts-mixing."""

from __future__ import annotations

from tests.rules.crosscheck import codes_and_lines, line_of, lint


def test_indi_contradicts_mixing_for_the_same_servo() -> None:
    name = "AL404_contradicts_mixing_fail.xml"
    found = lint(name)
    assert codes_and_lines(found) == [
        ("AL404", line_of(name, f'<set servo="{servo}"')) for servo in ("FL", "FR", "BR", "BL")
    ]
    assert found[0].message == (
        "servo FL is INDI actuator 0 and mixing motor 0 (MOTOR_FRONT_LEFT), whose signs "
        "disagree: G1_YAW[0] > 0 but YAW_COEF[0] < 0"
    )


def test_indi_agreeing_with_mixing_passes() -> None:
    assert lint("AL404_contradicts_mixing_pass.xml") == []
