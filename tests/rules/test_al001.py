"""AL001 xml-not-well-formed: its failing fixture reports it, its passing fixture does not."""

from __future__ import annotations

from tests.test_rules import findings_of

CODE = "AL001"


def test_failing_fixture() -> None:
    found = findings_of("AL001_xml_not_well_formed_fail.xml", CODE)
    assert found and "strict XML parsers reject this" in found[0].message


def test_passing_fixture() -> None:
    assert findings_of("AL001_xml_not_well_formed_pass.xml", CODE) == []
