"""AL107 duplicate-define: its failing fixture reports it, its passing fixture does not."""

from __future__ import annotations

from tests.test_rules import findings_of

CODE = "AL107"


def test_failing_fixture() -> None:
    found = findings_of("AL107_duplicate_define_fail.xml", CODE)
    assert found and "is defined again" in found[0].message


def test_passing_fixture() -> None:
    assert findings_of("AL107_duplicate_define_pass.xml", CODE) == []
