"""AL301 mixing-not-run."""

from __future__ import annotations

from airlint.findings import Severity
from airlint.rules.linting import lint_bytes
from tests.conftest import FIXTURES
from tests.rules.crosscheck import apply, codes_and_lines, line_of, lint


def test_mixing_not_run() -> None:
    name = "wiring_mixing_not_run.xml"
    found = lint(name)
    assert codes_and_lines(found) == [("AL301", line_of(name, '<set servo="FRONT"'))]
    assert "never called" in found[0].message
    fixed = apply((FIXTURES / name).read_bytes(), found[0])
    assert found[0].fix is not None and found[0].fix.applicability == "unsafe"
    report = lint_bytes(fixed, name)
    assert not [f for f in report.findings if f.code == "AL301"]
    assert (
        b'    <call fun="motor_mixing_run(autopilot_get_motors_on(),FALSE,values)"/>\n'
        b'    <set servo="FRONT"' in fixed
    )
    assert "instead of 0" in found[0].fix.message  # says how behaviour changes


def test_no_call_proposed_where_the_laws_are_not_a_mixers() -> None:
    # A surface reads motor_mixing.commands: running the mixer would move it.
    name = "AL301_not_a_mixer_no_fix_fail.xml"
    found = lint(name)
    assert codes_and_lines([f for f in found if f.code == "AL301"]) == [
        ("AL301", line_of(name, '<set servo="FRONT"'))
    ]
    assert found[0].fix is None and found[0].severity == Severity.WARNING
    assert "surface AIL_LEFT reads motor_mixing.commands" in found[0].message


def test_servos_in_groups_are_one_finding_not_an_al301_too() -> None:
    # The rig: 12 motors from 3 commands, the call commented out on purpose; AL302 says it once.
    found = lint("AL302_channel_grouping_rig_fail.xml")
    assert [f.code for f in found] == ["AL302"]
    assert found[0].severity == Severity.INFO


def test_mixing_call_after_sets_and_twice() -> None:
    name = "wiring_mixing_call_order.xml"
    found = lint(name)
    assert codes_and_lines(found) == [
        ("AL301", line_of(name, "<call fun=")),
        ("AL301", line_of(name, "<call fun=", 2)),
    ]
    assert "after the first set" in found[0].message and "again" in found[1].message
    assert found[1].fix is not None  # the same call (up to spaces) again: removable
    moved = apply((FIXTURES / name).read_bytes(), found[0])
    assert [f.message for f in lint_bytes(moved, name).findings if f.code == "AL301"] == [
        found[1].message.replace("line 18", "line 17")
    ]


def test_mixing_module_not_loaded() -> None:
    name = "wiring_mixing_not_loaded.xml"
    found = lint(name)
    assert codes_and_lines(found) == [("AL301", line_of(name, '<set servo="FRONT"'))]
    assert 'add <module name="motor_mixing"/>' in found[0].message


def test_includes_make_loading_and_servo_checks_conservative() -> None:
    assert lint("wiring_included_parts.xml") == []


def test_old_subsystem_form_and_explicit_table_pass() -> None:
    assert lint("wiring_subsystem_form.xml") == []


def test_a_fragment_without_firmware_is_not_missing_the_module() -> None:
    # The same laws in a file with <firmware> that does not load motor_mixing are reported.
    assert codes_and_lines(lint("AL301_mixing_not_loaded_fail.xml")) == [
        ("AL301", line_of("AL301_mixing_not_loaded_fail.xml", '<set servo="FRONT"'))
    ]
    assert lint("AL301_fragment_without_firmware_pass.xml") == []
