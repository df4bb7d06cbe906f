"""AL005 include-uses-ac-id: its failing fixture reports it, its passing fixture does not."""

from __future__ import annotations

from tests.test_rules import findings_of

CODE = "AL005"


def test_failing_fixture() -> None:
    found = findings_of("AL005_include_uses_ac_id_fail.xml", CODE)
    assert found and "depends on $AC_ID" in found[0].message


def test_passing_fixture() -> None:
    assert findings_of("AL005_include_uses_ac_id_pass.xml", CODE) == []
