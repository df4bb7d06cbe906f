"""AL207 thrust-inconsistent: THRUST_COEF that no layout of identical rotors explains."""

from __future__ import annotations

from tests.rules.mixing import QUAD_X, codes, findings


def test_a_hand_lowered_pair() -> None:
    found = findings([*QUAD_X[:3], [256, 256, 230, 230]])
    assert codes(found) == ["AL207"]
    assert found[0].message.startswith("THRUST_COEF[2] is 230, THRUST_COEF[3] is 230;")
    assert "they should be 256 (SCALE)" in found[0].message


def test_a_four_row_thrust_column_passes() -> None:
    columns = [[200, -200, -200, 200], [200, 200, -200, -200], QUAD_X[2], [205, 205, 307, 307]]
    assert codes(findings(columns)) == []
