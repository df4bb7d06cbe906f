"""AL108 unevaluated-coef: its failing fixture reports it, its passing fixture does not."""

from __future__ import annotations

from tests.test_rules import findings_of

CODE = "AL108"


def test_failing_fixture() -> None:
    found = findings_of("AL108_unevaluated_coef_fail.xml", CODE)
    assert found and "cannot be evaluated" in found[0].message


def test_passing_fixture() -> None:
    assert findings_of("AL108_unevaluated_coef_pass.xml", CODE) == []
