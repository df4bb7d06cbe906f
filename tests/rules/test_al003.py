"""AL003 include-not-found: its failing fixture reports it, its passing fixture does not."""

from __future__ import annotations

from tests.test_rules import findings_of

CODE = "AL003"


def test_failing_fixture() -> None:
    found = findings_of("AL003_include_not_found_fail.xml", CODE)
    assert found and "imu_missing.xml" in found[0].message


def test_passing_fixture() -> None:
    assert findings_of("AL003_include_not_found_pass.xml", CODE) == []
