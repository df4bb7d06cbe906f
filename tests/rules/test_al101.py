"""AL101 coef-count-mismatch: its failing fixture reports it, its passing fixture does not."""

from __future__ import annotations

from tests.test_rules import findings_of

CODE = "AL101"


def test_failing_fixture() -> None:
    found = findings_of("AL101_coef_count_fail.xml", CODE)
    assert found and "all four arrays have 4 entries" in found[0].message


def test_passing_fixture() -> None:
    assert findings_of("AL101_coef_count_pass.xml", CODE) == []
