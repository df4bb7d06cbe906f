"""The airframe model: sections and defines with spans, arrays entry by entry, servos, laws."""

from __future__ import annotations

import math
from unittest.mock import patch

from hypothesis import given
from hypothesis import strategies as st

from airlint.model import airframe
from airlint.model.airframe import Section, build
from airlint.model.coefs import evaluate, evaluate_unbounded, parse_array
from airlint.model.mixing import explicit_tables, mixing_tables
from airlint.source.scanner import scan

AIRFRAME = b"""<airframe name="quad">
  <servos driver="Pwm">
    <servo name="FL" no="0" min="1000" neutral="1100" max="1900"/>
  </servos>
  <command_laws>
    <call fun="motor_mixing_run(autopilot_get_motors_on(),FALSE,values)"/>
    <let var="t" value="@THRUST"/>
    <set servo="FL" value="motor_mixing.commands[ MOTOR_FRONT_LEFT ]"/>
  </command_laws>
  <section name="MIXING" prefix="MOTOR_MIXING_">
    <define name="SCALE" value="256"/>
    <define name="NB_MOTOR" value="4"/>
    <define name="ROLL_COEF" value="{ 25, -25, 97.0, -0 }"/>
    <define name="YAW_COEF" value="{ -MOTOR_MIXING_SCALE, MOTOR_MIXING_SCALE/2, (1+1)*3, MAX_PPRZ, }"/>
    <define name="PITCH_COEF" value="{ GAIN, , 1e999, 7.9 }"/>
    <define name="MAX_RATE" value="300" unit="deg/s" type="float"/>
  </section>
  <firmware name="rotorcraft">
    <target name="ap" board="lisa"><configure name="INDI_NUM_ACT" value="4"/></target>
    <module name="motor_mixing"/>
  </firmware>
  <include href="conf/mag/site.xml"/>
</airframe>
"""


def test_defines_keep_their_raw_value_span_unit_and_type() -> None:
    airframe = build(scan(AIRFRAME))
    section = airframe.mixing_sections()[0]
    rate = section.lookup("MAX_RATE")
    assert rate is not None and rate.value == "300"
    assert (rate.unit, rate.type) == ("deg/s", "float")
    attribute = rate.value_attr
    assert attribute is not None and AIRFRAME[attribute.value_start : attribute.value_end] == b"300"
    assert section.number("SCALE") == 256 and section.number("NB_MOTOR") == 4


def test_entries_keep_value_text_and_span() -> None:
    section = build(scan(AIRFRAME)).mixing_sections()[0]
    roll = section.array("ROLL_COEF")
    assert roll is not None and roll.braced
    assert [(e.text, e.value, e.c_value) for e in roll.entries] == [
        ("25", 25.0, 25), ("-25", -25.0, -25), ("97.0", 97.0, 97), ("-0", -0.0, 0),
    ]  # fmt: skip
    assert all(AIRFRAME[e.start : e.end].decode() == e.text for e in roll.entries)


def test_symbolic_entries_resolve_from_the_section() -> None:
    section = build(scan(AIRFRAME)).mixing_sections()[0]
    yaw = section.array("YAW_COEF")
    assert yaw is not None
    assert yaw.values() == [-256, 128, 6, 9600]  # a trailing comma, as C allows


def test_entries_that_cannot_be_evaluated_are_none() -> None:
    section = build(scan(AIRFRAME)).mixing_sections()[0]
    pitch = section.array("PITCH_COEF")
    assert pitch is not None
    assert [e.value for e in pitch.entries] == [None, None, None, 7.9]
    assert [e.c_value for e in pitch.entries][-1] == 7  # floats truncate toward zero
    assert pitch.values() is None


def test_arrays_without_braces_and_unbalanced_ones() -> None:
    plain = parse_array(b" 1, 2 ,3", 100, lambda name: None)
    assert plain is not None and not plain.braced
    assert [(e.start, e.end) for e in plain.entries] == [(101, 102), (104, 105), (107, 108)]
    assert parse_array(b"{ 1, 2", 0, lambda name: None) is None
    assert parse_array(b"{ {1}, {2} }", 0, lambda name: None) is None


def test_servos_laws_modules_and_includes() -> None:
    airframe = build(scan(AIRFRAME))
    servo = airframe.servo("FL")
    assert servo is not None and servo.driver == "Pwm" and servo.field("neutral") == "1100"
    assert [law.kind for law in airframe.laws] == ["call", "let", "set"]
    assert airframe.laws[2].motor_index() == "MOTOR_FRONT_LEFT"
    assert airframe.has_module("motor_mixing")
    assert airframe.configures["INDI_NUM_ACT"].get("value") == "4"
    assert [include.href for include in airframe.includes] == ["conf/mag/site.xml"]
    assert [table.nb_motor for table in mixing_tables(airframe)] == [4]


def test_c_integer_literals_evaluate_as_c_reads_them() -> None:
    def value(text: bytes) -> float | None:
        return evaluate(text, lambda name: None)

    assert value(b"0x10") == 16 and value(b"0X1fu") == 31 and value(b"-0x80") == -128
    assert value(b"010") == 8 and value(b"0") == 0 and value(b"012.5") == 12.5
    assert value(b"08") is None  # not C
    assert value(b"0x1p3") is None  # a hexadecimal float: left to AL108
    assert value(b"1e999") is None and evaluate_unbounded(b"1e999", lambda name: None) == math.inf
    assert evaluate_unbounded(b"9" * 5000, lambda name: None) == math.inf
    assert evaluate_unbounded(b"0x" + b"f" * 5000, lambda name: None) == math.inf


def test_entries_beyond_int32_are_overflows_with_no_value() -> None:
    array = parse_array(b"{ 1e308, 2147483647, -2147483648, 2147483648 }", 0, lambda name: None)
    assert array is not None
    assert [e.overflow for e in array.entries] == [True, False, False, True]
    assert [e.value for e in array.entries][::3] == [None, None]
    assert array.values() is None


def test_explicit_tables_leave_out_only_the_tables_a_preset_overrides() -> None:
    sections = {
        "preset": '<define name="TYPE" value="QUAD_X"/>',
        "number": '<define name="TYPE" value="2"/>',
        "unknown": '<define name="TYPE" value="H120"/>',
        "arrays": '<define name="ROLL_COEF" value="{ 1, -1 }"/>',
    }
    body = "".join(
        f'<section name="{name}" prefix="MOTOR_MIXING_">{define}</section>'
        for name, define in sections.items()
    )
    legacy = (
        '<section name="old" prefix="SUPERVISION_"><define name="TYPE" value="QUAD_X"/></section>'
    )
    airframe = build(scan(f'<airframe name="a">{body}{legacy}</airframe>'.encode()))
    tables = mixing_tables(airframe)
    assert [t.overridden for t in tables] == [True, True, False, False, False]
    assert [t.section.name for t in explicit_tables(airframe)] == ["unknown", "arrays", "old"]


@given(
    st.lists(
        st.tuples(st.sampled_from(["A", "B", "SCALE", "ROLL_COEF", "a", "Ā"]), st.booleans()),
        max_size=30,
    )
)
def test_defines_by_name_agree_with_a_walk_of_the_section(
    drawn: list[tuple[str, bool]],
) -> None:
    """lookup, all and repeated (a sorted index of hashes) against the defines in order; a
    define without a name takes no part, and ``NAME`` is ``name`` (xml-light's lookup)."""
    lines = [
        f'<define {"name" if upper else "NAME"}="{name}" value="{at}"/><define value="{at}"/>'
        for at, (name, upper) in enumerate(drawn)
    ]
    body = "".join(lines)
    data = f'<airframe><section name="MIXING" prefix="M_">{body}</section></airframe>'.encode()
    for run in (3, airframe.SORTED_RUN):  # keys sorted in runs of 3 then merged, or in one
        with patch.object(airframe, "SORTED_RUN", run):
            section = build(scan(data)).sections[0]
            agree_with_a_walk(section, drawn)


def agree_with_a_walk(section: Section, drawn: list[tuple[str, bool]]) -> None:
    walked = list(section.defines)
    assert [d.name for d in walked] == [name for name, _ in drawn]
    for name in {name for name, _ in drawn} | {"absent"}:
        same = [d for d in walked if d.name == name]
        assert [d.element.index for d in section.all(name)] == [d.element.index for d in same]
        winner = section.lookup(name)
        assert (winner.value if winner else None) == (same[-1].value if same else None)
    order = [d.name for d in walked]
    expected = sorted({n for n in order if order.count(n) > 1}, key=order.index)
    assert section.repeated() == expected
