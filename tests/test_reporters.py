"""Output formats: text, concise, json, json-lines, sarif, github, gitlab and junit."""

from __future__ import annotations

import json
import os
import re
from pathlib import Path
from typing import Any
from xml.etree import ElementTree

import pytest

from airlint import __version__
from airlint.commands import check as check_command
from airlint.findings import Finding, Severity
from airlint.reporters import FORMATS, base, github, ruledoc
from airlint.reporters.result import RunResult
from airlint.rules.base import load_all
from airlint.rules.linting import FileReport
from airlint.run import runner
from airlint.run.runner import with_progress
from airlint.source.scanner import scan
from tests.conftest import FIXTURES, ROOT, SHARED, imported_modules, run_cli

STABLE = "AL0,AL1,AL2,AL9"  # the families these tests are about; others may add findings
PROBLEMS = FIXTURES / "eco_problems.xml"  # two warnings (AL107, AL202)
MULTILINE = FIXTURES / "eco_multiline.xml"  # one error (AL104)
SCHEMA = SHARED / "reference" / "sarif-schema-2.1.0.json"
FINDING_KEYS = [
    "path", "line", "column", "end_line", "end_column", "start_byte", "end_byte",
    "code", "name", "severity", "message", "fix",
]  # fmt: skip


@pytest.fixture(autouse=True)
def _at_root(monkeypatch: pytest.MonkeyPatch) -> None:
    """Run from the project root, outside GitHub Actions, so paths and formats are predictable."""
    monkeypatch.chdir(ROOT)
    monkeypatch.delenv("GITHUB_ACTIONS", raising=False)
    monkeypatch.delenv("GITHUB_STEP_SUMMARY", raising=False)


def check(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    return run_cli(capsys, "check", "--isolated", "--select", STABLE, *argv)


def as_json(capsys: pytest.CaptureFixture[str], *paths: Path) -> list[dict[str, Any]]:
    _, out, _ = check(capsys, "--format", "json", *map(str, paths))
    findings: list[dict[str, Any]] = json.loads(out)["findings"]
    return findings


def test_text_shows_snippet_and_summary(capsys: pytest.CaptureFixture[str]) -> None:
    status, out, _ = check(capsys, str(MULTILINE))
    assert status == 1
    assert re.search(r"eco_multiline\.xml:6:20: AL104 \[error\] TYPE 'QUAD_X_CCW'", out)
    assert '            value="QUAD_X_CCW"/>' in out
    assert "^~~~~~~~~" in out
    assert out.rstrip().endswith("1 error in 1 file, 1 file checked")
    assert "\x1b[" not in out  # no colour on a pipe


def test_the_summary_counts_the_files_with_findings_apart_from_those_checked(
    capsys: pytest.CaptureFixture[str],
) -> None:
    clean = FIXTURES / "eco_clean.xml"
    findings = as_json(capsys, PROBLEMS, clean, MULTILINE)
    having = len({finding["path"] for finding in findings})
    _, out, _ = check(capsys, str(PROBLEMS), str(clean), str(MULTILINE))
    assert having == 2
    assert "1 error, 2 warnings in 2 files, 3 files checked" in out.splitlines()
    assert check(capsys, str(clean))[1].splitlines()[-1] == "no problems in 1 file"


def _fixable(findings: list[dict[str, Any]], applicability: str) -> list[dict[str, Any]]:
    return [f for f in findings if f["fix"] and f["fix"]["applicability"] == applicability]


@pytest.mark.parametrize("name", ["concise", "text"])
def test_fixable_findings_are_marked_and_counted(
    capsys: pytest.CaptureFixture[str], name: str
) -> None:
    paths = [
        FIXTURES / "AL305_removed_servo_macro_fail.xml",
        FIXTURES / "AL103_type_overrides_fail.xml",
    ]
    findings = [f for f in _all_json(capsys, *paths)]
    safe, unsafe = _fixable(findings, "safe"), _fixable(findings, "unsafe")
    assert safe and unsafe  # both kinds, or this test shows nothing
    _, out, _ = run_cli(capsys, "check", "--isolated", "--format", name, *map(str, paths))
    lines = [line for line in out.splitlines() if re.match(r"\S+:\d+:\d+: AL", line)]
    assert len(lines) == len(findings)
    for line, finding in zip(lines, findings):
        marked = f"{finding['code']} [{finding['severity']}] [*] " in line
        assert marked == (finding in safe), line
    summary = (
        f"[*] {len(safe)} fixable with 'airlint fix'; {len(unsafe)} more with "
        "'airlint fix --unsafe-fixes' (they change behaviour)"
    )
    assert (summary in out.splitlines()) == (name == "text")


@pytest.mark.parametrize("count", [1, 2])
def test_the_summary_of_unsafe_fixes_alone_says_they_are_fixable(
    capsys: pytest.CaptureFixture[str], count: int
) -> None:
    """Only fixes that change behaviour: the line says they are fixable, and how to fix them."""
    paths = [ROOT / "fixtures" / "airframes" / "seed_supervision_typo.xml"] * count
    findings = _all_json(capsys, *paths)
    assert not _fixable(findings, "safe") and len(_fixable(findings, "unsafe")) == count
    _, out, _ = run_cli(capsys, "check", "--isolated", *map(str, paths))
    change = "it changes" if count == 1 else "they change"
    line = f"{count} fixable with 'airlint fix --unsafe-fixes' ({change} behaviour)"
    assert out.splitlines()[-1] == line


def test_no_fixable_line_without_fixes(capsys: pytest.CaptureFixture[str]) -> None:
    assert not any(f["fix"] for f in as_json(capsys, MULTILINE))
    assert "fixable" not in check(capsys, str(MULTILINE))[1]


def _all_json(capsys: pytest.CaptureFixture[str], *paths: Path) -> list[dict[str, Any]]:
    _, out, _ = run_cli(capsys, "check", "--isolated", "--format", "json", *map(str, paths))
    findings: list[dict[str, Any]] = json.loads(out)["findings"]
    return findings


def test_concise_is_one_line_per_finding(capsys: pytest.CaptureFixture[str]) -> None:
    findings = as_json(capsys, PROBLEMS, MULTILINE)
    status, out, _ = check(capsys, "--format", "concise", str(PROBLEMS), str(MULTILINE))
    lines = out.splitlines()
    assert status == 1
    assert len(lines) == len(findings) == 3
    for line, finding in zip(lines, findings):
        expected = f"{finding['path']}:{finding['line']}:{finding['column']}: {finding['code']} "
        assert line.startswith(expected + f"[{finding['severity']}] ")


def test_json_contract(capsys: pytest.CaptureFixture[str]) -> None:
    _, out, _ = check(capsys, "--format", "json", str(PROBLEMS), str(FIXTURES / "eco_clean.xml"))
    document = json.loads(out)
    assert list(document) == ["files_checked", "files_skipped", "findings"]
    assert (document["files_checked"], document["files_skipped"]) == (2, 0)
    duplicate = document["findings"][0]
    assert list(duplicate) == FINDING_KEYS
    assert (duplicate["code"], duplicate["name"], duplicate["severity"]) == (
        "AL107",
        "duplicate-define",
        "warning",
    )
    data = PROBLEMS.read_bytes()
    assert (
        data[duplicate["start_byte"] : duplicate["end_byte"]]
        == b'<define name="SCALE" value="256"/>'
    )
    fix = duplicate["fix"]
    assert list(fix) == ["applicability", "message", "edits"] and fix["applicability"] == "safe"
    assert all(list(edit) == ["start_byte", "end_byte", "content"] for edit in fix["edits"])


def test_json_lines_match_json(capsys: pytest.CaptureFixture[str]) -> None:
    findings = as_json(capsys, PROBLEMS, MULTILINE)
    _, out, _ = check(capsys, "--format", "json-lines", str(PROBLEMS), str(MULTILINE))
    assert [json.loads(line) for line in out.splitlines()] == findings


def sarif(capsys: pytest.CaptureFixture[str], *paths: Path) -> dict[str, Any]:
    _, out, _ = check(capsys, "--format", "sarif", *map(str, paths))
    log: dict[str, Any] = json.loads(out)
    return log


def test_sarif_meets_github_code_scanning(capsys: pytest.CaptureFixture[str]) -> None:
    log = sarif(capsys, PROBLEMS.resolve(), MULTILINE)
    assert log["version"] == "2.1.0" and log["$schema"]
    (run,) = log["runs"]
    driver = run["tool"]["driver"]
    assert driver["name"] == "airlint" and driver["version"] == __version__
    assert "informationUri" not in driver  # no project URL in the metadata, no index release
    rules = driver["rules"]
    assert [rule["id"] for rule in rules] == list(load_all())
    for rule in rules:
        for key in ("shortDescription", "fullDescription"):
            assert 0 < len(rule[key]["text"]) <= 1024
        assert rule["name"] and rule["help"]["text"] and rule["help"]["markdown"]
        assert rule["defaultConfiguration"]["level"] in ("note", "warning", "error")
    assert {r["id"]: r["defaultConfiguration"]["level"] for r in rules}["AL104"] == "error"
    results = run["results"]
    assert [result["ruleId"] for result in results] == ["AL107", "AL202", "AL104"]
    for result in results:
        assert rules[result["ruleIndex"]]["id"] == result["ruleId"]
        assert result["message"]["text"]
        assert re.fullmatch(
            r"[0-9a-f]{32}:1", result["partialFingerprints"]["primaryLocationLineHash"]
        )
        (location,) = result["locations"]
        artifact = location["physicalLocation"]["artifactLocation"]
        assert artifact["uriBaseId"] == "%SRCROOT%"
        assert artifact["uri"].startswith("fixtures/airframes/eco_")  # relative to the repository
        region = location["physicalLocation"]["region"]
        assert region["startLine"] >= 1 and region["startColumn"] >= 1
        assert (region["endLine"], region["endColumn"]) >= (
            region["startLine"],
            region["startColumn"],
        )
    assert results[2]["level"] == "error" and results[0]["level"] == "warning"
    assert results[2]["locations"][0]["physicalLocation"]["region"] == {
        "startLine": 6,
        "startColumn": 20,
        "endLine": 6,
        "endColumn": 30,
    }


def test_sarif_validates_against_the_schema(capsys: pytest.CaptureFixture[str]) -> None:
    jsonschema = pytest.importorskip("jsonschema")
    if not SCHEMA.is_file():
        pytest.skip("the shared SARIF schema is not present")
    log = sarif(
        capsys, PROBLEMS, MULTILINE, FIXTURES / "eco_suppressed.xml", FIXTURES / "missing.xml"
    )
    jsonschema.validate(log, json.loads(SCHEMA.read_text(encoding="utf-8")))
    assert log["runs"][0]["invocations"][0]["executionSuccessful"] is False


def test_sarif_fingerprints_ignore_line_numbers(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    moved = tmp_path / "moved.xml"
    data = PROBLEMS.read_bytes()
    moved.write_bytes(data.replace(b"<airframe", b"<!-- a new comment -->\n\n<airframe", 1))

    def prints(path: Path) -> list[tuple[str, int]]:
        results = sarif(capsys, path)["runs"][0]["results"]
        return [
            (
                r["partialFingerprints"]["primaryLocationLineHash"],
                r["locations"][0]["physicalLocation"]["region"]["startLine"],
            )
            for r in results
        ]

    copy = tmp_path / "copy.xml"
    copy.write_bytes(data)
    before, after = prints(copy), prints(moved)
    assert [line + 2 for _, line in before] == [line for _, line in after]
    # same file name, same code, same source line: same fingerprint, wherever the line moved
    moved.rename(copy)
    assert [hash_ for hash_, _ in prints(copy)] == [hash_ for hash_, _ in before]


def test_sarif_fingerprints_number_repeats(tmp_path: Path) -> None:

    data = b"<airframe>\n  <x/>\n  <x/>\n</airframe>\n"
    findings = [
        Finding("a.xml", "AL107", "duplicate-define", Severity.WARNING, "m", 13, 17, 2, 3, 2, 7),
        Finding("a.xml", "AL107", "duplicate-define", Severity.WARNING, "m", 20, 24, 3, 3, 3, 7),
    ]
    result = RunResult([FileReport("a.xml", findings, document=scan(data))])
    prints = [fingerprint for _, fingerprint in base.fingerprints(result, str(tmp_path))]
    assert prints[0].split(":")[0] == prints[1].split(":")[0]
    assert [p.split(":")[1] for p in prints] == ["1", "2"]


def test_github_annotations(capsys: pytest.CaptureFixture[str]) -> None:
    status, out, _ = check(capsys, "--format", "github", str(PROBLEMS), str(MULTILINE))
    lines = out.splitlines()
    assert status == 1
    assert lines[0] == (
        "::error file=fixtures/airframes/eco_multiline.xml,line=6,col=20,endLine=6,endColumn=30,"
        "title=airlint (AL104)::TYPE 'QUAD_X_CCW' is not one of QUAD_PLUS, QUAD_X, HEXA_X, "
        "HEXA_PLUS, OCTO_X, OCTO_PLUS or 1-6; use QUAD_X with REVERSE TRUE for the opposite spin"
    )  # errors first
    assert lines[1].startswith("::warning file=fixtures/airframes/eco_problems.xml,line=6,col=5,")
    assert "title=airlint (AL107)::" in lines[1]


def test_github_escaping_and_notice_level(tmp_path: Path) -> None:

    finding = Finding(
        "a,b:c.xml",
        "AL108",
        "unevaluated-coef",
        Severity.INFO,
        "50% done\r\nnext",
        0,
        1,
        1,
        1,
        1,
        2,
    )
    line = github.annotation(finding, str(tmp_path))
    assert line == (
        "::notice file=a%2Cb%3Ac.xml,line=1,col=1,endLine=1,endColumn=2,title=airlint (AL108)"
        "::50%25 done%0D%0Anext"
    )


def test_github_is_the_default_in_github_actions(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setenv("GITHUB_ACTIONS", "true")
    _, out, _ = check(capsys, str(PROBLEMS))
    assert out.startswith("::warning file=")
    _, out, _ = check(capsys, "--format", "concise", str(PROBLEMS))
    assert not out.startswith("::")


def many_warnings(folder: Path, count: int) -> Path:
    defines = "".join(
        f'    <define name="X{i}" value="1"/>\n    <define name="X{i}" value="1"/>\n'
        for i in range(count)
    )
    path = folder / "many.xml"
    path.write_text(
        f'<airframe name="many">\n  <section name="MISC" prefix="MOTOR_MIXING_">\n{defines}'
        '    <define name="TYPE" value="QUAD_X"/>\n  </section>\n</airframe>\n'
    )
    return path


def test_github_step_summary_past_the_annotation_limit(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch, tmp_path: Path
) -> None:
    summary = tmp_path / "summary.md"
    summary.write_text("earlier step\n")
    monkeypatch.setenv("GITHUB_STEP_SUMMARY", str(summary))
    few = tmp_path / "few"
    few.mkdir()
    check(capsys, "--format", "github", str(many_warnings(few, 3)))
    assert summary.read_text() == "earlier step\n"  # all shown as annotations: no summary
    _, out, _ = check(capsys, "--format", "github", str(many_warnings(tmp_path, 12)))
    assert out.count("::warning ") == 12
    text = summary.read_text()
    assert text.startswith("earlier step\n### airlint: 12 findings")
    assert "| File | Line | Column | Code | Severity | Message |" in text
    assert text.count("| AL107 | warning |") == 12


def test_gitlab_code_quality(capsys: pytest.CaptureFixture[str]) -> None:
    _, out, _ = check(capsys, "--format", "gitlab", str(PROBLEMS), str(MULTILINE))
    issues = json.loads(out)
    assert [issue["severity"] for issue in issues] == ["minor", "minor", "major"]
    for issue in issues:
        assert issue["description"] and issue["check_name"].startswith("AL")
        assert issue["location"]["path"].startswith("fixtures/airframes/eco_")
        assert issue["location"]["lines"]["begin"] >= 1
    assert len({issue["fingerprint"] for issue in issues}) == 3
    assert base.level("gitlab", Severity.INFO) == "info"


def test_junit(capsys: pytest.CaptureFixture[str]) -> None:
    _, out, _ = check(capsys, "--format", "junit", str(PROBLEMS), str(FIXTURES / "eco_clean.xml"))
    suites = ElementTree.fromstring(out)
    assert (suites.get("tests"), suites.get("failures"), suites.get("errors")) == ("3", "2", "0")
    problems, clean = suites.findall("testsuite")
    assert problems.get("failures") == "2" and clean.get("failures") == "0"
    failure = problems.find("testcase/failure")
    assert failure is not None and failure.get("type") == "warning"
    assert clean.find("testcase/failure") is None


def test_junit_counts_no_info_finding_as_a_failure(capsys: pytest.CaptureFixture[str]) -> None:
    path = FIXTURES / "AL107_duplicate_define_fail.xml"
    findings = _all_json(capsys, path)
    infos = [f for f in findings if f["severity"] == "info"]
    assert infos and len(infos) < len(findings)  # infos beside a failure
    _, out, _ = run_cli(capsys, "check", "--isolated", "--format", "junit", str(path))
    suites = ElementTree.fromstring(out)
    failed = len(findings) - len(infos)
    assert (suites.get("tests"), suites.get("failures")) == (str(len(findings)), str(failed))
    cases = suites.findall("testsuite/testcase")
    assert len(cases) == len(findings)
    for case, finding in zip(cases, findings):
        failure, output = case.find("failure"), case.find("system-out")
        if finding["severity"] == "info":
            assert failure is None and output is not None
            assert output.text is not None and finding["message"] in output.text
        else:
            assert failure is not None and failure.get("type") == finding["severity"]


def test_every_format_is_available(capsys: pytest.CaptureFixture[str]) -> None:
    assert set(FORMATS) == {
        "text",
        "concise",
        "json",
        "json-lines",
        "sarif",
        "github",
        "gitlab",
        "junit",
    }
    assert all(name in check_command.FORMATS_HELP for name in FORMATS)
    for name in FORMATS:
        status, _, err = check(capsys, "--format", name, str(FIXTURES / "eco_clean.xml"))
        assert (status, err) == (0, "")


def test_unknown_format_is_a_usage_error(capsys: pytest.CaptureFixture[str]) -> None:
    status, out, err = check(capsys, "--format", "xml", str(PROBLEMS))
    assert status == 2 and out == ""
    assert err.startswith("airlint: error: unknown format 'xml'") and err.count("\n") == 1


def test_markdown_help_fences_examples() -> None:
    text = "Summary.\n\nFailing example::\n\n    <a/>\n\n    <b/>\n\nFix safety: none."
    assert (
        ruledoc.markdown(text)
        == "Summary.\n\nFailing example:\n\n```xml\n<a/>\n\n<b/>\n```\n\nFix safety: none."
    )


def test_progress_only_on_a_terminal(capsys: pytest.CaptureFixture[str]) -> None:
    items = list(range(50))
    assert list(with_progress(items, len(items))) == items
    assert capsys.readouterr().err == ""


def test_plain_check_does_not_import_rich() -> None:
    _, imported = imported_modules(FIXTURES / "eco_not_wellformed.xml")
    assert "airlint.cli" in imported
    assert not {"rich", "numpy"} & imported


@pytest.mark.slow
def test_parallel_run_reports_the_same_in_the_same_order(
    capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    """``-j 2`` forks workers over a folder; the output equals the serial run's, byte for byte."""
    serial = run_cli(capsys, "check", "--format", "json", "-j", "1", str(FIXTURES))
    monkeypatch.setattr(runner, "BYTES_PER_WORKER", 1)  # the small fixtures get a pool too
    targets = runner.discover([str(FIXTURES)], [])
    assert runner.pool_size(targets, 2) == 2 or os.cpu_count() == 1
    parallel = run_cli(capsys, "check", "--format", "json", "-j", "2", str(FIXTURES))
    assert serial == parallel
    assert '"findings": [' in serial[1]


def test_fix_reports_what_remains_without_fix_hints(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    target = tmp_path / "a.xml"
    target.write_bytes((FIXTURES / "AL305_removed_servo_macro_fail.xml").read_bytes())
    assert "[*]" in run_cli(capsys, "check", "--isolated", str(target))[1]
    status, out, err = run_cli(capsys, "fix", "--isolated", str(target))
    assert status == 0 and "AL305 [warning] SERVO_FRONT" in out  # the unsafe one remains, unmarked
    assert "[*]" not in out and "fixable" not in out
    assert "1 unsafe fix left out (--unsafe-fixes)" in err
