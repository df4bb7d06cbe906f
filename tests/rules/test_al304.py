"""AL304 servo-name-contradicts-table."""

from __future__ import annotations

import pytest

from airlint.findings import Severity
from airlint.math.geometry import PRESETS
from airlint.math.layout import CCW, CW, Geometry, Rotor
from airlint.rules.base import LintOptions
from airlint.rules.engine import lint_bytes
from tests.conftest import FIXTURES
from tests.rules.crosscheck import apply, codes_and_lines, line_of, lint


@pytest.mark.parametrize("preset", sorted(PRESETS))
def test_presets_in_canonical_order_check_clean(preset: str) -> None:
    path = FIXTURES / f"wiring_preset_{preset.lower()}.xml"
    report = lint_bytes(path.read_bytes(), str(path), LintOptions())
    assert [f for f in report.findings if f.severity >= Severity.WARNING] == []


def test_servo_name_contradicts_preset() -> None:
    name = "wiring_servo_name_contradicts.xml"
    found = lint(name)
    # One cause, one finding: the two servos that each fit the other's motor are a swap.
    assert codes_and_lines(found) == [("AL304", line_of(name, '<set servo="FRONT_LEFT"'))]
    assert found[0].message.startswith(
        "servos FRONT_LEFT and FRONT_RIGHT look swapped: FRONT_LEFT is front-left by its name "
        "but gets motor 1, which QUAD_X (MOTOR_FRONT_RIGHT) places front-right, and "
        "FRONT_RIGHT gets motor 0, placed front-left"
    )


def test_servo_name_contradicts_explicit_table() -> None:
    name = "wiring_table_names.xml"
    found = lint(name)
    # The whole roll column against every name: one cause, one finding.
    assert codes_and_lines(found) == [("AL304", line_of(name, '<set servo="nw_motor"'))]
    assert found[0].message.startswith(
        "the ROLL_COEF signs are opposite to the names of all 4 motor servos"
    )


def _quad_x(names: tuple[str | None, ...]) -> Geometry:
    rotors = PRESETS["QUAD_X"].geometry.rotors
    return Geometry(
        tuple(Rotor(r.x, r.y, r.spin, n) for r, n in zip(rotors, names)), source="frame.toml"
    )


def test_declared_geometry_names_replace_the_name_heuristics() -> None:
    name = "wiring_servo_name_contradicts.xml"
    # The frame is really wired this way: the servo called FRONT_LEFT sits where motor 1 is.
    swapped = _quad_x(("FRONT_RIGHT", "front_left", "BACK_RIGHT", "BACK_LEFT"))
    assert lint(name, swapped) == []
    # A geometry without names tells no servo's position: the names are not guessed at.
    assert lint(name, _quad_x((None, None, None, None))) == []
    # A geometry that names the servos where their names say: the swap is reported again.
    found = lint(name, _quad_x(("FRONT_LEFT", "FRONT_RIGHT", "BACK_RIGHT", "BACK_LEFT")))
    assert codes_and_lines(found) == codes_and_lines(lint(name))
    assert "front-left in frame.toml" in found[0].message


def test_tail_sitter_names_are_told_by_a_geometry() -> None:
    # A tail-sitter with Parrot-like names whose TOP is up, not front: declaring the layout in
    # the body frame (here QUAD_X order, names rotated) silences the heuristic for good.
    name = "wiring_table_names.xml"
    assert len(lint(name)) == 1
    rotated = Geometry(
        (
            Rotor(1, 1, CW, "nw_motor"),
            Rotor(1, -1, CCW, "ne_motor"),
            Rotor(-1, -1, CW, "se_motor"),
            Rotor(-1, 1, CCW, "sw_motor"),
        ),
        source="tailsitter.toml",
    )
    assert [f for f in lint(name, rotated) if f.code == "AL304"] == []


def test_a_swap_on_a_plus_frame_is_told_by_the_zero_coefficients() -> None:
    # PITCH_COEF[1] = 0 with full roll: motor 1 is on the roll axis, not at the back.
    name = "AL304_plus_frame_swap_fail.xml"
    found = lint(name)
    assert codes_and_lines(found) == [("AL304", line_of(name, '<set servo="BACK"'))]
    message = found[0].message
    assert message.startswith("servos BACK and RIGHT look swapped: BACK is back by its name")
    assert "the table is in channel order (SUPERVISION layout)" in message
    assert "NPS ACTUATOR_NAMES follow the same wiring" in message  # one cause, one finding
    assert found[0].fix is not None and found[0].fix.applicability == "unsafe"
    fixed = apply((FIXTURES / name).read_bytes(), found[0])
    assert b'<set servo="BACK" value="motor_mixing.commands[2]"/>' in fixed
    assert b'<set servo="RIGHT" value="motor_mixing.commands[1]"/>' in fixed
    after = lint_bytes(fixed, name).findings
    assert not [f for f in after if f.code == "AL304"]
    # With the servos right, the NPS names are what is left wrong: AL501 reports them now.
    assert [f.code for f in after if f.code == "AL501"] == ["AL501"]
    assert lint("AL304_plus_frame_pass.xml") == []


def test_a_cycle_of_three_servos_is_one_finding() -> None:
    name = "AL304_plus_frame_cycle_fail.xml"
    found = lint(name)
    assert codes_and_lines(found) == [("AL304", line_of(name, '<set servo="BACK"'))]
    assert found[0].message.startswith("servos BACK, RIGHT and LEFT are wired round a cycle")


@pytest.mark.parametrize(
    ("name", "start"),
    [
        (
            "AL304_rotated_names_fail.xml",
            "the names of all 4 motor servos are in a frame rotated 180°",
        ),
        ("AL304_tailsitter_top_bottom_fail.xml", "the names of all 4 motor servos use TOP/BOTTOM"),
        ("AL304_mkk_label_fail.xml", "servos FRONT_LEFT and BACK_RIGHT look swapped"),
    ],
)
def test_names_in_another_frame_or_only_labels_are_one_information(name: str, start: str) -> None:
    found = lint(name)
    assert [(f.code, f.severity) for f in found] == [("AL304", Severity.INFO)]
    assert found[0].message.startswith(start)


def test_mkk_label_note() -> None:
    assert "ACTUATORS_MKK_ADDR[no]" in lint("AL304_mkk_label_fail.xml")[0].message


def test_a_flipped_roll_column_against_every_name_is_one_finding() -> None:
    name = "AL304_roll_column_flipped_fail.xml"
    found = lint(name)
    assert codes_and_lines(found) == [("AL304", line_of(name, '<set servo="FRONT_LEFT"'))]
    assert found[0].severity == Severity.WARNING
    assert found[0].message.startswith("the ROLL_COEF signs are opposite to the names of all 4")


def test_asctec_slot_names_on_an_x_frame_are_not_positions() -> None:
    assert lint("AL304_asctec_slots_pass.xml") == []
    # The same sets with the Pwm driver: the names are positions, and contradict the table.
    data = (FIXTURES / "AL304_asctec_slots_pass.xml").read_bytes().replace(b"Asctec_v2", b"Pwm")
    assert {f.code for f in lint_bytes(data, "pwm.xml").findings if f.code == "AL304"} == {"AL304"}


def test_diagonal_names_on_a_plus_frame_are_not_judged_by_the_zeros() -> None:
    # A frame flown 45 degrees rotated: NE, SE, SW, NW on a + table (front, right, back, left).
    data = (FIXTURES / "AL304_plus_frame_pass.xml").read_bytes()
    for old, new in ((b'"FRONT"', b'"NE"'), (b'"RIGHT"', b'"SE"'), (b'"BACK"', b'"SW"')):
        data = data.replace(old, new)
    data = data.replace(b'"LEFT"', b'"NW"')
    assert not [f for f in lint_bytes(data, "origami.xml").findings if f.code == "AL304"]


def test_a_coaxial_x8_in_order_passes() -> None:
    # FL_TOP/FL_BOTTOM are one position; their opposite spins are by design.
    assert lint("AL304_coaxial_x8_pass.xml") == []


def test_a_swap_of_two_upper_rotors_of_an_x8() -> None:
    name = "AL304_coaxial_x8_swap_fail.xml"
    found = lint(name)
    assert codes_and_lines(found) == [("AL304", line_of(name, '<set servo="FL_TOP"'))]
    assert "servos FL_TOP and BR_TOP look swapped" in found[0].message


def test_a_coaxial_pair_fed_upside_down_is_one_finding() -> None:
    name = "AL304_coaxial_x8_levels_fail.xml"
    found = lint(name)
    assert codes_and_lines(found) == [("AL304", line_of(name, '<set servo="FL_TOP"'))]
    message = found[0].message
    assert "coaxial pairs FL_TOP/FL_BOTTOM (front-left) and BR_TOP/BR_BOTTOM" in message
    assert "upper and lower rotor of one of these pairs look exchanged" in message
    assert "NPS ACTUATOR_NAMES follow the same wiring" not in message  # nwl is the lower one
