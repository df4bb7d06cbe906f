"""AL501 nps-actuator-order."""

from __future__ import annotations

import pytest

from airlint.findings import Severity
from airlint.math.geometry import PRESETS
from airlint.rules.engine import lint_bytes
from airlint.model.airframe import build
from airlint.model.nps import actuator_names, nps_define
from airlint.source.scanner import scan
from tests.conftest import FIXTURES
from tests.rules.crosscheck import codes_and_lines, column_of, line_of, lint


@pytest.mark.parametrize(
    "name",
    [f"wiring_preset_{preset.lower()}.xml" for preset in sorted(PRESETS)]
    + [
        "indi_quad_x.xml",
        "indi_tailsitter.xml",
        "indi_fixedwing_throttle.xml",
        "nps_fixedwing.xml",
    ],
)
def test_simulators_in_output_order_pass(name: str) -> None:
    assert [f for f in lint(name) if f.code == "AL501"] == []


def test_names_out_of_preset_order() -> None:
    name = "nps_order_mixing.xml"
    found = lint(name)
    line = line_of(name, "ACTUATOR_NAMES")
    assert codes_and_lines(found) == [("AL501", line)] * 4
    assert [f.column for f in found] == [
        column_of(name, line, text) for text in ("ne_motor", "se_motor", "sw_motor", "nw_motor")
    ]
    assert found[0].message == (
        "ACTUATOR_NAMES[0] is ne_motor (front-right), but output 0 (motor_mixing.commands[0]) is "
        "front-left by QUAD_X (MOTOR_FRONT_LEFT): the simulator applies it to another rotor"
    )


def test_quoted_names_against_an_explicit_table() -> None:
    name = "nps_order_table.xml"
    found = lint(name)
    line = line_of(name, "ACTUATOR_NAMES")
    assert codes_and_lines(found) == [("AL501", line)] * 2
    assert [f.column for f in found] == [
        column_of(name, line, t) for t in ("right_motor", "left_motor")
    ]


def test_names_against_indi_actuators() -> None:
    name = "nps_order_indi.xml"
    found = lint(name)
    assert codes_and_lines(found) == [("AL501", line_of(name, "ACTUATOR_NAMES"))] * 4
    assert "output 0 (actuators_pprz[0]) is front-right by INDI" in found[0].message


def test_name_count_differs_from_nb_motor() -> None:
    name = "nps_count.xml"
    found = lint(name)
    assert codes_and_lines(found) == [("AL501", line_of(name, "ACTUATOR_NAMES"))]
    assert "4 names but the mixer has 6 motors" in found[0].message


@pytest.mark.parametrize(
    ("value", "names"),
    [
        (
            "nw_motor, ne_motor, se_motor, sw_motor",
            ["nw_motor", "ne_motor", "se_motor", "sw_motor"],
        ),
        ("{&quot;front_motor&quot;, &quot;back_motor&quot;}", ["front_motor", "back_motor"]),
        ('{"a", "b"}', ["a", "b"]),
        ("nw_motor, ne_motor}", ["nw_motor", "ne_motor"]),
        ("throttle-cmd-norm;fcs/x", ["throttle-cmd-norm", "fcs/x"]),
    ],
)
def test_actuator_names_parse(value: str, names: list[str]) -> None:
    quote = "'" if '"' in value else '"'
    data = (
        f'<airframe><section name="S" prefix="NPS_"><define name="ACTUATOR_NAMES" '
        f"value={quote}{value}{quote}/></section></airframe>"
    ).encode()
    define = nps_define(build(scan(data)), "ACTUATOR_NAMES")
    assert define is not None
    parsed = actuator_names(define)
    assert [n.text for n in parsed] == names
    assert all(data[n.start : n.end].decode() == n.text for n in parsed)


def test_names_on_the_perpendicular_axis_of_a_plus_frame() -> None:
    name = "AL501_plus_frame_fail.xml"
    found = lint(name)
    line = line_of(name, "ACTUATOR_NAMES")
    assert codes_and_lines(found) == [("AL501", line)] * 2
    assert [f.column for f in found] == [
        column_of(name, line, text) for text in ("back_motor", "right_motor")
    ]
    assert "is right by the table (ROLL_COEF[1] = -256, PITCH_COEF[1] = 0)" in found[0].message


def test_names_beyond_nb_motor_are_never_read() -> None:
    assert lint("AL501_extra_names_pass.xml") == []
    # Fewer names than motors: NPS reads past the list.
    data = (FIXTURES / "AL501_extra_names_pass.xml").read_bytes()
    data = data.replace(b", back_motor, left_motor, pusher, aileron", b"")
    found = [f for f in lint_bytes(data, "short.xml").findings if f.code == "AL501"]
    assert len(found) == 1 and "2 names but the mixer has 4 motors" in found[0].message


def test_a_simulator_section_without_an_nps_target_is_information() -> None:
    found = lint("AL501_no_nps_target_fail.xml")
    assert [(f.code, f.severity) for f in found] == [("AL501", Severity.INFO)] * 2
    assert found[0].message.endswith("(no nps target compiles this section)")


def test_names_that_follow_a_wrong_servo_wiring_are_reported_once_at_the_servo() -> None:
    found = lint("AL304_plus_frame_swap_fail.xml")
    assert [f.code for f in found] == ["AL304"]
