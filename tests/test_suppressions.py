"""Suppression comments, AL900 unused-suppression, and ``check --add-suppressions``."""

from __future__ import annotations

import difflib
import json
import os
import shutil
import stat
from pathlib import Path
from typing import Any

import pytest

from airlint.rules.suppressions import parse
from airlint.source.scanner import scan
from tests.conftest import CORPUS, FIXTURES, corpus_files, run_cli

STABLE = "AL0,AL1,AL2,AL9"  # the families these tests use; others may add findings

TABLE = """\
<?xml version="1.0"?>
<airframe name="t">
  <section name="MIXING" prefix="MOTOR_MIXING_">
    <define name="NB_MOTOR" value="4"/>
    <define name="SCALE" value="256"/>
{duplicate}
    <define name="ROLL_COEF" value="{{ 256, -256, -256, 256 }}"/>
    <define name="PITCH_COEF" value="{{ 256, 256, -256, -256 }}"/>
    <define name="YAW_COEF" value="{{ -256, 256, -256, 256 }}"/>
    <define name="THRUST_COEF" value="{{ 256, 256, 256, 256 }}"/>
  </section>
</airframe>
"""


def findings(capsys: pytest.CaptureFixture[str], path: Path, *argv: str) -> list[dict[str, Any]]:
    status, out, err = run_cli(capsys, "check", "--isolated", "--format", "json", *argv, str(path))
    assert status in (0, 1), err
    result: list[dict[str, Any]] = json.loads(out)["findings"]
    return result


def airframe(tmp_path: Path, duplicate: str, name: str = "t.xml") -> Path:
    path = tmp_path / name
    path.write_text(TABLE.format(duplicate=duplicate))
    return path


def found(capsys: pytest.CaptureFixture[str], path: Path, *argv: str) -> list[str]:
    return [f"{f['line']}:{f['code']}" for f in findings(capsys, path, "--select", STABLE, *argv)]


def apply_fix(data: bytes, finding: dict[str, Any]) -> bytes:
    for edit in sorted(finding["fix"]["edits"], key=lambda e: -e["start_byte"]):
        data = data[: edit["start_byte"]] + edit["content"].encode() + data[edit["end_byte"] :]
    return data


def test_unsuppressed_baseline(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = airframe(tmp_path, '    <define name="SCALE" value="256"/>')
    assert found(capsys, path) == ["6:AL107"]


@pytest.mark.parametrize(
    "duplicate",
    [
        '    <!-- airlint: disable=AL107 same value, harmless -->\n    <define name="SCALE" value="256"/>',
        '    <define name="SCALE" value="256"/> <!-- airlint: disable=AL107 -->',
        '    <define name="SCALE" value="256"/><!--airlint:disable=AL202,AL107-->',
        '    <!-- airlint: disable=AL107 -->\n    <define name="SCALE"\n            value="256"/>',
        '    <!-- airlint: disable-file=AL107 -->\n\n\n    <define name="SCALE" value="256"/>',
    ],
    ids=["line-before", "same-line", "list", "multi-line-tag", "file"],
)
def test_suppressed(tmp_path: Path, capsys: pytest.CaptureFixture[str], duplicate: str) -> None:
    path = airframe(tmp_path, duplicate)
    assert found(capsys, path) == ([] if "AL202" not in duplicate else ["6:AL900"])


def test_a_comment_two_lines_above_does_not_suppress(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = airframe(
        tmp_path, '    <!-- airlint: disable=AL107 -->\n\n    <define name="SCALE" value="256"/>'
    )
    assert found(capsys, path) == ["6:AL900", "8:AL107"]


def test_fixture_suppressions(capsys: pytest.CaptureFixture[str]) -> None:
    result = findings(capsys, FIXTURES / "eco_suppressed.xml", "--select", STABLE)
    assert [(f["line"], f["code"]) for f in result] == [(7, "AL900"), (10, "AL900"), (16, "AL900")]
    assert "unknown code AL999" in result[0]["message"]
    assert "no AL106 finding" in result[1]["message"]
    assert "malformed" in result[2]["message"] and result[2]["fix"] is None
    data = (FIXTURES / "eco_suppressed.xml").read_bytes()
    assert b"disable=AL107 kept until" in apply_fix(data, result[0])  # AL999 dropped, reason kept
    assert b"AL106" not in apply_fix(data, result[1])
    assert len(apply_fix(data, result[1]).splitlines()) == len(data.splitlines()) - 1


def test_unused_suppression_fixes(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    line = '    <define name="SCALE" value="256"/>'
    path = airframe(tmp_path, line.replace("SCALE", "OTHER") + " <!-- airlint: disable=AL107 -->")
    (finding,) = findings(capsys, path, "--select", STABLE)
    assert finding["code"] == "AL900" and finding["name"] == "unused-suppression"
    assert finding["severity"] == "warning" and finding["fix"]["applicability"] == "safe"
    fixed = apply_fix(path.read_bytes(), finding)
    assert fixed == TABLE.format(duplicate=line.replace("SCALE", "OTHER")).encode()


def test_no_al900_for_rules_that_do_not_run(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = airframe(
        tmp_path, '    <!-- airlint: disable=AL107 -->\n    <define name="OTHER" value="1"/>'
    )
    assert found(capsys, path) == ["6:AL900"]
    assert found(capsys, path, "--ignore", "AL107") == []
    assert found(capsys, path, "--ignore", "AL900") == []


def test_al900_can_be_suppressed(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = airframe(
        tmp_path, "    <!-- airlint: disable=AL107 --><!-- airlint: disable-file=AL900 -->"
    )
    assert found(capsys, path) == []


def test_no_al900_in_unreadable_files(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = tmp_path / "broken.xml"
    path.write_text("<airframe>\n  <!-- airlint: disable=AL107 -->\n  <section>\n</airframe>\n")
    assert {f["code"] for f in findings(capsys, path)} == {"AL002"}


def test_parse_directives() -> None:
    document = scan(
        b"<a>\n<!-- airlint: disable=al107, AL202 why -->\n<b\n c='1'/>\n"
        b"<!-- airlint: disable-file=AL001 -->\n<!-- not airlint -->\n<!-- airlint: nope -->\n</a>\n"
    )
    directives, malformed = parse(document)
    assert [(d.file_wide, d.codes, d.lines) for d in directives] == [
        (False, ("AL107", "AL202"), (2, 4)),  # the next line's tag spans lines 3-4
        (True, ("AL001",), (5, 6)),
    ]
    assert len(malformed) == 1


def copy_fixtures(folder: Path) -> list[Path]:
    folder.mkdir()
    names = [
        "eco_problems",
        "eco_multiline",
        "eco_not_wellformed",
        "eco_suppressed",
        "seed_supervision_typo",
    ]
    paths = [Path(shutil.copy(FIXTURES / f"{name}.xml", folder / f"{name}.xml")) for name in names]
    crlf = folder / "crlf.xml"
    crlf.write_bytes((FIXTURES / "eco_problems.xml").read_bytes().replace(b"\n", b"\r\n"))
    one_line = folder / "one_line.xml"
    one_line.write_bytes(
        b'\xef\xbb\xbf<?xml version="1.0"?><airframe name="x"><section name="MIXING" '
        b'prefix="MOTOR_MIXING_"><define name="TYPE" value="QUAD"/></section></airframe>\n'
    )
    return [*paths, crlf, one_line]


def only_insertions(before: bytes, after: bytes) -> list[bytes]:
    """The inserted lines, asserting that no line was changed or removed."""
    old, new = before.splitlines(keepends=True), after.splitlines(keepends=True)
    inserted = []
    for tag, i1, i2, j1, j2 in difflib.SequenceMatcher(
        None, old, new, autojunk=False
    ).get_opcodes():
        assert tag in ("equal", "insert"), (tag, old[i1:i2], new[j1:j2])
        inserted += new[j1:j2] if tag == "insert" else []
    return inserted


def test_add_suppressions_round_trip(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    folder = tmp_path / "airframes"
    paths = copy_fixtures(folder)
    os.chmod(folder / "crlf.xml", 0o640)
    before = {path: path.read_bytes() for path in paths}
    assert all(findings(capsys, path) for path in paths)

    status, out, err = run_cli(capsys, "check", "--isolated", "--add-suppressions", str(folder))
    assert status == 0 and out == ""
    assert err.startswith("airlint: added ") and err.endswith(f" to {len(paths)} files\n")
    assert sorted(os.listdir(folder)) == sorted(path.name for path in paths)  # no temp files left

    status, out, _ = run_cli(capsys, "check", "--isolated", "--format", "json", str(folder))
    assert status == 0 and json.loads(out)["findings"] == []
    one_line = folder / "one_line.xml"
    inserted = {
        path.name: only_insertions(before[path], path.read_bytes())
        for path in paths
        if path != one_line
    }
    assert inserted["eco_problems.xml"] == [
        b"    <!-- airlint: disable=AL107 -->\n",
        b"    <!-- airlint: disable=AL202 -->\n",
    ]
    assert all(text.endswith(b" -->\r\n") for text in inserted["crlf.xml"])
    assert stat.S_IMODE(os.stat(folder / "crlf.xml").st_mode) == 0o640
    # above the tag's first line, indented like it, though the finding is on its second line
    assert (
        b'    <!-- airlint: disable=AL104 -->\n    <define name="TYPE"\n'
        in (folder / "eco_multiline.xml").read_bytes()
    )
    # file-level findings: disable-file on the line after the XML declaration
    assert (
        (folder / "eco_not_wellformed.xml")
        .read_bytes()
        .startswith(b'<?xml version="1.0"?>\n<!-- airlint: disable-file=AL001 -->\n')
    )
    # a finding on the declaration's line: the comment goes right after the declaration
    declaration = b'\xef\xbb\xbf<?xml version="1.0"?>'
    added = b"<!-- airlint: disable=AL104 -->"
    assert one_line.read_bytes() == before[one_line].replace(declaration, declaration + added)

    status, _, err = run_cli(capsys, "check", "--isolated", "--add-suppressions", str(folder))
    assert (status, err) == (0, "airlint: added 0 suppression comments to 0 files\n")


def test_add_suppressions_merges_codes_per_line(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "merge.xml"
    path.write_bytes(
        b'<airframe name="m">\n  <section name="MIXING" prefix="MOTOR_MIXING_">\n\t\t<define name="TYPE" '
        b'value="QUAD_X"/><define name="TYPE" value="QUAD_Y"/>\n  </section>\n</airframe>\n'
    )
    before = path.read_bytes()
    assert found(capsys, path) == ["3:AL107", "3:AL104"]
    run_cli(capsys, "check", "--isolated", "--select", STABLE, "--add-suppressions", str(path))
    assert only_insertions(before, path.read_bytes()) == [
        b"\t\t<!-- airlint: disable=AL104,AL107 -->\n"
    ]
    assert found(capsys, path) == []


def test_add_suppressions_refuses_stdin(capsys: pytest.CaptureFixture[str]) -> None:
    status, _, err = run_cli(capsys, "check", "--add-suppressions", "-")
    assert status == 2 and "standard input" in err


@pytest.mark.slow  # writes a suppression into a copy of every corpus file
def test_add_suppressions_on_the_corpus(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    """Every real airframe: only insertions, and afterwards nothing is reported."""
    corpus_files()
    folder = Path(shutil.copytree(CORPUS, tmp_path / "airframes"))
    for copied in (folder, *folder.rglob("*")):  # a read-only corpus: the writer respects it
        copied.chmod(copied.stat().st_mode | 0o200)
    before = {path: path.read_bytes() for path in folder.rglob("*.xml")}
    status, _, err = run_cli(capsys, "check", "--isolated", "--add-suppressions", str(folder))
    assert status == 0, err
    status, out, _ = run_cli(capsys, "check", "--isolated", "--format", "concise", str(folder))
    assert (status, out) == (0, "")
    changed = 0
    for path, data in before.items():
        after = path.read_bytes()
        if after != data:
            changed += 1
            assert all(b"<!-- airlint: disable" in line for line in only_insertions(data, after)), (
                path
            )
    assert changed > 100
