"""Every rule on its failing and passing fixtures.

A failing fixture marks each expected finding with ``<!-- expect CODE [CODE...] -->`` on the
line before it; the findings at warning or above must be exactly the marked ones, and findings
at info must include the marked ones. A passing fixture ``<CODE>_*_pass*.xml`` has no finding
of its rule. A fixture of a rule that reports only when asked says so on a line of its own:
``<!-- lint with normalization=paparazzi -->`` or ``<!-- lint with expand-type -->``.
"""

from __future__ import annotations

import importlib
import re
from pathlib import Path

import pytest

from airlint.findings import Finding, Severity
from airlint.fixers.request import FixRequest
from airlint.rules.base import RULES, LintOptions, load_all
from airlint.rules.file.facts import OTHER_DOCUMENTS
from airlint.rules.linting import lint_bytes
from airlint.run.runner import Target, lint_target
from tests.conftest import FIXTURES, GEOMETRIES

MARKER_RE = re.compile(rb"<!-- expect ((?:AL\d{3} ?)+) -->")
OPTIONS_RE = re.compile(rb"<!-- lint with (normalization=[a-z-]+|expand-type) -->")
RULE_FIXTURES = sorted(FIXTURES.glob("AL[0-9][0-9][0-9]_*.xml"))


def expected_findings(data: bytes) -> set[tuple[str, int]]:
    expected: set[tuple[str, int]] = set()
    for number, line in enumerate(data.splitlines(), start=1):
        match = MARKER_RE.search(line)
        if match:
            expected.update((code, number + 1) for code in match.group(1).decode().split())
    return expected


def fixture_options(data: bytes) -> LintOptions:
    """The options a fixture asks to be linted with (none: the defaults)."""
    match = OPTIONS_RE.search(data)
    if match is None:
        return LintOptions()
    asked = match.group(1).decode()
    if asked == "expand-type":
        return LintOptions(fix_request=FixRequest(expand_type=True))
    return LintOptions(normalization=asked.split("=", 1)[1])


def findings_of(fixture: str, code: str) -> list[Finding]:
    """The findings of ``code`` on ``fixtures/airframes/<fixture>``, with the options it asks
    for: what each rule's own tests (``tests/rules/test_al*.py``) look at."""
    path = FIXTURES / fixture
    report = lint_target(Target(str(path), True), fixture_options(path.read_bytes()), None)
    return [finding for finding in report.findings if finding.code == code]


def lint_fixture(path: Path) -> set[tuple[str, int, Severity]]:
    options = fixture_options(path.read_bytes())
    report = lint_target(Target(str(path), True), options, None)
    return {(finding.code, finding.line, finding.severity) for finding in report.findings}


@pytest.mark.parametrize("code", sorted(load_all()))
def test_every_rule_has_failing_and_passing_fixtures(code: str) -> None:
    stems = [path.name for path in RULE_FIXTURES]
    failing = any(s.startswith(code) and "_fail" in s for s in stems)
    passing = any(s.startswith(code) and "_pass" in s for s in stems)
    family = importlib.import_module(f"airlint.rules.{RULES[code].family()}")
    if not (failing and passing) and not hasattr(family, "__path__"):  # pragma: no cover
        pytest.skip(f"{code}: its family is not yet split into one module per rule")
    assert failing, f"{code}: no failing fixture"
    assert passing, f"{code}: no passing fixture"


@pytest.mark.parametrize(
    "path", [p for p in RULE_FIXTURES if "_fail" in p.name], ids=lambda p: p.stem
)
def test_failing_fixture(path: Path) -> None:
    expected = expected_findings(path.read_bytes())
    assert expected, "a failing fixture marks what it expects"
    found = lint_fixture(path)
    loud = {(code, line) for code, line, severity in found if severity >= Severity.WARNING}
    quiet = {(code, line) for code, line, severity in found if severity < Severity.WARNING}
    assert loud == {item for item in expected if item not in quiet}
    assert expected <= loud | quiet


@pytest.mark.parametrize(
    "path", [p for p in RULE_FIXTURES if "_pass" in p.name], ids=lambda p: p.stem
)
def test_passing_fixture(path: Path) -> None:
    code = path.name[:5]
    found = lint_fixture(path)
    assert not [item for item in found if item[0] == code]
    assert not expected_findings(path.read_bytes())


def test_seed_typo_with_its_geometry() -> None:
    """The seed's SUPERVISION section with the seed's layout declared: AL204 names entry 5."""
    data = (FIXTURES / "seed_supervision_typo.xml").read_bytes()
    from airlint.math.geometry import load_geometry  # noqa: PLC0415 (numpy, through mixmath)

    geometry = load_geometry(str(GEOMETRIES / "seed_hexa.toml"))
    report = lint_bytes(data, "seed.xml", LintOptions(geometry=geometry))
    loud = [f for f in report.findings if f.severity >= Severity.WARNING]
    mismatch = [f for f in loud if f.code == "AL204"]
    assert len(mismatch) == 1
    roll_line = next(
        n for n, line in enumerate(data.splitlines(), 1) if b'name="ROLL_COEF"' in line
    )
    assert mismatch[0].line == roll_line
    assert "ROLL_COEF[5] is 72" in mismatch[0].message and "-72" in mismatch[0].message
    # The only other finding above info is the section itself being legacy (AL109).
    assert sorted(f.code for f in loud) == ["AL109", "AL204"]
    fix = mismatch[0].fix
    assert fix is not None and fix.applicability == "safe"
    assert [(data[e.start : e.end], e.content) for e in fix.edits] == [(b"72", b"-72")]


def test_seed_typo_without_geometry_warns_on_the_define() -> None:
    data = (FIXTURES / "seed_supervision_typo.xml").read_bytes()
    report = lint_bytes(data, "seed.xml")
    roll_line = next(
        n for n, line in enumerate(data.splitlines(), 1) if b'name="ROLL_COEF"' in line
    )
    on_roll = [f for f in report.findings if f.line == roll_line and f.severity >= Severity.WARNING]
    assert on_roll and "ROLL_COEF[5] = -72" in on_roll[0].message


@pytest.mark.parametrize("root", sorted(OTHER_DOCUMENTS))
@pytest.mark.parametrize("named", [True, False])
def test_another_paparazzi_document_is_skipped_named_or_found(root: str, named: bool) -> None:
    data = f'<?xml version="1.0"?>\n<!-- a comment -->\n<{root} name="a">\n  <x/>\n</{root}>\n'
    report = lint_bytes(data.encode(), "other.xml", LintOptions(named=named))
    assert report.skipped and not report.findings


def test_the_documents_paparazzi_keeps_beside_airframes_are_known() -> None:
    """Those the corpus's conf/airframes holds, and the other conf/ documents a user names."""
    kept = {"conf", "control_panel", "section", "flight_plan", "settings", "telemetry", "module"}
    assert kept <= OTHER_DOCUMENTS
    assert not {"airframe", "servos", "commands", "firmware", "modules"} & OTHER_DOCUMENTS


@pytest.mark.parametrize(
    "data",
    [
        b"<servos><servo name='M0' no='0' min='1000' neutral='1000' max='2000'/></servos>\n",
        b"<airfrane name='typo'><section name='MIXING'/></airfrane>\n",
        b"<Airframe name='case'/>\n",
    ],
)
def test_a_named_file_with_another_root_is_a_broken_airframe(data: bytes) -> None:
    named = lint_bytes(data, "x.xml", LintOptions(named=True))
    assert [f.code for f in named.findings] == ["AL002"] and not named.skipped
    assert "not <airframe>" in named.findings[0].message
    found = lint_bytes(data, "x.xml", LintOptions(named=False))
    assert found.skipped and not found.findings


def test_a_broken_paparazzi_document_is_reported_all_the_same() -> None:
    """The root is evidence only in a file that can be read: a fragment of airframe without
    its start tag, beginning with a section, is AL002."""
    data = b"<section name='IMU'><define name='A' value='1'/></section>\n<servos/>\n</airframe>\n"
    for named in (True, False):
        report = lint_bytes(data, "x.xml", LintOptions(named=named))
        assert [f.code for f in report.findings] == ["AL002"] and not report.skipped


def test_symbolic_entries_resolve_from_the_section() -> None:
    data = (FIXTURES / "AL108_unevaluated_coef_pass.xml").read_bytes()
    report = lint_bytes(data, "x.xml")
    assert not [f for f in report.findings if f.code == "AL108" or f.severity >= Severity.WARNING]
