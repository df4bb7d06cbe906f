"""AL305 removed-servo-macro."""

from __future__ import annotations

from airlint.rules.engine import lint_bytes
from tests.conftest import FIXTURES
from tests.rules.crosscheck import apply, codes_and_lines, line_of, lint


def test_removed_servo_macro() -> None:
    name = "wiring_removed_servo_macro.xml"
    found = lint(name)
    assert codes_and_lines(found) == [
        ("AL305", line_of(name, f"[SERVO_{servo}]")) for servo in ("FRONT", "RIGHT", "BACK", "LEFT")
    ] + [("AL305", line_of(name, "fs_landing"))]
    assert "use 3 to keep the old meaning" in found[3].message
    assert [f.fix.applicability for f in found if f.fix] == ["safe"] * 4 + ["unsafe"]
    data = (FIXTURES / name).read_bytes()
    for finding in reversed(found):
        data = apply(data, finding)
    assert b"commands[3]" in data and b"fs_landing.commands[0]" in data
    assert [f for f in lint_bytes(data, name).findings if f.code.startswith("AL3")] == []
