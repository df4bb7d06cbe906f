"""AL303 motor-macro-undefined."""

from __future__ import annotations

from airlint.rules.linting import lint_bytes
from tests.conftest import FIXTURES
from tests.rules.crosscheck import apply, codes_and_lines, line_of, line_text, lint


def test_motor_macro_not_defined_by_type() -> None:
    name = "AL303_macro_wrong_type_fail.xml"
    found = lint(name)
    assert codes_and_lines(found) == [
        ("AL303", line_of(name, "[MOTOR_FRONT]")),
        ("AL303", line_of(name, "[MOTOR_BACK]")),
    ]
    assert "MOTOR_FRONT is not defined by TYPE QUAD_X" in found[0].message
    assert found[0].column == line_text(name, found[0].line).index("MOTOR_FRONT") + 1


def test_motor_macro_without_type_is_fixed_by_the_table_signs() -> None:
    name = "AL303_macro_no_type_fail.xml"
    found = lint(name)
    assert codes_and_lines(found) == [("AL303", line_of(name, "[MOTOR_FRONT_LEFT]"))]
    assert "selects none" in found[0].message and "index 0" in found[0].message
    fixed = apply((FIXTURES / name).read_bytes(), found[0])
    assert b'value="motor_mixing.commands[0]"' in fixed
    assert [f for f in lint_bytes(fixed, name).findings if f.code.startswith("AL3")] == []


def test_macros_of_the_declared_type_pass() -> None:
    assert lint("AL303_macro_wrong_type_pass.xml") == []
