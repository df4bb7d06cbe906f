"""AL402 indi-g2-sign."""

from __future__ import annotations

from tests.rules.crosscheck import codes_and_lines, line_of, lint


def test_g2_sign_of_rotors() -> None:
    name = "AL402_rotor_signs_fail.xml"
    found = [f for f in lint(name) if f.code == "AL402"]
    assert codes_and_lines(found) == [
        ("AL402", line_of(name, 'name="G2"')),
        ("AL402", line_of(name, 'name="G2"')),
    ]
    assert "G2[0] is 60 but G1_YAW[0] is -1" in found[0].message
    assert "G2[1]" in found[1].message  # G2[3] is 0 and actuator 4 is a servo: not judged


def test_a_whole_g2_row_of_the_opposite_sign_is_one_finding() -> None:
    name = "AL402_g2_row_opposite_fail.xml"
    found = lint(name)
    assert codes_and_lines(found) == [("AL402", line_of(name, 'name="G2"'))]
    assert found[0].column == 5  # the define, not one entry
    assert "every rotor's G2 entry has the opposite sign" in found[0].message
    assert "(actuators 0, 1, 2, 3)" in found[0].message
    assert lint("AL402_g2_row_pass.xml") == []
