"""AL102 mixing-define-missing: its failing fixture reports it, its passing fixture does not."""

from __future__ import annotations

from tests.test_rules import findings_of

CODE = "AL102"


def test_failing_fixture() -> None:
    found = findings_of("AL102_define_missing_fail.xml", CODE)
    assert found and "lacks SCALE, THRUST_COEF" in found[0].message


def test_passing_fixture() -> None:
    assert findings_of("AL102_define_missing_pass.xml", CODE) == []
