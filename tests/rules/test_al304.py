"""AL304 servo-name-contradicts-table."""

from __future__ import annotations

from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from airlint.findings import Severity
from airlint.fixes.loop import FixOptions, FixOutcome, fix_bytes
from airlint.math.geometry import PRESETS
from airlint.math.layout import CCW, CW, Geometry, Rotor
from airlint.rules.base import LintOptions
from airlint.rules.linting import lint_bytes
from tests.conftest import FIXTURES
from tests.rules.crosscheck import apply, codes_and_lines, line_of, lint


@pytest.mark.parametrize("preset", sorted(PRESETS))
def test_presets_in_canonical_order_check_clean(preset: str) -> None:
    path = FIXTURES / f"wiring_preset_{preset.lower()}.xml"
    report = lint_bytes(path.read_bytes(), str(path), LintOptions())
    assert [f for f in report.findings if f.severity >= Severity.WARNING] == []


def test_servo_name_contradicts_preset() -> None:
    name = "wiring_servo_name_contradicts.xml"
    found = lint(name)
    # One cause, one finding: the two servos that each fit the other's motor are a swap.
    assert codes_and_lines(found) == [("AL304", line_of(name, '<set servo="FRONT_LEFT"'))]
    assert found[0].message.startswith(
        "servos FRONT_LEFT and FRONT_RIGHT look swapped: FRONT_LEFT is front-left by its name "
        "but gets motor 1, which QUAD_X (MOTOR_FRONT_RIGHT) places front-right, and "
        "FRONT_RIGHT gets motor 0, placed front-left"
    )


def test_servo_name_contradicts_explicit_table() -> None:
    name = "wiring_table_names.xml"
    found = lint(name)
    # The whole roll column against every name: one cause, one finding.
    assert codes_and_lines(found) == [("AL304", line_of(name, '<set servo="nw_motor"'))]
    assert found[0].message.startswith(
        "the ROLL_COEF signs are opposite to the names of all 4 motor servos"
    )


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
    assert len(lint(name)) == 1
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


def test_a_swap_on_a_plus_frame_is_told_by_the_zero_coefficients() -> None:
    # PITCH_COEF[1] = 0 with full roll: motor 1 is on the roll axis, not at the back.
    name = "AL304_plus_frame_swap_fail.xml"
    found = lint(name)
    assert codes_and_lines(found) == [("AL304", line_of(name, '<set servo="BACK"'))]
    message = found[0].message
    assert message.startswith("servos BACK and RIGHT look swapped: BACK is back by its name")
    assert "the table is in channel order (SUPERVISION layout)" in message
    assert "NPS ACTUATOR_NAMES follow the same wiring" in message  # one cause, one finding
    assert found[0].fix is not None and found[0].fix.applicability == "unsafe"
    fixed = apply((FIXTURES / name).read_bytes(), found[0])
    assert b'<set servo="BACK" value="motor_mixing.commands[2]"/>' in fixed
    assert b'<set servo="RIGHT" value="motor_mixing.commands[1]"/>' in fixed
    # The NPS names were listed in the servos' order: the same fix moves them with the servos.
    assert b'value="front_motor, right_motor, back_motor, left_motor"' in fixed
    after = lint_bytes(fixed, name).findings
    assert not [f for f in after if f.code in ("AL304", "AL501")]
    assert lint("AL304_plus_frame_pass.xml") == []


def test_a_cycle_of_three_servos_is_one_finding() -> None:
    name = "AL304_plus_frame_cycle_fail.xml"
    found = lint(name)
    assert codes_and_lines(found) == [("AL304", line_of(name, '<set servo="BACK"'))]
    assert found[0].message.startswith("servos BACK, RIGHT and LEFT are wired round a cycle")


@pytest.mark.parametrize(
    ("name", "start"),
    [
        (
            "AL304_rotated_names_fail.xml",
            "the names of all 4 motor servos are in a frame rotated 180°",
        ),
        ("AL304_tailsitter_top_bottom_fail.xml", "the names of all 4 motor servos use TOP/BOTTOM"),
        ("AL304_mkk_label_fail.xml", "servos FRONT_LEFT and BACK_RIGHT look swapped"),
    ],
)
def test_names_in_another_frame_or_only_labels_are_one_information(name: str, start: str) -> None:
    found = lint(name)
    assert [(f.code, f.severity) for f in found] == [("AL304", Severity.INFO)]
    assert found[0].message.startswith(start)


def test_mkk_label_note() -> None:
    assert "ACTUATORS_MKK_ADDR[no]" in lint("AL304_mkk_label_fail.xml")[0].message


def test_a_flipped_roll_column_against_every_name_is_one_finding() -> None:
    name = "AL304_roll_column_flipped_fail.xml"
    found = lint(name)
    assert codes_and_lines(found) == [("AL304", line_of(name, '<set servo="FRONT_LEFT"'))]
    assert found[0].severity == Severity.WARNING
    assert found[0].message.startswith("the ROLL_COEF signs are opposite to the names of all 4")


def test_asctec_slot_names_on_an_x_frame_are_not_positions() -> None:
    assert lint("AL304_asctec_slots_pass.xml") == []
    # The same sets with the Pwm driver: the names are positions, and contradict the table.
    data = (FIXTURES / "AL304_asctec_slots_pass.xml").read_bytes().replace(b"Asctec_v2", b"Pwm")
    assert {f.code for f in lint_bytes(data, "pwm.xml").findings if f.code == "AL304"} == {"AL304"}


def test_diagonal_names_on_a_plus_frame_are_not_judged_by_the_zeros() -> None:
    # A frame flown 45 degrees rotated: NE, SE, SW, NW on a + table (front, right, back, left).
    data = (FIXTURES / "AL304_plus_frame_pass.xml").read_bytes()
    for old, new in ((b'"FRONT"', b'"NE"'), (b'"RIGHT"', b'"SE"'), (b'"BACK"', b'"SW"')):
        data = data.replace(old, new)
    data = data.replace(b'"LEFT"', b'"NW"')
    assert not [f for f in lint_bytes(data, "origami.xml").findings if f.code == "AL304"]


def test_a_coaxial_x8_in_order_passes() -> None:
    # FL_TOP/FL_BOTTOM are one position; their opposite spins are by design.
    assert lint("AL304_coaxial_x8_pass.xml") == []


def test_a_swap_of_two_upper_rotors_of_an_x8() -> None:
    name = "AL304_coaxial_x8_swap_fail.xml"
    found = lint(name)
    assert codes_and_lines(found) == [("AL304", line_of(name, '<set servo="FL_TOP"'))]
    assert "servos FL_TOP and BR_TOP look swapped" in found[0].message


def test_a_coaxial_pair_fed_upside_down_is_one_finding() -> None:
    name = "AL304_coaxial_x8_levels_fail.xml"
    found = lint(name)
    assert codes_and_lines(found) == [("AL304", line_of(name, '<set servo="FL_TOP"'))]
    message = found[0].message
    assert "coaxial pairs FL_TOP/FL_BOTTOM (front-left) and BR_TOP/BR_BOTTOM" in message
    assert "upper and lower rotor of one of these pairs look exchanged" in message
    assert "NPS ACTUATOR_NAMES follow the same wiring" not in message  # nwl is the lower one


# --- the swap fix and the NPS ACTUATOR_NAMES ----------------------------------------------------


def _fixed(data: bytes, path: str = "x.xml") -> FixOutcome:
    return fix_bytes(data, path, FixOptions(LintOptions(), unsafe=True))


def _names(data: bytes) -> bytes:
    """The ACTUATOR_NAMES element's line."""
    (line,) = [line for line in data.splitlines() if b'"ACTUATOR_NAMES"' in line]
    return line


def _codes(data: bytes, *codes: str) -> list[str]:
    return [f.code for f in lint_bytes(data, "x.xml").findings if f.code in codes]


@pytest.mark.parametrize(
    "name", ["AL304_plus_frame_swap_fail.xml", "AL304_nps_quoted_swap_fail.xml"]
)
def test_the_swap_fix_reorders_names_listed_in_the_servos_order(name: str) -> None:
    """Fixture pairs: the fix gives the reviewed result byte for byte (quotes and spacing kept),
    touching only the two indices and the two names, and a second run changes nothing."""
    data = (FIXTURES / name).read_bytes()
    outcome = _fixed(data)
    assert outcome.refused == [] and [a.codes for a in outcome.applied] == ["AL304"]
    assert outcome.data == (FIXTURES / "fixed" / name).read_bytes()
    assert "and NPS ACTUATOR_NAMES[" in outcome.applied[0].fix.message
    assert len(outcome.changes) == 4  # two indices, two names
    names = _names(data)
    line_start = data.index(names)
    name_edits = [c for c in outcome.changes if line_start <= c.start < line_start + len(names)]
    assert len(name_edits) == 2
    assert sorted(c.content for c in name_edits) == sorted(
        data[c.start : c.end] for c in name_edits
    )  # the names exchange places; no other byte of the list moves
    assert _codes(data, "AL501") == [] and _codes(outcome.data, "AL304", "AL501") == []
    assert _fixed(outcome.data).data == outcome.data


def _plus(names: bytes, extra: bytes = b"") -> bytes:
    data = (FIXTURES / "AL304_plus_frame_swap_fail.xml").read_bytes()
    old = b'value="front_motor, back_motor, right_motor, left_motor" type="string[]"/>'
    assert old in data
    return data.replace(old, b'value="' + names + b'" type="string[]"/>' + extra)


@pytest.mark.parametrize(
    "data",
    [
        pytest.param(
            (FIXTURES / "AL304_nps_thrusts_swap_fail.xml").read_bytes(), id="gazebo-thrusts"
        ),
        pytest.param(_plus(b"front_motor, back_motor, right_motor, sw_motor"), id="name-apart"),
        pytest.param(
            _plus(
                b"front_motor, back_motor, right_motor, left_motor",
                b'\n    <define name="ACTUATOR_NAMES" value="front_motor, back_motor, right_motor, '
                b'left_motor" type="string[]"/>',
            ),
            id="two-lists",
        ),
    ],
)
def test_names_not_provably_in_the_servos_order_stay_and_the_swap_is_refused(
    data: bytes,
) -> None:
    (finding,) = [f for f in lint_bytes(data, "x.xml").findings if f.code == "AL304"]
    assert finding.fix is not None and "ACTUATOR_NAMES" not in finding.fix.message
    outcome = _fixed(data)
    assert outcome.data == data and outcome.applied == []
    (refused,) = outcome.refused
    assert refused.reason.startswith("it would bring AL501")


def test_names_already_out_of_order_are_left_and_keep_their_finding() -> None:
    # left_motor and front_motor were wrong before the swap; the swap changes nothing NPS reads.
    data = _plus(b"left_motor, back_motor, right_motor, front_motor")
    assert _codes(data, "AL501") == ["AL501"]
    outcome = _fixed(data)
    assert [a.codes for a in outcome.applied] == ["AL304"]
    assert _names(outcome.data) == _names(data)
    assert _codes(outcome.data, "AL304", "AL501") == ["AL501"]


def test_names_that_already_follow_the_table_need_no_change() -> None:
    data = _plus(b"front_motor, right_motor, back_motor, left_motor")
    outcome = _fixed(data)
    assert [a.codes for a in outcome.applied] == ["AL304"]
    assert "ACTUATOR_NAMES" not in outcome.applied[0].fix.message
    assert _names(outcome.data) == _names(data)
    assert _codes(outcome.data, "AL304", "AL501") == []


def test_names_of_actuators_pprz_are_not_moved_by_the_swap() -> None:
    data = _plus(
        b"front_motor, back_motor, right_motor, left_motor",
        b'\n    <define name="NO_MOTOR_MIXING" value="TRUE"/>',
    )
    outcome = _fixed(data)
    assert [a.codes for a in outcome.applied] == ["AL304"]
    assert _names(outcome.data) == _names(data)


def test_names_from_an_included_file_withhold_the_fix(tmp_path: Path) -> None:
    folder = tmp_path / "conf" / "airframes"
    folder.mkdir(parents=True)
    data = (FIXTURES / "AL304_plus_frame_swap_fail.xml").read_bytes()
    start = data.index(b'  <section name="SIMULATOR"')
    end = data.index(b"</section>", start) + len(b"</section>")
    (folder / "sim.xml").write_bytes(b"<airframe>\n" + data[start:end] + b"\n</airframe>\n")
    path = folder / "quad.xml"
    path.write_bytes(data[:start] + b'  <include href="conf/airframes/sim.xml"/>' + data[end:])
    (finding,) = [f for f in lint_bytes(path.read_bytes(), str(path)).findings if f.code == "AL304"]
    assert finding.fix is None
    assert finding.message.endswith(
        "; no fix: an included file defines NPS ACTUATOR_NAMES, which a fix of this file cannot "
        "reorder with the servos"
    )


_ROTORS = {  # servo name: (NPS name, ROLL_COEF, PITCH_COEF, YAW_COEF); opposite rotors spin alike
    "+": {
        "FRONT": ("front_motor", 0, 256, -256),
        "RIGHT": ("right_motor", -256, 0, 256),
        "BACK": ("back_motor", 0, -256, -256),
        "LEFT": ("left_motor", 256, 0, 256),
    },
    "x": {
        "FRONT_LEFT": ("nw_motor", 256, 256, -256),
        "FRONT_RIGHT": ("ne_motor", -256, 256, 256),
        "BACK_RIGHT": ("se_motor", -256, -256, -256),
        "BACK_LEFT": ("sw_motor", 256, -256, 256),
    },
}


def _names_value(names: list[str], separators: list[str], quoted: bool) -> str:
    if quoted:
        names = [f"&quot;{name}&quot;" for name in names]
    text = names[0] + "".join(sep + name for sep, name in zip(separators, names[1:]))
    return "{" + text + "}" if quoted else text


@settings(max_examples=40, deadline=None)
@given(
    frame=st.sampled_from(sorted(_ROTORS)),
    order=st.permutations(range(4)),
    pair=st.lists(st.integers(0, 3), min_size=2, max_size=2, unique=True),
    separators=st.lists(st.sampled_from([",", ", ", " , ", ",  "]), min_size=3, max_size=3),
    quoted=st.booleans(),
)
def test_a_swap_in_any_channel_order_moves_the_names_with_the_servos(
    frame: str, order: list[int], pair: list[int], separators: list[str], quoted: bool
) -> None:
    """A quad whose table is in channel order (row c is the rotor of the servo with no=c), in a
    random order, with two servos' indices exchanged and the NPS names written in the order the
    laws drive the servos: the fix leaves the servos and the names both on the table's rows."""
    rotors = list(_ROTORS[frame].items())
    at = [rotors[k] for k in order]  # channel c: (servo name, its row)
    i, j = pair
    driven = list(range(4))  # driven[k]: the channel whose servo gets motor_mixing.commands[k]
    driven[i], driven[j] = j, i
    servos = "".join(
        f'    <servo name="{servo}" no="{c}" min="1000" neutral="1100" max="1900"/>\n'
        for c, (servo, _) in enumerate(at)
    )
    laws = "".join(
        f'    <set servo="{at[driven[k]][0]}" value="motor_mixing.commands[{k}]"/>\n'
        for k in range(4)
    )
    rows = {
        name: "{ " + ", ".join(str(row[column]) for _, row in at) + " }"
        for column, name in ((1, "ROLL_COEF"), (2, "PITCH_COEF"), (3, "YAW_COEF"))
    }
    as_wired = _names_value([at[driven[k]][1][0] for k in range(4)], separators, quoted)
    kind = "" if quoted else ' type="string[]"'
    data = (
        '<airframe name="q">\n  <firmware name="rotorcraft">\n    <target name="nps" board="pc"/>\n'
        '    <module name="motor_mixing"/>\n  </firmware>\n  <servos driver="Pwm">\n'
        f"{servos}  </servos>\n"
        '  <section name="MIXING" prefix="MOTOR_MIXING_">\n'
        '    <define name="NB_MOTOR" value="4"/>\n    <define name="SCALE" value="256"/>\n'
        + "".join(f'    <define name="{n}" value="{v}"/>\n' for n, v in rows.items())
        + '    <define name="THRUST_COEF" value="{ 256, 256, 256, 256 }"/>\n  </section>\n'
        "  <command_laws>\n"
        '    <call fun="motor_mixing_run(autopilot_get_motors_on(),FALSE,values)"/>\n'
        f"{laws}  </command_laws>\n"
        '  <section name="SIMULATOR" prefix="NPS_">\n'
        f'    <define name="ACTUATOR_NAMES" value="{as_wired}"{kind}/>\n  </section>\n'
        "</airframe>\n"
    ).encode()
    outcome = _fixed(data)
    assert [a.codes for a in outcome.applied] == ["AL304"] and outcome.refused == []
    by_table = _names_value([servo_row[1][0] for servo_row in at], separators, quoted)
    assert f'value="{by_table}"'.encode() in outcome.data
    assert all(
        f'<set servo="{at[k][0]}" value="motor_mixing.commands[{k}]"/>'.encode() in outcome.data
        for k in range(4)
    )
    assert _codes(outcome.data, "AL304", "AL501") == []
