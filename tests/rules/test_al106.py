"""AL106 coef-exceeds-scale: one finding per table, loud only when entries stick out."""

from __future__ import annotations

from airlint.findings import Severity
from airlint.rules.base import LintOptions
from airlint.rules.linting import lint_bytes
from tests.test_rules import findings_of

CODE = "AL106"


def test_failing_fixture() -> None:
    (found,) = findings_of("AL106_coef_exceeds_scale_fail.xml", CODE)
    assert found.severity == Severity.WARNING
    assert "ROLL_COEF (-300, 300) beyond SCALE 256" in found.message
    assert "stick out" in found.message


def test_a_typo_whose_repair_the_geometry_rules_name_is_theirs() -> None:
    """One hexa entry typed 300 for 128 sticks out of SCALE, and AL202 names the repair that
    makes the table fit (with its fix): the typo is AL202's finding alone. With a second entry
    beyond SCALE no single repair fits, and AL106 names both, as entries that stick out (even
    at more than twice SCALE, which a table normalized to another SCALE shows in every entry,
    not in one)."""
    hexa = (
        b'<airframe name="a"><section name="MIXING" prefix="MOTOR_MIXING_">\n'
        b'<define name="NB_MOTOR" value="6"/>\n<define name="SCALE" value="256"/>\n'
        b'<define name="ROLL_COEF" value="{ 128, -128, -256, -128, 300, 256 }"/>\n'
        b'<define name="PITCH_COEF" value="{ 222, 222, 0, -222, -222, 0 }"/>\n'
        b'<define name="YAW_COEF" value="{ 128, -128, 128, -128, 128, -128 }"/>\n'
        b'<define name="THRUST_COEF" value="{ 256, 256, 256, 256, 256, 256 }"/>\n'
        b"</section></airframe>\n"
    )
    found = lint_bytes(hexa, "a.xml").findings
    assert [f.code for f in found] == ["AL202"]
    assert "ROLL_COEF[4] = 128" in found[0].message and found[0].fix is not None
    thrust = hexa.replace(b"256, 256, 256, 256, 256, 256", b"256, 256, 256, 256, 256, 600")
    (beyond,) = [f for f in lint_bytes(thrust, "a.xml").findings if f.code == "AL106"]
    assert "ROLL_COEF (300), THRUST_COEF (600)" in beyond.message
    assert "stick out" in beyond.message and "was normalized" not in beyond.message


def test_passing_fixture() -> None:
    assert findings_of("AL106_coef_exceeds_scale_pass.xml", CODE) == []


def test_a_table_normalized_to_256_with_scale_255_is_one_info() -> None:
    (found,) = findings_of("AL106_coef_exceeds_scale_small_fail.xml", CODE)
    assert found.severity == Severity.INFO
    assert "ROLL_COEF" in found.message and "YAW_COEF" in found.message
    assert "by 0.4%" in found.message
    assert found.fix is not None  # set SCALE to 256


def table(scale: str, roll: str, nb_motor: str = "4") -> bytes:
    return (
        '<airframe name="a"><section name="MIXING" prefix="MOTOR_MIXING_">\n'
        f'<define name="NB_MOTOR" value="{nb_motor}"/>\n<define name="SCALE" value="{scale}"/>\n'
        f'<define name="ROLL_COEF" value="{{ {roll} }}"/>\n'
        '<define name="PITCH_COEF" value="{ 0, 256, 0, -256 }"/>\n'
        '<define name="YAW_COEF" value="{ 128, -128, 128, -128 }"/>\n'
        '<define name="THRUST_COEF" value="{ 256, 256, 256, 256 }"/>\n'
        "</section></airframe>\n"
    ).encode()


def severities(data: bytes) -> list[Severity]:
    return [f.severity for f in lint_bytes(data, "a.xml").findings if f.code == CODE]


def test_a_uniformly_scaled_axis_is_info() -> None:
    assert severities(table("256", "-360, 0, 360, 0")) == [Severity.INFO]


def test_twice_scale_is_a_warning() -> None:
    assert severities(table("128", "-256, 0, 256, 0")) == [Severity.WARNING]


def test_entries_beyond_nb_motor_are_never_read() -> None:
    data = table("256", "-256, 0, 256, 0, 900", nb_motor="4")
    assert severities(data) == [Severity.INFO]


def test_a_configured_severity_is_kept() -> None:

    options = LintOptions(severities={CODE: Severity.ERROR})
    found = [f for f in lint_bytes(table("255", "-256, 0, 256, 0"), "a.xml", options).findings]
    assert [f.severity for f in found if f.code == CODE] == [Severity.ERROR]
