"""AL501 nps-actuator-order."""

from __future__ import annotations

import pytest

from airlint.findings import Severity
from airlint.math.geometry import PRESETS
from airlint.model.airframe import build
from airlint.model.nps import actuator_names, nps_define
from airlint.rules.linting import lint_bytes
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
    # Four names out of order: one finding per define, with the one order that fits, and the
    # names are in the servos' channel order (FR no 0, BR 1, BL 2, FL 3).
    name = "nps_order_mixing.xml"
    found = lint(name)
    line = line_of(name, "ACTUATOR_NAMES")
    assert codes_and_lines(found) == [("AL501", line)]
    assert found[0].column == column_of(name, line, "ne_motor")
    message = found[0].message
    assert message.startswith(
        "4 of the ACTUATOR_NAMES are out of order for motor_mixing.commands: [0] ne_motor "
        "(front-right) gets output 0, front-left; "
    )
    assert "(by QUAD_X)" in message
    assert message.endswith(
        "the order that fits is nw_motor, ne_motor, se_motor, sw_motor (names in channel order? "
        "each name is at its servo's channel no)"
    )


def test_one_name_out_of_place_is_reported_at_that_name() -> None:
    data = (FIXTURES / "nps_order_mixing.xml").read_bytes()
    data = data.replace(
        b"ne_motor, se_motor, sw_motor, nw_motor", b"nw_motor, ne_motor, se_motor, ne_motor"
    )
    found = [f for f in lint_bytes(data, "one.xml").findings if f.code == "AL501"]
    assert len(found) == 1
    assert found[0].message == (
        "ACTUATOR_NAMES[3] is ne_motor (front-right), but output 3 (motor_mixing.commands[3]) is "
        "back-left by QUAD_X (MOTOR_BACK_LEFT): the simulator applies it to another rotor"
    )


def test_several_orders_that_fit_are_all_named() -> None:
    name = "AL501_several_orders_fail.xml"
    found = lint(name)
    line = line_of(name, "ACTUATOR_NAMES")
    assert codes_and_lines(found) == [("AL501", line)]
    assert found[0].column == column_of(name, line, "back_motor")
    message = found[0].message
    assert "3 of the ACTUATOR_NAMES are out of order" in message
    assert "2 orders of the names fit by sign only" in message
    assert "the names are a + frame's and the table's rotors are diagonal" in message
    assert "the file cannot tell which one is meant" in message
    assert "order that fits is" not in message and "channel order" not in message


def test_quoted_names_against_an_explicit_table() -> None:
    name = "nps_order_table.xml"
    found = lint(name)
    line = line_of(name, "ACTUATOR_NAMES")
    assert codes_and_lines(found) == [("AL501", line)]
    assert found[0].column == column_of(name, line, "right_motor")
    assert "the order that fits is front_motor, back_motor, left_motor, right_motor" in (
        found[0].message
    )


def test_names_against_indi_actuators() -> None:
    name = "nps_order_indi.xml"
    found = lint(name)
    assert codes_and_lines(found) == [("AL501", line_of(name, "ACTUATOR_NAMES"))]
    assert "[0] nw_motor (front-left) gets output 0, front-right" in found[0].message
    assert "for actuators_pprz" in found[0].message and "(by INDI)" in found[0].message


def test_without_no_motor_mixing_nps_reads_the_mixer_and_the_names_are_al309_s() -> None:
    """NPS feeds ``motor_mixing.commands`` unless NPS_NO_MOTOR_MIXING is set, whether or not
    motor_mixing_run is called: the same INDI airframe without it flies zeros in the
    simulator, one AL309 finding, and no order of names is judged against actuators_pprz."""
    data = (FIXTURES / "nps_order_indi.xml").read_bytes()
    unset = data.replace(b'<define name="NO_MOTOR_MIXING" value="TRUE"/>', b"")
    assert unset != data
    found = lint_bytes(unset, "nps_order_indi.xml").findings
    codes = [f.code for f in found if f.code in ("AL309", "AL501", "AL503")]
    assert codes == ["AL309"], codes
    assert "NPS feeds its model motor_mixing.commands" in next(
        f.message for f in found if f.code == "AL309"
    )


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
    assert codes_and_lines(found) == [("AL501", line)]
    assert found[0].column == column_of(name, line, "back_motor")
    assert "[1] back_motor (back) gets output 1, right" in found[0].message


def test_names_beyond_nb_motor_are_never_read() -> None:
    assert lint("AL501_extra_names_pass.xml") == []
    # Fewer names than motors: NPS reads past the list.
    data = (FIXTURES / "AL501_extra_names_pass.xml").read_bytes()
    data = data.replace(b", back_motor, left_motor, pusher, aileron", b"")
    found = [f for f in lint_bytes(data, "short.xml").findings if f.code == "AL501"]
    assert len(found) == 1 and "2 names but the mixer has 4 motors" in found[0].message


def test_a_simulator_section_without_an_nps_target_is_information() -> None:
    found = lint("AL501_no_nps_target_fail.xml")
    assert [(f.code, f.severity) for f in found] == [("AL501", Severity.INFO)]
    assert found[0].message.endswith("(no nps target compiles this section)")


def test_names_that_follow_a_wrong_servo_wiring_are_reported_once_at_the_servo() -> None:
    found = lint("AL304_plus_frame_swap_fail.xml")
    assert [f.code for f in found] == ["AL304"]


def test_coaxial_names_out_of_order_are_placed_by_the_servos_levels() -> None:
    data = (FIXTURES / "AL304_coaxial_x8_pass.xml").read_bytes()
    data = data.replace(
        b"nwu, neu, seu, swu, nwl, nel, sel, swl", b"neu, seu, swu, nwu, nel, sel, swl, nwl"
    )
    found = [f for f in lint_bytes(data, "x8.xml").findings if f.code == "AL501"]
    assert len(found) == 1
    assert found[0].message.endswith(
        "the order that fits is nwu, neu, seu, swu, nwl, nel, sel, swl"
    )


def test_names_that_follow_a_servo_wired_by_a_removed_macro_are_the_servo_s_defect() -> None:
    """SERVO_BR stood for 3, QUAD_X's back-left motor, and the NPS names follow the servos: one
    cause, AL304's, which says that the simulator follows the same wiring; AL501 is silent."""
    name = "wiring_legacy_servo_macros_nps.xml"
    found = [f for f in lint(name) if f.code in ("AL304", "AL501")]
    assert codes_and_lines(found) == [("AL304", line_of(name, '"BR"', 2))]
    assert "NPS ACTUATOR_NAMES follow the same wiring" in found[0].message
