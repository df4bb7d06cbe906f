"""AL601 table-equals-preset: its failing fixture reports it, its passing fixture does not."""

from __future__ import annotations

from tests.test_rules import findings_of

CODE = "AL601"


def test_failing_fixture() -> None:
    found = findings_of("AL601_table_equals_preset_fail.xml", CODE)
    assert found and "HEXA_X preset with REVERSE TRUE" in found[0].message


def test_passing_fixture() -> None:
    assert findings_of("AL601_table_equals_preset_pass.xml", CODE) == []
