"""AL206 hover-infeasible: the CG outside the rotors' support."""

from __future__ import annotations

from tests.conftest import FIXTURES
from tests.rules.mixing import QUAD_X, codes, findings

from airlint.rules.engine import lint_bytes


def test_every_rotor_ahead_of_the_cg() -> None:
    data = (FIXTURES / "AL206_hover_infeasible_fail.xml").read_bytes()
    found = [f for f in lint_bytes(data, "x.xml").findings if f.code == "AL206"]
    assert len(found) == 1 and found[0].message.startswith("the implied layout cannot hover")


def test_a_centred_layout_hovers() -> None:
    assert codes(findings(QUAD_X)) == []
