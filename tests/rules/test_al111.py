"""AL111 coef-out-of-range: an entry no int32_t holds is reported, not computed with."""

from __future__ import annotations

import pytest

from airlint.rules.linting import lint_bytes
from tests.test_rules import findings_of

CODE = "AL111"


def test_failing_fixture() -> None:
    (found,) = findings_of("AL111_coef_out_of_range_fail.xml", CODE)
    assert "ROLL_COEF[0] '1e308' is beyond an int32_t" in found.message


def test_passing_fixture() -> None:
    assert findings_of("AL111_coef_out_of_range_pass.xml", CODE) == []


def test_hex_entries_evaluate_instead_of_al108() -> None:
    assert findings_of("AL111_coef_out_of_range_pass.xml", "AL108") == []


def table(roll: str) -> bytes:
    return (
        '<airframe name="a"><section name="MIXING" prefix="MOTOR_MIXING_">\n'
        '<define name="NB_MOTOR" value="4"/>\n<define name="SCALE" value="256"/>\n'
        f'<define name="ROLL_COEF" value="{{ {roll} }}"/>\n'
        '<define name="PITCH_COEF" value="{ 256, 256, -256, -256 }"/>\n'
        '<define name="YAW_COEF" value="{ -256, 256, -256, 256 }"/>\n'
        '<define name="THRUST_COEF" value="{ 256, 256, 256, 256 }"/>\n'
        "</section></airframe>\n"
    ).encode()


@pytest.mark.parametrize(
    ("entry", "beyond"),
    [
        ("1e308", "an int32_t"),
        ("-1e308", "an int32_t"),
        ("3e9", "an int32_t"),
        ("2147483648", "an int32_t"),
        ("0x80000000", "an int32_t"),
        ("1e999", "a double"),
        ("1e308 * 10", "a double"),
        ("9" * 5000, "a double"),
    ],
)
def test_an_overflow_is_reported_and_not_computed_with(entry: str, beyond: str) -> None:
    found = lint_bytes(table(f"{entry}, -256, -256, 256"), "a.xml").findings
    codes = [f.code for f in found]
    (overflow,) = [f for f in found if f.code == CODE]
    assert f"is beyond {beyond}" in overflow.message and len(overflow.message) < 300
    assert "AL108" not in codes  # not "cannot be evaluated"
    assert "AL201" not in codes  # no "rank 0 < 3" from an overflowing computation


def test_the_edges_of_int32_fit() -> None:
    found = lint_bytes(table("2147483647, -2147483648, -256, 256"), "a.xml").findings
    assert CODE not in [f.code for f in found]
