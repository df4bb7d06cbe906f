"""AL109 legacy-supervision-section: its failing fixture reports it, its passing fixture does not."""

from __future__ import annotations

from airlint.findings import Severity
from airlint.rules.linting import lint_bytes
from tests.test_rules import findings_of

CODE = "AL109"


def test_failing_fixture() -> None:
    found = findings_of("AL109_legacy_supervision_fail.xml", CODE)
    assert found and "SUPERVISION_ section" in found[0].message


def test_passing_fixture() -> None:
    assert findings_of("AL109_legacy_supervision_pass.xml", CODE) == []


def test_asctec_v1_trims_are_info_with_no_migration() -> None:
    (found,) = findings_of("AL109_legacy_supervision_trims_fail.xml", CODE)
    assert found.severity == Severity.INFO and found.fix is None
    assert "AscTec v1" in found.message and "delete it rather than migrate it" in found.message


def test_a_section_dead_in_its_era_is_info() -> None:
    data = (
        b'<airframe name="h">\n'
        b'  <section name="SUPERVISION" prefix="SUPERVISION_">\n'
        b'    <define name="NB_MOTOR" value="4"/>\n'
        b'    <define name="ROLL_COEF" value="{ 0, 0, 0, 0 }"/>\n'
        b"  </section>\n"
        b'  <firmware name="rotorcraft"><subsystem name="actuators" type="heli"/></firmware>\n'
        b"</airframe>\n"
    )
    (found,) = [f for f in lint_bytes(data, "h.xml").findings if f.code == CODE]
    assert found.severity == Severity.INFO and "heli" in found.message


def test_a_table_its_driver_ran_is_a_warning_with_its_migration() -> None:
    (found,) = findings_of("AL109_legacy_supervision_fail.xml", CODE)
    assert found.severity == Severity.WARNING and found.fix is not None
