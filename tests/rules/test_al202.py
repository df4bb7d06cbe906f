"""AL202 thrust-coupling: a roll, pitch or yaw column that does not sum to zero."""

from __future__ import annotations

import io
from contextlib import redirect_stderr, redirect_stdout
from pathlib import Path

from airlint.cli import main
from airlint.findings import Severity
from airlint.rules.base import LintOptions
from airlint.rules.linting import lint_bytes
from tests.conftest import FIXTURES
from tests.rules.mixing import QUAD_X, airframe, codes, findings


def test_a_sign_typo_names_its_repair() -> None:
    found = findings([[181, -181, 181, 181], *QUAD_X[1:]])
    assert codes(found) == ["AL202"]
    assert found[0].message.startswith("ROLL_COEF sums to 362, not 0")
    assert "ROLL_COEF[2] = -181" in found[0].message
    assert found[0].severity is Severity.ERROR  # one exact repair: a rotor pushes the wrong way


def test_a_three_row_table_of_an_off_centre_layout() -> None:
    found = findings([[173, -173, -173, 173], [200, 200, -133, -133], *QUAD_X[2:]])
    assert codes(found) == ["AL202"]
    assert "centroid off the CG" in found[0].message
    assert found[0].severity is Severity.WARNING  # a real layout: the axis only couples


def test_half_a_unit_per_motor_is_rounding() -> None:
    assert codes(findings([[181, -181, -180, 182], *QUAD_X[1:]])) == []


def test_a_declared_layout_leaves_the_sums_to_al204() -> None:
    from airlint.math.geometry import PRESETS  # noqa: PLC0415 (numpy, through mixmath)

    found = findings([[181, -181, 181, 181], *QUAD_X[1:]], geometry=PRESETS["QUAD_X"].geometry)
    assert codes(found) == ["AL204"]


def test_the_one_repair_is_an_unsafe_fix() -> None:
    found = [f for f in findings([[181, -181, 181, 181], *QUAD_X[1:]]) if f.code == "AL202"]
    fix = found[0].fix
    assert fix is not None and fix.applicability == "unsafe"
    assert [e.content for e in fix.edits] == [b"-181"]


def test_alternatives_are_all_named_and_not_fixed() -> None:
    # QUAD_PLUS with roll[1] negated: the roll of rotor 1 or of rotor 3 may be the wrong one
    # (the other choice is the mirrored layout, as real)
    columns = [[0, 256, 0, 256], [256, 0, -256, 0], [-128, 128, -128, 128], [256] * 4]
    found = [f for f in findings(columns) if f.code == "AL202"]
    assert "one of ROLL_COEF[1] = -256, ROLL_COEF[3] = -256" in found[0].message
    assert found[0].fix is None  # which rotor is wrong is not known
    # but either way both side motors now roll alike: no roll moment, whatever the layout
    assert "linearly dependent" in found[0].message
    assert found[0].severity is Severity.ERROR


def test_a_configured_severity_still_wins() -> None:
    data = airframe([[181, -181, 181, 181], *QUAD_X[1:]])
    found = lint_bytes(data, "t.xml", LintOptions(severities={"AL202": Severity.INFO})).findings
    assert [f.severity for f in found if f.code == "AL202"] == [Severity.INFO]


def test_fix_unsafe_repairs_the_seed_typo_without_a_geometry(tmp_path: Path) -> None:
    path = tmp_path / "seed.xml"
    path.write_bytes((FIXTURES / "seed_supervision_typo.xml").read_bytes())
    with redirect_stdout(io.StringIO()), redirect_stderr(io.StringIO()):
        main(["fix", "--unsafe-fixes", str(path)])
    assert b'value="{ 25, -25, 97, -97, 72, -72}"' in path.read_bytes()
    assert not [f for f in lint_bytes(path.read_bytes(), "seed.xml").findings if f.code == "AL202"]
