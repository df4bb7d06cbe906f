"""AL403 indi-thrust-sign."""

from __future__ import annotations

from tests.rules.crosscheck import codes_and_lines, line_of, lint


def test_thrust_sign_of_rotors() -> None:
    name = "indi_rotor_signs.xml"
    found = [f for f in lint(name) if f.code == "AL403"]
    assert codes_and_lines(found) == [("AL403", line_of(name, 'name="G1_THRUST"'))]
    assert "G1_THRUST[2] is .4" in found[0].message
