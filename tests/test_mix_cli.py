"""Tests of `airlint mix` through airlint.cli.main."""

from __future__ import annotations

import json
import re
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from airlint.cli import main
from airlint.math import geometry as geo
from airlint.math import mixmath as mm

FIXTURES = Path(__file__).resolve().parents[1] / "fixtures" / "geometry"
SEED = str(FIXTURES / "seed_hexa.toml")

# docs/design/mixing-math.md §1 / §3 and docs/design/airframe-format.md §2.4
SEED_WIKI = {
    "ROLL_COEF": [25, -25, 97, -97, 72, -72],
    "PITCH_COEF": [-75, -75, 0, 0, 75, 75],
    "YAW_COEF": [-154, 154, 256, -256, -115, 115],
    "THRUST_COEF": [256] * 6,
}
QUAD_X = {
    "ROLL_COEF": [181, -181, -181, 181],
    "PITCH_COEF": [181, 181, -181, -181],
    "YAW_COEF": [-128, 128, -128, 128],
    "THRUST_COEF": [256] * 4,
}
OCTO_X = {
    "ROLL_COEF": [98, -98, -237, -237, -98, 98, 237, 237],
    "PITCH_COEF": [237, 237, 98, -98, -237, -237, -98, 98],
    "YAW_COEF": [-128, 128] * 4,
    "THRUST_COEF": [256] * 8,
}
KEYS = ["NB_MOTOR", "SCALE", "ROLL_COEF", "PITCH_COEF", "YAW_COEF", "THRUST_COEF"]

PENTA = """
[[rotor]]
x = 0.4
y = -0.3
spin = "CW"
[[rotor]]
x = 0.4
y = 0.3
spin = "CCW"
[[rotor]]
x = -0.3
y = 0.3
spin = "CW"
[[rotor]]
x = -0.3
y = -0.3
spin = "CCW"
[[rotor]]
x = -0.5
y = 0.0
spin = "CW"
"""


def run(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    status = main(["mix", *argv])
    out, err = capsys.readouterr()
    return status, out, err


def parse_xml(text: str) -> dict[str, object]:
    section = ET.fromstring(text)
    assert section.tag == "section"
    assert section.attrib == {"name": "MIXING", "prefix": "MOTOR_MIXING_"}
    values: dict[str, object] = {}
    for define in section.findall("define"):
        value = define.attrib["value"]
        if value.startswith("{"):
            assert value.endswith("}")
            values[define.attrib["name"]] = [int(v) for v in value.strip("{} ").split(",")]
        else:
            values[define.attrib["name"]] = int(value)
    assert list(values) == KEYS
    return values


def test_seed_wiki_3dof_xml(capsys: pytest.CaptureFixture[str]) -> None:
    status, out, err = run(capsys, SEED, "--normalization", "wiki", "--model", "3dof")
    assert status == 0 and err == ""
    assert parse_xml(out) == {"NB_MOTOR": 6, "SCALE": 256, **SEED_WIKI}


def test_seed_wiki_json_both_models(capsys: pytest.CaptureFixture[str]) -> None:
    for model in mm.MODELS:
        status, out, err = run(
            capsys, SEED, "--normalization", "wiki", "--model", model, "--format", "json"
        )
        assert status == 0 and err == ""  # symmetric layout: the models agree, no note
        data = json.loads(out)
        assert list(data) == KEYS
        assert data == {"NB_MOTOR": 6, "SCALE": 256, **SEED_WIKI}


def test_xml_is_aligned_and_indented(capsys: pytest.CaptureFixture[str]) -> None:
    status, out, _ = run(capsys, SEED, "--normalization", "wiki")
    assert status == 0
    lines = out.splitlines()
    assert lines[0] == '<section name="MIXING" prefix="MOTOR_MIXING_">'
    assert lines[-1] == "</section>"
    assert all(line.startswith("  <") and not line.startswith("   ") for line in lines[1:-1])
    arrays = [line for line in lines if "_COEF" in line]
    assert len(arrays) == 4
    # the value attributes, the braces and every comma start in the same columns
    assert len({line.index('value="') for line in lines if "<define" in line}) == 1
    comma_columns = {tuple(m.start() for m in re.finditer(",", line)) for line in arrays}
    assert len(comma_columns) == 1
    assert len({line.index("}") for line in arrays}) == 1
    assert '"{ -154,  154,  256, -256, -115,  115 }"' in out


@pytest.mark.parametrize("spec", [*geo.PRESETS, "1", "2", "3", "4", "5", "6"])
def test_every_preset(capsys: pytest.CaptureFixture[str], spec: str) -> None:
    name = geo.PRESET_NUMBERS[int(spec)] if spec.isdigit() else spec
    expected = mm.table_for(geo.PRESETS[name].geometry, "paparazzi", 256, "3dof")
    for model in mm.MODELS:
        status, out, err = run(capsys, spec, "--model", model, "--format", "json")
        assert status == 0 and err == ""
        data = json.loads(out)
        assert [tuple(data[k]) for k in KEYS[2:]] == list(expected.columns)
        if name == "QUAD_X":
            assert data == {"NB_MOTOR": 4, "SCALE": 256, **QUAD_X}
        if name == "OCTO_X":
            assert data == {"NB_MOTOR": 8, "SCALE": 256, **OCTO_X}


def test_preset_xml_names_the_motors(capsys: pytest.CaptureFixture[str]) -> None:
    status, out, _ = run(capsys, "QUAD_X")
    assert status == 0
    assert parse_xml(out) == {"NB_MOTOR": 4, "SCALE": 256, **QUAD_X}
    assert "FRONT_LEFT" in out.splitlines()[1] and "CW" in out.splitlines()[1]


def test_precedence_command_line_file_defaults(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    path = tmp_path / "seed_wiki.toml"
    path.write_text('normalization = "wiki"\nscale = 512\n' + Path(SEED).read_text())
    _, out, _ = run(capsys, str(path), "--format", "json")
    data = json.loads(out)
    assert data["SCALE"] == 512 and max(data["YAW_COEF"]) == 512  # the file's settings
    _, out, _ = run(capsys, str(path), "--format", "json", "--scale", "256")
    assert json.loads(out) == {"NB_MOTOR": 6, "SCALE": 256, **SEED_WIKI}
    _, out, _ = run(capsys, str(path), "--format", "json", "--normalization", "paparazzi")
    data = json.loads(out)
    assert data["SCALE"] == 512 and max(data["YAW_COEF"]) == 256  # paparazzi: yaw at SCALE/2
    _, out, _ = run(capsys, SEED, "--format", "json")  # defaults: paparazzi, 256
    data = json.loads(out)
    assert data["SCALE"] == 256 and max(data["YAW_COEF"]) == 128 and max(data["ROLL_COEF"]) == 256


def test_asymmetric_layout_notes_model_difference(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    path = tmp_path / "penta.toml"
    path.write_text(PENTA)
    for model, other in (("4dof", "3dof"), ("3dof", "4dof")):
        status, out, err = run(capsys, str(path), "--model", model, "--format", "json")
        assert status == 0
        lines = err.splitlines()
        assert len(lines) == 1
        assert f"used the {model} model" in lines[0] and f"the {other} table differs" in lines[0]
        assert "centroid is off the CG" in lines[0] and "spins are unbalanced" in lines[0]
        thrust = json.loads(out)["THRUST_COEF"]
        assert (len(set(thrust)) > 1) == (model == "4dof")


def test_three_rotors_need_the_3dof_model(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    path = tmp_path / "tri.toml"
    path.write_text(
        '[[rotor]]\nx = 0.4\ny = -0.3\nspin = "CW"\n[[rotor]]\nx = 0.4\ny = 0.3\n'
        'spin = "CCW"\n[[rotor]]\nx = -0.5\ny = 0.0\nspin = "CW"\n'
    )
    status, out, err = run(capsys, str(path))
    assert status == 2 and out == ""
    assert err.count("\n") == 1 and "--model 3dof" in err and str(path) in err
    status, out, err = run(capsys, str(path), "--model", "3dof")
    assert status == 0 and parse_xml(out)["NB_MOTOR"] == 3
    assert "4dof model has no mixer" in err and "warning: no non-negative thrusts hover" in err


BAD_FIXTURES = [
    ("bad_missing_spin.toml", "rotor 2", "missing field 'spin'"),
    ("bad_spin.toml", "rotor 2", "bad spin"),
    ("bad_nan.toml", "rotor 3", "nan"),
    ("bad_inf.toml", "rotor 2", "inf"),
    ("bad_duplicate.toml", "rotor 4", "same position and same spin (CCW) as rotor 2"),
    ("bad_two_rotors.toml", "", "fewer than 3 rotors"),
    ("bad_collinear.toml", "", "collinear"),
    ("bad_on_cg.toml", "rotor 2", "on the CG"),
    ("bad_syntax.toml", "", "unreadable TOML"),
    ("bad_unknown_key.toml", "rotor 1", "unknown key 'axis'"),
    ("bad_unknown_top_key.toml", "", "unknown key 'normalisation'"),
]


@pytest.mark.parametrize(("fixture", "rotor", "problem"), BAD_FIXTURES)
def test_bad_geometry_exits_2_with_one_line(
    capsys: pytest.CaptureFixture[str], fixture: str, rotor: str, problem: str
) -> None:
    path = str(FIXTURES / fixture)
    status, out, err = run(capsys, path)
    assert status == 2 and out == ""
    assert err.endswith("\n") and err.count("\n") == 1
    assert err.startswith(f"airlint: error: {path}: ")
    assert rotor in err and problem in err and "Traceback" not in err


@pytest.mark.parametrize(
    ("argv", "problem"),
    [
        (["QUAD_Y"], "no such file or preset"),
        (["7"], "no such file or preset"),
        (["QUAD_X", "--scale", "0"], "scale must be an integer"),
        (["QUAD_X", "--scale", "lots"], "scale must be an integer"),
        (["QUAD_X", "--normalization", "octave"], "invalid choice"),
        (["QUAD_X", "--model", "6dof"], "invalid choice"),
        ([], "required"),
    ],
)
def test_bad_arguments(capsys: pytest.CaptureFixture[str], argv: list[str], problem: str) -> None:
    status, out, err = run(capsys, *argv)
    assert status == 2 and out == "" and problem in err
    if problem == "no such file or preset":  # a bad value: one line
        assert err.startswith("airlint: error: ") and err.count("\n") == 1
    else:  # what argparse rejects: the usage, the error and a --help hint
        lines = err.splitlines()
        assert lines[0].startswith("usage: airlint mix ")
        assert any(line.startswith("airlint mix: error: ") for line in lines)
        assert lines[-1] == "Run 'airlint mix --help' for more information."


def test_subprocess_has_no_traceback_and_imports_stay_light() -> None:
    bad = subprocess.run(
        [sys.executable, "-m", "airlint", "mix", str(FIXTURES / "bad_nan.toml")],
        capture_output=True,
        text=True,
        check=False,
    )
    assert bad.returncode == 2 and "Traceback" not in bad.stderr
    assert bad.stderr.count("\n") == 1
    code = "import sys, airlint.commands.mix; print('numpy' in sys.modules)"
    light = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert light.stdout.strip() == "False"
