"""AL110 bad-scale: a SCALE the mixer cannot divide by is a finding, and the table's shape is
still judged."""

from __future__ import annotations

import pytest

from airlint.findings import Finding, Severity
from airlint.rules.linting import lint_bytes
from tests.test_rules import findings_of

CODE = "AL110"


def test_failing_fixture() -> None:
    (found,) = findings_of("AL110_bad_scale_fail.xml", CODE)
    assert found.severity == Severity.ERROR and "changes sign" in found.message
    (rank,) = findings_of("AL110_bad_scale_fail.xml", "AL201")
    assert "ROLL_COEF is all zero" in rank.message


def test_passing_fixture() -> None:
    assert findings_of("AL110_bad_scale_pass.xml", CODE) == []


def table(scale: str, roll: str = "0, 0, 0, 0", extra: str = "") -> bytes:
    return (
        '<airframe name="a"><section name="MIXING" prefix="MOTOR_MIXING_">\n'
        f'<define name="NB_MOTOR" value="4"/>\n<define name="SCALE" value="{scale}"/>\n{extra}'
        f'<define name="ROLL_COEF" value="{{ {roll} }}"/>\n'
        '<define name="PITCH_COEF" value="{ 256, 256, -256, -256 }"/>\n'
        '<define name="YAW_COEF" value="{ -256, 256, -256, 256 }"/>\n'
        '<define name="THRUST_COEF" value="{ 256, 256, 256, 256 }"/>\n'
        "</section></airframe>\n"
    ).encode()


def findings(data: bytes) -> list[Finding]:
    return lint_bytes(data, "a.xml").findings


@pytest.mark.parametrize(
    ("scale", "severity", "words"),
    [
        ("0", Severity.ERROR, "division by zero"),
        ("-0", Severity.ERROR, "division by zero"),
        ("-256", Severity.ERROR, "changes sign"),
        ("abc", Severity.WARNING, "defined outside this file"),
        ("256.5", Severity.WARNING, "not an integer"),
        ("", Severity.ERROR, "has no value"),
        ("   ", Severity.ERROR, "has no value"),
        ("256,5", Severity.ERROR, "is not a number"),
        ("1e999", Severity.ERROR, "beyond an int32_t"),
        ("3e9", Severity.ERROR, "beyond an int32_t"),
        ("9" * 5000, Severity.ERROR, "beyond an int32_t"),
    ],
)
def test_a_bad_scale_is_a_finding_and_the_all_zero_column_is_still_found(
    scale: str, severity: Severity, words: str
) -> None:
    found = findings(table(scale))
    (bad,) = [f for f in found if f.code == CODE]
    assert bad.severity == severity and words in bad.message
    assert len(bad.message) < 400  # a 5000-digit SCALE is quoted in part
    assert "geometry rules check only the table's rank" in bad.message
    (rank,) = [f for f in found if f.code == "AL201"]
    assert "ROLL_COEF is all zero" in rank.message


def test_with_a_bad_scale_only_the_shape_is_judged() -> None:
    """A full-rank table that fits no layout: with SCALE 256 the geometry rules judge its gains;
    with a bad SCALE they stay quiet rather than judge them against a made-up SCALE."""
    roll = "300, -256, -256, 256"
    judged = {f.code for f in findings(table("256", roll))}
    assert judged & {"AL202", "AL203", "AL207"}
    assert not {f.code for f in findings(table("-256", roll))} & {"AL202", "AL203", "AL207"}


def test_a_good_scale_is_quiet() -> None:
    for scale in ("256", "255", "256.0", "0x100", "2*128", "MOTOR_MIXING_MY_SCALE"):
        extra = '<define name="MY_SCALE" value="256"/>\n'
        assert [f for f in findings(table(scale, extra=extra)) if f.code == CODE] == []


def test_a_preset_brings_its_own_scale() -> None:
    data = table("-256").replace(
        b'<define name="NB_MOTOR"', b'<define name="TYPE" value="QUAD_X"/>\n<define name="NB_MOTOR"'
    )
    assert [f for f in findings(data) if f.code == CODE] == []
