"""AL202 thrust-coupling: a roll, pitch or yaw column that does not sum to zero."""

from __future__ import annotations

from tests.rules.mixing import QUAD_X, codes, findings


def test_a_sign_typo_names_its_repair() -> None:
    found = findings([[181, -181, 181, 181], *QUAD_X[1:]])
    assert codes(found) == ["AL202"]
    assert found[0].message.startswith("ROLL_COEF sums to 362, not 0")
    assert "ROLL_COEF[2] = -181" in found[0].message


def test_a_three_row_table_of_an_off_centre_layout() -> None:
    found = findings([[173, -173, -173, 173], [200, 200, -133, -133], *QUAD_X[2:]])
    assert codes(found) == ["AL202"]
    assert "centroid off the CG" in found[0].message


def test_half_a_unit_per_motor_is_rounding() -> None:
    assert codes(findings([[181, -181, -180, 182], *QUAD_X[1:]])) == []


def test_a_declared_layout_leaves_the_sums_to_al204() -> None:
    from airlint.math.geometry import PRESETS

    found = findings([[181, -181, 181, 181], *QUAD_X[1:]], geometry=PRESETS["QUAD_X"].geometry)
    assert codes(found) == ["AL204"]
