"""AL104 unknown-mixing-type: its failing fixture reports it, its passing fixture does not."""

from __future__ import annotations

from tests.test_rules import findings_of

CODE = "AL104"


def test_failing_fixture() -> None:
    found = findings_of("AL104_unknown_type_fail.xml", CODE)
    assert found and "use QUAD_X with REVERSE TRUE" in found[0].message


def test_passing_fixture() -> None:
    assert findings_of("AL104_unknown_type_pass.xml", CODE) == []
