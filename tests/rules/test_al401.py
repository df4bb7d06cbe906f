"""AL401 indi-count-mismatch."""

from __future__ import annotations

import pytest

from airlint.findings import Severity
from airlint.rules.linting import lint_bytes
from tests.conftest import FIXTURES
from tests.rules.crosscheck import apply, codes_and_lines, line_of, lint


@pytest.mark.parametrize(
    "name",
    [
        "AL401_count_mismatch_pass.xml",
        "indi_quad_x.xml",
        "indi_fixedwing_throttle.xml",
        "indi_with_mixing.xml",
        "indi_tailsitter.xml",
    ],
)
def test_consistent_indi_airframes_pass(name: str) -> None:
    assert lint(name) == []


def test_array_lengths_disagree_with_indi_num_act() -> None:
    name = "AL401_count_mismatch_fail.xml"
    found = lint(name)
    assert codes_and_lines(found) == [
        ("AL401", line_of(name, 'name="G2"')),
        ("AL401", line_of(name, 'name="ACT_FREQ"')),
    ]
    assert found[0].message == "G2 has 3 entries; INDI_NUM_ACT is 4"


def test_indi_num_act_disagrees_with_all_arrays() -> None:
    name = "AL401_num_act_mismatch_fail.xml"
    found = lint(name)
    assert codes_and_lines(found) == [("AL401", line_of(name, "INDI_NUM_ACT"))]
    assert "INDI_NUM_ACT is 8, but all INDI arrays" in found[0].message
    assert found[0].fix is not None and found[0].fix.applicability == "unsafe"
    fixed = apply((FIXTURES / name).read_bytes(), found[0])
    assert b'<configure name="INDI_NUM_ACT" value="4"/>' in fixed
    assert not [f for f in lint_bytes(fixed, name).findings if f.code == "AL401"]


def test_count_mismatch_is_a_warning_the_build_passes() -> None:
    found = lint("AL401_count_mismatch_fail.xml") + lint("AL401_num_act_mismatch_fail.xml")
    assert found and {f.severity for f in found} == {Severity.WARNING}
