"""Tests of airlint.geometry: the six presets and TOML geometry files."""

from __future__ import annotations

import json
import math
import re
from pathlib import Path

import pytest

from airlint.math import geometry as geo
from airlint.math import mixmath as mm
from airlint.math.layout import CW

REPO = Path(__file__).resolve().parents[1]
FIXTURES = REPO / "fixtures" / "geometry"
SHARED = Path(__file__).resolve().parents[1].parent / "shared"
PRESETS_JSON = SHARED / "reference" / "presets.json"

# motor_mixing_types.h, as in docs/design/airframe-format.md §2.2 and §2.4 (REVERSE=false).
ALTERNATING_4 = (-128, 128) * 2
ALTERNATING_6 = (-128, 128) * 3
ALTERNATING_8 = (-128, 128) * 4
PRESET_TABLES = {
    "QUAD_PLUS": (1, "FRONT RIGHT BACK LEFT", (0, -256, 0, 256), (256, 0, -256, 0), ALTERNATING_4),
    "QUAD_X": (
        2,
        "FRONT_LEFT FRONT_RIGHT BACK_RIGHT BACK_LEFT",
        (181, -181, -181, 181),
        (181, 181, -181, -181),
        ALTERNATING_4,
    ),
    "HEXA_X": (
        3,
        "FRONT_LEFT FRONT_RIGHT RIGHT BACK_RIGHT BACK_LEFT LEFT",
        (128, -128, -256, -128, 128, 256),
        (222, 222, 0, -222, -222, 0),
        ALTERNATING_6,
    ),
    "HEXA_PLUS": (
        4,
        "FRONT FRONT_RIGHT BACK_RIGHT BACK BACK_LEFT FRONT_LEFT",
        (0, -222, -222, 0, 222, 222),
        (256, 128, -128, -256, -128, 128),
        ALTERNATING_6,
    ),
    "OCTO_X": (
        5,
        "FRONT_LEFT1 FRONT_RIGHT1 FRONT_RIGHT2 BACK_RIGHT1 BACK_RIGHT2 BACK_LEFT1 "
        "BACK_LEFT2 FRONT_LEFT2",
        (98, -98, -237, -237, -98, 98, 237, 237),
        (237, 237, 98, -98, -237, -237, -98, 98),
        ALTERNATING_8,
    ),
    "OCTO_PLUS": (
        6,
        "FRONT FRONT_RIGHT RIGHT BACK_RIGHT BACK BACK_LEFT LEFT FRONT_LEFT",
        (0, -181, -256, -181, 0, 181, 256, 181),
        (256, 181, 0, -181, -256, -181, 0, 181),
        ALTERNATING_8,
    ),
}

SEED_ROTORS = [
    (-0.35, -0.17, -1),
    (-0.35, 0.17, 1),
    (0.0, -0.25, 1),
    (0.0, 0.25, -1),
    (0.35, -0.33, -1),
    (0.35, 0.33, 1),
]

GOOD_ROTORS = """
[[rotor]]
x = 1
y = 0.0
spin = "cw"
name = "FRONT"
[[rotor]]
x = 0.0
y = 1.0
spin = "Ccw"
[[rotor]]
x = -1.0
y = 0.0
spin = "CW"
[[rotor]]
x = 0.0
y = -1.0
spin = "CCW"
"""


def test_preset_names_numbers_and_macros() -> None:
    assert list(geo.PRESETS) == [
        "QUAD_PLUS",
        "QUAD_X",
        "HEXA_X",
        "HEXA_PLUS",
        "OCTO_X",
        "OCTO_PLUS",
    ]
    for name, (number, macros, *_rest) in PRESET_TABLES.items():
        preset = geo.PRESETS[name]
        assert preset.name == name and preset.number == number
        assert geo.PRESET_NUMBERS[number] == name
        assert preset.motor_macros == tuple(f"MOTOR_{m}" for m in macros.split())
        spins = preset.geometry.spins
        assert spins[0] == CW and all(a == -b for a, b in zip(spins, spins[1:]))
        assert preset.geometry.source == name


@pytest.mark.parametrize("model", mm.MODELS)
@pytest.mark.parametrize("name", list(PRESET_TABLES))
def test_preset_tables(name: str, model: str) -> None:
    _, _, roll, pitch, yaw = PRESET_TABLES[name]
    table = mm.table_for(geo.PRESETS[name].geometry, "paparazzi", 256, model)
    assert table.columns == (roll, pitch, yaw, (256,) * len(roll))


def test_presets_match_presets_json() -> None:
    if not PRESETS_JSON.is_file():
        pytest.skip("shared reference data not available")
    ref = json.loads(PRESETS_JSON.read_text(encoding="utf-8"))
    assert {geo.PRESETS[n].number for n in ref["presets"]} == set(ref["type_numbers"].values())
    for name, number in ref["type_numbers"].items():
        assert geo.PRESET_NUMBERS[number] == name
    for name, entry in ref["presets"].items():
        preset = geo.PRESETS[name]
        assert list(preset.motor_macros) == entry["motor_macros"]
        assert len(preset.geometry.rotors) == len(entry["rotors"])
        for rotor, expected in zip(preset.geometry.rotors, entry["rotors"]):
            assert rotor.x == pytest.approx(expected["x"], abs=1e-6)
            assert rotor.y == pytest.approx(expected["y"], abs=1e-6)
            assert geo.spin_name(rotor.spin) == expected["spin"]
        columns = tuple(
            tuple(entry[k]) for k in ("ROLL_COEF", "PITCH_COEF", "YAW_COEF", "THRUST_COEF")
        )
        json_layout = (
            [r["x"] for r in entry["rotors"]],
            [r["y"] for r in entry["rotors"]],
            [1 if r["spin"] == "CCW" else -1 for r in entry["rotors"]],
        )
        for model in mm.MODELS:
            assert mm.table_for(preset.geometry, "paparazzi", 256, model).columns == columns
            assert mm.compute_table(*json_layout, "paparazzi", 256, model).columns == columns


@pytest.mark.parametrize("spec", ["QUAD_X", "quad_x", " Quad_X ", "2"])
def test_load_preset_by_name_or_number(spec: str) -> None:
    assert geo.load_geometry(spec) is geo.PRESETS["QUAD_X"].geometry


def test_load_seed_fixture() -> None:
    path = str(FIXTURES / "seed_hexa.toml")
    g = geo.load_geometry(path)
    assert [(r.x, r.y, r.spin) for r in g.rotors] == SEED_ROTORS
    assert g.rotors[4].name == "FRONT_LEFT"
    assert g.source == path and g.normalization is None and g.scale is None


def test_parse_options_and_lenient_spellings() -> None:
    g = geo.parse_geometry_toml(
        ('normalization = "per-axis"\nscale = 1024\n' + GOOD_ROTORS).encode(), "quad.toml"
    )
    assert g.normalization == "per-axis" and g.scale == 1024
    assert g.spins == (-1, 1, -1, 1) and g.rotors[0].name == "FRONT"
    assert isinstance(g.rotors[0].x, float) and g.rotors[1].name is None
    table = mm.table_for(g)
    assert table.scale == 1024 and max(table.roll) == 1024 and max(table.yaw) == 1024
    assert (
        mm.table_for(g, "paparazzi", 256).columns
        == mm.table_for(geo.PRESETS["QUAD_PLUS"].geometry).columns
    )


def test_rotor_on_cg_is_fine_when_not_degenerate() -> None:
    text = GOOD_ROTORS + '[[rotor]]\nx = 0.0\ny = 0.0\nspin = "CW"\n'
    g = geo.parse_geometry_toml(text.encode(), "five.toml")
    assert len(g.rotors) == 5 and mm.table_for(g, model="3dof").nb_motor == 5


def _error(text: str, source: str = "g.toml") -> str:
    with pytest.raises(geo.GeometryError) as info:
        geo.parse_geometry_toml(text.encode("utf-8"), source)
    message = str(info.value)
    assert "\n" not in message and message.startswith(f"{source}: ")
    return message


@pytest.mark.parametrize(
    ("fixture", "expected"),
    [
        ("bad_missing_spin.toml", "rotor 2: missing field 'spin'"),
        ("bad_spin.toml", "rotor 2: bad spin 'clockwise'"),
        ("bad_nan.toml", "rotor 3: x is nan"),
        ("bad_inf.toml", "rotor 2: y is inf"),
        (
            "bad_duplicate.toml",
            "rotor 4: same position and same spin (CCW) as rotor 2: a duplicate",
        ),
        ("bad_two_rotors.toml", "fewer than 3 rotors"),
        ("bad_collinear.toml", "collinear"),
        ("bad_on_cg.toml", "rotor 2 is on the CG"),
        ("bad_syntax.toml", "unreadable TOML"),
        ("bad_unknown_key.toml", "rotor 1: unknown key 'axis'"),
        ("bad_unknown_top_key.toml", "unknown key 'normalisation'"),
    ],
)
def test_bad_fixture_files(fixture: str, expected: str) -> None:
    path = str(FIXTURES / fixture)
    with pytest.raises(geo.GeometryError) as info:
        geo.load_geometry(path)
    message = str(info.value)
    assert message.startswith(f"{path}: ") and expected in message and "\n" not in message


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        ('normalization = "octave"\n' + GOOD_ROTORS, "bad normalization 'octave'"),
        ("scale = 0\n" + GOOD_ROTORS, "bad scale 0"),
        ("scale = 2.5\n" + GOOD_ROTORS, "bad scale 2.5"),
        ("scale = true\n" + GOOD_ROTORS, "bad scale True"),
        ("scale = 100000\n" + GOOD_ROTORS, "bad scale 100000"),
        ("", "no [[rotor]] tables"),
        ("rotor = 3\n", "'rotor' must be [[rotor]] tables"),
        ("rotor = [1, 2, 3]\n", "rotor 1: must be a table"),
        (GOOD_ROTORS.replace("x = 1\n", 'x = "1"\n'), "rotor 1: x must be a number"),
        (GOOD_ROTORS.replace("x = 1\n", "x = true\n"), "rotor 1: x must be a number"),
        (GOOD_ROTORS.replace("x = 1\n", "x = 1e6\n"), "rotor 1: x = 1e+06 is implausible"),
        (GOOD_ROTORS.replace('spin = "Ccw"', "spin = 1"), "rotor 2: bad spin 1"),
        (GOOD_ROTORS.replace('"FRONT"', '"FRONT LEFT"'), "rotor 1: bad name 'FRONT LEFT'"),
        (
            GOOD_ROTORS + '[[rotor]]\nx = 0.5\ny = 0.5\nspin = "CW"\nname = "FRONT"\n',
            "rotor 5: duplicate name 'FRONT' (also rotor 1)",
        ),
        (
            '[[rotor]]\nx = 1\ny = 0\nspin = "CW"\n[[rotor]]\nx = 0\ny = 1e-7\nspin = "CCW"\n'
            '[[rotor]]\nx = -1\ny = 0\nspin = "CW"\n[[rotor]]\nx = 0.5\ny = -1e-7\nspin = "CCW"\n',
            "ill-conditioned",
        ),
        (
            '[[rotor]]\nx = 1\ny = 1\nspin = "CW"\n[[rotor]]\nx = 1\ny = -1\nspin = "CW"\n'
            '[[rotor]]\nx = -1\ny = 1\nspin = "CCW"\n[[rotor]]\nx = -1\ny = -1\nspin = "CCW"\n',
            "linear function of position",
        ),
    ],
)
def test_bad_geometry_messages(text: str, expected: str) -> None:
    assert expected in _error(text)


def test_not_utf8() -> None:
    with pytest.raises(geo.GeometryError, match=re.escape("g.toml: unreadable TOML: not UTF-8")):
        geo.parse_geometry_toml(b"\xff\xfe[[rotor]]", "g.toml")


def test_missing_file_and_directory(tmp_path: Path) -> None:
    with pytest.raises(geo.GeometryError, match="no such file or preset"):
        geo.load_geometry(str(tmp_path / "nope.toml"))
    with pytest.raises(geo.GeometryError, match="cannot read"):
        geo.load_geometry(str(tmp_path))
    with pytest.raises(geo.GeometryError, match="QUAD_PLUS"):
        geo.load_geometry("7")  # not a preset number: names the presets


def test_preset_positions_are_on_the_unit_circle() -> None:
    for preset in geo.PRESETS.values():
        n = len(preset.geometry.rotors)
        for i, rotor in enumerate(preset.geometry.rotors):
            assert math.hypot(rotor.x, rotor.y) == pytest.approx(1)
            assert rotor.name == preset.motor_macros[i].removeprefix("MOTOR_")
        # clockwise from above: each next rotor is 360/n degrees further towards the right
        angles = [math.atan2(r.y, r.x) for r in preset.geometry.rotors]
        for a, b in zip(angles, angles[1:]):
            assert (b - a) % (2 * math.pi) == pytest.approx(2 * math.pi / n)


@pytest.mark.parametrize("digits", [4300, 5000])
def test_numbers_of_thousands_of_digits_are_one_short_line(digits: int) -> None:
    huge = "4" * digits
    for text in (
        f"scale = {huge}\n" + GOOD_ROTORS,
        GOOD_ROTORS.replace("x = 1\n", f"x = {huge}\n"),
    ):
        message = _error(text)
        assert len(message) < 200
        assert any(words in message for words in ("too many digits", "about 4300 digits"))
