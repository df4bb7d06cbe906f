"""AL603 expandable-type: its failing fixture reports it, its passing fixture does not."""

from __future__ import annotations

from tests.test_rules import findings_of

CODE = "AL603"


def test_failing_fixture() -> None:
    found = findings_of("AL603_expandable_type_fail.xml", CODE)
    assert found and "can be expanded" in found[0].message


def test_passing_fixture() -> None:
    assert findings_of("AL603_expandable_type_pass.xml", CODE) == []
