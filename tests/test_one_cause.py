"""One cause, one finding: a sign typo in a table whose servos and NPS names follow its layout
is AL202's finding, with its repair; the wiring rules do not also report the motor the typo
misplaces (AL304 by the servo's name, AL501 by the simulator's), and once the typo is
repaired the file is clean."""

from __future__ import annotations

import re
from collections import Counter
from collections.abc import Iterator
from pathlib import Path

import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from airlint.analysis.judgements import judge_implied
from airlint.analysis.readback import read_back
from airlint.math import mixmath
from airlint.math.geometry import PRESETS
from airlint.rules.linting import lint_bytes
from airlint.source.scanner import scan
from tests.conftest import corpus_files
from tests.rules.mixing import array

SCALE = 256
PRESET_NAMES = ("QUAD_X", "HEXA_X", "OCTO_PLUS")


def _airframe(preset: str, columns: list[list[int]], turned: bool = False) -> bytes:
    """A mixer airframe whose servos and NPS ACTUATOR_NAMES are named after the preset's
    rotors, each driven by its motor, with the table ``columns``; with ``turned``, each servo
    has the name of the rotor opposite its motor (a frame turned 180°)."""
    names = [macro.removeprefix("MOTOR_") for macro in PRESETS[preset].motor_macros]
    half = len(names) // 2 if turned else 0
    servo_names = [names[(i + half) % len(names)] for i in range(len(names))]
    return _wired(columns, servo_names, [f"{name.lower()}_motor" for name in names])


def _wired(
    columns: list[list[int]],
    servos: list[str],
    nps_names: list[str],
    wiring: list[int] | None = None,
    scale: int = SCALE,
) -> bytes:
    """A mixer airframe with the table ``columns``: servo ``servos[i]`` is channel ``i`` and
    is driven by ``motor_mixing.commands[wiring[i]]`` (by default ``i``), and NPS feeds
    output ``i`` to ``nps_names[i]``."""
    wiring = wiring if wiring is not None else list(range(len(servos)))
    servo_lines = "".join(
        f'    <servo name="{name}" no="{i}" min="1000" neutral="1100" max="1900"/>\n'
        for i, name in enumerate(servos)
    )
    laws = "".join(
        f'    <set servo="{name}" value="motor_mixing.commands[{motor}]"/>\n'
        for name, motor in zip(servos, wiring)
    )
    roll, pitch, yaw, thrust = columns
    return (
        '<airframe name="t">\n'
        '  <firmware name="rotorcraft">\n    <target name="ap" board="x"/>\n'
        '    <target name="nps" board="pc"/>\n    <module name="motor_mixing"/>\n'
        "  </firmware>\n"
        f'  <servos driver="Pwm">\n{servo_lines}  </servos>\n'
        "  <command_laws>\n"
        '    <call fun="motor_mixing_run(autopilot_get_motors_on(),FALSE,values)"/>\n'
        f"{laws}  </command_laws>\n"
        '  <section name="MIXING" prefix="MOTOR_MIXING_">\n'
        f'    <define name="NB_MOTOR" value="{len(roll)}"/>\n'
        f'    <define name="SCALE" value="{scale}"/>\n'
        f'    <define name="ROLL_COEF" value="{array(roll)}"/>\n'
        f'    <define name="PITCH_COEF" value="{array(pitch)}"/>\n'
        f'    <define name="YAW_COEF" value="{array(yaw)}"/>\n'
        f'    <define name="THRUST_COEF" value="{array(thrust)}"/>\n'
        "  </section>\n"
        '  <section name="SIMULATOR" prefix="NPS_">\n'
        f'    <define name="ACTUATOR_NAMES" value="{",".join(nps_names)}" type="string[]"/>\n'
        "  </section>\n"
        "</airframe>\n"
    ).encode()


WIRING_CODES = {"AL304", "AL501", "AL503"}


def _codes(data: bytes) -> list[str]:
    """The codes found, but AL601's (the table is a preset's: TYPE would say it shorter)."""
    return [f.code for f in lint_bytes(data, "t.xml").findings if f.code != "AL601"]


def _table(preset: str) -> list[list[int]]:
    table = mixmath.table_for(PRESETS[preset].geometry, "paparazzi", SCALE)
    return [list(column) for column in table.columns]


def test_the_sound_airframes_are_clean() -> None:
    for preset in PRESET_NAMES:
        assert _codes(_airframe(preset, _table(preset))) == [], preset


@settings(max_examples=30, deadline=None)
@given(st.sampled_from(PRESET_NAMES), st.integers(0, 1), st.integers(0, 7))
def test_a_sign_typo_is_one_finding_and_its_repair_cleans_the_file(
    preset: str, column: int, index: int
) -> None:
    columns = _table(preset)
    assume(index < len(columns[0]) and columns[column][index] != 0)
    true_value = columns[column][index]
    columns[column][index] = -true_value
    report = lint_bytes(_airframe(preset, columns), "t.xml")
    coupling = [f for f in report.findings if f.code == "AL202"]
    assume(coupling and coupling[0].fix is not None)  # AL202 names this one repair
    assert f"[{index}] = {true_value}" in coupling[0].message
    assert not {f.code for f in report.findings} & WIRING_CODES, [
        (f.code, f.message) for f in report.findings
    ]
    columns[column][index] = true_value
    assert _codes(_airframe(preset, columns)) == []


def _kinds(data: bytes) -> set[tuple[str, str]]:
    """The codes and severities found, but AL202's and AL601's."""
    findings = lint_bytes(data, "t.xml").findings
    return {(f.code, f.severity.label) for f in findings if f.code not in ("AL202", "AL601")}


@settings(max_examples=30, deadline=None)
@given(st.sampled_from(PRESET_NAMES), st.integers(0, 1), st.integers(0, 7))
def test_a_sign_typo_places_no_motor_by_a_servo_named_in_a_turned_frame(
    preset: str, column: int, index: int
) -> None:
    """Servos named in a frame turned 180° from the table's (AL304 says so, as info) and NPS
    names that follow the table: a motor whose place rests on the typo is not placed by its
    servo's name instead, so the typo adds AL202 and nothing else."""
    columns = _table(preset)
    clean = _kinds(_airframe(preset, columns, turned=True))
    assert clean == {("AL304", "info")}, preset
    assume(index < len(columns[0]) and columns[column][index] != 0)
    columns[column][index] = -columns[column][index]
    data = _airframe(preset, columns, turned=True)
    findings = lint_bytes(data, "t.xml").findings
    coupling = [f for f in findings if f.code == "AL202"]
    assume(coupling and coupling[0].fix is not None)
    assert _kinds(data) == clean
    turned = next(f.message for f in findings if f.code == "AL304")
    count = len(columns[0]) - 1  # the motor the typo leaves unplaced is not counted as judged
    assert f"the names of the {count} motor servos that the table places are" in turned


def _flips(columns: list[list[int]]) -> list[tuple[int, int]]:
    """Every non-zero roll, pitch and yaw entry, as ``(column, index)``."""
    return [(c, i) for c in range(3) for i, value in enumerate(columns[c]) if value != 0]


def _flipped(columns: list[list[int]], column: int, index: int) -> list[list[int]]:
    copy = [list(values) for values in columns]
    copy[column][index] = -copy[column][index]
    return copy


def test_a_typo_in_a_table_that_names_no_repair_leaves_the_wiring_unjudged() -> None:
    """A ``+`` quad whose entries exceed SCALE fits no layout exactly, so AL202 names no
    repair of a sign typo: any entry of its column may be the one, and no motor is placed
    (or spun) by that column, so the typo adds AL202 and nothing else."""
    columns = [[-360, 0, 360, 0], [0, -360, 0, 360], [128, -128, 128, -128], [256] * 4]
    servos = ["RIGHT", "BACK", "LEFT", "FRONT"]  # where the table's signs place each motor
    nps = [f"{name.lower()}_motor" for name in servos]
    clean = _kinds(_wired(columns, servos, nps))
    for column, index in _flips(columns):
        data = _wired(_flipped(columns, column, index), servos, nps)
        coupling = [f for f in lint_bytes(data, "t.xml").findings if f.code == "AL202"]
        assert coupling and coupling[0].fix is None, (column, index)
        assert _kinds(data) == clean, (column, index)


def test_a_motor_left_unplaced_makes_no_opposite_pair_look_unique() -> None:
    """An octo named by quadrant (two servos in each): with a sign typo that AL202 cannot
    pin to one entry, the candidates' motors are left unplaced, and the servos named opposite
    them still have two partners each: no spin pair is reported."""
    columns = _table("OCTO_X")
    rotors = PRESETS["OCTO_X"].geometry.rotors
    quadrant = ["F" if r.x > 0 else "B" for r in rotors]
    side = ["L" if r.y < 0 else "R" for r in rotors]
    servos = [f"{q}{s}_{i + 1}" for i, (q, s) in enumerate(zip(quadrant, side))]
    nps = [f"motor_{i + 1}" for i in range(len(servos))]
    clean = _kinds(_wired(columns, servos, nps))
    several = 0
    for column, index in _flips(columns):
        data = _wired(_flipped(columns, column, index), servos, nps)
        coupling = [f for f in lint_bytes(data, "t.xml").findings if f.code == "AL202"]
        several += bool(coupling) and coupling[0].fix is None
        assert _kinds(data) == clean, (column, index)
    assert several  # the case this test is for: a typo with several repairs


def test_a_typo_elsewhere_keeps_a_swap_reported() -> None:
    """A ``+`` quad whose RIGHT and LEFT servos are swapped (AL304) and whose NPS names follow
    the table: a sign typo on the front or back motor is AL202's, and the swap is still
    AL304's, judged on the ``+`` frame that the other motors show."""
    columns = _table("QUAD_PLUS")
    names = [macro.removeprefix("MOTOR_") for macro in PRESETS["QUAD_PLUS"].motor_macros]
    right, left = names.index("RIGHT"), names.index("LEFT")
    wiring = list(range(len(names)))
    wiring[right], wiring[left] = left, right
    nps = [f"{name.lower()}_motor" for name in names]
    clean = _kinds(_wired(columns, names, nps, wiring))
    assert ("AL304", "warning") in clean
    for index in (names.index("FRONT"), names.index("BACK")):
        data = _wired(_flipped(columns, 1, index), names, nps, wiring)
        assert any(f.code == "AL202" for f in lint_bytes(data, "t.xml").findings)
        assert _kinds(data) == clean, index


def test_a_motor_left_unplaced_gives_no_macro_its_place() -> None:
    """An octo whose laws name motors by ``MOTOR_<POS>`` without a TYPE (AL303): two motors
    in each quadrant, so the table's signs tell no macro its index; with a sign typo that
    leaves one of a quadrant's motors unplaced, the other is not named as the macro's index."""
    columns = _table("OCTO_X")
    names = [macro.removeprefix("MOTOR_") for macro in PRESETS["OCTO_X"].motor_macros]
    data = _wired(columns, names, [f"motor_{i}" for i in range(len(names))])
    macro = b"motor_mixing.commands[MOTOR_FRONT_LEFT]"
    with_macro = data.replace(b"motor_mixing.commands[0]", macro, 1)

    def hints(table: bytes) -> list[str]:
        found = lint_bytes(table, "t.xml").findings
        return [f.message for f in found if f.code == "AL303" and "(index" in f.message]

    assert b"MOTOR_FRONT_LEFT" in with_macro and hints(with_macro) == []
    rows = [i for i, r in enumerate(PRESETS["OCTO_X"].geometry.rotors) if r.x > 0 and r.y < 0]
    for index in rows:
        typo = _wired(_flipped(columns, 1, index), names, [f"motor_{i}" for i in range(8)])
        assert hints(typo.replace(b"motor_mixing.commands[0]", macro, 1)) == [], index


def _tricopter(columns: list[list[int]]) -> bytes:
    """A tricopter: three motors by the table (front-left, front-right, back) and its yaw on a
    tail servo that the command laws drive with ``@YAW``, outside the mixer."""
    names = ["FRONT_LEFT", "FRONT_RIGHT", "BACK"]
    data = _wired(columns, names, [f"{name.lower()}_motor" for name in names])
    tail = '    <servo name="TAIL" no="3" min="1000" neutral="1500" max="2000"/>\n  </servos>'
    data = data.replace(b"  </servos>", tail.encode(), 1)
    law = '    <set servo="TAIL" value="@YAW"/>\n  </command_laws>'
    return data.replace(b"  </command_laws>", law.encode(), 1)


def _no_authority(columns: list[list[int]]) -> bool:
    """Whether the roll and pitch columns and the thrust column of a table are linearly
    dependent: their 3 by 3 determinant is zero (exact, in integers)."""
    (a, b, c), (d, e, f), (g, h, i) = columns[0], columns[1], columns[3]
    return a * (e * i - f * h) - b * (d * i - f * g) + c * (d * h - e * g) == 0


def test_a_typo_in_a_table_whose_yaw_is_a_servo_is_one_finding() -> None:
    """A tricopter's table is not read back (its yaw column is zero, its yaw a servo's), but the
    columns it drives must sum to zero: a sign typo is AL202's, with no repair named, and no
    motor is placed by the broken column. Where the typo leaves the roll, pitch and thrust
    columns linearly dependent, an axis has no moment of its own whatever the layout: error."""
    columns = [[256, -256, 0], [128, 128, -256], [0, 0, 0], [256, 256, 256]]
    clean = lint_bytes(_tricopter(columns), "t.xml").findings
    assert [f.code for f in clean] == []
    severities = set()
    for column, index in _flips(columns):
        typo = _flipped(columns, column, index)
        found = lint_bytes(_tricopter(typo), "t.xml").findings
        severity = "error" if _no_authority(typo) else "warning"
        severities.add(severity)
        assert [(f.code, f.severity.label) for f in found] == [("AL202", severity)], index
        assert found[0].fix is None and "driven outside the mixer" in found[0].message
        assert ("cannot be controlled" in found[0].message) == (severity == "error")
    assert severities == {"error", "warning"}  # both kinds of typo are swept


def test_dependent_columns_of_a_table_whose_yaw_is_a_servo_are_uncontrollable() -> None:
    """Roll and pitch columns that each sum to zero but are the same column leave a tricopter
    with no independent roll: AL201, as for a table that is read back, and no motor is placed
    by the columns (which of them is wrong is not known)."""
    columns = [[256, -256, 0], [256, -256, 0], [0, 0, 0], [256, 256, 256]]
    found = lint_bytes(_tricopter(columns), "t.xml").findings
    assert [(f.code, f.severity.label) for f in found] == [("AL201", "error")]
    assert "driven outside the mixer" in found[0].message


_COEF_RE = re.compile(rb'<define\s+name="(?:ROLL|PITCH|YAW)_COEF"\s+value="([^"]*)"')
_NUMBER_RE = re.compile(rb"-?\d+")
SAMPLE_EVERY = 6
"""One file in this many of the corpus's files with a mixing table is swept (all of them take
minutes)."""


def _sampled_defines() -> Iterator[tuple[Path, bytes, Counter[str], re.Match[bytes]]]:
    """Each roll, pitch and yaw define outside comments of a sample of the corpus's files with
    a mixing table: the file, its bytes and codes found, and the define."""
    tables = [path for path in corpus_files() if b"MOTOR_MIXING" in path.read_bytes()]
    for path in tables[::SAMPLE_EVERY]:
        data = path.read_bytes()
        before = Counter(f.code for f in lint_bytes(data, str(path)).findings)
        comments = [(token.start, token.end) for token in scan(data).comments()]
        for define in _COEF_RE.finditer(data):
            if not any(start <= define.start() < end for start, end in comments):
                yield path, data, before, define


@pytest.mark.slow
def test_every_sign_typo_of_real_tables_is_one_finding() -> None:
    """Each non-zero roll, pitch and yaw entry of a sample of the Paparazzi airframes' tables,
    flipped in turn: the typo adds exactly one finding (none in a commented-out table)."""
    typos = 0
    for path, data, before, define in _sampled_defines():
        for number in _NUMBER_RE.finditer(define.group(1)):
            text = number.group()
            if int(text) == 0:
                continue
            start, end = define.start(1) + number.start(), define.start(1) + number.end()
            flipped = text[1:] if text.startswith(b"-") else b"-" + text
            typo = data[:start] + flipped + data[end:]
            after = Counter(f.code for f in lint_bytes(typo, str(path)).findings)
            added = after - before
            assert sum(added.values()) == 1, (path.name, text, start, dict(added))
            typos += 1
    assert typos > 100


def _swapped(columns: list[list[int]], column: int, i: int, j: int) -> list[list[int]]:
    swapped = [list(c) for c in columns]
    swapped[column][i], swapped[column][j] = swapped[column][j], swapped[column][i]
    return swapped


def test_entries_swapped_within_a_column_are_one_finding() -> None:
    """Two entries of one roll, pitch or yaw column swapped by hand, in airframes whose servos
    and NPS names follow the table: a table left with dependent columns is AL201's error
    alone (no motor is placed by it), one that no layout gives is AL203's alone (the entries
    it names place no motor), and a swap that is another motor order of a layout is the
    servo names' (AL304, the simulator's names AL501). Never more than one rule; a swap that
    none reports leaves a table that some layout gives exactly (with names too coarse to
    place its motors apart: a hexa's FRONT_LEFT and LEFT)."""
    seen: Counter[str] = Counter()
    for preset in PRESET_NAMES:
        columns = _table(preset)
        count = len(columns[0])
        for column in range(3):
            for i in range(count):
                for j in range(i + 1, count):
                    if columns[column][i] == columns[column][j]:
                        continue
                    swapped = _swapped(columns, column, i, j)
                    codes = set(_codes(_airframe(preset, swapped)))
                    if not codes:
                        readback = read_back(swapped, SCALE)
                        assert judge_implied(swapped, SCALE, readback).consistent, (preset, i, j)
                        seen["none"] += 1
                    elif codes & {"AL201", "AL203"}:
                        assert len(codes) == 1, (preset, column, i, j, codes)
                    else:
                        assert codes <= {"AL304", "AL501"}, (preset, column, i, j, codes)
                    seen.update(codes)
    assert seen["AL201"] and seen["AL203"], seen  # both kinds of swap are swept


@pytest.mark.slow
def test_swapped_entries_of_real_tables_name_no_motor_by_a_broken_table() -> None:
    """Two entries of a roll, pitch or yaw column of a sample of the Paparazzi airframes'
    tables, swapped in turn: where the swap leaves the table with dependent columns (AL201), no
    motor is placed by it for the servo names (AL304), the simulator's names (AL501) or the
    simulator's model (AL503); where it fits no layout (AL203), the model is not judged on the
    entries AL203 names."""
    broken = 0
    for path, data, before, define in _sampled_defines():
        numbers = list(_NUMBER_RE.finditer(define.group(1)))
        for i, first in enumerate(numbers):
            for second in numbers[i + 1 :]:
                if int(first.group()) == int(second.group()):
                    continue
                base = define.start(1)
                swapped = bytearray(data)
                swapped[base + second.start() : base + second.end()] = first.group()
                swapped[base + first.start() : base + first.end()] = second.group()
                found = lint_bytes(bytes(swapped), str(path)).findings
                added = Counter(f.code for f in found) - before
                if "AL201" in added:
                    assert not added.keys() & WIRING_CODES, (path.name, i, dict(added))
                if "AL203" in added:
                    assert "AL503" not in added, (path.name, i, dict(added))
                broken += bool(added.keys() & {"AL201", "AL203"})
    assert broken > 50


def test_a_wrong_nb_motor_is_one_finding() -> None:
    """NB_MOTOR one off in an airframe whose arrays, servos, NPS names agree: AL101 alone, not
    also every servo index (AL302), unused index (AL308) and simulator count (AL501) that the
    wrong count then contradicts."""
    for preset in PRESET_NAMES:
        columns = _table(preset)
        count = len(columns[0])
        data = _airframe(preset, columns)
        for wrong in (count - 1, count + 1):
            typo = data.replace(
                f'name="NB_MOTOR" value="{count}"'.encode(),
                f'name="NB_MOTOR" value="{wrong}"'.encode(),
            )
            assert typo != data
            found = lint_bytes(typo, "t.xml").findings
            assert [f.code for f in found if f.code != "AL601"] == ["AL101"], (preset, wrong)


def test_an_index_typed_as_another_is_one_finding() -> None:
    """One law's motor index typed as another's: AL302 names the shared index and the one left
    unused, and neither AL308 nor the servo names' check (AL304, by the shared motor's row)
    reports the same slip again."""
    for preset in PRESET_NAMES:
        columns = _table(preset)
        count = len(columns[0])
        for slipped in range(1, count):
            law = f'value="motor_mixing.commands[{slipped}]"'.encode()
            typo = _airframe(preset, columns).replace(law, b'value="motor_mixing.commands[0]"')
            found = [f for f in lint_bytes(typo, "t.xml").findings if f.code != "AL601"]
            assert [f.code for f in found] == ["AL302"], (preset, slipped, found)
            assert f"motor index {slipped} drives no servo" in found[0].message


def test_a_typo_that_leaves_an_axis_without_its_moment_is_an_error() -> None:
    """A ``+`` quad whose LEFT roll entry is typed with RIGHT's sign: two repairs fit (the file
    cannot tell which side is wrong), so AL202 names both, but either way the roll command now
    moves the two side motors together, as thrust and yaw do: the four columns are dependent,
    the vehicle cannot roll, and the finding is an error. A typo that keeps them independent
    (the pitch entry of a diagonal quad) stays as it was."""
    plus = [[0, -256, 0, 256], [256, 0, -256, 0], [-256, 256, -256, 256], [256, 256, 256, 256]]
    names = ["FRONT", "RIGHT", "BACK", "LEFT"]
    typo = _flipped(plus, 0, 3)
    found = lint_bytes(_wired(typo, names, [n.lower() + "_motor" for n in names]), "t.xml")
    (coupling,) = found.findings
    assert (coupling.code, coupling.severity.label) == ("AL202", "error")
    assert "linearly dependent" in coupling.message and "one of" in coupling.message
    diagonal = lint_bytes(_airframe("QUAD_X", _flipped(_table("QUAD_X"), 1, 0)), "t.xml")
    coupling = next(f for f in diagonal.findings if f.code == "AL202")
    assert "linearly dependent" not in coupling.message
