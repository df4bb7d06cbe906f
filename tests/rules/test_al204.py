"""AL204 table-geometry-mismatch: entries against the declared layout."""

from __future__ import annotations

from airlint.math.geometry import PRESETS
from tests.rules.mixing import QUAD_X, airframe, codes, findings

QUAD = PRESETS["QUAD_X"].geometry


def test_a_wrong_sign_is_named_with_a_safe_fix() -> None:
    columns = [QUAD_X[0], [181, 181, -181, 181], *QUAD_X[2:]]
    found = findings(columns, geometry=QUAD)
    assert codes(found) == ["AL204"]
    assert "PITCH_COEF[3] is 181, the layout implies -181" in found[0].message
    fix = found[0].fix
    assert fix is not None and fix.applicability == "safe"
    data = airframe(columns)
    assert [(data[e.start : e.end], e.content) for e in fix.edits] == [(b"181", b"-181")]


def test_a_rotor_count_mismatch() -> None:
    found = findings([c[:3] for c in QUAD_X], geometry=QUAD)
    assert [f.message for f in found if f.code == "AL204"] == [
        "the table has 3 motors; QUAD_X has 4 rotors"
    ]


def test_the_declared_table_passes() -> None:
    assert codes(findings(QUAD_X, geometry=QUAD)) == []
