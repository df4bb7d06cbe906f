"""AL109 legacy-supervision-section: its failing fixture reports it, its passing fixture does not."""

from __future__ import annotations

from tests.test_rules import findings_of

CODE = "AL109"


def test_failing_fixture() -> None:
    found = findings_of("AL109_legacy_supervision_fail.xml", CODE)
    assert found and "SUPERVISION_ section" in found[0].message


def test_passing_fixture() -> None:
    assert findings_of("AL109_legacy_supervision_pass.xml", CODE) == []
