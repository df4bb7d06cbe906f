"""AL204 table-geometry-mismatch: entries against the declared layout."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from airlint.findings import Finding
from airlint.math.geometry import PRESETS
from airlint.rules.base import LintOptions
from airlint.run.runner import Target, lint_target
from tests.conftest import FIXTURES, run_cli
from tests.rules.mixing import QUAD_X, airframe, codes, findings
from tests.test_rules import findings_of

QUAD = PRESETS["QUAD_X"].geometry


def lint_fixture_findings(fixture: str) -> list[Finding]:
    """Every finding on a fixture, with its sidecar."""
    return lint_target(Target(str(FIXTURES / fixture), True), LintOptions(), None).findings


def test_a_wrong_sign_is_named_with_a_safe_fix() -> None:
    columns = [QUAD_X[0], [181, 181, -181, 181], *QUAD_X[2:]]
    found = findings(columns, geometry=QUAD)
    assert codes(found) == ["AL204"]
    assert "PITCH_COEF[3] is 181, the layout implies -181" in found[0].message
    fix = found[0].fix
    assert fix is not None and fix.applicability == "safe"
    data = airframe(columns)
    assert [(data[e.start : e.end], e.content) for e in fix.edits] == [(b"181", b"-181")]


def test_a_rotor_count_mismatch() -> None:
    found = findings([c[:3] for c in QUAD_X], geometry=QUAD)
    assert [f.message for f in found if f.code == "AL204"] == [
        "the table has 3 motors; QUAD_X has 4 rotors"
    ]


def test_the_declared_table_passes() -> None:
    assert codes(findings(QUAD_X, geometry=QUAD)) == []


def test_a_coaxial_table_with_declared_thrust_factors_passes() -> None:
    # the sidecar declares `thrust = 0.8` for the lower rotors; the table is `airlint mix`'s
    assert findings_of("AL204_coaxial_weighted_pass.xml", "AL204") == []
    assert not [
        f for f in lint_fixture_findings("AL204_coaxial_weighted_pass.xml") if f.code < "AL3"
    ]


def test_a_coaxial_typo_is_named_against_the_weighted_layout() -> None:
    found = findings_of("AL204_coaxial_weighted_fail.xml", "AL204")
    assert [f.message.split(" (")[0] for f in found] == [
        "YAW_COEF[5] is 102, the layout implies -102"
    ]
    fix = found[0].fix
    assert fix is not None and fix.applicability == "safe"


def test_fix_restores_the_weighted_table(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    for suffix in (".xml", ".geometry.toml"):
        shutil.copy(FIXTURES / f"AL204_coaxial_weighted_fail{suffix}", tmp_path / f"x8{suffix}")
    run_cli(capsys, "fix", str(tmp_path / "x8.xml"))
    fixed = [line for line in (tmp_path / "x8.xml").read_text().splitlines() if "define" in line]
    clean = (FIXTURES / "AL204_coaxial_weighted_pass.xml").read_text().splitlines()
    assert fixed == [line for line in clean if "define" in line]
