"""AL207 thrust-inconsistent: THRUST_COEF that no layout of identical rotors explains."""

from __future__ import annotations

from airlint.findings import Severity
from airlint.rules.linting import lint_bytes
from tests.conftest import FIXTURES
from tests.rules.mixing import QUAD_X, codes, findings


def test_a_hand_lowered_pair() -> None:
    found = findings([*QUAD_X[:3], [256, 256, 230, 230]])
    assert codes(found) == ["AL207"]
    assert found[0].message.startswith("THRUST_COEF[2] is 230, THRUST_COEF[3] is 230;")
    assert "they should be 256 (SCALE)" in found[0].message


def test_a_four_row_thrust_column_passes() -> None:
    columns = [[200, -200, -200, 200], [200, 200, -200, -200], QUAD_X[2], [205, 205, 307, 307]]
    assert codes(findings(columns)) == []


def test_coaxial_thrust_factors_are_left_to_al203() -> None:
    # an X8 whose lower rotors give 0.8 of the thrust: THRUST_COEF { 284 x4, 228 x4 }
    data = (FIXTURES / "AL203_coaxial_x8_4dof_info.xml").read_bytes()
    found = lint_bytes(data, "x8.xml").findings
    assert [(f.code, f.severity) for f in found] == [("AL203", Severity.INFO)]
