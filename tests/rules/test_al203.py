"""AL203 inconsistent-yaw: no layout of identical rotors gives the table."""

from __future__ import annotations

from tests.conftest import FIXTURES
from tests.rules.mixing import QUAD_X, codes, findings

from airlint.rules.engine import lint_bytes


def test_hand_tuned_yaw() -> None:
    data = (FIXTURES / "AL203_inconsistent_yaw_fail.xml").read_bytes()
    found = [f for f in lint_bytes(data, "x.xml").findings if f.code == "AL203"]
    assert len(found) == 1


def test_uniform_yaw_passes() -> None:
    assert codes(findings(QUAD_X)) == []
