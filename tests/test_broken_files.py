"""A file that xml-light rejects (AL002): the parts that read without ambiguity are judged all
the same, their findings marked, without fixes, and the run says so once."""

from __future__ import annotations

import json
import re
import shutil
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from airlint.findings import Finding
from airlint.fixes.loop import FixOptions, fix_bytes
from airlint.math.geometry import PRESETS
from airlint.rules.base import RULES, LintOptions, load_all
from airlint.rules.file.facts import BROKEN_FILE_CHECKED
from airlint.rules.file.gate import IN_BROKEN_FILE
from airlint.rules.linting import FileReport, lint_bytes
from tests.conftest import FIXTURES, run_cli
from tests.test_rules import RULE_FIXTURES, fixture_options

DESCRIPTION = FIXTURES / "AL002_broken_description_table_fail.xml"
UNTERMINATED = FIXTURES / "AL204_broken_file_table_fail.xml"
QUAD = LintOptions(geometry=PRESETS["QUAD_X"].geometry)
ROOT_RE = re.compile(rb"<airframe[^>]*>")


def lint(data: bytes, options: LintOptions | None = None) -> FileReport:
    return lint_bytes(data, "a.xml", options)


def shown(findings: list[Finding]) -> list[tuple[str, str]]:
    """Code and message of each finding other than AL002, the mark taken off."""
    return [(f.code, f.message.removesuffix(IN_BROKEN_FILE)) for f in findings if f.code != "AL002"]


def repaired(data: bytes) -> bytes:
    """The description fixture as its author meant it."""
    return data.replace(b"frame, motors clockwise from front left<description>", b"</description>")


def test_the_table_of_a_file_with_a_second_description_start_tag_is_judged() -> None:
    data = DESCRIPTION.read_bytes()
    report = lint(data)
    assert [f.code for f in report.findings] == ["AL304", "AL002"]
    wiring, broken = report.findings
    assert wiring.in_broken_file and wiring.fix is None and wiring.message.endswith(IN_BROKEN_FILE)
    assert not broken.in_broken_file and report.notes == {BROKEN_FILE_CHECKED}
    sound = lint(repaired(data))
    assert shown(sound.findings) == shown(report.findings) and not sound.notes
    assert not any(f.in_broken_file for f in sound.findings)


def test_only_the_table_reads_when_an_unterminated_tag_may_hide_items() -> None:
    data = UNTERMINATED.read_bytes()
    geometry = PRESETS["QUAD_X"].geometry
    found = lint(data, LintOptions(geometry=geometry)).findings
    assert [(f.code, f.in_broken_file, f.fix) for f in found] == [
        ("AL002", False, None),
        ("AL204", True, None),
    ]
    sound = data.replace(b'max="1900"\n', b'max="1900"/>\n')
    (fixable,) = [f for f in lint(sound, QUAD).findings if f.code == "AL204"]
    assert fixable.fix is not None and shown([fixable]) == shown(found)


def test_no_fix_is_applied_to_a_broken_file() -> None:
    data = UNTERMINATED.read_bytes()
    outcome = fix_bytes(data, "a.xml", FixOptions(QUAD, unsafe=True))
    assert outcome.data == data and not outcome.applied


NAMED_QUAD = b"""<airframe name="q">
  <firmware name="rotorcraft">
    <module name="motor_mixing"/>
  </firmware>
  <servos driver="Pwm">
    <servo name="FRONT_LEFT" no="0" min="1000" neutral="1100" max="1900"/>
    <servo name="FRONT_RIGHT" no="1" min="1000" neutral="1100" max="1900"/>
    <servo name="BACK_RIGHT" no="2" min="1000" neutral="1100" max="1900"/>
    <servo name="BACK_LEFT" no="3" min="1000" neutral="1100" max="1900"/>
  </servos>
  <command_laws>
    <call fun="motor_mixing_run(autopilot_get_motors_on(),FALSE,values)"/>
    <set servo="FRONT_LEFT" value="motor_mixing.commands[0]"/>
    <set servo="FRONT_RIGHT" value="motor_mixing.commands[1]"/>
    <set servo="BACK_RIGHT" value="motor_mixing.commands[2]"/>
    <set servo="BACK_LEFT" value="motor_mixing.commands[3]"/>
  </command_laws>
  <section name="MIXING" prefix="MOTOR_MIXING_">
    <define name="NB_MOTOR" value="4"/>
    <define name="SCALE" value="256"/>
    <define name="ROLL_COEF" value="{  181, -181, -181,  181 }"/>
    <define name="PITCH_COEF" value="{ -181, -181,  181,  181 }"/>
    <define name="YAW_COEF" value="{ -128,  128, -128,  128 }"/>
    <define name="THRUST_COEF" value="{  256,  256,  256,  256 }"/>
  </section>
</airframe>
"""


def codes(data: bytes, options: LintOptions | None = None) -> list[str]:
    """The codes found, once each, in order."""
    return sorted({f.code for f in lint(data, options).findings})


def test_the_named_quad_reports_its_table_in_both_readings() -> None:
    assert codes(NAMED_QUAD, QUAD) == ["AL204", "AL304"]


def test_the_wiring_is_not_judged_when_a_part_of_the_file_does_not_read() -> None:
    broken = NAMED_QUAD.replace(b'<module name="motor_mixing"/>', b'<module name="motor_mixing"')
    assert codes(broken, QUAD) == ["AL002", "AL204"]  # the table alone: AL304 reads the servos


def test_a_broken_item_the_model_reads_leaves_the_table_alone() -> None:
    broken = NAMED_QUAD.replace(b"</servos>", b"")  # the servos hold the rest: which ones?
    assert codes(broken, QUAD) == ["AL002", "AL204"]


def test_a_mixing_section_whose_start_tag_does_not_read_makes_the_table_ambiguous() -> None:
    hidden = b'  <section name="MIXING" prefix="MOTOR_MIXING_"\n    <define name="TYPE" value="QUAD_X"/>\n'
    broken = NAMED_QUAD.replace(b"</airframe>", hidden + b"  </section>\n</airframe>")
    assert codes(broken, QUAD) == ["AL002"]
    commented = NAMED_QUAD.replace(b"</airframe>", b"<!--" + hidden + b"-->\n</airframe>")
    assert codes(commented.replace(b"</servos>", b""), QUAD) == ["AL002", "AL204"]


def test_a_problem_inside_the_section_leaves_it_unjudged() -> None:
    broken = NAMED_QUAD.replace(b'value="256"/>', b'value="256"/>/>', 1)
    assert codes(broken, QUAD) == ["AL002"]


def test_a_section_inside_a_closed_element_is_not_the_airframe_s() -> None:
    inside = NAMED_QUAD.replace(b"  </firmware>\n", b"").replace(
        b"  </section>\n", b"  </section>\n  </firmware>\n"
    )
    broken = inside.replace(b"</servos>", b"")
    assert codes(inside, QUAD) == [] and codes(broken, QUAD) == ["AL002"]


def test_a_geometry_finding_on_a_table_with_a_zero_axis_needs_the_command_laws() -> None:
    tail = NAMED_QUAD.replace(b"{ -128,  128, -128,  128 }", b"{ 0, 0, 0, 0 }")
    laws = b'    <set servo="TAIL" value="@YAW"/>\n  </command_laws>'
    driven = tail.replace(b"  </command_laws>", laws)
    assert "AL201" in codes(tail) and "AL201" not in codes(driven)
    broken = tail.replace(b'<module name="motor_mixing"/>', b'<module name="motor_mixing"')
    assert "AL201" not in codes(broken)  # the laws may drive the yaw: they do not read


def test_the_marks_are_in_json_and_sarif_and_the_note_is_said_once(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    for name in (DESCRIPTION.name, "AL304_plus_frame_swap_fail.xml"):
        shutil.copy(FIXTURES / name, tmp_path / name)
    (tmp_path / "second.xml").write_bytes(DESCRIPTION.read_bytes())
    status, out, err = run_cli(
        capsys, "check", "--isolated", "--no-cache", "--format", "json", str(tmp_path)
    )
    marked = {
        (Path(f["path"]).name, f["code"], f.get("in_broken_file"))
        for f in json.loads(out)["findings"]
    }
    assert (DESCRIPTION.name, "AL304", True) in marked and ("second.xml", "AL304", True) in marked
    assert ("AL304_plus_frame_swap_fail.xml", "AL304", None) in marked
    assert not {item for item in marked if item[1] == "AL002" and item[2] is not None}
    assert status == 1 and err.count("2 files that the build cannot read (AL002)") == 1
    status, out, err = run_cli(
        capsys, "check", "--isolated", "--no-cache", "--format", "sarif", str(tmp_path)
    )
    results = json.loads(out)["runs"][0]["results"]
    marks = [r.get("properties") for r in results if r["ruleId"] == "AL304"]
    assert status == 1 and err.count("2 files that the build cannot read (AL002)") == 1
    assert marks.count({"inBrokenFile": True}) == 2 and None in marks


def test_a_warm_run_keeps_the_marks_and_the_note(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], private_cache: Path
) -> None:
    shutil.copy(DESCRIPTION, tmp_path / DESCRIPTION.name)
    argv = ("check", "--isolated", "--format", "json", "-j", "1", str(tmp_path))
    cold = run_cli(capsys, *argv)
    warm = run_cli(capsys, *argv)
    assert cold == warm and '"in_broken_file": true' in cold[1]
    assert "1 file that the build cannot read (AL002)" in warm[2]


# --- a broken description before any airframe: the findings of the sound one, marked ------------

load_all()
_AIRFRAMES = [
    path
    for path in RULE_FIXTURES
    if ROOT_RE.search(path.read_bytes()) and "AL002" not in path.name and "AL00" not in path.name
]


def _kept(findings: list[Finding], spans: list[tuple[int, int]]) -> list[tuple[str, int, str]]:
    return sorted(
        (f.code, f.start, f.message)
        for f in findings
        if RULES[f.code].family() != "file" and any(a <= f.start and f.end <= b for a, b in spans)
    )


@settings(max_examples=60, deadline=None)
@given(path=st.sampled_from(_AIRFRAMES))
def test_a_file_broken_by_a_second_description_tag_reports_what_the_sound_file_does(
    path: Path,
) -> None:
    """Where every item reads, the broken file's findings are the sound file's, marked."""
    data = path.read_bytes()
    options = fixture_options(data)
    root = ROOT_RE.search(data)
    assert root is not None
    sound = data[: root.end()] + b"<description>d</description>" + data[root.end() :]
    broken = data[: root.end()] + b"<description>d <description>" + data[root.end() :]
    sound_report = lint_bytes(sound, str(path), options)
    broken_report = lint_bytes(broken, str(path), options)
    assert sound_report.document is not None and sound_report.document.root is not None
    spans = [
        (item.start, item.outer_end)
        for item in sound_report.document.root.children
        if item.name != "description"
    ]
    if "AL002" in {f.code for f in sound_report.findings}:
        return  # broken already: not this test's file
    assert all(f.in_broken_file for f in broken_report.findings if f.code != "AL002")
    assert all(f.fix is None for f in broken_report.findings)
    expected = _kept(sound_report.findings, spans)
    found = [
        (c, s, m.removesuffix(IN_BROKEN_FILE)) for c, s, m in _kept(broken_report.findings, spans)
    ]
    assert found == expected


def test_two_mixing_sections_make_the_table_ambiguous() -> None:
    second = NAMED_QUAD.replace(
        b"</airframe>", b'  <section name="M2" prefix="MOTOR_MIXING_"/>\n</airframe>'
    )
    broken = second.replace(b'<module name="motor_mixing"/>', b'<module name="motor_mixing"')
    assert codes(broken, QUAD) == ["AL002"]


def test_a_legacy_section_is_judged_but_by_al109_which_reads_the_firmware() -> None:
    legacy = NAMED_QUAD.replace(b'prefix="MOTOR_MIXING_"', b'prefix="SUPERVISION_"').replace(
        b'name="SCALE" value="256"', b'name="SCALE" value="128"'
    )
    assert {"AL106", "AL109"} <= set(codes(legacy))
    broken = legacy.replace(b'<module name="motor_mixing"/>', b'<module name="motor_mixing"')
    found = codes(broken)
    assert "AL106" in found and "AL109" not in found
