"""AL002 unreadable-airframe: its failing fixture reports it, its passing fixture does not."""

from __future__ import annotations

from tests.test_rules import findings_of

CODE = "AL002"


def test_failing_fixture() -> None:
    found = findings_of("AL002_unreadable_mismatched_fail.xml", CODE)
    assert found and "is closed by </firmware>" in found[0].message


def test_passing_fixture() -> None:
    assert findings_of("AL002_unreadable_pass.xml", CODE) == []
