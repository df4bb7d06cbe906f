"""Servo and actuator names → positions on the frame (docs/design/airframe-format.md §4)."""

from __future__ import annotations

import pytest

from airlint.math.geometry import PRESETS
from airlint.math.layout import CCW, CW, Geometry, Rotor
from airlint.model.positions import (
    Namer,
    Position,
    from_signs,
    is_surface,
    name_level,
    name_position,
)

FRONT, BACK, LEFT, RIGHT = Position(1, 0), Position(-1, 0), Position(0, -1), Position(0, 1)
FL, FR, BL, BR = Position(1, -1), Position(1, 1), Position(-1, -1), Position(-1, 1)


@pytest.mark.parametrize(
    ("name", "expected"),
    [
        # full words and their combinations, in any case, run together or suffixed
        ("FRONT", FRONT),
        ("BACK", BACK),
        ("LEFT", LEFT),
        ("RIGHT", RIGHT),
        ("REAR", BACK),
        ("FRONT_LEFT", FL),
        ("LEFT_FRONT", FL),
        ("BACK_RIGHT", BR),
        ("REAR_LEFT", BL),
        ("FRONTLEFT", FL),
        ("FrontRight", FR),
        ("front_right", FR),
        ("FRONT_LEFT1", FL),
        ("FRONT_RIGHT2", FR),
        ("MOTOR_FRONT_LEFT", FL),
        ("BMOTOR_FRONT", FRONT),
        ("MIDDLE_RIGHT", RIGHT),
        ("CENTER_LEFT", LEFT),
        ("front_motor", FRONT),
        # short forms
        ("FL", FL),
        ("FR", FR),
        ("BR", BR),
        ("BL", BL),
        ("fl1_motor", FL),
        ("FL_1", FL),
        ("BR_4", BR),
        ("rl_motor", BL),
        ("mr_motor", RIGHT),
        ("RR", RIGHT),
        ("LL", LEFT),
        # compass, north = nose, with upper/lower coaxial suffixes
        ("NE", FR),
        ("NW", FL),
        ("SE", BR),
        ("SW", BL),
        ("nw_motor", FL),
        ("neu_motor", FR),
        ("swl_motor", BL),
        # Parrot: top = front
        ("TOP_LEFT", FL),
        ("TOP_RIGHT", FR),
        ("BOTTOM_LEFT", BL),
        ("BOTTOM_RIGHT", BR),
        ("top_left_motor", FL),
        # single letters only beside a motor word
        ("f_motor", FRONT),
        ("l_motor", LEFT),
        ("MOTOR_R", RIGHT),
    ],
)
def test_positional_names(name: str, expected: Position) -> None:
    assert name_position(name) == expected


@pytest.mark.parametrize(
    "name",
    [
        "MOTOR_0",
        "MOTOR_12",
        "A1",
        "A2",
        "B1",
        "B2",
        "M3",
        "FF",
        "DD",
        "DR",
        "UR",
        "UL",
        "RM",
        "mot",
        "SERVO_TEST",
        "TAIL",
        "AIL_LEFT",
        "S_AILERON_RIGHT",
        "ELEVON_LEFT",
        "FLAP_RIGHT",
        "TILT_LEFT",
        "VTAIL_LEFT",
        "BAIL_RIGHT",
        "MOTOR_PUSH",
        "ele_left",
        "FRONT_BACK",
        "LEFT_RIGHT",
        "",
        "_",
        "throttle-cmd-norm",
    ],
)
def test_opaque_names(name: str) -> None:
    assert name_position(name) is None


def test_contradiction_is_an_axis_pointing_both_ways() -> None:
    assert FL.contradicts(FR) and FL.contradicts(BL) and not FL.contradicts(FRONT)
    assert not FRONT.contradicts(LEFT) and FRONT.contradicts(BACK)
    assert [p.label for p in (FL, BR, FRONT, LEFT)] == ["front-left", "back-right", "front", "left"]


@pytest.mark.parametrize(
    ("roll", "pitch", "expected"),
    [
        (181, 181, FL),
        (-181, 181, FR),
        (-181, -181, BR),
        (0, 256, FRONT),
        (-256, 0, RIGHT),
        (0, 0, None),
        (None, -1.5, BACK),
    ],
)
def test_from_signs(roll: float | None, pitch: float | None, expected: Position | None) -> None:
    assert from_signs(roll, pitch) == expected


def test_preset_macro_names_match_preset_geometry() -> None:
    for preset in PRESETS.values():
        namer = Namer(preset.geometry)
        for macro, rotor in zip(preset.motor_macros, preset.geometry.rotors):
            assert name_position(macro) == namer(rotor.name)


def test_namer_with_geometry_uses_only_declared_names() -> None:
    geometry = Geometry(
        (Rotor(0.2, 0.0, CW, "UR"), Rotor(0.0, 0.3, CCW, "Right_One"), Rotor(-0.2, 0.0, CW, None)),
        source="g.toml",
    )
    namer = Namer(geometry)
    assert namer("UR") == FRONT and namer("ur") == FRONT and namer("RIGHT_ONE") == RIGHT
    assert namer("FRONT_LEFT") is None  # not named by the geometry: not guessed
    assert namer.source == "in g.toml" and Namer().source == "by its name"


def test_namer_judges_names_as_a_group() -> None:
    namer = Namer()
    assert namer.positions(["FL", "FR", "BR", "BL"]) == {"FL": FL, "FR": FR, "BR": BR, "BL": BL}
    # A tail-sitter's Up/Bottom names: UR and UL are unknown, so BR and BL are not trusted.
    assert namer.positions(["UR", "BR", "BL", "UL"]) == {}
    declared = Namer(
        Geometry(
            (Rotor(1, 1, CW, "UR"), Rotor(-1, 1, CCW, "BR"), Rotor(-1, -1, CW, "BL")), source="g"
        )
    )
    assert declared.positions(["UR", "BR", "BL", "UL"]) == {"UR": FR, "BR": BR, "BL": BL}


def test_surfaces_are_told_from_motors() -> None:
    for name in ("AIL_LEFT", "FLAP_RIGHT", "ELEVON_L", "ELE", "RUDDER", "TILT_FRONT", "VTAIL_L"):
        assert is_surface(name), name
    for name in ("FRONT_LEFT", "M1", "MOTOR_0", "tailRotor", "ELEC", "select"):
        assert not is_surface(name), name


@pytest.mark.parametrize(
    ("upper", "lower", "position"),
    [
        ("A1U", "A1L", None),
        ("FL_TOP", "FL_BOTTOM", FL),
        ("FRONT_UPPER", "FRONT_LOWER", FRONT),
        ("UPPER", "LOWER", None),
        ("neu", "nel", FR),
        ("nwu_motor", "nwl_motor", FL),
        ("flu", "fll", FL),
    ],
)
def test_coaxial_names_are_one_position_with_a_level(
    upper: str, lower: str, position: Position | None
) -> None:
    assert name_position(upper) == name_position(lower) == position
    assert (name_level(upper), name_level(lower)) == ("upper", "lower")


def test_top_and_bottom_alone_are_still_front_and_back() -> None:
    assert name_position("TOP_LEFT") == FL and name_level("TOP_LEFT") is None
    assert name_position("BOTTOM_RIGHT") == BR and name_level("BOTTOM_RIGHT") is None
    assert name_level("FRONT_LEFT") is None and name_level("ne_motor") is None
