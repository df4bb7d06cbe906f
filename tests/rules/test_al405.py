"""AL405 indi-name-sign."""

from __future__ import annotations

from airlint.math.layout import CCW, CW, Geometry, Rotor
from tests.rules.crosscheck import codes_and_lines, line_of, lint


def test_g1_matrix_rows_contradict_servo_names() -> None:
    name = "AL405_name_sign_fail.xml"
    found = lint(name)
    assert codes_and_lines(found) == [
        ("AL405", line_of(name, f'<set servo="{servo}"'))
        for servo in ("FRONT_LEFT", "FRONT_RIGHT", "BACK_RIGHT", "BACK_LEFT")
    ]
    assert "G1_ROLL[0] = -20.0, G1_PITCH[0] = 14.0 place front-right" in found[0].message


def test_declared_geometry_tells_a_tail_sitter() -> None:
    name = "AL405_name_sign_fail.xml"
    # Declared in INDI's frame, the rotor called FRONT_LEFT is where G1 says: front-right.
    frame = Geometry(
        (
            Rotor(1, 1, CW, "FRONT_LEFT"),
            Rotor(1, -1, CCW, "FRONT_RIGHT"),
            Rotor(-1, -1, CW, "BACK_RIGHT"),
            Rotor(-1, 1, CCW, "BACK_LEFT"),
        ),
        source="tailsitter.toml",
    )
    assert lint(name, frame) == []


def test_g1_rows_agreeing_with_servo_names_pass() -> None:
    assert lint("AL405_name_sign_pass.xml") == []
