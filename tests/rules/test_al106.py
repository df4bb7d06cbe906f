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
    beyond SCALE, in THRUST_COEF, no single repair fits: AL202 names the roll entry as the
    probable typo of its column, and AL106 the thrust one, as an entry that sticks out (even at
    more than twice SCALE, which a table normalized to another SCALE shows in every entry, not
    in one)."""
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
    both = lint_bytes(thrust, "a.xml").findings
    (beyond,) = [f for f in both if f.code == "AL106"]
    assert beyond.message.startswith("THRUST_COEF (600) beyond SCALE 256")
    (coupling,) = [f for f in both if f.code == "AL202"]
    assert "ROLL_COEF[4] = 300 is beyond SCALE 256" in coupling.message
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


def test_a_typo_beyond_scale_in_a_column_with_no_repair_to_name_is_al202s() -> None:
    """A hexa table that fits no layout exactly (two pitch entries 200 for 222), whose
    ROLL_COEF[0] is then typed 526 for 128: no single-entry change makes it fit, so AL202 names
    no repair, but it names the one entry beyond SCALE, the others within it, as probably the
    typo; AL106 leaves it to that one finding."""
    pitch = "222, 200, 0, -222, -200, 0"
    rest = (
        f'<define name="PITCH_COEF" value="{{ {pitch} }}"/>\n'
        '<define name="YAW_COEF" value="{ 128, -128, 128, -128, 128, -128 }"/>\n'
        '<define name="THRUST_COEF" value="{ 256, 256, 256, 256, 256, 256 }"/>\n'
        "</section></airframe>\n"
    )
    head = (
        '<airframe name="a"><section name="MIXING" prefix="MOTOR_MIXING_">\n'
        '<define name="NB_MOTOR" value="6"/>\n<define name="SCALE" value="256"/>\n'
    )
    sound = f'{head}<define name="ROLL_COEF" value="{{ 128, -128, -256, -128, 128, 256 }}"/>\n'
    typo = sound.replace("{ 128,", "{ 526,")
    assert [f.code for f in lint_bytes((sound + rest).encode(), "a.xml").findings] == ["AL203"]
    found = lint_bytes((typo + rest).encode(), "a.xml").findings
    assert [f.code for f in found] == ["AL202"], [(f.code, f.message) for f in found]
    assert "ROLL_COEF[0] = 526 is beyond SCALE 256" in found[0].message
    assert "probably the typo" in found[0].message and found[0].fix is None


def test_a_thrust_typo_beyond_scale_with_no_repair_to_name_is_al207s() -> None:
    """The same hexa that fits no layout exactly (AL203 says so), its THRUST_COEF[0] typed 526
    for 256: AL207 names that entry, the others within SCALE, as probably a typo, and AL106
    leaves it to that one finding."""
    head = (
        '<airframe name="a"><section name="MIXING" prefix="MOTOR_MIXING_">\n'
        '<define name="NB_MOTOR" value="6"/>\n<define name="SCALE" value="256"/>\n'
        '<define name="ROLL_COEF" value="{ 128, -128, -256, -128, 128, 256 }"/>\n'
        '<define name="PITCH_COEF" value="{ 222, 200, 0, -222, -200, 0 }"/>\n'
        '<define name="YAW_COEF" value="{ 128, -128, 128, -128, 128, -128 }"/>\n'
    )
    sound = "256, 256, 256, 256, 256, 256"
    codes = []
    for thrust in (sound, sound.replace("256", "526", 1)):
        data = f'{head}<define name="THRUST_COEF" value="{{ {thrust} }}"/>\n</section></airframe>\n'
        codes.append(lint_bytes(data.encode(), "a.xml").findings)
    assert [f.code for f in codes[0]] == ["AL203"]
    added = [f for f in codes[1] if f.code != "AL203"]
    assert [f.code for f in added] == ["AL207"], [(f.code, f.message) for f in added]
    assert "THRUST_COEF[0] = 526 is beyond SCALE 256" in added[0].message
