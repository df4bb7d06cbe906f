"""INDI cross-checks (AL401-AL405)."""

from __future__ import annotations

import pytest

from airlint.math.layout import CCW, CW, Geometry, Rotor
from airlint.rules.engine import lint_bytes
from tests.conftest import FIXTURES
from tests.test_wiring import apply, codes_and_lines, line_of, lint


@pytest.mark.parametrize(
    "name",
    [
        "indi_quad_x.xml",
        "indi_fixedwing_throttle.xml",
        "indi_with_mixing.xml",
        "indi_tailsitter.xml",
    ],
)
def test_consistent_indi_airframes_pass(name: str) -> None:
    assert lint(name) == []


def test_array_lengths_disagree_with_indi_num_act() -> None:
    name = "indi_count_mismatch.xml"
    found = lint(name)
    assert codes_and_lines(found) == [
        ("AL401", line_of(name, 'name="G2"')),
        ("AL401", line_of(name, 'name="ACT_FREQ"')),
    ]
    assert found[0].message == "G2 has 3 entries; INDI_NUM_ACT is 4"


def test_indi_num_act_disagrees_with_all_arrays() -> None:
    name = "indi_num_act_mismatch.xml"
    found = lint(name)
    assert codes_and_lines(found) == [("AL401", line_of(name, "INDI_NUM_ACT"))]
    assert "INDI_NUM_ACT is 8, but all INDI arrays" in found[0].message
    assert found[0].fix is not None and found[0].fix.applicability == "unsafe"
    fixed = apply((FIXTURES / name).read_bytes(), found[0])
    assert b'<configure name="INDI_NUM_ACT" value="4"/>' in fixed
    assert not [f for f in lint_bytes(fixed, name).findings if f.code == "AL401"]


def test_g2_and_thrust_signs_of_rotors() -> None:
    name = "indi_rotor_signs.xml"
    found = lint(name)
    assert codes_and_lines(found) == [
        ("AL403", line_of(name, 'name="G1_THRUST"')),
        ("AL402", line_of(name, 'name="G2"')),
        ("AL402", line_of(name, 'name="G2"')),
    ]
    assert "G1_THRUST[2] is .4" in found[0].message
    assert "G2[0] is 60 but G1_YAW[0] is -1" in found[1].message
    assert "G2[1]" in found[2].message  # G2[3] is 0 and actuator 4 is a servo: not judged


def test_indi_contradicts_mixing_for_the_same_servo() -> None:
    name = "indi_contradicts_mixing.xml"
    found = lint(name)
    assert codes_and_lines(found) == [
        ("AL404", line_of(name, f'<set servo="{servo}"')) for servo in ("FL", "FR", "BR", "BL")
    ]
    assert found[0].message == (
        "servo FL is INDI actuator 0 and mixing motor 0 (MOTOR_FRONT_LEFT), whose signs "
        "disagree: G1_YAW[0] > 0 but YAW_COEF[0] < 0"
    )


def test_g1_matrix_rows_contradict_servo_names() -> None:
    name = "indi_name_sign.xml"
    found = lint(name)
    assert codes_and_lines(found) == [
        ("AL405", line_of(name, f'<set servo="{servo}"'))
        for servo in ("FRONT_LEFT", "FRONT_RIGHT", "BACK_RIGHT", "BACK_LEFT")
    ]
    assert "G1_ROLL[0] = -20.0, G1_PITCH[0] = 14.0 place front-right" in found[0].message


def test_declared_geometry_tells_a_tail_sitter() -> None:
    name = "indi_name_sign.xml"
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
