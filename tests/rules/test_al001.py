"""AL001 xml-not-well-formed: its failing fixture reports it, its passing fixture does not."""

from __future__ import annotations

import pytest

from airlint.rules.linting import lint_bytes
from tests.test_rules import findings_of

CODE = "AL001"


def test_failing_fixture() -> None:
    found = findings_of("AL001_xml_not_well_formed_fail.xml", CODE)
    assert found and "strict XML parsers reject this" in found[0].message


def test_passing_fixture() -> None:
    assert findings_of("AL001_xml_not_well_formed_pass.xml", CODE) == []


@pytest.mark.parametrize(
    ("body", "hint"),
    [
        (b'<set servo="A" value="$roll < 0"/>', "a raw '<' in an attribute value"),
        (b'<set servo="A" value="x && y"/>', "a raw '&' in an attribute value"),
        (b'<define name="M" value="F&S 1.1"/>', "a raw '&' in an attribute value"),
        (b'<define name="H" value="\\"host\\""/>', "a backslash-escaped quote"),
        (b"<!-- a -- b -->", "'--' inside a comment"),
        (b'<define name="N" value="caf\xe9"/>', "bytes that are not UTF-8"),
    ],
)
def test_the_hint_names_the_cause_at_the_offending_byte(body: bytes, hint: str) -> None:
    data = b'<airframe name="a">\n  ' + body + b"\n</airframe>\n"
    found = [f for f in lint_bytes(data, "a.xml").findings if f.code == CODE]
    assert len(found) == 1 and f"({hint}" in found[0].message


def test_attributes_without_a_blank_are_strict_xml_only() -> None:
    data = b'<airframe name="a">\n  <define name="A" value="0.08"unit="rad"/>\n</airframe>\n'
    found = lint_bytes(data, "a.xml").findings
    assert [f.code for f in found] == [CODE]
    assert found[0].message == "strict XML parsers reject this: not well-formed (invalid token)"
