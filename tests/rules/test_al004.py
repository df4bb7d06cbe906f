"""AL004 include-escapes-root: its failing fixture reports it, its passing fixture does not."""

from __future__ import annotations

from tests.test_rules import findings_of

CODE = "AL004"


def test_failing_fixture() -> None:
    found = findings_of("AL004_include_escapes_root_fail.xml", CODE)
    assert found and "leads outside the Paparazzi root" in found[0].message


def test_passing_fixture() -> None:
    assert findings_of("AL004_include_escapes_root_pass.xml", CODE) == []
