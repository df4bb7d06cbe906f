"""AL900 unused-suppression: its failing fixture reports it, its passing fixture does not."""

from __future__ import annotations

from tests.test_rules import findings_of

CODE = "AL900"


def test_failing_fixture() -> None:
    found = findings_of("AL900_unused_suppression_fail.xml", CODE)
    assert found and "no AL107 finding" in found[0].message


def test_passing_fixture() -> None:
    assert findings_of("AL900_unused_suppression_pass.xml", CODE) == []
