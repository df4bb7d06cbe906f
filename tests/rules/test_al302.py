"""AL302 motor-index-invalid."""

from __future__ import annotations

from airlint.findings import Severity
from tests.rules.crosscheck import codes_and_lines, line_of, lint


def test_motor_index_invalid_and_unused() -> None:
    name = "AL302_motor_index_invalid_fail.xml"
    found = lint(name)
    assert codes_and_lines(found) == [
        ("AL308", line_of(name, "<command_laws>")),
        ("AL302", line_of(name, "commands[4]")),
        ("AL302", line_of(name, '<set servo="M2"')),
    ]
    assert found[0].severity == Severity.WARNING
    assert "2 (MOTOR_BACK_RIGHT), 3 (MOTOR_BACK_LEFT)" in found[0].message
    assert "beyond NB_MOTOR 4" in found[1].message
    assert "drives servo M2 and also servo M1" in found[2].message


def test_servo_idx_and_driver_no_macros_resolve() -> None:
    assert lint("AL302_servo_idx_macro_pass.xml") == []


def test_deliberate_channel_grouping_is_one_finding() -> None:
    # 12 motors from 3 commands, two surfaces on commands 3 and 4, the mixer commented out:
    # one design choice, so one AL302 at info (no AL302 per servo, no AL308).
    name = "AL302_channel_grouping_rig_fail.xml"
    found = [f for f in lint(name) if f.code in ("AL302", "AL308")]
    assert codes_and_lines(found) == [("AL302", line_of(name, '<set servo="M1"'))]
    assert found[0].severity == Severity.INFO
    message = found[0].message
    assert "index 0 drives M1, M2, M3, M4" in message and "index 2 drives M9" in message
    assert "surfaces AIL_LEFT (index 3), FLAP_RIGHT (index 4)" in message
    assert "indices 5, 6, 7, 8, 9, 10, 11 of NB_MOTOR 12 drive nothing" in message
    assert "motor_mixing_run is not called" in message


def test_grouping_with_the_mixer_running_is_a_warning() -> None:
    name = "AL302_channel_grouping_mixed_fail.xml"
    found = [f for f in lint(name) if f.code in ("AL302", "AL308")]
    assert [f.severity for f in found] == [Severity.WARNING]
    assert "each motor should drive exactly one servo" in found[0].message


def test_surfaces_are_called_surfaces() -> None:
    name = "AL302_surface_on_motor_index_fail.xml"
    found = [f for f in lint(name) if f.code == "AL302"]
    assert codes_and_lines(found) == [
        ("AL302", line_of(name, '<set servo="AIL_LEFT"')),
        ("AL302", line_of(name, '<set servo="ELEVON_RIGHT"')),
    ]
    assert "drives surface AIL_LEFT and also servo BACK_LEFT" in found[0].message
    assert "(read for surface ELEVON_RIGHT) is index 4, beyond NB_MOTOR 4" in found[1].message
    assert all("motor AIL" not in f.message and "servo AIL" not in f.message for f in found)
    assert not [f for f in lint(name) if f.code == "AL306"]  # a surface is not a motor range


def test_each_motor_on_one_servo_passes() -> None:
    assert lint("AL302_motor_index_invalid_pass.xml") == []
