"""A ``*_pass.xml`` fixture passes every rule, not only the one it is named after.

The one exception is stated here: several pass fixtures keep the QUAD_X table written out
explicitly, which AL601 (info: the table equals a preset) notes; that is the table the
neighbouring fail fixture breaks, so it stays.
"""

from __future__ import annotations

from pathlib import Path

import pytest

from airlint.findings import Severity
from airlint.rules.base import LintOptions
from airlint.run.runner import Target, lint_target
from tests.conftest import FIXTURES

PASS_FIXTURES = sorted(FIXTURES.glob("*_pass.xml"))
ALLOWED_INFO = {"AL601"}  # the explicit QUAD_X table; see the module docstring


def test_there_are_pass_fixtures() -> None:
    assert len(PASS_FIXTURES) >= 30


@pytest.mark.parametrize("path", PASS_FIXTURES, ids=lambda path: path.name)
def test_a_pass_fixture_passes_every_rule(path: Path) -> None:
    report = lint_target(Target(str(path), True), LintOptions(), None)
    own = path.name.split("_", 1)[0]
    unexpected = [
        f"{f.line}:{f.column} {f.code} [{f.severity.label}] {f.message}"
        for f in report.findings
        if f.code == own or f.severity >= Severity.WARNING or f.code not in ALLOWED_INFO
    ]
    assert not unexpected, "\n".join(unexpected)


def test_al201_pass_reports_nothing_at_all() -> None:
    """The issue's case: the tricopter whose yaw is a tail servo once reported AL301."""
    path = FIXTURES / "AL201_uncontrollable_pass.xml"
    assert lint_target(Target(str(path), True), LintOptions(), None).findings == []
