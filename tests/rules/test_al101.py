"""AL101 coef-count-mismatch: its failing fixture reports it, its passing fixture does not."""

from __future__ import annotations

import pytest

from airlint.findings import Severity
from airlint.math.geometry import PRESETS
from airlint.rules.base import LintOptions
from airlint.rules.linting import lint_bytes
from tests.test_rules import findings_of

CODE = "AL101"


def test_failing_fixture() -> None:
    found = findings_of("AL101_coef_count_fail.xml", CODE)
    assert found and "all four arrays have 4 entries" in found[0].message


def test_passing_fixture() -> None:
    assert findings_of("AL101_coef_count_pass.xml", CODE) == []


def table(nb_motor: str) -> bytes:
    return (
        '<airframe name="a"><section name="MIXING" prefix="MOTOR_MIXING_">\n'
        f'<define name="NB_MOTOR" value="{nb_motor}"/>\n<define name="SCALE" value="256"/>\n'
        '<define name="ROLL_COEF" value="{ 256, -256, -256, 256 }"/>\n'
        '<define name="PITCH_COEF" value="{ 256, 256, -256, -256 }"/>\n'
        '<define name="YAW_COEF" value="{ -256, 256, -256, 256 }"/>\n'
        '<define name="THRUST_COEF" value="{ 256, 256, 256, 256 }"/>\n'
        "</section></airframe>\n"
    ).encode()


@pytest.mark.parametrize(
    ("nb_motor", "severity", "words", "fixable"),
    [
        ("5" * 5000, Severity.ERROR, "is beyond any array size", True),
        ("1e999", Severity.ERROR, "is beyond any array size", True),
        ("", Severity.ERROR, "is empty", True),
        ("4,", Severity.ERROR, "is not a C constant expression", True),
        ("MY_COUNT", Severity.WARNING, "a macro defined outside this file", False),
    ],
)
def test_an_nb_motor_airlint_cannot_evaluate_is_reported_not_skipped(
    nb_motor: str, severity: Severity, words: str, fixable: bool
) -> None:
    (found,) = [f for f in lint_bytes(table(nb_motor), "a.xml").findings if f.code == CODE]
    assert found.severity == severity and words in found.message and len(found.message) < 300
    assert "the arrays have 4 entries" in found.message
    assert (found.fix is not None) == fixable


def test_a_hex_nb_motor_is_a_number() -> None:
    assert [f for f in lint_bytes(table("0x4"), "a.xml").findings if f.code == CODE] == []


@pytest.mark.parametrize(
    ("preset", "words", "fixable"),
    [
        ("QUAD_X", "; QUAD_X has 4 rotors too", True),
        (
            "HEXA_X",
            "; HEXA_X has 6 rotors, as NB_MOTOR says: the arrays lack rows for motors 4-5, so "
            "NB_MOTOR is left as it is",
            False,
        ),
        ("OCTO_X", "", True),
    ],
)
def test_a_declared_layout_says_which_count_it_has(preset: str, words: str, fixable: bool) -> None:
    options = LintOptions(geometry=PRESETS[preset].geometry)
    (found,) = [f for f in lint_bytes(table("6"), "a.xml", options).findings if f.code == CODE]
    assert found.message == "NB_MOTOR is 6, but all four arrays have 4 entries" + words
    assert (found.fix is not None) == fixable


def test_a_layout_of_nb_motor_rotors_says_the_arrays_have_rows_to_spare() -> None:
    six = table("4").replace(b" }", b", 0, 0 }")
    options = LintOptions(geometry=PRESETS["QUAD_X"].geometry)
    (found,) = [f for f in lint_bytes(six, "a.xml", options).findings if f.code == CODE]
    assert found.message == (
        "NB_MOTOR is 4, but all four arrays have 6 entries; QUAD_X has 4 rotors, as NB_MOTOR "
        "says: the arrays have rows to spare (the mixer drops rows 4-5), so NB_MOTOR is left "
        "as it is"
    )
    assert found.fix is None
