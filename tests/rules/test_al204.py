"""AL204 table-geometry-mismatch: entries against the declared layout."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from airlint.findings import Finding
from airlint.math.geometry import PRESETS
from airlint.rules.base import LintOptions
from airlint.rules.linting import lint_bytes
from airlint.run.runner import Target, lint_target
from tests.conftest import FIXTURES, run_cli
from tests.rules.mixing import QUAD_X, airframe, codes, findings
from tests.test_geometry import PRESET_TABLES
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


# --- a table whose NB_MOTOR the arrays contradict (AL101) ---------------------------------------


def miscounted(columns: list[list[int]], nb_motor: int, preset: str) -> list[Finding]:
    """The findings on a table of these columns under NB_MOTOR ``nb_motor``, ``preset`` declared."""
    data = airframe(columns).replace(
        f'name="NB_MOTOR" value="{len(columns[0])}"'.encode(),
        f'name="NB_MOTOR" value="{nb_motor}"'.encode(),
    )
    return lint_bytes(data, "t.xml", LintOptions(geometry=PRESETS[preset].geometry)).findings


def preset_columns(preset: str) -> list[list[int]]:
    """The preset's table as motor_mixing_types.h writes it."""
    _, _, roll, pitch, yaw = PRESET_TABLES[preset]
    return [list(roll), list(pitch), list(yaw), [256] * len(roll)]


@settings(max_examples=40, deadline=None)
@given(
    preset=st.sampled_from(sorted(PRESET_TABLES)),
    data=st.data(),
)
def test_the_rows_the_arrays_have_are_compared_with_the_first_rotors_of_a_layout_of_nb_motor(
    preset: str, data: st.DataObject
) -> None:
    full = preset_columns(preset)
    rotors = len(full[0])
    rows = data.draw(st.integers(4, rotors - 1), label="rows") if rotors > 4 else 4
    columns = [column[:rows] for column in full]
    if rows == rotors:  # a quad: the arrays have more rows than NB_MOTOR, but the mixer reads 4
        columns = [column + column[:2] for column in full]
    assert codes(miscounted(columns, rotors, preset)) == []
    axis = data.draw(st.integers(0, 2), label="axis")
    index = data.draw(
        st.sampled_from([i for i in range(min(rows, rotors)) if full[axis][i]]), label="index"
    )
    columns[axis][index] = -columns[axis][index]
    found = [f for f in miscounted(columns, rotors, preset) if f.code == "AL204"]
    name = ("ROLL_COEF", "PITCH_COEF", "YAW_COEF")[axis]
    assert len(found) == 1 and found[0].fix is None
    assert found[0].message.startswith(
        f"{name}[{index}] is {columns[axis][index]}, the layout implies {full[axis][index]} ("
    )
    assert "as many as NB_MOTOR" in found[0].message


def test_rows_beyond_nb_motor_are_not_compared() -> None:
    columns = [column + column[:2] for column in QUAD_X]
    columns[0][5] = 250  # a row the mixer drops
    found = miscounted(columns, 4, "QUAD_X")
    assert codes(found) == [] and codes(found, "AL1") == ["AL101"]
    columns[1][1] = -181
    (mismatch,) = [f for f in miscounted(columns, 4, "QUAD_X") if f.code == "AL204"]
    assert "the first 4 rows, which the mixer reads, compared with the 4 rotors of QUAD_X" in (
        mismatch.message
    )


def test_all_rows_are_compared_with_a_layout_of_as_many_rotors_as_the_arrays() -> None:
    columns = [list(column) for column in QUAD_X]
    assert codes(miscounted(columns, 8, "QUAD_X")) == []
    columns[2][3] = -128
    (mismatch,) = [f for f in miscounted(columns, 8, "QUAD_X") if f.code == "AL204"]
    assert mismatch.message.startswith("YAW_COEF[3] is -128, the layout implies 128 (")
    assert "the 4 rows compared with the 4 rotors of QUAD_X, as many as the arrays" in (
        mismatch.message
    )


def test_a_layout_of_neither_count_is_said_so() -> None:
    found = [f for f in miscounted([list(c) for c in QUAD_X], 6, "OCTO_X") if f.code == "AL204"]
    assert [f.message for f in found] == [
        "NB_MOTOR is 6 but the arrays have 4 entries, AL101; OCTO_X has 8 rotors, neither "
        "count: the table cannot be compared with it"
    ]


def test_without_a_declared_layout_a_miscounted_table_is_left_to_al101() -> None:
    data = airframe([list(c) for c in QUAD_X]).replace(b'value="4"', b'value="6"', 1)
    assert codes(lint_bytes(data, "t.xml").findings, "AL") == ["AL101"]


def test_the_count_fixtures() -> None:
    (nb_motor,) = findings_of("AL204_count_nb_motor_fail.xml", "AL204")
    assert nb_motor.message.startswith("YAW_COEF[2] is 128, the layout implies -128 (")
    assert "motors 4-5 have no row" in nb_motor.message
    (arrays,) = findings_of("AL204_count_arrays_fail.xml", "AL204")
    assert "as many as the arrays" in arrays.message
