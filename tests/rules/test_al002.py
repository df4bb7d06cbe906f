"""AL002 unreadable-airframe: its failing fixture reports it, its passing fixture does not."""

from __future__ import annotations

from airlint.rules.file.gate import IN_BROKEN_FILE
from airlint.rules.linting import lint_bytes
from tests.test_rules import findings_of

CODE = "AL002"


def test_failing_fixture() -> None:
    found = findings_of("AL002_unreadable_mismatched_fail.xml", CODE)
    assert found and "is closed by </firmware>" in found[0].message


def test_passing_fixture() -> None:
    assert findings_of("AL002_unreadable_pass.xml", CODE) == []


def test_a_file_without_its_airframe_start_tag_is_one_finding() -> None:
    data = (
        b'<?xml version="1.0"?>\n<firmware name="rotorcraft"/>\n'
        b'<section name="MIXING" prefix="MOTOR_MIXING_"/>\n<servos/>\n</airframe>\n'
    )
    found = lint_bytes(data, "a.xml").findings
    # xml-light stops at the second root, between the opening quote of its last value and
    # the tag's "/>" (the oracle says so): the finding is where xml-light says
    assert [(f.code, f.line, f.column) for f in found] == [(CODE, 3, 32)]
    assert found[0].message == (
        "xml-light: End of file expected (line 3, characters 31-45): the file has no"
        " <airframe> start tag: this </airframe> closes nothing (at line 5, column 1)"
    )


def test_an_end_tag_in_another_case_is_one_finding() -> None:
    data = b'<airframe name="a">\n  <servos>\n  </SERVOS>\n</airframe>\n'
    found = lint_bytes(data, "a.xml").findings
    assert [(f.code, f.line) for f in found] == [(CODE, 3)]
    assert "in another case" in found[0].message


def test_an_intact_mixing_section_is_still_linted_and_says_repair_first() -> None:
    data = (
        b'<airframe name="a">\n'
        b'  <section name="MIXING" prefix="MOTOR_MIXING_">\n'
        b'    <define name="TYPE" value="QUAD_X_CCW"/>\n'
        b"  </section>\n"
        b'  <firmware name="rotorcraft">\n'
        b'    <module name="motor_mixing">\n'
        b"  </firmware>\n"
        b'  <servos><servo name="A" no="0" min="0" neutral="1" max="2"/></servos>\n'
        b"</airframe>\n"
    )
    found = lint_bytes(data, "a.xml").findings
    assert [f.code for f in found] == ["AL104", CODE]
    assert found[0].message.endswith(IN_BROKEN_FILE) and found[0].fix is None
    assert found[0].in_broken_file and not found[1].in_broken_file


def test_a_section_with_a_structural_error_inside_is_not_linted() -> None:
    data = (
        b'<airframe name="a">\n'
        b'  <section name="MIXING" prefix="MOTOR_MIXING_">\n'
        b'    <define name="TYPE" value="QUAD_X_CCW"/> />\n'
        b"  </section>\n"
        b"</airframe>\n"
    )
    assert [f.code for f in lint_bytes(data, "a.xml").findings] == [CODE]


def test_the_finding_carries_xml_light_s_message_and_position() -> None:
    data = b'<airframe name="a">\n  <section name="S">\n    <define name="A" value="1"/>/>\n'
    data += b"  </section>\n</airframe>\n"
    found = lint_bytes(data, "a.xml").findings
    assert [(f.code, f.line, f.column, f.end_column) for f in found] == [(CODE, 3, 34, 35)]
    assert found[0].message == (
        "xml-light: Xml node expected (line 3, character 33):"
        " '>' outside a tag (a stray '/>' after an element)"
    )


def test_causes_after_the_first_keep_airlint_s_position() -> None:
    data = b'<airframe name="a">\n  <servos>\n  </SERVOS>\n  x > y\n</airframe>\n'
    found = lint_bytes(data, "a.xml").findings
    assert [(f.code, f.line) for f in found] == [(CODE, 3), (CODE, 4)]
    assert found[0].message.startswith("xml-light: End of tag expected : 'servos' (line 3,")
    assert found[1].message == (
        "'>' outside a tag (a stray '>') (after xml-light's first error, line 3)"
    )
