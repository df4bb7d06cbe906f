"""The SUPERVISION_ -> MOTOR_MIXING_ migration (AL109's unsafe fix), point by point, and its
reviewed run over the legacy airframes of the shared corpus (docs/migration-review.md)."""

from __future__ import annotations

import re
import sys
from collections import Counter
from pathlib import Path

if sys.version_info >= (3, 11):
    import tomllib
else:  # the tomli that the package requires there
    import tomli as tomllib
import pytest

from airlint.findings import Fix
from airlint.fixers.supervision import supervision_fix
from airlint.fixes.loop import FixOptions, FixOutcome, fix_bytes
from airlint.model.airframe import SUPERVISION_PREFIX, build
from airlint.model.mixing import mixing_tables
from airlint.rules.base import LintOptions
from airlint.rules.linting import lint_bytes
from airlint.source.scanner import Document
from tests.conftest import CORPUS, FIXTURES, ROOT, run_cli

OUTCOMES = ROOT / "tests" / "corpus" / "migration_outcomes.toml"
NAMED_CODE = re.compile(r"\[(AL\d{3})\]")
MOTORS = ("FRONT", "RIGHT", "BACK", "LEFT")


def migration(data: bytes, home: str | Path | None = None) -> Fix:
    """The AL109 fix of the file's SUPERVISION_ section."""
    document = Document(data)
    airframe = build(document)
    (table,) = [t for t in mixing_tables(airframe) if t.section.prefix == SUPERVISION_PREFIX]
    fix = supervision_fix(document, airframe, table, home)
    assert fix is not None
    return fix


def migrate(data: bytes) -> FixOutcome:
    options = LintOptions()
    options.enabled = {"AL109"}.__contains__
    return fix_bytes(data, "x.xml", FixOptions(options, unsafe=True))


def fixture(name: str) -> bytes:
    return (FIXTURES / f"migration_{name}.xml").read_bytes()


def section(message: str, part: str) -> str:
    """The ``did``, ``refused`` or ``left undone`` part of a migration message."""
    match = re.search(rf"(?:^|; ){part}: (.*?)(?=; (?:did|refused|left undone): |$)", message)
    return match.group(1) if match else ""


def assert_check_promise(data: bytes, fix: Fix, new: bytes) -> None:
    """check reports nothing after the migration that was not there before or is named."""
    before = Counter(f.code for f in lint_bytes(data, "x.xml", LintOptions()).findings)
    after = Counter(f.code for f in lint_bytes(new, "x.xml", LintOptions()).findings)
    named = set(NAMED_CODE.findall(fix.message))
    unexplained = {code for code in after - before if code not in named}
    assert not unexplained, (unexplained, fix.message)


# --- 1. drivers that mix on the ESC board ----------------------------------------------------------


def test_asctec_v1_is_refused_and_its_trims_are_attitude_trims() -> None:
    for name in ("asctec_v1", "asctec_v1_trims"):
        fix = migration(fixture(name))
        assert fix.edits == ()
        assert fix.message.startswith("no migration: ")
        assert "AscTec v1" in fix.message and "board, which mixes" in fix.message
        assert "trims on the attitude commands" in fix.message
        assert (
            "load the motor_mixing" not in fix.message
            and "motor_mixing.commands" not in fix.message
        )
        outcome = migrate(fixture(name))
        assert outcome.applied == [] and outcome.data == fixture(name)


def test_sim_targets_do_not_decide_the_driver() -> None:
    # the asctec_v1 fixture builds mkk for its sim target only: the flight driver decides
    assert "AscTec v1" in migration(fixture("asctec_v1")).message


# --- 2. values across units ------------------------------------------------------------------------


def test_limits_are_not_copied_across_units() -> None:
    data = fixture("units")
    outcome = migrate(data)
    (applied,) = outcome.applied
    message = applied.fix.message
    assert b'neutral="3"' not in outcome.data and b'max="200"' not in outcome.data
    assert "MIN_MOTOR 3 is not in µs, the unit of driver pwm_supervision" in section(
        message, "refused"
    )
    assert "[AL105]" in section(message, "left undone")
    assert_check_promise(data, applied.fix, outcome.data)


def test_pwm_servos_refuse_byte_limits_of_an_mkk_driver() -> None:
    data = fixture("units").replace(b'type="pwm_supervision"', b'type="mkk"')
    message = migration(data).message
    assert "servo FRONT has min 1000, not in 0..255 like driver mkk's MIN/MAX_MOTOR" in message


def test_non_zero_trims_are_scaled_into_pprz_units_with_the_factor() -> None:
    data = fixture("mkk_trims")
    outcome = migrate(data)
    (applied,) = outcome.applied
    did = section(applied.fix.message, "did")
    assert "TRIM_A 6 -> TRIM_ROLL 277 (driver units to pprz: x46.2 = 9600 / (MAX_MOTOR 210" in did
    assert "TRIM_E -3 -> TRIM_PITCH -138" in did
    assert b'<define name="TRIM_ROLL"   value="277"/>' in outcome.data
    assert_check_promise(data, applied.fix, outcome.data)


def test_a_trim_without_a_known_scale_becomes_a_comment() -> None:
    outcome = migrate(fixture("units"))
    assert (
        b'<!-- not migrated, set the TRIM_ROLL (pprz units) from <define name="TRIM_A" '
        b'value="40"/> -->'
    ) in outcome.data
    refused = section(outcome.applied[0].fix.message, "refused")
    assert "TRIM_A 40 became a comment" in refused and "the scale is unknown" in refused


# --- 3. defines with an old meaning ----------------------------------------------------------------


def test_front_rotor_cw_is_not_renamed() -> None:
    fix = migration(fixture("front_rotor_cw"))
    assert fix.edits == ()
    assert "FRONT_ROTOR_CW selected the hard-coded plus mixer of booz2_supervision.h" in fix.message
    assert b"MOTOR_MIXING_FRONT_ROTOR_CW" not in migrate(fixture("front_rotor_cw")).data


# --- 4. old drivers pre-scaled the commands --------------------------------------------------------


def test_pwm_supervision_gives_the_per_axis_gain_factor() -> None:
    data = re.sub(rb"    <define name=\"STOP_MOTOR\".*\n", b"", fixture("pwm_supervision"))
    message = migration(data).message
    undone = section(message, "left undone")
    assert "actuators_pwm_supervision.c doubled roll, pitch and yaw" in undone
    # 2 x 9600 / (1900 - 1100) for the attitude axes; 9600 x ((1900 - 1100) / 200) / 800
    assert "roll x24, pitch x24, yaw x24 and the thrust x48" in undone
    assert "if the file predates 2012-03-22" in undone  # a <subsystem> file does not show its date


def test_pwm_supervision_gains_say_what_no_factor_carries() -> None:
    data = re.sub(rb"    <define name=\"STOP_MOTOR\".*\n", b"", fixture("pwm_supervision"))
    uneven = data.replace(b"{  256,  256,  256,  256 }", b"{  256,  256,  230,  230 }")
    refused = migration(uneven)  # no one thrust command gives each motor its old idle
    assert refused.edits == () and "worst case: PWM channel" in refused.message
    data = data.replace(b"{  256,  256,  256,  256 }", b"{  230,  230,  230,  230 }")
    data = data.replace(
        b"  </servos>",
        b'    <servo name="TAIL" no="4" min="1000" neutral="1500" max="2000"/>\n  </servos>',
    ).replace(
        b"  <command_laws/>",
        b'  <command_laws>\n    <set servo="TAIL" value="@YAW"/>\n  </command_laws>',
    )
    undone = section(migration(data).message, "left undone")
    assert "from 2012-03-22 on, x1" in undone
    # 1100 x (230 - 256) / 256
    assert "idled off MIN_MOTOR by -111.7 µs where THRUST_COEF is 230" in undone
    assert "the surfaces (TAIL) are driven from the same commands" in undone
    assert "no single factor keeps both" in undone


def test_stop_motor_shows_the_code_of_2012_with_gains_x1() -> None:
    # only the supervision.c of the +-9600 commands read STOP_MOTOR
    message = migration(fixture("pwm_supervision")).message
    assert "the loop gains stay x1 on every axis" in section(message, "left undone")
    assert "for the code of 2012-03-22 to 2012-10-18" in section(message, "did")
    assert "doubled" not in message


def test_constant_laws_that_pwm_supervision_overwrote_are_wired() -> None:
    stubs = "".join(f'    <set servo="{n}" value="{i}"/>\n' for i, n in enumerate(MOTORS))
    data = fixture("pwm_supervision").replace(
        b"  <command_laws/>", f"  <command_laws>\n{stubs}  </command_laws>".encode()
    )
    outcome = migrate(data)
    (applied,) = outcome.applied
    assert "constant laws of the motor servos (FRONT 0, RIGHT 1, BACK 2, LEFT 3)" in (
        section(applied.fix.message, "did")
    )
    laws = outcome.data.split(b"<command_laws>")[1].split(b"</command_laws>")[0]
    assert laws.strip().splitlines()[0].strip().startswith(b'<call fun="motor_mixing_run(')
    for index, name in enumerate(MOTORS):
        law = f'<set servo="{name}" value="motor_mixing.commands[{index}]"/>'.encode()
        assert laws.count(law) == 1
    assert_check_promise(data, applied.fix, outcome.data)
    # an MKK driver wrote no PWM channel over the laws: they stay, and nothing is wired
    mkk = migration(data.replace(b'type="pwm_supervision"', b'type="mkk"')).message
    assert "the command laws already set FRONT, RIGHT, BACK, LEFT" in mkk


def test_a_booz2_makefile_airframe_is_from_before_the_pprz_range() -> None:
    message = migration(fixture("booz2_mkk")).message
    undone = section(message, "left undone")
    assert "as in every booz2 <makefile> airframe" in undone
    assert "roll x46.2, pitch x46.2, yaw x46.2" in undone  # 9600 / (210 - 2)
    assert 'rewrite it as <firmware name="rotorcraft">' in undone
    assert "driver mkk, from include $(CFG_BOOZ)/subsystems/booz2_actuators_mkk.makefile" in message


def test_a_commented_out_makefile_line_is_not_the_driver() -> None:
    assert "booz2_actuators_asctec" not in migration(fixture("booz2_mkk")).message


def test_a_makefile_with_the_v2_protocol_define_is_asctec_v2() -> None:
    data = fixture("booz2_mkk").replace(
        b"include $(CFG_BOOZ)/subsystems/booz2_actuators_mkk.makefile",
        b"ap.CFLAGS += -DACTUATORS_ASCTEC_V2_PROTOCOL\n"
        b"ap.srcs += $(SRC_FIRMWARE)/actuators/actuators_asctec.c",
    )
    message = migration(data).message
    assert "driver asctec_v2, from ap.CFLAGS += -DACTUATORS_ASCTEC_V2_PROTOCOL" in message


# --- 5. modules that read the old names ------------------------------------------------------------


def test_without_a_paparazzi_tree_the_modules_are_said_unsearched() -> None:
    message = migration(fixture("pwm_supervision")).message
    assert "were not searched: no Paparazzi tree given (--paparazzi-home)" in message


def test_modules_reading_the_old_names_are_listed(tmp_path: Path) -> None:
    assert "has no sw/airborne" in migration(fixture("pwm_supervision"), tmp_path).message
    (tmp_path / "conf" / "modules").mkdir(parents=True)
    (tmp_path / "conf" / "modules" / "gps_reader.xml").write_text(
        '<module name="gps_reader" dir="gps"><makefile><file name="gps_reader.c"/>'
        "</makefile></module>"
    )
    source = tmp_path / "sw" / "airborne" / "modules" / "gps"
    source.mkdir(parents=True)
    (source / "gps_reader.c").write_text(
        "int n = SUPERVISION_NB_MOTOR;\nint c = supervision.commands[0];\n"
    )
    message = migration(fixture("pwm_supervision"), tmp_path).message
    assert (
        "loaded modules read the old names and stop compiling: gps_reader (SUPERVISION_NB_MOTOR, "
        "supervision.commands in sw/airborne/modules/gps/gps_reader.c)"
    ) in message
    (source / "gps_reader.c").write_text("int n = MOTOR_MIXING_NB_MOTOR;\n")
    assert "no loaded module's C reads" in migration(fixture("pwm_supervision"), tmp_path).message


def test_modules_in_subfolders_are_searched_and_unread_ones_named(tmp_path: Path) -> None:
    data = fixture("pwm_supervision").replace(
        b'<module name="gps_reader"/>',
        b'<module name="gps_reader"/>\n    <load name="ATMOS/hoverPropsOff.xml"/>',
    )
    (tmp_path / "sw" / "airborne").mkdir(parents=True)
    message = migration(data, tmp_path).message  # no description of either module yet
    assert (
        "were searched in" in message
        and "but not all: gps_reader, ATMOS/hoverPropsOff.xml" in message
    )
    assert "no loaded module's C reads" not in message
    specs = tmp_path / "conf" / "modules"
    (specs / "ATMOS").mkdir(parents=True)
    (specs / "gps_reader.xml").write_text('<module name="gps_reader" dir="gps"/>')
    (specs / "ATMOS" / "hoverPropsOff.xml").write_text(
        '<module name="hoverPropsOff" dir="ATMOS"><makefile>'
        '<file name="hoverPropsOff.c"/></makefile></module>'
    )
    source = tmp_path / "sw" / "airborne" / "modules" / "ATMOS"
    source.mkdir(parents=True)
    (source / "hoverPropsOff.c").write_text("v = SUPERVISION_STOP_MOTOR;\n")
    message = migration(data, tmp_path).message
    assert (
        "loaded modules read the old names and stop compiling: ATMOS/hoverPropsOff "
        "(SUPERVISION_STOP_MOTOR in sw/airborne/modules/ATMOS/hoverPropsOff.c)"
    ) in message


# --- 6. which Paparazzi the result targets ---------------------------------------------------------


def test_a_subsystem_firmware_gets_the_call_of_its_era() -> None:
    outcome = migrate(fixture("pwm_supervision"))
    message = outcome.applied[0].fix.message
    assert message.startswith(
        "migrate SUPERVISION_ to MOTOR_MIXING_ for Paparazzi v5.0 (2013-06) to the 2017-02 "
        "autopilot refactor"
    )
    assert b'<call fun="motor_mixing_run(autopilot_motors_on,FALSE,values)"/>' in outcome.data
    assert "from 2017-02 on, the call's first argument is autopilot_get_motors_on()" in message
    assert 'replace <subsystem name="actuators" type="pwm_supervision"/> by type="pwm"' in message


def test_a_module_firmware_gets_todays_call() -> None:
    outcome = migrate((FIXTURES / "fix_legacy_servos.xml").read_bytes())
    message = outcome.applied[0].fix.message
    assert "for today's Paparazzi" in message and "2017-02" not in message
    assert b"motor_mixing_run(autopilot_get_motors_on(),FALSE,values)" in outcome.data
    assert "loop gains" not in message  # the firmware already ran motor_mixing


# --- 7. the fixer's own output -----------------------------------------------------------------------


def test_the_marker_comment_is_not_a_suppression() -> None:
    data = re.sub(
        rb"  <servos.*?</servos>\n", b"", fixture("pwm_supervision"), flags=re.S
    )  # no servos: STOP_MOTOR becomes a comment
    outcome = migrate(data)
    assert b"<!-- not migrated, set the motor servos' min from" in outcome.data
    after = lint_bytes(outcome.data, "x.xml", LintOptions())
    assert "AL900" not in {f.code for f in after.findings}


# --- 9. cosmetics ------------------------------------------------------------------------------------


def test_a_removed_define_takes_its_comment_and_renames_keep_the_column() -> None:
    outcome = migrate(fixture("pwm_supervision"))
    assert b"send 1 ms pulses" not in outcome.data  # the comment went with STOP_MOTOR
    assert b"\n  <define" not in outcome.data and b"  \n" not in outcome.data
    new = migrate(fixture("mkk_trims")).data.decode()
    columns = {line.index("value=") for line in new.splitlines() if "<define name=" in line}
    assert columns == {31}  # as before: TRIM_ROLL, TRIM_PITCH, TRIM_YAW took up the padding
    assert "<!-- idle -->" not in new


def test_every_fixture_keeps_the_check_promise() -> None:
    for path in sorted(FIXTURES.glob("migration_*.xml")):
        data = path.read_bytes()
        outcome = migrate(data)
        for applied in outcome.applied:
            assert_check_promise(data, applied.fix, outcome.data)


@pytest.mark.parametrize("diff", [True, False])
def test_fix_explains_each_migration_on_stderr(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], diff: bool
) -> None:
    path = tmp_path / "mkk.xml"
    path.write_bytes(fixture("booz2_mkk"))
    status, out, err = run_cli(
        capsys, "fix", "--unsafe-fixes", *(["--diff"] if diff else []), str(path)
    )
    assert ("+++ b/" in out) == diff and status == (1 if diff else 0)
    lines = err.splitlines()
    assert lines[0].startswith(f"airlint: migration: {path}:") and "AL109 migrate" in lines[0]
    parts = [line.split(":")[0].strip() for line in lines if line.startswith("  did")]
    assert parts == ["did"]
    explained = " ".join(line.strip() for line in lines)
    for told in ("left undone:", "roll x46.2", 'driver="Mkk"', "proven on 2000 seeded commands"):
        assert told in explained
    assert "[check does not report this]" in explained
    # --show-fixes lists it once, as before
    path.write_bytes(fixture("booz2_mkk"))
    err = run_cli(capsys, "fix", "--unsafe-fixes", "--show-fixes", "--diff", str(path))[2]
    assert "airlint: migration:" not in err and err.count("AL109 migrate") == 1


# --- the reviewed corpus run --------------------------------------------------------------------------


def _outcomes() -> list[dict[str, str]]:
    with OUTCOMES.open("rb") as stream:
        return list(tomllib.load(stream)["file"])


def _outcome_of(fix: Fix) -> str:
    if not fix.edits:
        return "refused"
    return "partial" if "the motor servos are unknown" in fix.message else "migrated"


def test_recorded_outcomes_are_complete_and_reviewed() -> None:
    recorded = _outcomes()
    assert len({entry["path"] for entry in recorded}) == len(recorded)
    for entry in recorded:
        assert entry["verdict"] in ("right", "refused rightly", "wrong"), entry
        assert entry["outcome"] in ("migrated", "partial", "refused"), entry
        assert (entry["outcome"] == "refused") == (entry["verdict"] == "refused rightly"), entry
    if CORPUS.is_dir():
        legacy = {
            str(path.relative_to(CORPUS))
            for path in CORPUS.rglob("*.xml")
            if b'prefix="SUPERVISION_"' in path.read_bytes()
        }
        assert legacy == {entry["path"] for entry in recorded}


@pytest.mark.parametrize("entry", _outcomes(), ids=lambda entry: entry["path"])
def test_corpus_migration_matches_its_review(entry: dict[str, str]) -> None:
    path = CORPUS / entry["path"]
    if not path.is_file():
        pytest.skip("the shared Paparazzi corpus is not present")
    data = path.read_bytes()
    fix = migration(data)
    assert _outcome_of(fix) == entry["outcome"], fix.message
    assert entry["expect"] in fix.message, fix.message
    assert entry["verdict"] != "wrong"
    if entry["outcome"] == "migrated":  # every migration offered passed the proof
        assert "proven on 2000 seeded commands, armed and disarmed" in fix.message
    if fix.edits:
        outcome = migrate(data)
        (applied,) = outcome.applied
        assert applied.fix == fix
        assert_check_promise(data, fix, outcome.data)


# --- the mixer loaded where the legacy driver was ---------------------------------------------------


def _codes(data: bytes, path: str = "x.xml") -> Counter[str]:
    return Counter(f.code for f in lint_bytes(data, path, LintOptions()).findings)


def test_the_mixer_is_loaded_next_to_the_driver_that_built_supervision() -> None:
    """v5's motor_mixing.makefile adds the mixer to the target it is loaded for, as the
    legacy driver's makefile added supervision.c: the migration loads it after the driver, in
    the driver's indentation, and the migrated file no longer fails AL301."""
    data = fixture("mkk_trims")
    outcome = migrate(data)
    (applied,) = outcome.applied
    assert section(applied.fix.message, "did").count('<subsystem name="motor_mixing"/>') == 1
    assert "load the mixer" not in applied.fix.message
    driver = b'    <subsystem name="actuators" type="mkk"/>\n'
    assert driver + b'    <subsystem name="motor_mixing"/>\n' in outcome.data
    assert outcome.data.count(b'name="motor_mixing"') == 1
    assert _codes(outcome.data)["AL301"] == 0
    unloaded = outcome.data.replace(b'    <subsystem name="motor_mixing"/>\n', b"")
    assert _codes(unloaded)["AL301"] == 1  # the test would see a mixer left unloaded


def test_each_target_that_built_supervision_gets_the_mixer() -> None:
    """An ap and a sim target that each load the MKK driver each built supervision.c: each
    gets the mixer, at the end of the driver's line when only a comment follows it there."""
    firmware = (
        b'  <firmware name="rotorcraft">\n'
        b'    <target name="ap" board="lisa_l_1.0">\n'
        b'      <subsystem name="actuators" type="mkk"/> <!-- ESCs on I2C -->\n'
        b"    </target>\n"
        b'    <target name="sim" board="pc">\n'
        b'      <subsystem name="actuators" type="mkk"/>\n'
        b"    </target>\n"
        b"  </firmware>\n"
    )
    data = re.sub(rb'  <firmware name="rotorcraft">.*</firmware>\n', firmware, fixture("mkk_trims"),
                  flags=re.DOTALL)  # fmt: skip
    outcome = migrate(data)
    (applied,) = outcome.applied
    assert "(2), where supervision.c was built" in applied.fix.message
    assert (
        b'type="mkk"/> <!-- ESCs on I2C -->\n      <subsystem name="motor_mixing"/>\n'
        in outcome.data
    )
    assert b'type="mkk"/>\n      <subsystem name="motor_mixing"/>\n    </target>' in outcome.data
    assert _codes(outcome.data)["AL301"] == 0


def test_a_sim_target_with_another_driver_that_built_supervision_gets_the_mixer() -> None:
    """An AscTec v2 airframe simulated with the MKK driver: both drivers built supervision.c,
    and the command laws now call the mixer in every target, so the sim target gets it too
    (without it, its build no longer links)."""
    firmware = (
        b'  <firmware name="rotorcraft">\n'
        b'    <target name="ap" board="lisa_l_1.1">\n'
        b'      <subsystem name="actuators" type="asctec_v2"/>\n'
        b"    </target>\n"
        b'    <target name="sim" board="pc">\n'
        b'      <subsystem name="actuators" type="mkk"/>\n'
        b"    </target>\n"
        b"  </firmware>\n"
    )
    data = re.sub(rb'  <firmware name="rotorcraft">.*</firmware>\n', firmware, fixture("mkk_trims"),
                  flags=re.DOTALL)  # fmt: skip
    outcome = migrate(data)
    (applied,) = outcome.applied
    assert "driver asctec_v2" in applied.fix.message
    assert (
        'after each <subsystem name="actuators" type="asctec_v2"/> or <subsystem '
        'name="actuators" type="mkk"/> (2), where supervision.c was built' in applied.fix.message
    )
    for driver in (b"asctec_v2", b"mkk"):
        loaded = b'type="' + driver + b'"/>\n      <subsystem name="motor_mixing"/>\n'
        assert loaded in outcome.data, driver


def _with_include(data: bytes) -> bytes:
    include = b'  <include href="conf/airframes/calib.xml"/>\n'
    return data.replace(b"  <servos", include + b"  <servos", 1)


def test_the_mixer_is_not_loaded_where_an_include_may_load_it(tmp_path: Path) -> None:
    """An include that cannot be read may load motor_mixing, and loading it twice builds it
    twice: the migration then leaves it to the user, and says check cannot see it. In a tree
    where the include is read, it is loaded when the include does not load it, and not where
    the include does."""
    data = _with_include(fixture("mkk_trims"))
    unknown = migration(data)
    assert (
        'load the mixer: <subsystem name="motor_mixing"/>, unless a file it includes loads it '
        "[check does not report this]" in section(unknown.message, "left undone")
    )
    assert all(b'motor_mixing"/>' not in edit.content for edit in unknown.edits)
    airframes = tmp_path / "conf" / "airframes"
    airframes.mkdir(parents=True)
    (airframes / "plane.xml").write_bytes(data)
    calib = b'<airframe>\n  <section name="IMU" prefix="IMU_"/>\n</airframe>\n'
    for loads, expected in ((False, 1), (True, 0)):
        firmware = b'  <firmware name="rotorcraft">\n    <subsystem name="motor_mixing"/>\n'
        text = calib.replace(b"</airframe>", firmware + b"  </firmware>\n</airframe>")
        (airframes / "calib.xml").write_bytes(text if loads else calib)
        found = lint_bytes(data, str(airframes / "plane.xml"), LintOptions()).findings
        (fix,) = [f.fix for f in found if f.code == "AL109" and f.fix is not None]
        inserted = [e for e in fix.edits if b'<subsystem name="motor_mixing"/>' in e.content]
        assert len(inserted) == expected, fix.message
        assert "load the mixer" not in fix.message
