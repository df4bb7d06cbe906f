"""Helpers of the cross-check rule tests (AL3xx, AL4xx, AL5xx): lint a fixture, find its lines."""

from __future__ import annotations

from airlint.findings import Finding
from airlint.fixes.pieces import splice
from airlint.math.layout import Geometry
from airlint.rules.base import LintOptions
from airlint.rules.linting import lint_bytes
from tests.conftest import FIXTURES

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


def line_text(name: str, line: int) -> str:
    return (FIXTURES / name).read_text().splitlines()[line - 1]


def column_of(name: str, line: int, text: str) -> int:
    return line_text(name, line).index(text) + 1
