"""AL106 coef-exceeds-scale: its failing fixture reports it, its passing fixture does not."""

from __future__ import annotations

from tests.test_rules import findings_of

CODE = "AL106"


def test_failing_fixture() -> None:
    found = findings_of("AL106_coef_exceeds_scale_fail.xml", CODE)
    assert found and "beyond SCALE 255" in found[0].message


def test_passing_fixture() -> None:
    assert findings_of("AL106_coef_exceeds_scale_pass.xml", CODE) == []
