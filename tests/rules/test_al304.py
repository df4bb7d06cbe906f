"""AL304 servo-name-contradicts-table."""

from __future__ import annotations

import pytest

from airlint.findings import Severity
from airlint.math.geometry import PRESETS
from airlint.math.layout import CCW, CW, Geometry, Rotor
from airlint.rules.base import LintOptions
from airlint.rules.engine import lint_bytes
from tests.conftest import FIXTURES
from tests.rules.crosscheck import codes_and_lines, line_of, lint


@pytest.mark.parametrize("preset", sorted(PRESETS))
def test_presets_in_canonical_order_check_clean(preset: str) -> None:
    path = FIXTURES / f"wiring_preset_{preset.lower()}.xml"
    report = lint_bytes(path.read_bytes(), str(path), LintOptions())
    assert [f for f in report.findings if f.severity >= Severity.WARNING] == []


def test_servo_name_contradicts_preset() -> None:
    name = "wiring_servo_name_contradicts.xml"
    found = lint(name)
    assert codes_and_lines(found) == [
        ("AL304", line_of(name, '<set servo="FRONT_LEFT"')),
        ("AL304", line_of(name, '<set servo="FRONT_RIGHT"')),
    ]
    assert found[0].message == (
        "servo FRONT_LEFT is front-left by its name, but it is driven by motor 1, which "
        "QUAD_X (MOTOR_FRONT_RIGHT) places front-right"
    )


def test_servo_name_contradicts_explicit_table() -> None:
    name = "wiring_table_names.xml"
    found = lint(name)
    assert codes_and_lines(found) == [
        ("AL304", line_of(name, f'<set servo="{servo}"'))
        for servo in ("nw_motor", "ne_motor", "se_motor", "sw_motor")
    ]
    assert "ROLL_COEF[1] = 256" in found[1].message


def _quad_x(names: tuple[str | None, ...]) -> Geometry:
    rotors = PRESETS["QUAD_X"].geometry.rotors
    return Geometry(
        tuple(Rotor(r.x, r.y, r.spin, n) for r, n in zip(rotors, names)), source="frame.toml"
    )


def test_declared_geometry_names_replace_the_name_heuristics() -> None:
    name = "wiring_servo_name_contradicts.xml"
    # The frame is really wired this way: the servo called FRONT_LEFT sits where motor 1 is.
    swapped = _quad_x(("FRONT_RIGHT", "front_left", "BACK_RIGHT", "BACK_LEFT"))
    assert lint(name, swapped) == []
    # A geometry without names tells no servo's position: the names are not guessed at.
    assert lint(name, _quad_x((None, None, None, None))) == []
    # A geometry that names the servos where their names say: the swap is reported again.
    found = lint(name, _quad_x(("FRONT_LEFT", "FRONT_RIGHT", "BACK_RIGHT", "BACK_LEFT")))
    assert codes_and_lines(found) == codes_and_lines(lint(name))
    assert "front-left in frame.toml" in found[0].message


def test_tail_sitter_names_are_told_by_a_geometry() -> None:
    # A tail-sitter with Parrot-like names whose TOP is up, not front: declaring the layout in
    # the body frame (here QUAD_X order, names rotated) silences the heuristic for good.
    name = "wiring_table_names.xml"
    assert len(lint(name)) == 4
    rotated = Geometry(
        (
            Rotor(1, 1, CW, "nw_motor"),
            Rotor(1, -1, CCW, "ne_motor"),
            Rotor(-1, -1, CW, "se_motor"),
            Rotor(-1, 1, CCW, "sw_motor"),
        ),
        source="tailsitter.toml",
    )
    assert [f for f in lint(name, rotated) if f.code == "AL304"] == []
