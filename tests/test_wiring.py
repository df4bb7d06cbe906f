"""Command-law and servo cross-checks (AL301-AL308), on fixtures and over the corpus."""

from __future__ import annotations

import pytest

from airlint.findings import Finding, Severity
from airlint.fixes.engine import splice
from airlint.math.geometry import PRESETS
from airlint.math.layout import CCW, CW, Geometry, Rotor
from airlint.rules.base import Context, LintOptions, family_rules
from airlint.rules.engine import lint_bytes
from airlint.source.scanner import scan
from tests.conftest import FIXTURES, corpus_files

CROSS_CHECK_PREFIXES = ("AL3", "AL4", "AL5")


def lint(name: str, geometry: Geometry | None = None) -> list[Finding]:
    """The cross-check findings (AL3xx, AL4xx, AL5xx) of a fixture."""
    path = FIXTURES / name
    report = lint_bytes(path.read_bytes(), str(path), LintOptions(geometry=geometry))
    return [f for f in report.findings if f.code.startswith(CROSS_CHECK_PREFIXES)]


def line_of(name: str, text: str, occurrence: int = 1) -> int:
    """The 1-based number of the ``occurrence``-th element line of a fixture holding ``text``."""
    lines = [
        number
        for number, line in enumerate((FIXTURES / name).read_text().splitlines(), 1)
        if text in line and line.lstrip().startswith("<") and not line.lstrip().startswith("<!--")
    ]
    return lines[occurrence - 1]


def codes_and_lines(findings: list[Finding]) -> list[tuple[str, int]]:
    return [(finding.code, finding.line) for finding in findings]


def apply(data: bytes, finding: Finding) -> bytes:
    assert finding.fix is not None
    return splice(data, sorted(finding.fix.edits, key=lambda edit: edit.start))


@pytest.mark.parametrize("preset", sorted(PRESETS))
def test_presets_in_canonical_order_check_clean(preset: str) -> None:
    path = FIXTURES / f"wiring_preset_{preset.lower()}.xml"
    report = lint_bytes(path.read_bytes(), str(path), LintOptions())
    assert [f for f in report.findings if f.severity >= Severity.WARNING] == []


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


def test_motor_index_invalid_and_unused() -> None:
    name = "wiring_motor_index_invalid.xml"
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


def test_motor_index_unused() -> None:
    name = "wiring_motor_index_unused.xml"
    found = lint(name)
    assert codes_and_lines(found) == [("AL308", line_of(name, "<command_laws>"))]
    assert "index 5 (MOTOR_LEFT) of NB_MOTOR 6 drives no servo" in found[0].message


def test_motor_macro_not_defined_by_type() -> None:
    name = "wiring_macro_wrong_type.xml"
    found = lint(name)
    assert codes_and_lines(found) == [
        ("AL303", line_of(name, "[MOTOR_FRONT]")),
        ("AL303", line_of(name, "[MOTOR_BACK]")),
    ]
    assert "MOTOR_FRONT is not defined by TYPE QUAD_X" in found[0].message
    assert found[0].column == line_text(name, found[0].line).index("MOTOR_FRONT") + 1


def line_text(name: str, line: int) -> str:
    return (FIXTURES / name).read_text().splitlines()[line - 1]


def test_motor_macro_without_type_is_fixed_by_the_table_signs() -> None:
    name = "wiring_macro_no_type.xml"
    found = lint(name)
    assert codes_and_lines(found) == [("AL303", line_of(name, "[MOTOR_FRONT_LEFT]"))]
    assert "selects none" in found[0].message and "index 0" in found[0].message
    fixed = apply((FIXTURES / name).read_bytes(), found[0])
    assert b'value="motor_mixing.commands[0]"' in fixed
    assert [f for f in lint_bytes(fixed, name).findings if f.code.startswith("AL3")] == []


def test_servo_name_contradicts_preset() -> None:
    name = "wiring_servo_name_contradicts.xml"
    found = lint(name)
    assert codes_and_lines(found) == [
        ("AL304", line_of(name, '<set servo="FRONT_LEFT"')),
        ("AL304", line_of(name, '<set servo="FRONT_RIGHT"')),
    ]
    assert found[0].message == (
        "servo FRONT_LEFT is front-left by its name, but it is driven by motor 1, which "
        "QUAD_X (MOTOR_FRONT_RIGHT) places front-right"
    )


def test_servo_name_contradicts_explicit_table() -> None:
    name = "wiring_table_names.xml"
    found = lint(name)
    assert codes_and_lines(found) == [
        ("AL304", line_of(name, f'<set servo="{servo}"'))
        for servo in ("nw_motor", "ne_motor", "se_motor", "sw_motor")
    ]
    assert "ROLL_COEF[1] = 256" in found[1].message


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
    assert len(lint(name)) == 4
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


def test_removed_servo_macro() -> None:
    name = "wiring_removed_servo_macro.xml"
    found = lint(name)
    assert codes_and_lines(found) == [
        ("AL305", line_of(name, f"[SERVO_{servo}]")) for servo in ("FRONT", "RIGHT", "BACK", "LEFT")
    ] + [("AL305", line_of(name, "fs_landing"))]
    assert "use 3 to keep the old meaning" in found[3].message
    assert [f.fix.applicability for f in found if f.fix] == ["safe"] * 4 + ["unsafe"]
    data = (FIXTURES / name).read_bytes()
    for finding in reversed(found):
        data = apply(data, finding)
    assert b"commands[3]" in data and b"fs_landing.commands[0]" in data
    assert [f for f in lint_bytes(data, name).findings if f.code.startswith("AL3")] == []


def test_servo_idx_and_driver_no_macros_resolve() -> None:
    assert lint("wiring_servo_idx_macro.xml") == []


def test_servo_range_order() -> None:
    name = "wiring_servo_range.xml"
    found = lint(name)
    assert codes_and_lines(found) == [
        ("AL306", line_of(name, '<servo name="FRONT"')),
        ("AL306", line_of(name, '<servo name="BACK"')),
    ]
    assert "min 1000, neutral 1900, max 1900" in found[0].message


def test_undeclared_servo() -> None:
    name = "wiring_undeclared_servo.xml"
    found = lint(name)
    assert codes_and_lines(found) == [
        ("AL307", line_of(name, 'servo="front"')),
        ("AL307", line_of(name, 'servo="LEFTT"')),
    ]
    assert "case-sensitive: 'FRONT'" in found[0].message


def test_command_laws_before_servos() -> None:
    name = "wiring_laws_before_servos.xml"
    found = lint(name)
    assert codes_and_lines(found) == [("AL307", line_of(name, "<command_laws>"))]


def test_cross_check_families_run_on_every_corpus_file() -> None:
    files = corpus_files()
    for path in files:
        context = Context(str(path), scan(path.read_bytes()), LintOptions())
        for family in ("wiring", "indi", "nps"):
            for rule in family_rules(family):
                rule.check(context)
    assert len(files) > 900
