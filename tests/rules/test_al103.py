"""AL103 type-overrides-table: its failing fixture reports it, its passing fixture does not."""

from __future__ import annotations

from tests.test_rules import findings_of

CODE = "AL103"


def test_failing_fixture() -> None:
    found = findings_of("AL103_type_overrides_fail.xml", CODE)
    assert found and "the preset wins" in found[0].message


def test_passing_fixture() -> None:
    assert findings_of("AL103_type_overrides_pass.xml", CODE) == []
