"""`airlint show`: the terminal explanation, the SVG picture and its PNG rendering."""

from __future__ import annotations

import importlib
import json
import math
import os
import re
import shlex
import struct
import subprocess
import sys
import xml.etree.ElementTree as ET
import zlib
from collections.abc import Sequence
from dataclasses import replace
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from airlint.analysis.coaxial import SOURCES, pair_levels
from airlint.analysis.explain import explain_table
from airlint.commands import show
from airlint.findings import Finding, Severity
from airlint.fixers.style import section_xml
from airlint.math import mixmath
from airlint.math.geometry import COAXIAL_LAYOUTS, PRESETS, spin_name
from airlint.model.airframe import build
from airlint.model.mixing import mixing_tables
from airlint.model.wiring import Wiring
from airlint.reporters import picture
from airlint.run.explaining import explain_file, explain_preset
from airlint.source.scanner import scan
from tests.conftest import FIXTURES, GEOMETRIES, ROOT, run_cli

SVG_NS = "{http://www.w3.org/2000/svg}"
SEED = FIXTURES / "seed_supervision_typo.xml"
SEED_GEOMETRY = GEOMETRIES / "seed_hexa.toml"
SWAPPED = FIXTURES / "show_quad_swapped.xml"
TYPE_HEXA = FIXTURES / "show_type_hexa_x.xml"
SEED_SPINS = ["CW", "CCW", "CCW", "CW", "CW", "CCW"]  # docs/design/mixing-math.md §1


@pytest.fixture(autouse=True)
def _plain_terminal(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setenv("COLUMNS", "100")
    monkeypatch.setenv("NO_COLOR", "1")
    monkeypatch.delenv("FORCE_COLOR", raising=False)


def _rows(out: str) -> dict[int, list[str]]:
    """Table rows by motor index, split on whitespace."""
    rows = {}
    for line in out.splitlines():
        fields = line.split()
        if fields and fields[0].isdigit() and len(fields) >= 10:
            rows[int(fields[0])] = fields
    return rows


@pytest.fixture
def corrected_seed(tmp_path: Path) -> Path:
    path = tmp_path / "seed_corrected.xml"
    path.write_bytes(SEED.read_bytes().replace(b"72, 72}", b"72, -72}"))
    return path


def _renderer_or_skip() -> None:
    try:
        importlib.import_module("cairosvg")
    except (ImportError, OSError) as error:
        pytest.skip(f"cairosvg cannot be imported: {error}")


# Terminal ------------------------------------------------------------------------------------


def test_corrected_seed_rows(capsys: pytest.CaptureFixture[str], corrected_seed: Path) -> None:
    status, out, err = run_cli(capsys, "show", str(corrected_seed))
    assert status == 0, err
    rows = _rows(out)
    assert sorted(rows) == list(range(6))
    assert [rows[i][8] for i in range(6)] == SEED_SPINS
    assert [int(v) for v in rows[5][2:6]] == [-72, 75, 115, 256]
    assert [rows[i][1] for i in range(6)] == ["-"] * 6  # no command laws
    assert [rows[i][6] for i in range(6)] == ["206°", "154°", "270°", "90°", "317°", "43°"]
    assert rows[4][7] == rows[5][7] == "1.00"
    assert all(float(rows[i][9]) <= 1 for i in range(6))
    assert re.search(r"best fit\s+wiki normalization", out)
    assert re.search(r"thrust\s+decoupled", out)
    assert re.search(r"spins\s+3 CW, 3 CCW: balanced", out)
    assert re.search(r"hover\s+feasible", out)
    assert re.search(r"rank\s+3, condition number", out)
    assert "AL202" not in out
    assert all(len(line) <= 100 for line in out.splitlines())


def test_typo_is_pointed_at(capsys: pytest.CaptureFixture[str]) -> None:
    status, out, _ = run_cli(capsys, "show", str(SEED))
    assert status == 1  # AL202 is an error: one exact repair
    rows = _rows(out)
    assert rows[5][9:11] == ["roll", "+144"]
    assert all(len(rows[i]) == 10 for i in range(5))  # other rows deviate within rounding
    assert [rows[i][8] for i in range(6)] == SEED_SPINS
    assert "ROLL_COEF[5] = 72 looks like a typo for -72" in out
    assert re.search(r"thrust\s+coupled: ROLL_COEF sums to 144", out)
    assert "AL202 [error]" in out and "AL109 [warning]" in out


def test_typo_against_declared_layout(capsys: pytest.CaptureFixture[str]) -> None:
    status, out, _ = run_cli(capsys, "show", str(SEED), "--geometry", str(SEED_GEOMETRY))
    assert status == 1  # AL204 is an error
    rows = _rows(out)
    assert rows[5][-1] == "✗"
    assert all(rows[i][-1] != "✗" for i in range(5))
    assert rows[5][9:11] == ["roll", "+144"]
    assert rows[5][11:14] == ["43°", "1.00", "CCW"]  # declared angle, arm, spin
    assert "disagrees at rotor 5 (roll +144)" in out
    assert "AL204 [error]" in out


def test_sidecar_geometry_is_declared(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    airframe = tmp_path / "quad.xml"
    airframe.write_bytes(SWAPPED.read_bytes())
    rotors = "".join(
        f'[[rotor]]\nx = {r.x!r}\ny = {r.y!r}\nspin = "{spin_name(r.spin)}"\n'
        for r in PRESETS["QUAD_X"].geometry.rotors
    )
    (tmp_path / "quad.geometry.toml").write_text(rotors)
    status, out, _ = run_cli(capsys, "show", str(airframe))
    assert status == 1
    rows = _rows(out)
    assert [rows[i][-1] == "✗" for i in range(4)] == [False, False, True, True]
    assert rows[2][1] == "BACK_RIGHT" and rows[2][6] == "225°" and rows[2][10] == "135°"
    assert "spin CCW (declared CW)" in out


def test_type_preset_with_macros_and_reverse(capsys: pytest.CaptureFixture[str]) -> None:
    status, out, _ = run_cli(capsys, "show", str(TYPE_HEXA))
    assert status == 0
    rows = _rows(out)
    assert [rows[i][1] for i in range(6)] == ["M_FL", "M_FR", "M_R", "M_BR", "M_BL", "M_L"]
    assert [rows[i][8] for i in range(6)] == ["CCW", "CW"] * 3  # REVERSE flips the preset's spins
    assert [rows[i][6] for i in range(6)] == ["330°", "30°", "90°", "150°", "210°", "270°"]
    assert "TYPE HEXA_X with REVERSE" in out


@pytest.mark.parametrize("name", list(PRESETS))
def test_presets(capsys: pytest.CaptureFixture[str], name: str) -> None:
    status, out, _ = run_cli(capsys, "show", "--preset", name)
    assert status == 0
    preset = PRESETS[name]
    rows = _rows(out)
    assert [rows[i][1] for i in range(len(rows))] == list(preset.motor_macros)
    for i, rotor in enumerate(preset.geometry.rotors):
        assert rows[i][8] == ("CW" if rotor.spin < 0 else "CCW")
        assert rows[i][7] == "1.00"
    assert re.search(r"best fit\s+paparazzi normalization", out)


def test_console_rendering_is_plain() -> None:
    from rich.console import Console  # noqa: PLC0415 (rich: slow to import)

    console = Console(width=100, no_color=True, force_terminal=False, record=True)
    with console.capture() as capture:
        show.print_explanation(console, "QUAD_X", explain_preset("QUAD_X"))
    text = capture.get()
    assert "\x1b[" not in text
    assert "MOTOR_FRONT_LEFT" in text and "315°" in text


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        ((), "needs an AIRFRAME"),
        (("x.xml", "--preset", "QUAD_X"), "needs an AIRFRAME"),
        (("--preset", "QUAD_Y"), "unknown preset"),
        (("no-such-file.xml",), "no-such-file.xml"),
        ((str(SEED), "--table", "2"), "--table 2"),
        ((str(SEED), "--geometry", "no-such.toml"), "no such file or preset"),
    ],
)
def test_usage_errors(
    capsys: pytest.CaptureFixture[str], argv: tuple[str, ...], message: str
) -> None:
    status, _, err = run_cli(capsys, "show", *argv)
    assert status == 2
    assert message in err


def test_tables_that_cannot_be_shown(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    path = tmp_path / "broken.xml"
    path.write_text(
        '<airframe name="broken"><section name="MIXING" prefix="MOTOR_MIXING_">'
        '<define name="NB_MOTOR" value="4"/><define name="SCALE" value="256"/>'
        '<define name="ROLL_COEF" value="{1, 2, 3, 4}"/></section></airframe>'
    )
    status, out, err = run_cli(capsys, "show", str(path), "--svg", str(tmp_path / "x.svg"))
    assert status == 1
    assert "cannot evaluate: PITCH_COEF is missing" in out
    assert "nothing to draw" in err and not (tmp_path / "x.svg").exists()
    status, out, _ = run_cli(capsys, "show", str(ROOT / "pyproject.toml"))
    assert status == 1 and "not an airframe" in out


# Picture -------------------------------------------------------------------------------------


def _svg(capsys: pytest.CaptureFixture[str], tmp_path: Path, *argv: str) -> str:
    target = tmp_path / "out.svg"
    run_cli(capsys, "show", *argv, "--svg", str(target))
    return target.read_text(encoding="utf-8")


@pytest.mark.parametrize(
    "argv",
    [
        ("--preset", "OCTO_X"),
        (str(SEED),),
        (str(SEED), "--geometry", str(SEED_GEOMETRY)),
        (str(SWAPPED), "--geometry", "QUAD_X"),
        (str(TYPE_HEXA),),
    ],
)
def test_svg_is_well_formed_and_deterministic(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, argv: tuple[str, ...]
) -> None:
    text = _svg(capsys, tmp_path, *argv)
    root = ET.fromstring(text.encode("utf-8"))
    assert root.tag == f"{SVG_NS}svg"
    assert root.get("version") == "1.1" and root.get("viewBox") == "0 0 800 640"
    assert "href" not in text and "url(" not in text  # no external resources
    assert not re.search(r"\d\.\d{3}", text)  # coordinates rounded to 2 decimals
    assert _svg(capsys, tmp_path, *argv) == text


def test_svg_marks_disagreeing_rotors(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    root = ET.fromstring(_svg(capsys, tmp_path, str(SWAPPED), "--geometry", "QUAD_X"))
    rings = [
        c
        for c in root.iter(f"{SVG_NS}circle")
        if c.get("stroke") == picture.MARK and c.get("stroke-width") == "4"
    ]
    assert len(rings) == 2
    texts = [t.text or "" for t in root.iter(f"{SVG_NS}text")]
    assert "show_quad_swapped" in texts and "BACK_RIGHT" in texts
    assert any("declared CW" in t for t in texts)
    # motor 2 (back-right in QUAD_X) carries back-left coefficients: it shows the back-left colour
    fills = {c.get("stroke") for c in root.iter(f"{SVG_NS}circle")}
    assert picture.colour(1, -1) in fills


def test_picture_colours_and_spins() -> None:
    assert len({picture.colour(r, p) for r in (1, -1) for p in (1, -1)}) == 4
    assert picture.colour(0, 5) == picture.colour(5, 0) == picture.GREY
    rotors = (picture.Rotor(0, 1.0, 0.0, 0, 256, -1), picture.Rotor(1, -1.0, 0.0, 0, -256, 1))
    root = ET.fromstring(picture.svg(picture.Diagram("t", "s", rotors)))
    arcs = [p.get("d", "") for p in root.iter(f"{SVG_NS}path")]
    sweeps = [d.split()[8] for d in arcs]  # "M x y A r r 0 large sweep x y"
    assert sweeps[:2] == ["1", "0"]  # CW is a clockwise sweep on the page, CCW the other way


def test_picture_escapes_names() -> None:
    rotors = (
        picture.Rotor(0, 1.0, 0.0, 9, 9, 1, label='<&">\x01'),
        picture.Rotor(1, -0.5, 0.87, -9, 9, -1),
        picture.Rotor(2, -0.5, -0.87, 9, -9, 1),
    )
    text = picture.svg(picture.Diagram('a <b> & "c"', "\x00sub", rotors))
    root = ET.fromstring(text)
    assert root.find(f"{SVG_NS}title") is not None
    assert any(t.text == '<&">' for t in root.iter(f"{SVG_NS}text"))


def _png_facts(data: bytes) -> tuple[int, int, int]:
    """Width, height and the number of distinct byte values in the decompressed image data."""
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = struct.unpack(">II", data[16:24])
    position, idat = 8, b""
    while position < len(data):
        length, kind = struct.unpack(">I4s", data[position : position + 8])
        if kind == b"IDAT":
            idat += data[position + 8 : position + 8 + length]
        position += 12 + length
    return width, height, len(set(zlib.decompress(idat)))


def test_png_renders(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    _renderer_or_skip()
    target = tmp_path / "seed.png"
    status, _, err = run_cli(capsys, "show", str(SEED), "--png", str(target))
    assert status == 1, err  # the seed's AL202 error; the picture is written all the same
    width, height, distinct = _png_facts(target.read_bytes())
    assert (width, height) == (1600, 1280)
    assert distinct > 20  # not blank


def test_png_of_every_preset(tmp_path: Path) -> None:
    _renderer_or_skip()
    for name in PRESETS:
        data = show.render_png(show.svg_for(name, explain_preset(name)), scale=0.5)
        width, height, distinct = _png_facts(data)
        assert (width, height) == (400, 320) and distinct > 20


# Documentation -------------------------------------------------------------------------------


def _doc_commands() -> list[list[str]]:
    doc = (ROOT / "docs" / "show.md").read_text(encoding="utf-8")
    commands = []
    for line in doc.splitlines():
        if line.startswith("$ airlint show ") and "docs/img/" in line:
            words = shlex.split(line)[2:]
            commands.append(words[: words.index(">")] if ">" in words else words)
    return commands


def test_committed_pictures_regenerate_byte_identically(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    commands = _doc_commands()
    assert len(commands) >= 2
    monkeypatch.chdir(ROOT)
    for argv in commands:
        index = argv.index("--svg") + 1
        committed = ROOT / argv[index]
        argv[index] = str(tmp_path / committed.name)
        run_cli(capsys, *argv)
        assert (tmp_path / committed.name).read_bytes() == committed.read_bytes(), committed.name


def test_findings_are_narrowed_to_the_section_and_its_laws() -> None:

    data = SWAPPED.read_bytes()
    airframe = build(scan(data))
    law = data.index(b'<set servo="BACK_LEFT"')
    servos = data.index(b"<servos")

    def finding(start: int) -> Finding:
        return Finding("f", "AL999", "test", Severity.ERROR, "m", start, start + 1, 1, 1, 1, 2)

    shown = explain_table(
        mixing_tables(airframe)[0], airframe, None, [finding(law), finding(servos)]
    )
    assert [f.start for f in shown.findings] == [law]
    assert not show._ok(shown)


# A first run without surprises -----------------------------------------------------------------


def test_picture_is_written_before_the_text_and_a_closed_pipe_is_quiet(tmp_path: Path) -> None:
    picture_path = tmp_path / "swapped.svg"
    env = dict(os.environ, PATH=os.path.dirname(sys.executable) + os.pathsep + os.environ["PATH"])
    done = subprocess.run(
        [
            "bash",
            "-c",
            f"airlint show {SWAPPED} --geometry QUAD_X --svg {picture_path} 2>err | head -1",
        ],
        cwd=tmp_path,
        env=env,
        capture_output=True,
        text=True,
        check=True,
    )
    assert done.stdout == "show_quad_swapped: section MIXING (prefix MOTOR_MIXING_)\n"
    assert (tmp_path / "err").read_text() == ""  # no traceback, no "Broken pipe"
    assert picture_path.read_text().startswith("<?xml")


def test_no_trailing_spaces_and_one_wrap_width(capsys: pytest.CaptureFixture[str]) -> None:
    _, out, _ = run_cli(capsys, "show", str(SEED), "--geometry", str(SEED_GEOMETRY))
    lines = out.splitlines()
    assert all(line == line.rstrip() for line in lines)
    assert max(len(line) for line in lines) <= 100
    legend = next(line for line in lines if line.startswith("implied, declared:"))
    note = next(line for line in lines if line.lstrip().startswith("note"))
    assert len(legend) > 90 and len(note) > 90  # both wrap at the terminal's 100 columns


def test_show_names_the_model_the_rules_name(capsys: pytest.CaptureFixture[str]) -> None:
    _, out, _ = run_cli(capsys, "show", str(SEED), "--geometry", str(SEED_GEOMETRY))
    _, checked, _ = run_cli(capsys, "check", "--geometry", str(SEED_GEOMETRY), str(SEED))
    assert "wiki normalization, 3dof model, SCALE 256" in checked
    assert "best fit  wiki normalization, 3dof model" in out
    assert "declared  seed_hexa.toml: wiki normalization, 3dof model" in out
    assert "4dof model," not in out
    subtitle = show.svg_for("seed", explain_file(str(SEED), str(SEED_GEOMETRY))[1][0])
    assert "wiki normalization, 3dof model" in subtitle


def test_the_legend_explains_the_swapped_pair_line(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    text = _svg(capsys, tmp_path, str(SWAPPED), "--geometry", "QUAD_X")
    assert 'stroke-dasharray="2,4"' in text  # the dotted line between the pair
    assert "a swapped pair" in text
    plain = _svg(capsys, tmp_path, "--preset", "QUAD_X")
    assert "a swapped pair" not in plain  # nothing dotted to explain


def test_preset_column_is_labelled_as_macros(capsys: pytest.CaptureFixture[str]) -> None:
    _, out, _ = run_cli(capsys, "show", "--preset", "QUAD_X")
    header = next(line for line in out.splitlines() if line.lstrip().startswith("#"))
    assert header.split()[:2] == ["#", "macro"]
    assert "MOTOR_FRONT_LEFT" in out
    _, out, _ = run_cli(capsys, "show", str(TYPE_HEXA))
    header = next(line for line in out.splitlines() if line.lstrip().startswith("#"))
    assert header.split()[1] == "servo"


def test_a_weighted_coaxial_table_agrees_with_its_sidecar(
    capsys: pytest.CaptureFixture[str],
) -> None:
    # the sidecar declares `thrust = 0.8` for the lower rotors of an X8
    status, out, _ = run_cli(capsys, "show", str(FIXTURES / "AL204_coaxial_weighted_pass.xml"))
    assert status == 0
    assert "4dof model, max error 0.44; agrees" in " ".join(out.split())


# Servos: the wiring model's ------------------------------------------------------------------

_QUAD_X_TABLE = b"""    <define name="NB_MOTOR" value="4"/>
    <define name="SCALE" value="256"/>
    <define name="ROLL_COEF" value="{ 181, -181, -181, 181 }"/>
    <define name="PITCH_COEF" value="{ 181, 181, -181, -181 }"/>
    <define name="YAW_COEF" value="{ -128, 128, -128, 128 }"/>
    <define name="THRUST_COEF" value="{ 256, 256, 256, 256 }"/>
"""
LAW_FORMS = (
    b"""<airframe name="laws">
  <servos driver="Pwm">
    <servo name="A" no="0" min="1000" neutral="1100" max="1900"/>
    <servo name="B" no="1" min="1000" neutral="1100" max="1900"/>
    <servo name="C" no="2" min="1000" neutral="1100" max="1900"/>
    <servo name="D" no="3" min="1000" neutral="1100" max="1900"/>
  </servos>
  <command_laws>
    <call fun="motor_mixing_run(autopilot_get_motors_on(),FALSE,values)"/>
    <set servo="A" value="motor_mixing.commands[0]"/>
    <set servo="B" value="motor_mixing.commands[SERVO_B_IDX]"/>
    <let var="c" value="motor_mixing.commands[2]"/>
    <set servo="C" value="$c"/>
    <set servo="D" value="supervision.commands[3]"/>
  </command_laws>
  <section name="MIXING" prefix="MOTOR_MIXING_">
"""
    + _QUAD_X_TABLE
    + b"""  </section>
  <section name="OLD" prefix="SUPERVISION_">
"""
    + _QUAD_X_TABLE
    + b"""  </section>
</airframe>
"""
)


def test_servos_are_the_wiring_models_for_every_law_form() -> None:
    airframe = build(scan(LAW_FORMS))
    mixing, legacy = mixing_tables(airframe)
    wiring = Wiring(airframe)
    # a number, a SERVO_<NAME>_IDX macro, a <let> read by a later <set>; supervision.commands
    # belongs to the legacy table only
    assert wiring.servos_by_motor(mixing) == {0: ["A"], 1: ["B"], 2: ["C"]}
    assert wiring.servos_by_motor(legacy) == {3: ["D"]}
    assert wiring.servos_by_motor() == wiring.servos_by_motor(mixing)  # what the rules see
    for table in (mixing, legacy):
        shown = explain_table(table, airframe, None)
        listed = {m.index: m.servos for m in shown.motors if m.servos}
        assert listed == wiring.servos_by_motor(table)


def test_findings_of_a_let_law_belong_to_its_table() -> None:
    airframe = build(scan(LAW_FORMS))
    let = LAW_FORMS.index(b"<let ")
    finding = Finding("f", "AL999", "test", Severity.WARNING, "m", let, let + 1, 1, 1, 1, 2)
    mixing, legacy = mixing_tables(airframe)
    assert explain_table(mixing, airframe, None, [finding]).findings == [finding]
    assert explain_table(legacy, airframe, None, [finding]).findings == []


# Coaxial pairs -------------------------------------------------------------------------------

COAXIAL_X8 = FIXTURES / "show_coaxial_x8.xml"  # pair by pair, lower first, levels in the names
WEIGHTED_X8 = FIXTURES / "AL203_coaxial_x8_4dof_info.xml"  # lower rotors at 0.8 thrust


def _headed_rows(out: str) -> list[dict[str, str]]:
    """The rows of the first table, cells by header; the position columns keep their three
    fields (angle, arm, spin)."""
    lines = out.splitlines()
    start = next(k for k, line in enumerate(lines) if line.lstrip().startswith("#"))
    headers = lines[start].split()
    rows = []
    for line in lines[start + 2 :]:
        if not line.strip():
            break
        fields, cells = line.split(), {}
        for header in headers:
            take = 3 if header in ("implied", "declared") else 1
            cells[header], fields = " ".join(fields[:take]), fields[take:]
        rows.append(cells)
    return rows


def _drawn_sites(text: str) -> dict[tuple[float, float], dict[str, list[tuple[float, str]]]]:
    """The rotors drawn left of the legend, by centre: their discs (radius) and spin arcs
    (radius, sweep flag), each in document order."""
    root = ET.fromstring(text)
    sites: dict[tuple[float, float], dict[str, list[tuple[float, str]]]] = {}
    for circle in root.iter(f"{SVG_NS}circle"):
        cx, cy = float(circle.get("cx", 0)), float(circle.get("cy", 0))
        if circle.get("stroke-width") == "3" and cx < picture.LEGEND_X:
            site = sites.setdefault((cx, cy), {"discs": [], "arcs": []})
            site["discs"].append((float(circle.get("r", 0)), ""))
    for path in root.iter(f"{SVG_NS}path"):
        d = path.get("d", "").split()  # M x0 y0 A r r 0 large sweep x1 y1, ending at the top
        radius, x1, y1 = float(d[4]), float(d[9]), float(d[10])
        if x1 < picture.LEGEND_X:
            key = min(sites, key=lambda c: math.hypot(c[0] - x1, c[1] - (y1 + radius)))
            sites[key]["arcs"].append((radius, d[8]))
    return sites


def _arms(text: str) -> int:
    root = ET.fromstring(text)
    return sum(
        1
        for line in root.iter(f"{SVG_NS}line")
        if line.get("stroke") == picture.FRAME
        and (float(line.get("x1", 0)), float(line.get("y1", 0))) == (picture.CX, picture.CY)
    )


def _sweep(spin: int) -> str:
    return "1" if spin < 0 else "0"  # CW is a clockwise sweep on the page


@pytest.mark.parametrize("name", list(COAXIAL_LAYOUTS))
def test_coaxial_layout_is_drawn_as_concentric_pairs(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, name: str
) -> None:
    layout = COAXIAL_LAYOUTS[name]
    text = _svg(capsys, tmp_path, "--preset", name.lower())
    sites = _drawn_sites(text)
    pairs = layout.coaxial_pairs()
    assert len(sites) == len(pairs) == _arms(text)  # one arm per pair
    for i, j in pairs:
        upper, lower = (i, j) if layout.rotors[i].level == "upper" else (j, i)
        rotor = layout.rotors[upper]
        centre = picture._screen(rotor.x, rotor.y)  # unit arms: the longest is ARM long
        nearest = min(sites, key=lambda c: math.hypot(c[0] - centre[0], c[1] - centre[1]))
        # drawn where the rounded table puts it: within half a pixel of the layout
        assert math.hypot(nearest[0] - centre[0], nearest[1] - centre[1]) < 0.5
        site = sites[nearest]
        (outer, _), (inner, _) = site["discs"]  # the upper rotor drawn last: on top
        assert inner < outer
        arcs = sorted(site["arcs"])  # the inner (upper) arc first
        assert [sweep for _, sweep in arcs] == [
            _sweep(layout.rotors[upper].spin),
            _sweep(layout.rotors[lower].spin),
        ]
        assert {sweep for _, sweep in arcs} == {"0", "1"}  # both spins visible
        assert arcs[0][0] < inner < arcs[1][0] < outer  # each arrow on its own rotor
    texts = [t.text or "" for t in ET.fromstring(text).iter(f"{SVG_NS}text")]
    for rotor_index, rotor in enumerate(layout.rotors):
        assert f"{rotor.level} {rotor_index}: {rotor.name}" in texts


@pytest.mark.parametrize("name", list(COAXIAL_LAYOUTS))
def test_coaxial_layout_rows_are_labelled_upper_and_lower(
    capsys: pytest.CaptureFixture[str], name: str
) -> None:
    status, out, _ = run_cli(capsys, "show", "--preset", name)
    assert status == 0
    layout = COAXIAL_LAYOUTS[name]
    rows = _headed_rows(out)
    assert [row["level"] for row in rows] == [r.level for r in layout.rotors]
    assert [row["rotor"] for row in rows] == [r.name for r in layout.rotors]
    assert [row["implied"].split()[2] for row in rows] == [spin_name(r.spin) for r in layout.rotors]
    for i, j in layout.coaxial_pairs():  # one implied position per pair
        assert rows[i]["implied"].split()[:2] == rows[j]["implied"].split()[:2]
    listed = ", ".join(
        f"{i}/{j}" if layout.rotors[i].level == "upper" else f"{j}/{i}"
        for i, j in layout.coaxial_pairs()
    )
    assert f"(upper/lower) {listed}: as {name} declares them" in " ".join(out.split())


def test_a_table_read_back_pairs_its_rotors_and_the_names_give_the_levels(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    status, out, _ = run_cli(capsys, "show", str(COAXIAL_X8))
    assert status == 0
    rows = _headed_rows(out)
    # each servo's name ends in its level letter (neu, nel): the lower rotor comes first
    assert [row["level"][0] for row in rows] == [row["servo"][-1] for row in rows]
    assert [row["level"] for row in rows][:2] == ["lower", "upper"]  # not the motor order
    assert "from the servo names" in out and "identical rotors" not in out
    sites = _drawn_sites(_svg(capsys, tmp_path, str(COAXIAL_X8)))
    assert len(sites) == 4
    assert all(len(site["discs"]) == 2 and len(site["arcs"]) == 2 for site in sites.values())


def test_a_declared_coaxial_geometry_is_drawn_paired(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    # the sidecar of this fixture declares the X8 with levels and weaker lower rotors
    text = _svg(capsys, tmp_path, str(FIXTURES / "AL204_coaxial_weighted_pass.xml"))
    sites = _drawn_sites(text)
    assert len(sites) == 4 == _arms(text)
    _, out, _ = run_cli(capsys, "show", str(FIXTURES / "AL204_coaxial_weighted_pass.xml"))
    assert [row["level"] for row in _headed_rows(out)] == ["upper"] * 4 + ["lower"] * 4
    assert "as AL204_coaxial_weighted_pass.geometry.toml declares them" in " ".join(out.split())


def test_implied_thrust_factors_are_shown_not_called_inconsistent(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    status, out, _ = run_cli(capsys, "show", str(WEIGHTED_X8))
    assert status == 0
    rows = _headed_rows(out)
    assert [row["factor"] for row in rows] == ["1.00"] * 4 + ["0.80"] * 4
    assert [row["level"] for row in rows] == ["upper"] * 4 + ["lower"] * 4
    assert all(row["implied"].split()[1] == "1.00" for row in rows)  # not a shorter arm
    assert all(float(row["deviation"]) <= 1 for row in rows)
    flat = " ".join(out.split())
    assert "no layout of identical rotors fits" not in flat
    fitted = re.search(r"max error (\d+\.\d+), with the implied thrust factors", flat)
    assert fitted is not None and float(fitted.group(1)) <= 1  # rounding only
    assert "motors 4-7 give 0.80 of their coaxial partners' thrust (motors 0-3)" in flat
    assert "the weaker rotor is the lower one" in flat
    texts = [t.text or "" for t in ET.fromstring(_svg(capsys, tmp_path, str(WEIGHTED_X8))).iter()]
    assert "lower 4, thrust 0.80" in texts and "upper 0" in texts


@pytest.mark.slow
@settings(max_examples=12, deadline=None)
@given(
    factor=st.floats(0.6, 0.95),
    name=st.sampled_from(sorted(COAXIAL_LAYOUTS)),
    model=st.sampled_from(["4dof", "3dof"]),
)
def test_any_weaker_lower_rotor_is_explained_with_its_factor(
    factor: float, name: str, model: str
) -> None:
    layout = COAXIAL_LAYOUTS[name]
    weighted = replace(
        layout,
        rotors=tuple(replace(r, thrust=factor) if r.level == "lower" else r for r in layout.rotors),
    )
    table = mixmath.table_for(weighted, "paparazzi", 256, model)
    data = f'<airframe name="a">{section_xml(table.columns, 256, [])}</airframe>'.encode()
    airframe = build(scan(data))
    explanation = explain_table(mixing_tables(airframe)[0], airframe, None)
    assert explanation.factors
    for motor, rotor in zip(explanation.motors, layout.rotors):
        assert motor.level == rotor.level
        expected = factor if rotor.level == "lower" else 1.0
        assert motor.thrust == pytest.approx(expected, abs=0.02)
        assert motor.deviation is not None and max(map(abs, motor.deviation)) <= 1.5


def test_which_rotor_is_upper_declared_then_names_then_factors_then_order() -> None:
    top, bottom = ["FL_TOP"], ["FL_BOTTOM"]

    def upper(
        declared: Sequence[str | None] = (),
        servos: dict[int, list[str]] | None = None,
        thrust: Sequence[float] = (),
    ) -> tuple[int, str]:
        levels = pair_levels([(0, 1)], declared=declared, servos=servos, thrust=thrust)
        return next(i for i, level in levels.level.items() if level == "upper"), levels.reason()

    names, weaker_second = {0: top, 1: bottom}, [1.0, 0.8]
    assert upper(["lower", "upper"], names, weaker_second)[0] == 1
    assert upper([None, None], names, weaker_second) == (0, "from the servo names")
    assert upper(servos={0: bottom, 1: ["FL"]}, thrust=weaker_second)[0] == 1  # one name is enough
    assert upper(servos={0: top, 1: top}, thrust=[0.8, 1.0]) == (  # names that contradict
        1,
        "the weaker rotor is the lower one",
    )
    assert upper(thrust=[0.99, 1.0]) == (0, SOURCES["order"])  # within rounding: no weaker one
    assert upper() == (0, SOURCES["order"])


def test_rotors_side_by_side_are_not_a_coaxial_pair() -> None:
    x8 = mixmath.table_for(COAXIAL_LAYOUTS["X8"], "paparazzi", 256)
    roll, pitch, yaw, thrust = (list(column) for column in x8.columns)
    # motors 0 and 4 moved apart sideways (a wing's tip and middle props): they read back close
    # to each other, but their roll coefficients differ by more than rounding
    roll[0], roll[4] = roll[0] + 3, roll[4] - 3
    columns = tuple(tuple(column) for column in (roll, pitch, yaw, thrust))
    data = f'<airframe name="a">{section_xml(tuple(map(tuple, columns)), 256, [])}</airframe>'
    airframe = build(scan(data.encode()))
    explanation = explain_table(mixing_tables(airframe)[0], airframe, None)
    assert (
        math.hypot(
            explanation.motors[0].x - explanation.motors[4].x,
            explanation.motors[0].y - explanation.motors[4].y,
        )
        < mixmath.PAIR_TOLERANCE
    )  # close enough for the thrust-factor fit to pair them
    assert explanation.pairs == ((1, 5), (2, 6), (3, 7))
    assert explanation.motors[0].level == explanation.motors[4].level == ""


def test_rotors_left_out_of_yaw_have_no_implied_spin() -> None:
    """A hexa whose front and back rotors get no yaw (YAW_COEF 0, yaw left to the others): the
    table says nothing of their spin, so show says it is unknown rather than guess one."""
    angles = [math.radians(60 * i) for i in range(6)]
    roll = [round(-256 * math.sin(a)) for a in angles]
    pitch = [round(256 * math.cos(a)) for a in angles]
    yaw = [0, 256, -256, 0, 256, -256]
    columns = [roll, pitch, yaw, [256] * 6]
    data = (
        f'<airframe name="a">{section_xml(tuple(map(tuple, columns)), 256, [])}</airframe>'.encode()
    )
    airframe = build(scan(data))
    explanation = explain_table(mixing_tables(airframe)[0], airframe, None)
    assert [motor.spin for motor in explanation.motors] == [(v > 0) - (v < 0) for v in yaw]
    facts = dict(explanation.facts)
    assert facts["spins"] == "2 CW, 2 CCW, 2 unknown (zero YAW_COEF)"
    assert "motors 0, 3" in facts["note"]
    yaw[0] = 64  # a rotor that yaws with the others: not a subset, every spin is implied
    data = (
        f'<airframe name="a">{section_xml(tuple(map(tuple, columns)), 256, [])}</airframe>'.encode()
    )
    airframe = build(scan(data))
    explanation = explain_table(mixing_tables(airframe)[0], airframe, None)
    assert explanation.motors[0].spin == 1 and "unknown" not in dict(explanation.facts)["spins"]


MISFIT = b"""<airframe name="misfit">
  <firmware name="rotorcraft"><module name="motor_mixing"/></firmware>
  <servos driver="Pwm">
    <servo name="BACK_LEFT" no="0" min="1000" neutral="1000" max="2000"/>
    <servo name="BACK_RIGHT" no="1" min="1000" neutral="1000" max="2000"/>
    <servo name="FRONT_RIGHT" no="2" min="1000" neutral="1000" max="2000"/>
    <servo name="FRONT_LEFT" no="3" min="1000" neutral="1000" max="2000"/>
  </servos>
  <section name="MIXING" prefix="MOTOR_MIXING_">
    <define name="NB_MOTOR" value="4"/>
    <define name="SCALE" value="256"/>
    <define name="ROLL_COEF" value="{ 256, -256, -128, 128 }"/>
    <define name="PITCH_COEF" value="{ -256, -256, 256, 256 }"/>
    <define name="YAW_COEF" value="{ 256, -256, 256, -256 }"/>
    <define name="THRUST_COEF" value="{ 256, 256, 256, 256 }"/>
  </section>
  <command_laws>
    <call fun="motor_mixing_run(autopilot_get_motors_on(),FALSE,values)"/>
    <set servo="BACK_LEFT" value="motor_mixing.commands[SERVO_BACK_LEFT]"/>
    <set servo="BACK_RIGHT" value="motor_mixing.commands[SERVO_BACK_RIGHT]"/>
    <set servo="FRONT_RIGHT" value="motor_mixing.commands[SERVO_FRONT_RIGHT]"/>
    <set servo="FRONT_LEFT" value="motor_mixing.commands[SERVO_FRONT_LEFT]"/>
  </command_laws>
</airframe>
"""
"""A table no layout of identical rotors fits (AL203: roll off by 64 at every rotor), wired
through the removed SERVO_<NAME> macros (AL305)."""


@pytest.fixture
def misfit(tmp_path: Path) -> Path:
    path = tmp_path / "misfit.xml"
    path.write_bytes(MISFIT)
    return path


def test_legacy_servo_macros_name_the_servos_as_check_reads_them(
    capsys: pytest.CaptureFixture[str], misfit: Path
) -> None:
    _, checked, _ = run_cli(capsys, "check", "--format", "json", "--select", "AL305", str(misfit))
    fixes = {f["fix"]["message"] for f in json.loads(checked)["findings"]}
    (message,) = fixes  # one fix for the block: each macro and the number check reads
    numbers = dict(re.findall(r"SERVO_(\w+) with (\d+)", message))
    _, out, _ = run_cli(capsys, "show", str(misfit))
    rows = _rows(out)
    assert len(numbers) == len(rows) == 4
    assert {name: str(index) for index, row in rows.items() for name in [row[1]]} == numbers
    assert out.count("AL305 [warning]") == 4  # the laws' findings belong to the table


def test_show_names_the_best_fit_that_al203_names(
    capsys: pytest.CaptureFixture[str], misfit: Path
) -> None:
    _, checked, _ = run_cli(
        capsys, "check", "--select", "AL203", "--format", "concise", str(misfit)
    )
    named = re.search(r"the best fit \((\w+) normalization, (\w+) model\)", checked)
    assert named is not None, checked
    _, out, _ = run_cli(capsys, "show", str(misfit))
    assert f"best fit  {named[1]} normalization, {named[2]} model, max error 64.00" in out
    deviations = re.findall(r"\[(\d)\] ([+-]\d+)", checked.split("differs at ")[1].split(";")[0])
    rows = _rows(out)
    for index, value in deviations:  # each rotor's deviation, as AL203 lists it
        assert f"roll {value}" in " ".join(rows[int(index)])


def test_a_table_that_fits_no_layout_is_marked_on_the_picture(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, misfit: Path
) -> None:
    text = _svg(capsys, tmp_path, str(misfit))
    texts = [element.text or "" for element in ET.fromstring(text).iter(f"{SVG_NS}text")]
    assert any("no layout of identical rotors fits this table" in t for t in texts)
    assert sorted(t for t in texts if t.startswith("roll ")) == ["roll +64"] * 2 + ["roll -64"] * 2
    assert text.count(f'stroke="{picture.MARK}" stroke-width="4"') == 4  # every rotor ringed
    healthy = _svg(capsys, tmp_path, str(SWAPPED))  # a table that fits: no mark, no warning
    assert "no layout" not in healthy and f'stroke="{picture.MARK}"' not in healthy


def test_without_cairosvg_the_svg_is_still_written(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setitem(sys.modules, "cairosvg", None)  # importing it raises ImportError
    svg, png = tmp_path / "a.svg", tmp_path / "b.png"
    status, _, err = run_cli(capsys, "show", str(SEED), "--svg", str(svg), "--png", str(png))
    assert status == 2 and "--png needs cairosvg" in err
    assert svg.read_text(encoding="utf-8").startswith("<?xml") and not png.exists()
    status, out, _ = run_cli(capsys, "show", str(SEED), "--png", str(png))
    assert (status, out) == (2, "") and not png.exists()  # --png alone: fails before output


@pytest.mark.parametrize("argv", [[str(SEED)], ["--preset", "QUAD_X"], [str(TYPE_HEXA)]])
def test_no_trailing_blank_line(capsys: pytest.CaptureFixture[str], argv: list[str]) -> None:
    _, out, _ = run_cli(capsys, "show", *argv)
    assert out.endswith("\n") and not out.endswith("\n\n")


def test_tables_are_separated_by_one_blank_line() -> None:
    airframe = build(scan(LAW_FORMS))
    explanations = [explain_table(table, airframe, None) for table in mixing_tables(airframe)]
    text = show.render_text("laws", explanations)
    assert len(explanations) == 2 and "\n\nlaws: section OLD" in text
    assert not text.endswith("\n\n")
