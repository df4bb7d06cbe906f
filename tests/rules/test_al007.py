"""AL007 doctype-not-found: only in a whole Paparazzi tree; elsewhere the run says it once."""

from __future__ import annotations

from pathlib import Path

from airlint.rules.base import LintOptions
from airlint.rules.engine import lint_bytes
from airlint.rules.file.reading import dtd_unchecked
from tests.test_rules import findings_of

CODE = "AL007"
DATA = b'<!DOCTYPE airframe SYSTEM "../airframe.dtd">\n<airframe name="a"/>\n'


def test_failing_fixture() -> None:
    found = findings_of("AL007_doctype_not_found_fail.xml", CODE)
    assert len(found) == 1 and "File not found" in found[0].message


def test_passing_fixture() -> None:
    assert findings_of("AL007_doctype_not_found_pass.xml", CODE) == []


def test_a_partial_tree_gives_no_finding_but_a_note(tmp_path: Path) -> None:
    folder = tmp_path / "conf" / "airframes" / "mine" / "old"
    folder.mkdir(parents=True)
    path = folder / "a.xml"
    path.write_bytes(DATA)
    report = lint_bytes(DATA, str(path), LintOptions())
    assert [f for f in report.findings if f.code in ("AL006", "AL007")] == []
    assert dtd_unchecked(str(path), DATA, None)
    (tmp_path / "conf" / "modules").mkdir()
    (tmp_path / "sw").mkdir()
    report = lint_bytes(DATA, str(path), LintOptions())
    assert [f.code for f in report.findings if f.code == CODE] == [CODE]
    assert not dtd_unchecked(str(path), DATA, None)
