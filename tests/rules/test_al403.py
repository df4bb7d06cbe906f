"""AL403 indi-thrust-sign."""

from __future__ import annotations

from tests.rules.crosscheck import codes_and_lines, line_of, lint


def test_thrust_sign_of_rotors() -> None:
    name = "AL403_thrust_sign_fail.xml"
    found = lint(name)
    # Actuator 4 is a servo: its zero thrust entry is not judged.
    assert codes_and_lines(found) == [("AL403", line_of(name, 'name="G1_THRUST"'))]
    assert "G1_THRUST[2] is .4" in found[0].message


def test_negative_thrust_of_rotors_passes() -> None:
    assert lint("AL403_thrust_sign_pass.xml") == []


def test_thrust_sign_beside_a_g2_sign() -> None:
    name = "AL402_rotor_signs_fail.xml"
    found = [f for f in lint(name) if f.code == "AL403"]
    assert codes_and_lines(found) == [("AL403", line_of(name, 'name="G1_THRUST"'))]
