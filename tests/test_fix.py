"""``airlint fix``: byte-exact edits, safe and unsafe fixes, migrations, diffs and exit codes."""

from __future__ import annotations

import io
import re
import shutil
import subprocess
import sys
from dataclasses import replace
from pathlib import Path

import pytest

from airlint.cli import main
from airlint.findings import Edit, Finding, Fix, Severity
from airlint.fixers.request import FixRequest
from airlint.fixers.style import section_xml
from airlint.fixers.table_fixes import scale_fix
from airlint.fixes.diff import unified_diff
from airlint.fixes.loop import FixOptions, FixOutcome, _select, fix_bytes
from airlint.fixes.pieces import splice
from airlint.fixes.verification import Lint, announced, unannounced
from airlint.math import mixmath
from airlint.math.geometry import load_geometry
from airlint.math.layout import Geometry, Rotor
from airlint.model.mixing import MixingTable
from airlint.rules.base import LintOptions
from airlint.rules.linting import lint_bytes
from airlint.rules.structure import al106_coef_exceeds_scale, al107_duplicate_define
from airlint.source.edits import remove_element
from airlint.source.scanner import Document, Element
from tests.conftest import FIXTURES, GEOMETRIES, run_cli

FIX_FIXTURES = [*sorted(FIXTURES.glob("fix_*.xml")), FIXTURES / "seed_supervision_typo.xml"]
SEED_GEOMETRY = GEOMETRIES / "seed_hexa.toml"


def copy(tmp_path: Path, name: str) -> Path:
    target = tmp_path / name
    shutil.copyfile(FIXTURES / name, target)
    return target


def fix(
    data: bytes,
    unsafe: bool = False,
    geometry: str | None = None,
    request: FixRequest | None = None,
    enabled: set[str] | None = None,
) -> FixOutcome:

    options = LintOptions(
        geometry=load_geometry(geometry) if geometry else None,
        fix_request=request or FixRequest(),
    )
    if enabled is not None:
        options.enabled = enabled.__contains__
    return fix_bytes(data, "x.xml", FixOptions(options, unsafe))


def assert_exact(outcome: FixOutcome) -> None:
    """The result is the original with exactly the reported changes, each inside applied spans."""
    assert outcome.error is None
    assert splice(outcome.original, outcome.changes) == outcome.data
    spans = sorted(span for applied in outcome.applied for span in applied.spans)
    for change in outcome.changes:
        assert any(start <= change.start and change.end <= end for start, end in _merge(spans)), (
            change
        )


def _merge(spans: list[tuple[int, int]]) -> list[tuple[int, int]]:
    merged: list[tuple[int, int]] = []
    for start, end in spans:
        if merged and start <= merged[-1][1]:
            merged[-1] = (merged[-1][0], max(end, merged[-1][1]))
        else:
            merged.append((start, end))
    return merged


def codes(outcome: FixOutcome) -> list[str]:
    return [applied.codes for applied in outcome.applied]


# --- the core ------------------------------------------------------------------------------------


def test_safe_fix_changes_only_its_bytes_and_second_run_is_a_no_op() -> None:
    data = (FIXTURES / "fix_single_quotes.xml").read_bytes()
    outcome = fix(data)
    assert_exact(outcome)
    assert codes(outcome) == ["AL101"]
    assert outcome.data == data.replace(b"name='NB_MOTOR' value='3'", b"name='NB_MOTOR' value='4'")
    assert outcome.changes == (Edit(data.index(b"'3'") + 1, data.index(b"'3'") + 2, b"4"),)
    assert outcome.hidden_unsafe == 1  # AL601 needs --unsafe-fixes
    assert not fix(outcome.data).changed


@pytest.mark.parametrize("path", FIX_FIXTURES, ids=lambda p: p.name)
@pytest.mark.parametrize("unsafe", [False, True], ids=["safe", "unsafe"])
def test_every_fixture_is_exact_and_idempotent(path: Path, unsafe: bool) -> None:
    geometry = str(SEED_GEOMETRY) if "hexa" in path.name or "seed" in path.name else None
    outcome = fix(path.read_bytes(), unsafe, geometry)
    assert_exact(outcome)
    again = fix(outcome.data, unsafe, geometry)
    assert not again.changed and again.error is None


def test_crlf_survives_and_inserted_lines_use_crlf() -> None:
    data = (FIXTURES / "fix_crlf.xml").read_bytes()
    outcome = fix(data, unsafe=True)
    assert_exact(outcome)
    assert codes(outcome) == ["AL101", "AL109"]  # safe first, so the migration sees NB_MOTOR 4
    new = outcome.data
    assert new.count(b"\n") == new.count(b"\r\n")
    assert b"trailing spaces kept here:   \r\n" in new
    assert (
        b"  <command_laws>\r\n"
        b'    <call fun="motor_mixing_run(autopilot_motors_on,FALSE,values)"/>\r\n'
        b'    <set servo="NW" value="motor_mixing.commands[0]"/>\r\n'
    ) in new
    assert b'<servo name="SE" no="2" min="1000" neutral="1100" max="1900"/>\r\n' in new
    assert b"MIN_MOTOR" not in new and b"MAX_MOTOR" not in new


def test_tabs_survive_and_new_lines_are_indented_with_tabs() -> None:
    data = (FIXTURES / "fix_tabs.xml").read_bytes()
    outcome = fix(data, unsafe=True, request=FixRequest(prefer="table"))
    assert_exact(outcome)
    assert codes(outcome) == ["AL107", "AL109"]  # --prefer table keeps tables equal to a preset
    new = outcome.data
    assert b"\t<command_laws>\n\t\t<call fun=" in new and b"\t</command_laws>\n\t<section" in new
    assert b'\t\t<servo name="C"\tno="2" min="1000" neutral="1150" max="1950"/>\n' in new
    assert b'\t\t<define name="ROLL_COEF"\tvalue="{\t181,\t-181,\t-181,\t181 }"/>\n' in new
    assert new.count(b'name="SCALE"') == 1
    assert not re.search(rb"\n {2,}<", new)  # no line indented with spaces


def test_single_quotes_and_spaced_closing_are_kept_in_new_defines() -> None:
    data = (FIXTURES / "fix_single_quotes.xml").read_bytes()
    outcome = fix(data, unsafe=True)
    assert_exact(outcome)
    assert codes(outcome) == ["AL101", "AL601"]
    assert (
        b"  <section name='MIXING' prefix='MOTOR_MIXING_'>\n"
        b"    <define name='TRIM_ROLL' value='0' />\n"
        b"    <define name='TYPE' value='QUAD_X' />\n"
        b"    <define name='REVERSE' value='TRUE' />\n"
        b"  </section>\n"
    ) in outcome.data
    assert b'"' not in outcome.data


def test_latin1_bytes_are_kept_and_scale_fix_gives_the_gain_change() -> None:
    data = (FIXTURES / "fix_latin1.xml").read_bytes()
    outcome = fix(data, unsafe=True)
    assert_exact(outcome)
    assert codes(outcome) == ["AL107", "AL106"]
    expected = data.replace(b'    <define name="TRIM_YAW" value="0"/>\n', b"", 1).replace(
        b'name="SCALE" value="255"', b'name="SCALE" value="256"'
    )
    assert outcome.data == expected
    assert b"d'\xe9cole" in outcome.data and b'description="\xe9chelle"' in outcome.data
    message = outcome.applied[1].fix.message
    assert "set SCALE to 256" in message and "roll x1.004, pitch x1.004, yaw x1.004" in message
    assert outcome.applied[1].fix.applicability == "unsafe"


# --- unsafe fixes --------------------------------------------------------------------------------


def test_prefer_type_drops_the_ignored_table() -> None:
    data = (FIXTURES / "fix_type_and_table.xml").read_bytes()
    outcome = fix(data, unsafe=True, enabled={"AL103"})
    assert_exact(outcome)
    assert codes(outcome) == ["AL103"] and len(outcome.applied[0].findings) == 6
    new = outcome.data.decode()
    assert '<define name="TYPE" value="QUAD_X"/>' in new and "REVERSE" in new
    assert not re.search("NB_MOTOR|SCALE|_COEF", new.split("<section")[1])
    assert "commands[MOTOR_FRONT_LEFT]" in new
    assert "motor_mixing already uses the preset" in outcome.applied[0].fix.message


def test_prefer_table_drops_type_and_numbers_the_motor_macros() -> None:
    data = (FIXTURES / "fix_type_and_table.xml").read_bytes()
    outcome = fix(data, unsafe=True, request=FixRequest(prefer="table"), enabled={"AL103"})
    assert_exact(outcome)
    new = outcome.data.decode()
    assert "TYPE" not in new and "REVERSE" not in new
    assert 'value="motor_mixing.commands[0]"' in new and 'value="motor_mixing.commands[3]"' in new
    message = outcome.applied[0].fix.message
    assert "mixes with the table instead of the preset" in message
    # 181 became 256; the table's yaw is the preset's with REVERSE
    assert "multiply the stabilization gains by roll x0.707, pitch x0.707, yaw x1 " in message


def test_table_equal_to_preset_becomes_type_and_expand_type_reverses_it() -> None:
    data = (FIXTURES / "fix_legacy_servos.xml").read_bytes()
    migrated = fix(data, unsafe=True)
    assert codes(migrated) == ["AL109", "AL601"]
    assert b'<define name="TYPE" value="QUAD_PLUS"/>' in migrated.data
    expanded = fix(migrated.data, unsafe=True, request=FixRequest(expand_type=True))
    assert_exact(expanded)
    assert codes(expanded) == ["AL603"]
    assert (
        b'    <define name="NB_MOTOR"    value="4"/>\n'
        b'    <define name="SCALE"       value="256"/>\n'
        b'    <define name="ROLL_COEF"   value="{    0, -256,    0,  256 }"/>\n'
        b'    <define name="PITCH_COEF"  value="{  256,    0, -256,    0 }"/>\n'
        b'    <define name="YAW_COEF"    value="{ -128,  128, -128,  128 }"/>\n'
        b'    <define name="THRUST_COEF" value="{  256,  256,  256,  256 }"/>\n'
    ) in expanded.data
    assert not fix(expanded.data, unsafe=True, request=FixRequest(expand_type=True)).changed


def test_expand_type_numbers_the_motor_macros() -> None:
    data = (FIXTURES / "fix_type_only.xml").read_bytes()
    assert not fix(data, unsafe=True).changed  # AL603 only on request
    outcome = fix(data, unsafe=True, request=FixRequest(expand_type=True))
    assert_exact(outcome)
    new = outcome.data.decode()
    assert "MOTOR_FRONT" not in new and 'servo="LEFT"  value="motor_mixing.commands[3]"' in new
    assert '<define name="TRIM_ROLL" value="0"/>' in new and "TYPE" not in new


def _columns(data: bytes) -> list[list[int]]:
    arrays = re.findall(rb'_COEF" +value="\{([^}]*)\}"', data)
    return [[int(v) for v in array.split(b",")] for array in arrays]


def test_normalization_change_gives_the_gain_factors() -> None:

    data = (FIXTURES / "fix_wiki_hexa.xml").read_bytes()
    request = FixRequest(normalization="paparazzi")
    exact = mixmath.table_for(load_geometry(str(SEED_GEOMETRY)), "paparazzi", 256, "4dof")
    declared = fix(data, unsafe=True, geometry=str(SEED_GEOMETRY), request=request)
    assert_exact(declared)
    assert codes(declared) == ["AL602"]
    assert re.search(
        r"from wiki to paparazzi \(.*seed_hexa.toml, 4dof model, SCALE 256\): "
        r"multiply the stabilization gains by roll x0.379, pitch x0.381, yaw x2 to "
        r"keep the loop gains",
        declared.applied[0].fix.message,
    )
    roll = ", ".join(f"{v:4d}" for v in exact.roll)
    assert f'"ROLL_COEF"   value="{{ {roll} }}"'.encode() in declared.data
    assert _columns(declared.data) == [list(column) for column in exact.columns]
    implied = fix(data, unsafe=True, request=request)  # a wiki table gives the layout in metres
    assert_exact(implied)
    assert "(the implied layout, 4dof model, SCALE 256)" in implied.applied[0].fix.message
    for got, want in zip(_columns(implied.data), exact.columns):
        assert all(abs(a - b) <= 1 for a, b in zip(got, want))
    for outcome in (declared, implied):
        assert not fix(outcome.data, unsafe=True, request=request).changed


def test_normalization_is_not_guessed_when_the_implied_layout_does_not_decide_it() -> None:

    h_quad = Geometry(
        (Rotor(0.2, -0.35, -1), Rotor(0.2, 0.35, 1), Rotor(-0.2, 0.35, -1), Rotor(-0.2, -0.35, 1))
    )
    table = mixmath.table_for(h_quad, "per-axis", 256, "4dof")  # the aspect ratio is lost
    data = f"<airframe>\n{section_xml(table.columns, 256, [])}\n</airframe>\n".encode()
    report = lint_bytes(
        data, "x.xml", LintOptions(fix_request=FixRequest(normalization="paparazzi"))
    )
    (finding,) = [f for f in report.findings if f.code == "AL602"]
    assert finding.fix is None and "declare the layout with --geometry" in finding.message


def test_migration_checks_clean_apart_from_what_it_left_undone(tmp_path: Path) -> None:
    """Every finding check reports after the migration was there before it or is a step the
    message names by its code ("[AL105]"); see tests/test_migration.py for the corpus run."""
    for name in ("fix_legacy_servos.xml", "fix_crlf.xml", "fix_tabs.xml", "fix_legacy_laws.xml"):
        data = (FIXTURES / name).read_bytes()
        before = {f.code for f in fix(data).report.findings} - {"AL109"}
        outcome = fix(data, unsafe=True)
        (migration,) = [a for a in outcome.applied if a.codes == "AL109"]
        named = set(re.findall(r"\[(AL\d{3})\]", migration.fix.message))
        for finding in outcome.report.findings:
            assert finding.code in before | named, (name, finding.message)
    clean = fix((FIXTURES / "fix_legacy_servos.xml").read_bytes(), unsafe=True)
    assert clean.report.findings == []
    named = set(re.findall(r"\[(AL\d{3})\]", clean.applied[0].fix.message))
    assert named == {"AL601"} and codes(clean) == ["AL109", "AL601"]  # its safe fix follows
    seed = fix((FIXTURES / "seed_supervision_typo.xml").read_bytes(), True, str(SEED_GEOMETRY))
    assert codes(seed) == ["AL204"]  # no driver in the file: the migration is refused
    (refusal,) = [f for f in seed.report.findings if f.code == "AL109"]
    assert refusal.fix is None
    assert "by hand (no migration: the flight targets load no actuators" in refusal.message


def test_migration_rewrites_existing_laws_and_lists_what_it_cannot_prove() -> None:
    data = (FIXTURES / "fix_legacy_laws.xml").read_bytes()
    outcome = fix(data, unsafe=True, enabled={"AL109"})
    assert_exact(outcome)
    new = outcome.data.decode()
    assert '<call fun="motor_mixing_run(autopilot_motors_on,FALSE,values)"/>' in new
    assert '<set servo="RIGHT" value="motor_mixing.commands[2]"/>' in new
    assert '<servo name="BACK"  no="1" min="0" neutral="3" max="200"/>' in new
    assert '<define name="MIN_MOTOR_STARTUP" value="10"/>' in new
    message = outcome.applied[0].fix.message
    for undone in ("MIN_MOTOR_STARTUP 10 was kept", "autopilot_get_motors_on()"):
        assert undone in message.partition("left undone:")[2]


def test_migration_without_servos_comments_out_stop_motor() -> None:
    data = (FIXTURES / "fix_legacy_servos.xml").read_bytes()
    no_servos = re.sub(rb"  <servos.*?</servos>\n", b"", data, flags=re.S)
    outcome = fix(no_servos, unsafe=True, enabled={"AL109"})
    assert_exact(outcome)
    assert (
        b'<!-- not migrated, set the motor servos\' min from <define name="STOP_MOTOR" value="1000"/> -->'
        in outcome.data
    )
    assert b'<define name="MIN_MOTOR"  value="1100"/>' in outcome.data  # #error until moved
    message = outcome.applied[0].fix.message
    assert "the motor servos are unknown (no <servos> declare the motors)" in message


# --- the fixer's guarantees ----------------------------------------------------------------------


def _finding(code: str, start: int, fix_: Fix | None) -> Finding:
    return Finding("x", code, "n", Severity.ERROR, "m", start, start + 1, 1, 1, 1, 2, fix_)


def test_overlapping_fixes_wait_for_the_next_round_and_safe_ones_go_first() -> None:
    first = Fix("safe", "a", (Edit(0, 4, b"x"),))
    overlapping = Fix("safe", "b", (Edit(3, 6, b"y"),))
    touching_insert = Fix("safe", "c", (Edit(4, 4, b"z"),))
    apart = Fix("safe", "d", (Edit(6, 7, b"w"),))
    unsafe = Fix("unsafe", "e", (Edit(9, 9, b"u"),))
    findings = [
        _finding("AL101", i, f)
        for i, f in enumerate([first, overlapping, touching_insert, apart, unsafe])
    ]
    findings.append(_finding("AL107", 5, first))  # the same fix for another finding
    chosen = _select(findings, unsafe=True)
    assert list(chosen) == [first, apart] and len(chosen[first]) == 2
    assert list(_select(findings[4:5], unsafe=True)) == [unsafe]
    assert not _select(findings[4:5], unsafe=False)


def test_a_fix_that_breaks_the_file_is_refused(monkeypatch: pytest.MonkeyPatch) -> None:
    data = (FIXTURES / "fix_latin1.xml").read_bytes()

    def broken(document: Document, table: object) -> Fix | None:
        start = document.data.find(b"</section>")
        if start < 0:  # the broken file, linted again: its intact parts still are
            return None
        return Fix("unsafe", "break it", (Edit(start, start + 2, b""),))

    monkeypatch.setattr(al106_coef_exceeds_scale, "scale_fix", broken)
    outcome = fix(data, unsafe=True)
    assert outcome.data == data and not outcome.changed and outcome.applied == []
    assert outcome.error is not None and "introduce AL002" in outcome.error


def test_a_fix_that_does_not_fix_is_refused(monkeypatch: pytest.MonkeyPatch) -> None:
    data = (FIXTURES / "fix_latin1.xml").read_bytes()

    def useless(document: Document, table: object) -> Fix:
        start = document.data.index(b"<!--") + 4
        return Fix("unsafe", "touch a comment", (Edit(start, start, b" "),))

    monkeypatch.setattr(al106_coef_exceeds_scale, "scale_fix", useless)
    outcome = fix(data, unsafe=True)
    assert not outcome.changed and outcome.error is not None
    assert "'touch a comment' did not remove AL106" in outcome.error


MARKER = b"  <!-- airlint: SCALE was 255 -->\n"  # read as a malformed suppression (AL900)


def _scale_fix_with_marker(monkeypatch: pytest.MonkeyPatch, note: str) -> None:
    """AL106's fix, plus a marker comment above the section, its message ending in ``note``."""

    def marked(document: Document, table: MixingTable) -> Fix | None:
        fix_ = scale_fix(document, table)
        if fix_ is None:
            return None
        at = document.data.index(b"  <section")
        return replace(fix_, message=fix_.message + note, edits=(*fix_.edits, Edit(at, at, MARKER)))

    monkeypatch.setattr(al106_coef_exceeds_scale, "scale_fix", marked)


def test_a_fix_that_brings_a_finding_it_does_not_announce_is_refused(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """The fixer's own output must not trigger a finding: the marker comment is AL900."""
    data = (FIXTURES / "fix_latin1.xml").read_bytes()
    _scale_fix_with_marker(monkeypatch, "")
    outcome = fix(data, unsafe=True)
    assert_exact(outcome)
    assert codes(outcome) == ["AL107"]  # the other fix is applied
    assert outcome.data == data.replace(b'    <define name="TRIM_YAW" value="0"/>\n', b"", 1)
    (refused,) = outcome.refused
    assert refused.codes == "AL106" and refused.line == 6 and refused.round == 2
    assert refused.fix.message.startswith("set SCALE to 256")
    assert refused.reason.startswith("it would bring AL900 (malformed suppression;")
    assert "at line 4 of its result" in refused.reason
    assert [f.code for f in outcome.report.findings] == ["AL106"]  # still reported
    again = fix(outcome.data, unsafe=True)
    assert not again.changed and again.error is None and len(again.refused) == 1


def test_a_fix_that_announces_its_consequence_is_kept(monkeypatch: pytest.MonkeyPatch) -> None:
    data = (FIXTURES / "fix_latin1.xml").read_bytes()
    _scale_fix_with_marker(monkeypatch, "; the marker comment is reported [AL900]")
    outcome = fix(data, unsafe=True)
    assert_exact(outcome)
    assert codes(outcome) == ["AL107", "AL106"] and outcome.refused == []
    assert MARKER in outcome.data
    assert [f.code for f in outcome.report.findings] == ["AL900"]


def test_only_the_fix_that_brings_the_finding_is_refused_in_its_round(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    """Two fixes of one round: the one whose output is a marker comment is refused, the other
    is applied, and the next round's fix sees the file they leave."""
    data = (FIXTURES / "fix_latin1.xml").read_bytes()
    trim = b'    <define name="TRIM_ROLL" value="0"/>\n'
    data = data.replace(
        b'    <define name="TRIM_YAW"', trim + trim + b'    <define name="TRIM_YAW"', 1
    )

    def marked(document: Document, element: Element) -> Edit:
        edit = remove_element(document, element)
        if b"TRIM_YAW" in document.data[element.start : element.end]:
            return replace(edit, content=b"    <!-- airlint: removed TRIM_YAW -->\n")
        return edit

    monkeypatch.setattr(al107_duplicate_define, "remove_element", marked)
    outcome = fix(data, unsafe=True)
    assert_exact(outcome)
    assert codes(outcome) == ["AL107", "AL106"]
    assert outcome.applied[0].fix.message == "remove the earlier TRIM_ROLL"
    (refused,) = outcome.refused
    assert refused.fix.message == "remove the earlier TRIM_YAW" and refused.round == 1
    assert "AL900" in refused.reason
    assert outcome.data.count(trim) == 1 and outcome.data.count(b'"TRIM_YAW"') == 2
    assert [f.code for f in outcome.report.findings] == ["AL107"]


def _lint_finding(code: str, start: int, message: str, severity: Severity) -> Finding:
    return Finding("x", code, "n", severity, message, start, start + 3, 1, 1, 1, 4)


def test_findings_are_matched_across_the_edits_by_place_then_by_message() -> None:
    error, info = Severity.ERROR, Severity.INFO
    before = [
        _lint_finding("AL204", 10, "ROLL_COEF[5] is 72 (line 13)", error),
        _lint_finding("AL501", 40, "order", Severity.WARNING),
    ]
    edits = [Edit(0, 0, b"12345")]  # five bytes inserted before both
    moved = [
        _lint_finding("AL204", 15, "ROLL_COEF[5] is 72 (line 14)", error),  # same place
        _lint_finding("AL501", 90, "order", Severity.WARNING),  # same message
    ]
    assert unannounced(before, moved, edits, set()) == []
    renumbered = [_lint_finding("AL204", 70, "ROLL_COEF[5] is 73 (line 20)", error)]
    assert unannounced(before, renumbered, edits, set()) == []  # numbers do not count
    other = _lint_finding("AL204", 70, "PITCH_COEF[1] is 3", error)
    assert unannounced(before, [*moved, other], edits, set()) == [other]
    assert unannounced(before, [*moved, other], edits, {"AL204"}) == []
    twice = [*moved, _lint_finding("AL501", 95, "order", Severity.WARNING)]
    assert unannounced(before, twice, edits, set()) == twice[2:]  # each explains one
    revealed = _lint_finding("AL601", 15, "the table equals QUAD_X", info)
    assert unannounced(before, [*moved, revealed], edits, set()) == []  # info: harmless
    assert announced("left undone: x [AL105]; y [AL301], z [ALxyz]") == {"AL105", "AL301"}


@pytest.mark.slow
def test_every_fixture_fixed_with_unsafe_fixes_brings_no_unannounced_finding() -> None:
    """What check reports after `fix --unsafe-fixes` was there before, or an applied fix's
    message names its code; info findings (a table that now equals a preset) aside."""
    seen = 0
    for path in sorted(FIXTURES.glob("*.xml")):
        sidecar = path.with_suffix(".geometry.toml")
        geometry = str(sidecar) if sidecar.exists() else None
        if geometry is None and ("hexa" in path.name or "seed" in path.name):
            geometry = str(SEED_GEOMETRY)
        data = path.read_bytes()
        outcome = fix(data, True, geometry)
        assert outcome.error is None, (path.name, outcome.error)
        seen += outcome.changed
        assert_nothing_unannounced(data, outcome, geometry)
    assert seen > 20


def assert_nothing_unannounced(data: bytes, outcome: FixOutcome, geometry: str | None) -> None:
    """The result's warnings and errors were in the original or are announced, both by code
    alone and finding by finding (matched through the composed changes)."""
    options = LintOptions(geometry=load_geometry(geometry) if geometry else None)
    before = Lint(data, outcome.path, options).visible.findings
    named = {code for applied in outcome.applied for code in announced(applied.fix.message)}
    serious = [f for f in outcome.report.findings if f.severity >= Severity.WARNING]
    unexplained = {f.code for f in serious} - {f.code for f in before} - named
    assert not unexplained, (outcome.path, unexplained)
    new = unannounced(before, outcome.report.findings, outcome.changes, named)
    assert not new, (outcome.path, [(f.code, f.line, f.message) for f in new])


def test_only_enabled_rules_are_fixed() -> None:
    data = (FIXTURES / "fix_latin1.xml").read_bytes()
    outcome = fix(data, unsafe=True, enabled={"AL106"})
    assert (
        codes(outcome) == ["AL106"]
        and b'"TRIM_YAW" value="0"/>\n    <define name="TRIM_YAW"' in outcome.data
    )
    assert [f.code for f in outcome.report.findings] == []  # AL107 is disabled, not reported


# --- the command ---------------------------------------------------------------------------------


def test_fix_writes_in_place_and_reports(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = copy(tmp_path, "fix_latin1.xml")
    original = path.read_bytes()
    status, out, err = run_cli(capsys, "fix", "--show-fixes", str(path))
    assert status == 0
    assert out.splitlines()[0] == f"{path}:8: AL107 remove the earlier TRIM_YAW"
    assert "1 unsafe fix left out (--unsafe-fixes)" in err
    assert path.read_bytes() == original.replace(
        b'    <define name="TRIM_YAW" value="0"/>\n', b"", 1
    )
    status, out, err = run_cli(capsys, "fix", "--unsafe-fixes", "--exit-non-zero-on-fix", str(path))
    assert status == 1 and b'"SCALE" value="256"' in path.read_bytes()
    assert run_cli(capsys, "fix", "--unsafe-fixes", "--exit-non-zero-on-fix", str(path))[0] == 0


def test_fix_writes_what_the_fixes_left_after_a_refusal(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    path = copy(tmp_path, "fix_latin1.xml")
    original = path.read_bytes()
    _scale_fix_with_marker(monkeypatch, "")
    status, out, err = run_cli(capsys, "fix", "--unsafe-fixes", "--show-fixes", str(path))
    assert status == 0 and "airlint: error" not in err, err
    assert out.splitlines()[0] == f"{path}:8: AL107 remove the earlier TRIM_YAW"
    assert "AL106" in out  # the refused fix's finding is still reported
    assert path.read_bytes() == original.replace(
        b'    <define name="TRIM_YAW" value="0"/>\n', b"", 1
    )
    assert run_cli(capsys, "fix", "--unsafe-fixes", "--diff", str(path))[:2] == (0, "")


def test_exit_status_follows_check_on_the_result(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = copy(tmp_path, "seed_supervision_typo.xml")
    status, out, _ = run_cli(capsys, "fix", str(path), "--geometry", str(SEED_GEOMETRY))
    assert status == 0 and "AL109" in out  # the typo is fixed; the warning remains
    fixed = path.read_bytes()
    status, out, _ = run_cli(capsys, "fix", "--unsafe-fixes", str(path))
    assert status == 0 and "AL109" in out  # no driver shown: the migration is refused
    assert path.read_bytes() == fixed


@pytest.mark.parametrize("name", ["fix_crlf.xml", "fix_latin1.xml", "fix_tabs.xml"])
def test_diff_is_accepted_by_git_apply(
    tmp_path: Path,
    capfdbinary: pytest.CaptureFixture[bytes],
    monkeypatch: pytest.MonkeyPatch,
    name: str,
) -> None:

    if shutil.which("git") is None:
        pytest.skip("git is not installed")
    monkeypatch.chdir(tmp_path)
    (tmp_path / "sub").mkdir()
    path = Path("sub") / name
    shutil.copyfile(FIXTURES / name, path)
    original = path.read_bytes()
    assert main(["fix", "--diff", "--unsafe-fixes", str(path)]) == 1
    diff = capfdbinary.readouterr().out
    assert path.read_bytes() == original
    assert diff.startswith(f"--- a/sub/{name}\n+++ b/sub/{name}\n".encode())
    subprocess.run(["git", "init", "-q"], check=True)
    subprocess.run(["git", "apply", "-"], input=diff, check=True)
    assert path.read_bytes() == fix(original, unsafe=True).data
    assert main(["fix", "--diff", "--unsafe-fixes", str(path)]) == 0
    assert capfdbinary.readouterr().out == b""


def test_diff_keeps_bytes_and_marks_a_missing_final_newline(tmp_path: Path) -> None:
    path = copy(tmp_path, "fix_latin1.xml")
    assert unified_diff(b"a\xe9\r\nb", b"a\xe9\r\nc", str(path)).endswith(
        b"-b\n\\ No newline at end of file\n+c\n\\ No newline at end of file\n"
    )
    data = path.read_bytes()
    diff = unified_diff(data, fix(data).data, str(path))
    assert b"d'\xe9cole" not in diff  # unchanged lines far from the edit are not in the hunk
    assert b'-    <define name="TRIM_YAW" value="0"/>\n' in diff


def test_stdin_is_fixed_to_stdout(
    monkeypatch: pytest.MonkeyPatch, capfdbinary: pytest.CaptureFixture[bytes]
) -> None:

    data = (FIXTURES / "fix_crlf.xml").read_bytes()
    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(data)))
    status = main(["fix", "-", "--stdin-filename", "crlf.xml"])
    captured = capfdbinary.readouterr()
    assert status == 0
    assert captured.out == data.replace(b'"NB_MOTOR" value="6"', b'"NB_MOTOR" value="4"')
    assert b"crlf.xml:12:3: AL109" in captured.err


# --- configuration and suppression comments ------------------------------------------------------


def test_suppressed_findings_are_not_fixed(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = copy(tmp_path, "fix_single_quotes.xml")
    data = path.read_bytes().replace(
        b"    <define name='NB_MOTOR'",
        b"    <!-- airlint: disable=AL101 kept on purpose -->\n    <define name='NB_MOTOR'",
    )
    path.write_bytes(data)
    assert run_cli(capsys, "fix", str(path))[0] == 0
    assert path.read_bytes() == data
    stale = data.replace(b"value='3'", b"value='4'")  # now the suppression is unused: AL900
    path.write_bytes(stale)
    status, out, _ = run_cli(capsys, "fix", "--show-fixes", str(path))
    assert status == 0 and "AL900 remove the suppression" in out
    assert path.read_bytes() == stale.replace(
        b"    <!-- airlint: disable=AL101 kept on purpose -->\n", b""
    )


def test_configured_normalization_geometry_and_fail_level(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tmp_path)
    shutil.copyfile(FIXTURES / "fix_wiki_hexa.xml", tmp_path / "hexa.xml")
    shutil.copyfile(FIXTURES / "fix_latin1.xml", tmp_path / "latin.xml")
    shutil.copyfile(SEED_GEOMETRY, tmp_path / "hexa.toml")
    (tmp_path / "airlint.toml").write_text(
        'normalization = "paparazzi"\nfail-on = "warning"\n[geometry]\n"hexa.xml" = "hexa.toml"\n'
    )
    status, out, _ = run_cli(capsys, "check", "hexa.xml")
    assert (
        status == 0
        and "AL602 [info] the table follows the wiki normalization, not paparazzi" in out
    )
    status, out, _ = run_cli(capsys, "fix", "--unsafe-fixes", "--show-fixes", "hexa.xml")
    assert status == 0, out
    assert re.search(
        r"hexa.xml:4: AL602 re-normalize the table from wiki to paparazzi \(\S*hexa.toml, 4dof", out
    )
    assert run_cli(capsys, "check", "hexa.xml")[:2] == (0, "no problems in 1 file\n")
    # AL106 (info: 256 with SCALE 255) is left: fails at fail-on info only
    assert run_cli(capsys, "fix", "latin.xml")[0] == 0
    status, out, _ = run_cli(capsys, "fix", "--config", "fail-on='info'", "latin.xml")
    assert status == 1 and "AL106" in out
    assert run_cli(capsys, "fix", "--config", "fail-on='error'", "latin.xml")[0] == 0


def test_migration_rewrites_references_to_its_defines() -> None:
    data = (FIXTURES / "fix_legacy_servos.xml").read_bytes()
    data = data.replace(
        b'"{    0, -256,    0,  256 }"', b'"{    0, -SUPERVISION_SCALE, 0, SUPERVISION_SCALE }"'
    )
    data = data.replace(
        b"  <firmware",
        b'  <section name="OTHER" prefix="OTHER_">\n'
        b'    <define name="T" value="SUPERVISION_TRIM_A + SUPERVISION_STOP_MOTOR + SUPERVISION_X"/>\n'
        b"  </section>\n\n  <firmware",
    )
    outcome = fix(data, unsafe=True, enabled={"AL109"})
    assert_exact(outcome)
    assert b'"{    0, -MOTOR_MIXING_SCALE, 0, MOTOR_MIXING_SCALE }"' in outcome.data
    assert (
        b'value="MOTOR_MIXING_TRIM_ROLL + SUPERVISION_STOP_MOTOR + SUPERVISION_X"' in outcome.data
    )
    message = outcome.applied[0].fix.message
    assert (
        "left undone: SUPERVISION_STOP_MOTOR is still referenced but no longer defined" in message
    )


def test_the_command_says_why_a_fix_was_refused(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The swap of AL304 would leave the NPS names (AL501) out of order, which its message does
    not announce (the gazebo thrusts and torques keep it from reordering them): the fixer
    refuses it, and the command says so on standard error."""
    target = copy(tmp_path, "AL304_nps_thrusts_swap_fail.xml")
    before = target.read_bytes()
    status, _, err = run_cli(capsys, "fix", "--unsafe-fixes", str(target))
    assert status == 0 and target.read_bytes() == before
    (note,) = [line for line in err.splitlines() if "fix not applied" in line]
    assert note.startswith(f"airlint: note: {target}:") and ": AL304 fix not applied: " in note
    assert "it would bring AL501" in note
