"""AL602 other-normalization: its failing fixture reports it, its passing fixture does not."""

from __future__ import annotations

from tests.test_rules import findings_of

CODE = "AL602"


def test_failing_fixture() -> None:
    found = findings_of("AL602_other_normalization_fail.xml", CODE)
    assert found and "follows the wiki normalization, not paparazzi" in found[0].message


def test_passing_fixture() -> None:
    assert findings_of("AL602_other_normalization_pass.xml", CODE) == []
