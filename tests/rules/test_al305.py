"""AL305 removed-servo-macro."""

from __future__ import annotations

import re

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from airlint.findings import Finding, Severity
from airlint.fixes.loop import FixOptions, fix_bytes
from airlint.fixes.pieces import splice
from airlint.model.era import old_era_marker
from airlint.rules.linting import lint_bytes
from tests.conftest import FIXTURES
from tests.rules.crosscheck import apply, codes_and_lines, line_of, lint


def test_removed_servo_macro() -> None:
    name = "wiring_removed_servo_macro.xml"
    found = lint(name)
    assert codes_and_lines(found) == [
        ("AL305", line_of(name, f"[SERVO_{servo}]")) for servo in ("FRONT", "RIGHT", "BACK", "LEFT")
    ] + [("AL305", line_of(name, "fs_landing"))]
    assert "use 3 to keep the old meaning" in found[3].message
    assert [f.fix.applicability for f in found if f.fix] == ["safe"] * 4 + ["unsafe"]
    assert len({f.fix for f in found[:4]}) == 1  # the block's motor indices: one fix
    data = (FIXTURES / name).read_bytes()
    for fix_of in reversed(list(dict.fromkeys(f.fix for f in found))):
        data = apply(data, next(f for f in found if f.fix == fix_of))
    assert b"commands[3]" in data and b"fs_landing.commands[0]" in data
    assert [f for f in lint_bytes(data, name).findings if f.code.startswith("AL3")] == []


BLOCK = FIXTURES / "wiring_removed_servo_macro.xml"


def _variant(old: bytes, new: bytes) -> bytes:
    data = BLOCK.read_bytes()
    assert data.count(old) == 1
    return data.replace(old, new)


@pytest.mark.parametrize(
    ("old", "new", "why"),
    [
        (b'name="LEFT" no="3"', b'name="LEFT" no="7"', "LEFT's no is not below NB_MOTOR"),
        (b'name="LEFT" no="3"', b'name="LEFT" no="x"', "LEFT's no is not a number"),
    ],
)
def test_a_block_is_converted_whole_or_not_by_the_safe_fixes(
    old: bytes, new: bytes, why: str
) -> None:
    data = _variant(old, new)
    motors = [f for f in lint_bytes(data, "x.xml").findings if f.code == "AL305"][:4]
    fixes = {f.fix for f in motors if f.fix is not None}
    assert len(fixes) == 1, why  # one fix for the macros that have a number
    (fix,) = fixes
    assert fix.applicability == "unsafe", why  # never three of four converted by `airlint fix`
    outcome = fix_bytes(data, "x.xml")
    assert outcome.data.count(b"[SERVO_") == data.count(b"[SERVO_"), why
    unsafe = fix_bytes(data, "x.xml", FixOptions(unsafe=True))
    left = [f for f in motors if f.fix is not None and _kept(f, unsafe.data)]
    assert left in ([], [f for f in motors if f.fix is not None]), why  # together, or none
    if left:  # none: the engine refused the block's fix as a whole, and says why
        assert [r.fix for r in unsafe.refused] == [fix], why


def _kept(finding: Finding, data: bytes) -> bool:
    name = finding.message.split()[0].encode("ascii")  # SERVO_FRONT
    return b"[" + name + b"]" in data


def test_the_block_fix_is_applied_whole() -> None:
    outcome = fix_bytes(BLOCK.read_bytes(), str(BLOCK))
    (applied,) = [a for a in outcome.applied if "SERVO_FRONT with 0" in a.fix.message]
    assert [f.code for f in applied.findings] == ["AL305"] * 4
    assert len(applied.fix.edits) == 4 and b"motor_mixing.commands[SERVO_" not in outcome.data


def test_removed_servo_macro_is_a_warning_in_a_current_file() -> None:
    found = lint("AL305_removed_servo_macro_fail.xml")
    assert [f.code for f in found] == ["AL305"] * 5
    assert {f.severity for f in found} == {Severity.WARNING}
    assert "does not compile on Paparazzi since #3206" in found[0].message


def test_removed_servo_macro_is_info_in_a_file_of_an_older_era() -> None:
    # <subsystem>: a file of the era before Paparazzi v6, when SERVO_<name> compiled.
    found = lint("AL305_removed_servo_macro_old_era_fail.xml")
    assert [f.code for f in found] == ["AL305"] * 5
    assert {f.severity for f in found} == {Severity.INFO}
    assert "only compiles with Paparazzi before #3206" in found[0].message
    assert "(<subsystem>)" in found[0].message
    assert found[0].fix is not None  # the numeric index still keeps the meaning


@pytest.mark.parametrize(
    ("text", "marker"),
    [
        (b'<subsystem name="motor_mixing"/>', "<subsystem>"),
        (b'<load name="x.xml"/>', "<load name=...>"),
        (b'<define name="autopilot_motors_on" value="FALSE"/>', "autopilot_motors_on"),
        (b'value="fbw_motors_on"', "autopilot_motors_on"),
        (b'<module name="motor_mixing"/> autopilot_get_motors_on()', None),
    ],
)
def test_old_era_markers(text: bytes, marker: str | None) -> None:
    assert old_era_marker(text) == marker


def test_a_block_with_a_suppressed_macro_is_left_whole() -> None:
    law = b'    <set servo="RIGHT" value="motor_mixing.commands[SERVO_RIGHT]"/>\n'
    data = _variant(law, b"    <!-- airlint: disable=AL305 kept for an old build -->\n" + law)
    outcome = fix_bytes(data, "x.xml")
    assert outcome.data.count(b"motor_mixing.commands[SERVO_") == 4  # none, not three of four
    visible = [f for f in outcome.report.findings if f.code == "AL305"]
    assert len(visible) == 4 and not any(f.code == "AL900" for f in outcome.report.findings)
    whole = fix_bytes(BLOCK.read_bytes(), "x.xml")  # the same block unsuppressed: all four
    assert whole.data.count(b"motor_mixing.commands[SERVO_") == 0


# The wiring rules read SERVO_<NAME> as AL305's fix writes it ---------------------------------

WIRING_CODES = ("AL301", "AL302", "AL304", "AL308", "AL404", "AL501")
PLUS_NAMES = ("FRONT", "RIGHT", "BACK", "LEFT")
X_NAMES = ("FL", "FR", "BR", "BL")
NPS_NAMES = ("nw_motor", "ne_motor", "se_motor", "sw_motor")


def _macro_airframe(
    names: tuple[str, ...], numbers: list[int], table: str, order: list[int], nps: list[int] | None
) -> bytes:
    """Four servos wired by their removed SERVO_<NAME> macros, in the laws' ``order``."""
    servos = "\n".join(
        f'    <servo name="{name}" no="{number}" min="1000" neutral="1100" max="1900"/>'
        for name, number in zip(names, numbers)
    )
    laws = "\n".join(
        f'    <set servo="{names[k]}" value="motor_mixing.commands[SERVO_{names[k]}]"/>'
        for k in order
    )
    simulator = (
        ""
        if nps is None
        else '  <section name="SIMULATOR" prefix="NPS_">\n    <define name="ACTUATOR_NAMES" '
        f'value="{", ".join(NPS_NAMES[k] for k in nps)}" type="string[]"/>\n  </section>\n'
    )
    return (
        '<airframe name="legacy">\n  <firmware name="rotorcraft">\n'
        '    <target name="nps" board="pc"/>\n    <module name="motor_mixing"/>\n'
        f'  </firmware>\n  <servos driver="Pwm">\n{servos}\n  </servos>\n'
        f'  <section name="MIXING" prefix="MOTOR_MIXING_">\n    {table}\n  </section>\n'
        '  <command_laws>\n    <call fun="motor_mixing_run(autopilot_get_motors_on(),FALSE,values)"/>\n'
        f"{laws}\n  </command_laws>\n{simulator}</airframe>\n"
    ).encode()


TABLES = (
    '<define name="TYPE" value="QUAD_X"/>',
    '<define name="TYPE" value="QUAD_PLUS"/>',
    '<define name="NB_MOTOR" value="4"/><define name="SCALE" value="256"/>'
    '<define name="ROLL_COEF" value="{ 256, -256, -256, 256 }"/>'
    '<define name="PITCH_COEF" value="{ 256, 256, -256, -256 }"/>'
    '<define name="YAW_COEF" value="{ -256, 256, -256, 256 }"/>'
    '<define name="THRUST_COEF" value="{ 256, 256, 256, 256 }"/>',
)


def _wiring(data: bytes) -> list[tuple[str, int, Severity, str]]:
    """The wiring findings, without their columns; an index is said as its number."""
    numbers = dict(re.findall(rb'name="(\w+)" no="(\d+)"', data))
    found = []
    for f in lint_bytes(data, "legacy.xml").findings:
        if f.code in WIRING_CODES:
            message = re.sub(
                r"commands\[SERVO_(\w+)\]",
                lambda m: f"commands[{numbers[m.group(1).encode()].decode()}]",
                f.message,
            )
            found.append((f.code, f.line, f.severity, message))
    return sorted(found)


@settings(max_examples=60, deadline=None)
@given(
    names=st.sampled_from((PLUS_NAMES, X_NAMES)),
    numbers=st.lists(st.integers(0, 4), min_size=4, max_size=4),
    table=st.sampled_from(TABLES),
    order=st.permutations(range(4)),
    nps=st.none() | st.permutations(range(4)),
)
def test_wiring_rules_read_removed_macros_as_the_fix_writes_them(
    names: tuple[str, ...],
    numbers: list[int],
    table: str,
    order: list[int],
    nps: list[int] | None,
) -> None:
    """Checking the macros, and checking the numbers AL305's fix writes for them, give the same
    wiring findings (AL302, AL304, AL308, AL501 ...), at the same lines and severities."""
    data = _macro_airframe(names, numbers, table, [int(k) for k in order], nps)
    fixes = [f.fix for f in lint_bytes(data, "legacy.xml").findings if f.code == "AL305"]
    edits = sorted(
        {e for fix in fixes if fix is not None for e in fix.edits}, key=lambda e: e.start
    )
    assert len(edits) == 4  # every macro is a declared servo's, with a number
    fixed = splice(data, edits)
    assert b"SERVO_" not in fixed.split(b"<command_laws>")[1]
    assert _wiring(data) == _wiring(fixed)


def test_plus_names_against_an_x_table_are_reported_through_the_macros() -> None:
    """The case that was silent: a + frame's servo set wired by its channel numbers against
    QUAD_X (BACK no=1 is QUAD_X's front-right motor)."""
    name = "AL304_legacy_servo_macros_fail.xml"
    found = [f for f in lint(name) if f.code == "AL304"]
    assert [f.line for f in found] == [line_of(name, '"BACK"', 2), line_of(name, '"RIGHT"', 2)]
    assert (
        "driven by motor 1, which QUAD_X (MOTOR_FRONT_RIGHT) places front-right" in found[0].message
    )
