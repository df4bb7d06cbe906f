"""AL205 spin-imbalance: unequal numbers of CW and CCW rotors."""

from __future__ import annotations

from airlint.math.layout import Geometry, Rotor
from airlint.rules.linting import lint_bytes
from tests.conftest import FIXTURES
from tests.rules.mixing import QUAD_X, codes, findings


def test_implied_spins() -> None:
    data = (FIXTURES / "AL205_spin_imbalance_fail.xml").read_bytes()
    found = [f for f in lint_bytes(data, "x.xml").findings if f.code == "AL205"]
    assert [f.message for f in found] == ["the implied layout has 4 CW and 2 CCW rotors"]


def test_declared_spins() -> None:
    rotors = (Rotor(1, -1, -1), Rotor(1, 1, 1), Rotor(-1, 1, -1), Rotor(-1, -1, -1))
    found = findings(QUAD_X, geometry=Geometry(rotors, source="odd.toml"))
    assert "the declared layout has 3 CW and 1 CCW rotors" in [
        f.message for f in found if f.code == "AL205"
    ]


def test_balanced_spins_pass() -> None:
    assert codes(findings(QUAD_X)) == []
