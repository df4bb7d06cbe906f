"""A migrated airframe proves against the DTD of the Paparazzi version its migration targets.

The SUPERVISION_ migration (AL109's fix) writes for one of two eras: Paparazzi v5.0 to the
2017-02 refactor for a ``<subsystem>`` firmware, today's Paparazzi for a ``<module>`` one. Two
small DTDs in the shape of those eras are written here; each migrated file is proved against
the DTD of its era, beside it, with AL006 and, where OCaml is installed, with xml-light's own
prover (``tests/xmllight_prove.ml``, built by ``tests/test_xmllight_oracle.py``).
"""

from __future__ import annotations

import re
import subprocess
import sys
from pathlib import Path

if sys.version_info >= (3, 11):
    import tomllib
else:  # the tomli that the package requires there
    import tomli as tomllib
import pytest

from airlint.fixes.loop import FixOptions, fix_bytes
from airlint.rules.base import LintOptions
from airlint.rules.linting import lint_bytes
from tests.conftest import CORPUS, ROOT
from tests.test_xmllight_oracle import build

_COMMON = """<!ELEMENT include EMPTY>
<!ELEMENT servos (servo)*>
<!ELEMENT servo EMPTY>
<!ELEMENT commands (axis)*>
<!ELEMENT axis EMPTY>
<!ELEMENT rc_commands (set)*>
<!ELEMENT auto_rc_commands (set)*>
<!ELEMENT ap_only_commands (copy)*>
<!ELEMENT copy EMPTY>
<!ELEMENT command_laws (let|set|call|ratelimit)*>
<!ELEMENT let EMPTY>
<!ELEMENT set EMPTY>
<!ELEMENT call EMPTY>
<!ELEMENT ratelimit EMPTY>
<!ELEMENT configure EMPTY>
<!ATTLIST airframe name CDATA #IMPLIED>
<!ATTLIST include href CDATA #REQUIRED>
<!ATTLIST servos driver CDATA #IMPLIED>
<!ATTLIST servo name CDATA #REQUIRED no CDATA #REQUIRED min CDATA #REQUIRED neutral CDATA #REQUIRED max CDATA #REQUIRED>
<!ATTLIST axis name CDATA #REQUIRED failsafe_value CDATA #REQUIRED>
<!ATTLIST set value CDATA #REQUIRED command CDATA #IMPLIED servo CDATA #IMPLIED>
<!ATTLIST call fun CDATA #REQUIRED>
<!ATTLIST copy command CDATA #REQUIRED>
<!ATTLIST let var CDATA #REQUIRED value CDATA #REQUIRED>
<!ATTLIST ratelimit var CDATA #REQUIRED value CDATA #REQUIRED rate_min CDATA #REQUIRED rate_max CDATA #REQUIRED>
<!ATTLIST section name CDATA #IMPLIED prefix CDATA #IMPLIED>
<!ATTLIST define name CDATA #REQUIRED value CDATA #IMPLIED unit CDATA #IMPLIED code_unit CDATA #IMPLIED integer CDATA #IMPLIED>
<!ATTLIST configure name CDATA #REQUIRED value CDATA #REQUIRED>
<!ATTLIST firmware name CDATA #REQUIRED>
<!ATTLIST target name CDATA #REQUIRED board CDATA #REQUIRED processor CDATA #IMPLIED>
"""
V5_DTD = (
    """<!-- The shape of a Paparazzi v5 tree (2013-2017): subsystems, makefile sections, linear
     definitions, modules loaded with <load>, and command laws that may <call> a function. -->
<!ELEMENT airframe (include|servos|commands|rc_commands|auto_rc_commands|ap_only_commands|command_laws|section|makefile|modules|firmware|description)*>
<!ELEMENT section (define|linear)*>
<!ELEMENT define EMPTY>
<!ELEMENT linear EMPTY>
<!ELEMENT makefile (#PCDATA)>
<!ELEMENT modules (load)*>
<!ELEMENT load (configure|define)*>
<!ELEMENT firmware (target|subsystem|configure|define)*>
<!ELEMENT target (subsystem|configure|define)*>
<!ELEMENT subsystem (configure|define)*>
<!ELEMENT description (#PCDATA)>
<!ATTLIST linear name CDATA #REQUIRED arity CDATA #REQUIRED coeff1 CDATA #REQUIRED coeff2 CDATA #IMPLIED coeff3 CDATA #IMPLIED>
<!ATTLIST makefile target CDATA #IMPLIED location CDATA #IMPLIED>
<!ATTLIST modules main_freq CDATA #IMPLIED target CDATA #IMPLIED>
<!ATTLIST load name CDATA #REQUIRED target CDATA #IMPLIED>
<!ATTLIST subsystem name CDATA #REQUIRED type CDATA #IMPLIED>
"""
    + _COMMON
)
V6_DTD = (
    """<!-- The shape of a Paparazzi v6 tree: modules in the firmware, a description; no
     subsystem, makefile or linear. -->
<!ELEMENT airframe (include|servos|commands|rc_commands|auto_rc_commands|ap_only_commands|command_laws|section|modules|firmware|autopilot|description)*>
<!ELEMENT section (define|comment)*>
<!ELEMENT define EMPTY>
<!ELEMENT comment (#PCDATA)>
<!ELEMENT modules (module)*>
<!ELEMENT firmware (target|module|autopilot|configure|define|comment)*>
<!ELEMENT target (module|autopilot|configure|define|comment)*>
<!ELEMENT module (configure|define|comment)*>
<!ELEMENT autopilot EMPTY>
<!ELEMENT description (#PCDATA)>
<!ATTLIST autopilot name CDATA #REQUIRED freq CDATA #IMPLIED>
<!ATTLIST modules main_freq CDATA #IMPLIED target CDATA #IMPLIED>
<!ATTLIST module name CDATA #REQUIRED type CDATA #IMPLIED dir CDATA #IMPLIED>
"""
    + _COMMON
)
ERAS = {"v5": V5_DTD, "v6": V6_DTD}

_SECTION = """  <section name="SUPERVISION" prefix="SUPERVISION_">
    <define name="MIN_MOTOR" value="{min}"/>
    <define name="MAX_MOTOR" value="{max}"/>
    <define name="TRIM_A" value="0"/>
    <define name="TRIM_E" value="0"/>
    <define name="TRIM_R" value="0"/>
    <define name="NB_MOTOR" value="4"/>
    <define name="SCALE" value="256"/>
    <define name="ROLL_COEF"   value="{{    0, -256,    0,  256 }}"/>
    <define name="PITCH_COEF"  value="{{  256,    0, -256,    0 }}"/>
    <define name="YAW_COEF"    value="{{ -128,  128, -128,  128 }}"/>
    <define name="THRUST_COEF" value="{{  256,  256,  256,  256 }}"/>
  </section>
"""
_SERVOS = """  <servos driver="{driver}">
    <servo name="FRONT" no="0" min="{low}" neutral="{low}" max="{high}"/>
    <servo name="RIGHT" no="1" min="{low}" neutral="{low}" max="{high}"/>
    <servo name="BACK"  no="2" min="{low}" neutral="{low}" max="{high}"/>
    <servo name="LEFT"  no="3" min="{low}" neutral="{low}" max="{high}"/>
  </servos>
  <commands>
    <axis name="ROLL" failsafe_value="0"/>
    <axis name="PITCH" failsafe_value="0"/>
    <axis name="YAW" failsafe_value="0"/>
    <axis name="THRUST" failsafe_value="0"/>
  </commands>
  <command_laws/>
"""
DOCTYPE = '<?xml version="1.0"?>\n<!DOCTYPE airframe SYSTEM "airframe.dtd">\n'
FIXTURES = {
    # name: (era the migration targets, the legacy airframe)
    "pwm_supervision_v5": (
        "v5",
        DOCTYPE
        + '<airframe name="q">\n'
        + _SERVOS.format(driver="Pwm", low=1000, high=2000)
        + _SECTION.format(min=1100, max=1900)
        + """  <firmware name="rotorcraft">
    <target name="ap" board="lisa_m_1.0">
      <subsystem name="actuators" type="pwm_supervision"/>
    </target>
    <subsystem name="radio_control" type="ppm"/>
  </firmware>
  <makefile>
CFLAGS += -DUSE_GPS
  </makefile>
</airframe>
""",
    ),
    "mkk_v5": (
        "v5",
        DOCTYPE
        + '<airframe name="q">\n'
        + _SERVOS.format(driver="Mkk", low=0, high=255)
        + _SECTION.format(min=3, max=200)
        + """  <modules>
    <load name="gps_ubx_ucenter.xml"/>
  </modules>
  <firmware name="rotorcraft">
    <target name="ap" board="booz_1.0"/>
    <subsystem name="actuators" type="mkk"/>
  </firmware>
</airframe>
""",
    ),
    "module_firmware_v6": (
        "v6",
        DOCTYPE
        + '<airframe name="q">\n'
        + _SERVOS.format(driver="Pwm", low=1000, high=2000)
        + _SECTION.format(min=1100, max=1900)
        + """  <firmware name="rotorcraft">
    <target name="ap" board="lisa_m_2.0"/>
    <module name="motor_mixing"/>
    <module name="actuators" type="pwm"/>
  </firmware>
</airframe>
""",
    ),
}


def target_era(message: str) -> str:
    """The era the migration's message says it targets."""
    if "for today's Paparazzi" in message:
        return "v6"
    assert "for Paparazzi v5.0 (2013-06) to the 2017-02 autopilot refactor" in message, message
    return "v5"


def migrate(data: bytes) -> tuple[bytes, str]:
    """The migrated bytes and the era the migration targets."""
    options = LintOptions()
    options.enabled = {"AL109"}.__contains__
    outcome = fix_bytes(data, "x.xml", FixOptions(options, unsafe=True))
    assert outcome.error is None, outcome.error
    (applied,) = outcome.applied
    return outcome.data, target_era(applied.fix.message)


def rejections(path: Path) -> list[str]:
    """What AL006 rejects in the file at ``path``, as xml-light words it."""
    options = LintOptions()
    options.enabled = {"AL006"}.__contains__
    report = lint_bytes(path.read_bytes(), str(path), options)
    return [f.message.rsplit("; xml-light: ", 1)[-1] for f in report.findings if f.code == "AL006"]


def place(folder: Path, name: str, data: bytes, era: str) -> Path:
    folder.mkdir(parents=True, exist_ok=True)
    (folder / "airframe.dtd").write_text(ERAS[era])
    path = folder / name
    path.write_bytes(data)
    return path


@pytest.fixture(scope="module")
def prover(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return build(tmp_path_factory, "xmllight_prove")


def prove(prover: Path, paths: list[Path]) -> list[str]:
    result = subprocess.run([str(prover), *map(str, paths)], capture_output=True, check=True)
    return result.stdout.decode("utf-8", "replace").splitlines()


@pytest.mark.parametrize("name", sorted(FIXTURES))
def test_a_migrated_fixture_proves_against_its_target_era_s_dtd(name: str, tmp_path: Path) -> None:
    era, legacy = FIXTURES[name]
    data = legacy.encode()
    migrated, target = migrate(data)
    assert target == era
    before = place(tmp_path / "before", "a.xml", data, era)
    after = place(tmp_path / "after", "a.xml", migrated, era)
    assert rejections(before) == []  # the legacy file proves in its own era
    assert rejections(after) == []
    other = place(tmp_path / "other", "a.xml", migrated, "v6" if era == "v5" else "v5")
    assert rejections(other) != []  # the eras differ where the migration's output lies


@pytest.mark.parametrize("name", sorted(FIXTURES))
def test_xml_light_proves_the_migrated_fixture_too(name: str, tmp_path: Path, prover: Path) -> None:
    era, legacy = FIXTURES[name]
    migrated, _ = migrate(legacy.encode())
    after = place(tmp_path / "after", "a.xml", migrated, era)
    other = place(tmp_path / "other", "a.xml", migrated, "v6" if era == "v5" else "v5")
    ok, rejected = prove(prover, [after, other])
    assert ok == "OK"
    assert rejected.startswith("REJECT\tprove\t")


# -- The legacy airframes of the corpus ------------------------------------------------------

_DOCTYPE_RE = re.compile(rb"<!DOCTYPE[^>]*>[ \t]*\r?\n?")
_XML_DECL_RE = re.compile(rb"<\?xml[^>]*\?>[ \t]*\r?\n?")


def with_doctype(data: bytes) -> bytes:
    """``data`` naming ``airframe.dtd`` beside it (its own DOCTYPE, if any, replaced), so that
    xml-light proves it: the same change to the file before and after the migration."""
    data = _DOCTYPE_RE.sub(b"", data, count=1)
    declaration = _XML_DECL_RE.match(data)
    at = declaration.end() if declaration else 0
    return data[:at] + b'<!DOCTYPE airframe SYSTEM "airframe.dtd">\n' + data[at:]


def legacy_corpus_files() -> list[str]:
    with (ROOT / "tests" / "corpus" / "migration_outcomes.toml").open("rb") as stream:
        entries = tomllib.load(stream)["file"]
    return [entry["path"] for entry in entries if entry["outcome"] != "refused"]


def corpus_pairs(tmp_path: Path) -> list[tuple[str, str, Path, Path]]:
    """Each migrated legacy corpus airframe: its name, its target era, and its copies before
    and after the migration beside that era's DTD."""
    if not CORPUS.is_dir():
        pytest.skip("the shared Paparazzi corpus is not present")
    pairs = []
    for index, name in enumerate(legacy_corpus_files()):
        data = with_doctype((CORPUS / name).read_bytes())
        migrated, era = migrate(data)
        before = place(tmp_path / str(index) / "before", "a.xml", data, era)
        after = place(tmp_path / str(index) / "after", "a.xml", migrated, era)
        pairs.append((name, era, before, after))
    assert len(pairs) > 50
    return pairs


@pytest.mark.slow  # whole-corpus or heavy: the full suite and CI run it
def test_corpus_migrations_bring_no_rejection_of_their_target_era(tmp_path: Path) -> None:
    """Legacy corpus airframes, copied beside the DTD of the era their migration targets: the
    migration adds nothing that DTD rejects (most corpus files already use elements that
    era's DTD rejects, and those stay)."""
    brought = []
    for name, era, before, after in corpus_pairs(tmp_path):
        new = sorted(set(rejections(after)) - set(rejections(before)))
        if new:
            brought.append((name, era, new))
    assert brought == []


@pytest.mark.slow
def test_xml_light_proves_every_corpus_migration_it_proved_before(
    tmp_path: Path, prover: Path
) -> None:
    pairs = corpus_pairs(tmp_path)
    answers = prove(prover, [path for _, _, before, after in pairs for path in (before, after)])
    proved = [index for index in range(len(pairs)) if answers[2 * index] == "OK"]
    worse = [(pairs[i][0], answers[2 * i + 1]) for i in proved if answers[2 * i + 1] != "OK"]
    assert worse == []
