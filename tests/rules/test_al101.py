"""AL101 coef-count-mismatch: its failing fixture reports it, its passing fixture does not."""

from __future__ import annotations

import pytest

from airlint.findings import Severity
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
