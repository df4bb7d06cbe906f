"""The SUPERVISION_ -> MOTOR_MIXING_ migration (AL109).

What the legacy code did, read in the Paparazzi sources of each era (docs/migration-review.md):

- ``supervision.c`` (``booz_supervision.c`` in the booz2 tree) ran the table only where the
  actuators driver built it: MKK, AscTec v2 (``ACTUATORS_ASCTEC_V2_PROTOCOL``) and
  ``pwm_supervision``. AscTec v1 (``actuators_asctec.c`` without that define) sends the attitude
  commands to the AscTec board, which mixes; there ``SUPERVISION_TRIM_*`` were trims on the
  attitude commands and the table was never read.
- ``supervision.commands[i] = (coef * command + trim) / SCALE`` was bounded to
  ``MIN_MOTOR..MAX_MOTOR`` and written straight to the driver: the limits and the trims are in
  driver units (µs for PWM, 0..255 for MKK and AscTec). ``motor_mixing`` writes 0..9600 and the
  ``<set>`` laws map that onto the servo's neutral..max.
- ``actuators_pwm_supervision.c`` multiplied roll, pitch and yaw by 2 and mapped the thrust as
  ``thrust * ((MAX_MOTOR - MIN_MOTOR) / 200) + MIN_MOTOR`` before mixing.
- ``FRONT_ROTOR_CW`` chose the hard-coded plus mixer of ``booz2_supervision.h`` (2008-2009).

The result targets the first Paparazzi releases with MOTOR_MIXING_: v5.0 (2013-06) until the
autopilot refactor of 2017-02, the releases that still build ``<subsystem>`` firmware. The call
written is the one of that era, ``motor_mixing_run(autopilot_motors_on,FALSE,values)``.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from dataclasses import dataclass
from pathlib import Path

from airlint.analysis.legacy_proof import (
    TOLERANCE,
    Target,
    describe,
    legacy_path,
    target_path,
)
from airlint.analysis.legacy_proof import prove as prove_paths
from airlint.findings import Edit, Fix
from airlint.fixers.presets import preset_table
from airlint.fixers.style import (
    append_children,
    child_indent,
    encode_lines,
    factor_text,
    integer_table,
    remove_define,
    rename_name,
    style_of,
)
from airlint.model.airframe import (
    MIXING_PREFIX,
    SUPERVISION_PREFIX,
    Airframe,
    Define,
    Law,
    Servo,
    build,
)
from airlint.model.mixing import PRESET_NAMES, RUN_CALL, MixingTable
from airlint.model.positions import from_signs, name_position
from airlint.model.wiring import legacy_servo_index
from airlint.source.edits import line_ending, line_indent, replace_value
from airlint.source.scanner import Document, Element

TRIMS = {"TRIM_A": "TRIM_ROLL", "TRIM_E": "TRIM_PITCH", "TRIM_R": "TRIM_YAW"}
MOVED = (("MIN_MOTOR", "neutral"), ("MAX_MOTOR", "max"), ("STOP_MOTOR", "min"))
DRIVER_UNIT_DEFINES = ("MIN_MOTOR_STARTUP", "MAX_NEGATIVE_MOTOR_STEP", "MAX_POSITIVE_MOTOR_STEP")

TARGET = (
    "Paparazzi v5.0 (2013-06) to the 2017-02 autopilot refactor, the releases with MOTOR_MIXING_ "
    "that still build <subsystem> firmware"
)
ERA_CALL = "motor_mixing_run(autopilot_motors_on,FALSE,values)"
"""The call of the target era; from 2017-02 on the first argument is autopilot_get_motors_on()."""
TARGET_NOW = "today's Paparazzi (the firmware already loads motor_mixing as a <module>)"
MIXER_ERA = "motor_mixing firmware"

SUPERVISION_DRIVERS = ("pwm_supervision", "mkk", "asctec_v2")
"""Drivers whose build ran supervision.c over the table."""
DRIVER_UNITS = {"pwm_supervision": "µs", "pwm": "µs", "mkk": "0..255", "asctec_v2": "0..255"}
MIXER_DRIVERS = ("pwm", "mkk", "asctec_v2")
"""Servo drivers of a firmware that already runs motor_mixing."""
SERVO_DRIVERS = {"mkk": "Mkk", "asctec_v2": "Asctec_v2"}
"""The ``<servos driver>`` that v5 gives each I2C ESC driver (``Actuator<driver>Set``)."""
V5_ACTUATORS = {
    "mkk": '<subsystem name="actuators" type="mkk"/>',
    "asctec_v2": '<subsystem name="actuators" type="asctec_v2"/>',
}
PROOF_COUNT = 2000
ERA_TEXT = {"2010": "before 2012-03-22", "2012": "of 2012-03-22 to 2012-10-18"}
OTHER_DRIVERS = {
    "skiron": "actuators_skiron.c runs supervision.c but sends output i to byte "
    "ACTUATORS_SKIRON_IDX[i] of one I2C frame; no servo driver is known that keeps that mapping "
    "under motor_mixing, so which servo each motor becomes cannot be proven",
    "heli": "actuators_heli.c sets the actuators from the command laws (SetActuatorsFromCommands) "
    "and never runs supervision.c: the table was not read",
}
"""Drivers whose sources were read and that the migration cannot carry over."""
_NOT_FLIGHT_TARGETS = ("sim", "nps", "hitl", "jsbsim")

_LEGACY_REF_RE = re.compile(rb"\bsupervision(?=\s*\.\s*commands\b|_run\b)")
_MIXER_REF_RE = re.compile(rb"\b(?:supervision|motor_mixing)(?:_run\b|\s*\.\s*commands\b)")
_SUPERVISION_NAME_RE = re.compile(rb"\bSUPERVISION_([A-Za-z0-9_]+)")
_COMMANDS_RE = re.compile(rb"\b(?:supervision|motor_mixing)\s*\.\s*commands\s*\[\s*([^\]]*?)\s*\]")
_NUMBER_RE = re.compile(r"-?\d+(\.\d*)?")
_MAKEFILE_DRIVERS = (  # the first that matches a line wins: v2 before v1
    (re.compile(rb"actuators_pwm_supervision"), "pwm_supervision"),
    (re.compile(rb"actuators_asctec_v2|ACTUATORS_ASCTEC_V2_PROTOCOL"), "asctec_v2"),
    (re.compile(rb"actuators_mkk"), "mkk"),
    (re.compile(rb"actuators_asctec"), "asctec"),
    (re.compile(rb"actuators_buss"), "buss"),
)
_C_NAMES_RE = re.compile(rb"\bSUPERVISION_[A-Z][A-Z0-9_]*|\bsupervision(?:\s*\.\s*\w+|_run\w*)")

UNREPORTED = "[check does not report this]"
_MODULE_NAME_RE = re.compile(r"[A-Za-z0-9_]+(?:/[A-Za-z0-9_]+)*")


@dataclass(frozen=True)
class Driver:
    """The actuators driver of the flight target, and the text that shows it."""

    name: str
    evidence: str
    era: str  # "booz2 <makefile> (2008-2010)" or "<firmware> with <subsystem> (2010-2012)"


def legacy_drivers(document: Document, airframe: Airframe) -> list[Driver]:
    """The actuators drivers the flight targets build (sim/nps targets are left out)."""
    found: dict[str, Driver] = {}
    for element in airframe.firmware_elements:
        for item in _flight_items(element):
            if item.name in ("subsystem", "module") and item.get("name") == "actuators":
                kind = (item.get("type") or "").strip()
                evidence = f'<{item.name} name="actuators" type="{kind}"/>'
                found.setdefault(kind, Driver(kind, evidence, "<firmware> with <subsystem>"))
    root = document.root
    raw: dict[str, Driver] = {}
    for element in root.iter("makefile") if root is not None else ():
        for name, evidence in _makefile_drivers(document, element):
            raw.setdefault(name, Driver(name, evidence, "booz2 <makefile>"))
    if "asctec_v2" in raw:  # -DACTUATORS_ASCTEC_V2_PROTOCOL next to actuators_asctec.c
        raw.pop("asctec", None)
    for name, driver in raw.items():
        found.setdefault(name, driver)
    return list(found.values())


def _flight_items(element: Element) -> Iterator[Element]:
    for child in element.children:
        if child.name == "target" and (child.get("name") or "").strip() in _NOT_FLIGHT_TARGETS:
            continue
        yield child
        yield from _flight_items(child)


def _makefile_drivers(document: Document, element: Element) -> Iterator[tuple[str, str]]:
    if element.close is None:
        return
    for raw in document.data[element.end : element.close[0]].splitlines():
        line = raw.strip()
        if line.startswith(b"#") or not (line.startswith(b"include") or line.startswith(b"ap.")):
            continue
        for pattern, name in _MAKEFILE_DRIVERS:
            if pattern.search(line):
                yield name, line.decode("ascii", "replace")
                break


class _Refused(Exception):
    """The whole migration is refused; the text says why."""


class _Migration:
    """Collects the edits, the steps done, refused and left undone of one section's migration."""

    def __init__(
        self, document: Document, airframe: Airframe, table: MixingTable, home: Path | None
    ) -> None:
        self.document = document
        self.airframe = airframe
        self.table = table
        self.section = table.section
        self.home = home
        self.edits: list[Edit] = []
        self.done: list[str] = []
        self.refused: list[str] = []
        self.undone: list[str] = []
        self.gone: set[int] = set()  # starts of the defines removed or commented out
        self.limits: tuple[float, float] | None = None  # MIN_MOTOR, MAX_MOTOR once moved
        self.driver = Driver("", "", "")
        self.modern = False  # the firmware already loads motor_mixing as a <module>
        self.eras: tuple[str, ...] = ("2010", "2012")  # the supervision.c the build may have run
        self.call = ERA_CALL
        self.motors: list[Servo] = []
        self.stubs: list[Law] = []  # constant laws of motor servos that the old driver overwrote

    def run(self) -> Fix:
        try:
            self.driver = self.check_driver()
        except _Refused as refusal:
            return Fix("unsafe", f"no migration: {refusal}", ())
        if self.driver.era.startswith("booz2"):
            self.eras = ("2010",)
        elif self.section.lookup("STOP_MOTOR") is not None:
            self.eras = ("2012",)  # only the supervision.c of the +-9600 commands reads it
        self.rename_section()
        referenced = self.rewrite_laws()
        motors, why = self.motor_servos(referenced)
        self.motors = motors
        if why and (not referenced or any(self.section.all(name) for name, _ in MOVED)):
            laws = "" if referenced else ", so no command laws were added"
            self.undone.append(f"the motor servos are unknown ({why}){laws}")
        self.move_limits(motors)
        self.convert_trims()
        wired = referenced
        if not referenced and motors:
            wired = self.add_laws(motors)
        if wired and motors:
            self.set_driver(motors)
            self.name_notes(motors)
        self.rewrite_references()
        self.firmware_note()
        self.notes(wired)
        if wired and motors:
            failed = self.prove()
            if failed is not None:
                return Fix("unsafe", f"no migration: {failed}", ())
        target = TARGET_NOW if self.modern else TARGET
        message = f"migrate SUPERVISION_ to MOTOR_MIXING_ for {target}; did: " + "; ".join(
            self.done
        )
        if self.refused:
            message += "; refused: " + "; ".join(self.refused)
        if self.undone:
            message += "; left undone: " + "; ".join(self.undone)
        return Fix("unsafe", message, tuple(sorted(self.edits, key=lambda edit: edit.start)))

    # --- what the legacy build did with the section ----------------------------------------------

    def check_driver(self) -> Driver:
        rotor_cw = self.section.lookup("FRONT_ROTOR_CW")
        if rotor_cw is not None:
            raise _Refused(
                "FRONT_ROTOR_CW selected the hard-coded plus mixer of booz2_supervision.h "
                "(2008-2009; front, right, back, left with the front rotor clockwise), which has "
                "no MOTOR_MIXING_ counterpart; renaming it would give a define nothing reads. "
                "Write the table for the real layout (TYPE QUAD_PLUS, or --geometry) by hand"
            )
        drivers = legacy_drivers(self.document, self.airframe)
        names = sorted({driver.name for driver in drivers})
        board = [d for d in drivers if d.name == "asctec"]
        if board:
            raise _Refused(
                f"{board[0].evidence} is AscTec v1: the attitude commands go to the AscTec "
                "board, which mixes; only actuators_asctec_v2 defines "
                "ACTUATORS_ASCTEC_V2_PROTOCOL and builds supervision.c, so this table never ran "
                "and motor_mixing must not be wired in. Its TRIM_A/E/R are trims on the attitude "
                "commands (actuators_asctec.c added SUPERVISION_TRIM_* to the commands until "
                "2012-10), not mixer settings"
            )
        if not drivers:
            raise _Refused(
                "the flight targets load no actuators driver, so nothing shows that "
                "supervision.c ran this table (MKK, AscTec v2 and pwm_supervision build it)"
            )
        converted = self._mixer_firmware(drivers)
        if converted is not None:
            return converted
        unknown = [d for d in drivers if d.name not in SUPERVISION_DRIVERS]
        for driver in unknown:
            if driver.name in OTHER_DRIVERS:
                raise _Refused(f"{driver.evidence}: {OTHER_DRIVERS[driver.name]}")
        if unknown:
            raise _Refused(
                f"{unknown[0].evidence}: that driver is not one known to run supervision.c "
                "(MKK, AscTec v2, pwm_supervision), so the file does not show what read this table"
            )
        if len(names) > 1:
            raise _Refused(
                f"the flight targets build several drivers ({', '.join(names)}), whose units "
                "for MIN/MAX_MOTOR differ; which one the section was written for is the user's call"
            )
        return drivers[0]

    def _mixer_firmware(self, drivers: list[Driver]) -> Driver | None:
        """The driver of a firmware that already loads motor_mixing (the section was left
        behind when it was converted): its table is what the mixer was meant to read."""
        mixer = [m for m in self.airframe.modules if m.name == "motor_mixing"]
        if not mixer or len(drivers) != 1 or drivers[0].name not in MIXER_DRIVERS:
            return None
        self.modern = mixer[0].element.name == "module"
        if self.modern:
            self.call = RUN_CALL
        return Driver(drivers[0].name, drivers[0].evidence, MIXER_ERA)

    # --- the section ------------------------------------------------------------------------------

    def rename_section(self) -> None:
        element = self.section.element
        prefix = element.attr("prefix")
        assert prefix is not None
        self.edits.append(replace_value(self.document, prefix, MIXING_PREFIX))
        name = element.attr("name")
        if name is None:
            q = prefix.quote.decode("ascii")
            self.edits.append(
                Edit(prefix.start, prefix.start, f"name={q}MIXING{q} ".encode("ascii"))
            )
        elif name.value != "MIXING":
            self.edits.append(replace_value(self.document, name, "MIXING"))
        self.done.append(
            f'section renamed to name="MIXING" prefix="MOTOR_MIXING_" (driver {self.driver.name}, '
            f"from {self.driver.evidence})"
        )

    def convert_trims(self) -> None:
        """TRIM_A/E/R were added at supervision.c's output, in driver units: a zero is renamed,
        another value is scaled into pprz units by 9600 / (MAX_MOTOR - MIN_MOTOR)."""
        renamed: list[str] = []
        for define in (d for d in self.section.defines if d.name in TRIMS):
            new = TRIMS[define.name]
            value = (define.value or "").strip()
            number = _number(value)
            if number == 0:
                self.edits.append(rename_name(self.document, define, new))
                renamed.append(f"{define.name} -> {new}")
                continue
            self.gone.add(define.element.start)
            if number is None or self.limits is None or define.value_attr is None:
                why = (
                    f"{value!r} is not a number"
                    if number is None
                    else "MIN/MAX_MOTOR were not moved, so the scale is unknown"
                )
                self.edits.append(self._comment_out(define, f"{new} (pprz units)"))
                self.refused.append(
                    f"{define.name} {value} became a comment: it is in driver units, {new} is in "
                    f"pprz units (x9600 / (MAX_MOTOR - MIN_MOTOR)) and {why}"
                )
                continue
            if self.eras == ("2012",):
                self.edits.append(rename_name(self.document, define, new))
                self.done.append(
                    f"{define.name} {value} -> {new} {value} (pprz units already: the "
                    "supervision.c that reads STOP_MOTOR took the commands in +-9600)"
                )
                continue
            low, high = self.limits
            factor = 9600 / (high - low)
            scaled = round(number * factor)
            self.edits.append(rename_name(self.document, define, new))
            self.edits.append(replace_value(self.document, define.value_attr, str(scaled)))
            self.done.append(
                f"{define.name} {value} -> {new} {scaled} (driver units to pprz: "
                f"x{factor_text(factor)} = 9600 / (MAX_MOTOR {_text(high)} - MIN_MOTOR {_text(low)}))"
            )
        if renamed:
            self.done.append(", ".join(dict.fromkeys(renamed)) + " (0 in any unit)")

    # --- command laws -----------------------------------------------------------------------------

    def rewrite_laws(self) -> bool:
        """Rename supervision references in the command laws; whether any law uses the mixer."""
        data, referenced, count = self.document.data, False, 0
        for law in self.airframe.laws:
            for attribute in law.element.attributes:
                raw = data[attribute.value_start : attribute.value_end]
                base = attribute.value_start
                referenced = referenced or _MIXER_REF_RE.search(raw) is not None
                for match in _LEGACY_REF_RE.finditer(raw):
                    self.edits.append(
                        Edit(base + match.start(), base + match.end(), b"motor_mixing")
                    )
                    count += 1
                for match in _COMMANDS_RE.finditer(raw):
                    index = match.group(1).decode("ascii", "replace")
                    number = _literal_index(index, self.airframe)
                    if index.startswith("SERVO_") and number is not None:
                        start, end = base + match.start(1), base + match.end(1)
                        self.edits.append(Edit(start, end, str(number).encode("ascii")))
                        count += 1
        if count:
            self.done.append(
                "command laws: supervision -> motor_mixing, SERVO_<NAME> indices -> the servo's no"
            )
        return referenced

    def rewrite_references(self) -> None:
        """``SUPERVISION_X`` in attribute values becomes ``MOTOR_MIXING_X`` where this section
        alone defines X; references to the defines moved into the servos are listed."""
        own = {d.name: d for d in self.section.defines}
        elsewhere = {
            s.prefix + d.name
            for s in self.airframe.sections
            if s is not self.section
            for d in s.defines
        }
        root, data = self.document.root, self.document.data
        stale: dict[str, None] = {}
        count = 0
        for element in root.iter() if root is not None else ():
            if element.start in self.gone or element == self.section.element:
                continue
            for attribute in element.attributes:
                raw = data[attribute.value_start : attribute.value_end]
                for match in _SUPERVISION_NAME_RE.finditer(raw):
                    name = match.group(1).decode("ascii")
                    define = own.get(name)
                    if define is None or f"SUPERVISION_{name}" in elsewhere:
                        continue
                    if define.element.start in self.gone:
                        stale[f"SUPERVISION_{name}"] = None
                        continue
                    edit = Edit(
                        attribute.value_start + match.start(),
                        attribute.value_start + match.end(),
                        (MIXING_PREFIX + TRIMS.get(name, name)).encode("ascii"),
                    )
                    if not any(e.start < edit.end and edit.start < e.end for e in self.edits):
                        self.edits.append(edit)
                        count += 1
        if count:
            self.done.append("SUPERVISION_<NAME> references -> MOTOR_MIXING_<NAME>")
        if stale:
            verb = "is" if len(stale) == 1 else "are"
            self.undone.append(
                f"{', '.join(stale)} {verb} still referenced but no longer defined {UNREPORTED}"
            )

    # --- the motor servos -------------------------------------------------------------------------

    def motor_count(self) -> int | None:
        columns = self.table.columns()
        if self.table.nb_motor is not None and self.table.nb_motor == int(self.table.nb_motor):
            count = int(self.table.nb_motor)
            return count if columns is None or len(columns[0]) == count else None
        return len(columns[0]) if columns else None

    def motor_servos(self, referenced: bool) -> tuple[list[Servo], str]:
        """The servos of motors 0..N-1, or [] and why they cannot be proven."""
        count = self.motor_count()
        if count is None:
            return [], "the section gives no motor count"
        if not self.airframe.servos:
            return [], "no <servos> declare the motors"
        if referenced:
            return self._servos_from_laws(count)
        by_channel: dict[int, list[Servo]] = {}
        for servo in self.airframe.servos:
            number = (servo.field("no") or "").strip()
            if number.isascii() and number.isdigit():
                by_channel.setdefault(int(number), []).append(servo)
        servos = [by_channel.get(index, []) for index in range(count)]
        if any(len(found) != 1 for found in servos):
            return [], f"servos no 0-{count - 1} are not each declared exactly once"
        motors = [found[0] for found in servos]
        names = {servo.name for servo in motors}
        sets = [law for law in self.airframe.laws if law.kind == "set"]
        if self.driver.name == "pwm_supervision":  # its PWM loop overwrote channels 0..N-1
            self.stubs = [
                law for law in sets if law.servo in names and _NUMBER_RE.fullmatch(_stripped(law))
            ]
        taken = {law.servo for law in sets if law not in self.stubs}
        busy = [servo.name for servo in motors if servo.name in taken]
        if busy:
            self.stubs = []
            return [], f"the command laws already set {', '.join(busy)}"
        return motors, ""

    def _servos_from_laws(self, count: int) -> tuple[list[Servo], str]:
        mapping: dict[int, Servo] = {}
        for law in self.airframe.laws:
            index = law.motor_index() if law.kind == "set" else None
            if index is None:
                continue
            servo = self.airframe.servo(law.servo or "")
            resolved = _literal_index(index, self.airframe)
            if servo is None or resolved is None or resolved in mapping:
                return [], "the command laws do not map each motor to one declared servo"
            mapping[resolved] = servo
        if sorted(mapping) != list(range(count)):
            return [], f"the command laws do not set motors 0-{count - 1} each once"
        return [mapping[index] for index in range(count)], ""

    def move_limits(self, motors: list[Servo]) -> None:
        """MIN/MAX/STOP_MOTOR (driver units) become the motor servos' neutral, max and min, where
        their values and the servos' are in the driver's units."""
        values = {}
        for name, _ in MOVED:
            define = self.section.lookup(name)
            if define is not None:
                values[name] = (define.value or "").strip()
        mismatch = self._unit_mismatch(motors, values)
        if mismatch:
            self.refused.append(mismatch)
        usable = bool(motors) and mismatch is None
        kept = []
        for name, field in MOVED:
            defines = self.section.all(name)
            if not defines:
                continue
            value = values[name]
            reason = f" ({value!r} is not a number)" if usable else ""
            self.gone.update(define.element.start for define in defines)
            if usable and _NUMBER_RE.fullmatch(value):
                for servo in motors:
                    self._set_field(servo, field, value)
                self.edits += [remove_define(self.document, d.element) for d in defines]
                names = ", ".join(servo.name for servo in motors)
                self.done.append(f"{name} {value} -> {field} of {names}")
            elif name == "STOP_MOTOR":  # kept, it would be read in pprz units: a spinning stop
                self.edits += [
                    self._comment_out(define, f"motor servos' {field}") for define in defines
                ]
                self.undone.append(
                    f"STOP_MOTOR {value} (driver units) became a comment: set it as the motor "
                    f"servos' min{reason} {UNREPORTED}"
                )
            else:
                kept.append((name, value, field, reason))
        if kept:
            listed = ", ".join(f"{name} {value}" for name, value, _, _ in kept)
            fields = " and ".join(field for _, _, field, _ in kept)
            self.undone.append(
                f"{listed} not moved into the motor servos' {fields}{kept[0][3]}: "
                "the build stops with #error until they are [AL105]"
            )
        if usable and "STOP_MOTOR" not in values:
            self.check_stopped(motors, _number(values.get("MIN_MOTOR", "")))
        low = _number(values.get("MIN_MOTOR", ""))
        high = _number(values.get("MAX_MOTOR", ""))
        if usable and low is not None and high is not None and high > low:
            self.limits = (low, high)

    def check_stopped(self, motors: list[Servo], idle: float | None) -> None:
        """Disarmed, supervision.c wrote 0 (pwm_supervision: PWM_OFF 1000 µs); motor_mixing
        writes STOP_MOTOR -9600, which the laws map to the servo's min: the min becomes the
        old value, so the motors stay stopped as before."""
        if self.driver.era == MIXER_ERA:
            return
        stopped = 1000.0 if self.driver.name == "pwm_supervision" else 0.0
        changed = []
        if idle is not None and idle < stopped:
            self.undone.append(
                f"disarmed, the old driver sent {_text(stopped)}, above the idle MIN_MOTOR "
                f"{_text(idle)}: one servo min cannot give both {UNREPORTED}"
            )
            return
        for servo in motors:
            number = _number((servo.field("min") or "").strip())
            if number != stopped:
                self._set_field(servo, "min", _text(stopped))
                was = servo.field("min")
                changed.append(f"{servo.name} (was {was.strip()})" if was else servo.name)
        if changed:
            self.done.append(
                f"min {_text(stopped)} for {', '.join(changed)}: disarmed, the old driver sent "
                f"{_text(stopped)} and motor_mixing's stop now sends the servo min"
            )

    def _unit_mismatch(self, motors: list[Servo], values: dict[str, str]) -> str | None:
        """Why the limits cannot be copied into these servos, or None."""
        unit = DRIVER_UNITS[self.driver.name]
        for name, value in values.items():
            number = _number(value)
            if number is not None and _unit_of(number) not in (unit, "both"):
                return (
                    f"MIN/MAX/STOP_MOTOR not moved: {name} {value} is not in {unit}, the unit of "
                    f"driver {self.driver.name}"
                )
        for servo in motors:
            for field in ("min", "neutral", "max"):
                number = _number((servo.field(field) or "").strip())
                if number is not None and _unit_of(number) not in (unit, "both"):
                    return (
                        f"MIN/MAX/STOP_MOTOR not moved: servo {servo.name} has {field} "
                        f"{_text(number)}, not in {unit} like driver {self.driver.name}'s "
                        "MIN/MAX_MOTOR; copying across units would set a wrong idle"
                    )
        return None

    def _set_field(self, servo: Servo, field: str, value: str) -> None:
        attribute = servo.element.attr(field)
        if attribute is None:
            anchor = servo.element.attributes[-1] if servo.element.attributes else None
            q = anchor.quote.decode("ascii") if anchor else '"'
            at = anchor.end if anchor else servo.element.name_end
            self.edits.append(Edit(at, at, f" {field}={q}{value}{q}".encode("ascii")))
        elif attribute.value.strip() != value:
            self.edits.append(replace_value(self.document, attribute, value))

    def _comment_out(self, define: Define, what: str) -> Edit:
        """A comment that keeps the define; it does not start with ``airlint:`` (a suppression)."""
        element = define.element
        original = self.document.data[element.start : element.outer_end].replace(b"--", b"- -")
        text = f"<!-- not migrated, set the {what} from ".encode("ascii")
        return Edit(element.start, element.outer_end, text + original + b" -->")

    def add_laws(self, motors: list[Servo]) -> bool:
        """Old output i went to channel i: call the mixer and set servo ``no`` i from output i."""
        laws_elements = self.airframe.laws_elements
        servos_elements = self.airframe.servos_elements
        if laws_elements and laws_elements[0].start < servos_elements[0].start:
            self.undone.append(
                "no command laws were added: <command_laws> comes before <servos> [AL307]"
            )
            return False
        if len(laws_elements) > 1:
            self.undone.append(
                f"no command laws were added: there are several <command_laws> {UNREPORTED}"
            )
            return False
        style = style_of(self.document, motors[0].element)
        call = style.element("call", ("fun", self.call))
        stubbed = {law.servo for law in self.stubs}
        lines = [] if self.stubs else [call]
        lines += [
            style.element(
                "set", ("servo", servo.name), ("value", f"motor_mixing.commands[{index}]")
            )
            for index, servo in enumerate(motors)
            if servo.name not in stubbed
        ]
        if self.stubs:
            self.wire_stubs(motors, call)
            if lines:
                self.edits.append(append_children(self.document, laws_elements[0], lines))
        elif laws_elements:
            self.edits.append(append_children(self.document, laws_elements[0], lines))
        else:
            self.edits.append(self._new_laws(servos_elements[-1], lines))
        self.done.append(
            f"command laws: {self.call} and motor i -> the servo with no i ({len(motors)} motors)"
        )
        return True

    def wire_stubs(self, motors: list[Servo], call: str) -> None:
        """Constant laws of the motor servos, which pwm_supervision overwrote with its output,
        now read the mixer; the call goes on its own line before the first of them."""
        index = {servo.name: number for number, servo in enumerate(motors)}
        for law in self.stubs:
            value = law.element.attr("value")
            assert value is not None
            text = f"motor_mixing.commands[{index[law.servo or '']}]"
            self.edits.append(replace_value(self.document, value, text))
        first = min(law.element.start for law in self.stubs)
        indent = line_indent(self.document, first)
        at = first - len(indent)
        line = encode_lines(self.document, [call], indent)[0] + line_ending(self.document)
        self.edits.append(Edit(at, at, line))
        listed = ", ".join(dict.fromkeys(f"{law.servo} {_stripped(law)}" for law in self.stubs))
        self.done.append(
            f"constant laws of the motor servos ({listed}), which actuators_pwm_supervision.c "
            "overwrote with the supervision output, now read motor_mixing.commands"
        )

    def _new_laws(self, servos: Element, lines: list[str]) -> Edit:
        eol = line_ending(self.document)
        indent = line_indent(self.document, servos.start)
        inner = encode_lines(self.document, lines, child_indent(self.document, servos))
        block = [indent + b"<command_laws>", *inner, indent + b"</command_laws>"]
        return Edit(servos.outer_end, servos.outer_end, b"".join(eol + line for line in block))

    def set_driver(self, motors: list[Servo]) -> None:
        """The I2C ESC drivers read only the servos of a ``<servos driver="...">`` block of their
        name; v5 gives a block without one the board's Default driver (PWM on the Lisa boards)."""
        want = SERVO_DRIVERS.get(self.driver.name)
        if want is None:
            return
        blocks = {
            element.start: element
            for servo in motors
            for element in self.airframe.servos_elements
            if element.start <= servo.element.start < element.outer_end
        }
        starts = {servo.element.start for servo in motors}
        block = next(iter(blocks.values())) if len(blocks) == 1 else None
        others = [c for c in block.children if c.name == "servo"] if block else []
        if block is None or {c.start for c in others} != starts:
            self.undone.append(
                f"the motor servos share their <servos> block with other servos, or span several: "
                f'move {", ".join(s.name for s in motors)} into their own <servos driver="{want}"> '
                f"block {UNREPORTED}"
            )
            return
        current = block.attr("driver")
        if current is not None and current.value == want:
            return
        if current is not None:
            self.edits.append(replace_value(self.document, current, want))
        else:
            at = block.start + 1 + len(block.name)
            q = block.attributes[0].quote.decode("ascii") if block.attributes else '"'
            self.edits.append(Edit(at, at, f" driver={q}{want}{q}".encode("ascii")))
        self.done.append(
            f'motor servos under <servos driver="{want}"> ({self.driver.name}: without it v5 sends '
            "them to the board's Default driver, PWM on the Lisa boards, and the ESCs get nothing)"
        )

    def firmware_note(self) -> None:
        """What v5 loads for the driver (actuators_mkk.makefile, actuators_asctec_v2.makefile)."""
        form = V5_ACTUATORS.get(self.driver.name)
        if form is None or self.driver.era == MIXER_ERA:
            return
        if not self.driver.era.startswith("booz2"):  # the booz2 note names the form
            self.done.append(f"the firmware keeps {form}, v5's form of the driver")
        if self.driver.name == "mkk":
            mkk = self.airframe.sections_with_prefix("ACTUATORS_MKK_")
            if not mkk or any(mkk[0].lookup(name) is None for name in ("NB", "ADDR")):
                self.undone.append(
                    "v5's actuators_mkk.makefile needs a section ACTUATORS_MKK_ with NB and ADDR "
                    f"(the bus address of each servo no) {UNREPORTED}"
                )

    def prove(self) -> str | None:
        """Run both paths on seeded commands (legacy_proof); the refusal text, or None."""
        if self.driver.era == MIXER_ERA:
            return None
        legacy = legacy_path(self.airframe, self.table, self.driver.name)
        target: Target | str = "the migration leaves the build incomplete"
        if not isinstance(legacy, str) and self.limits is not None:
            data = self.document.data
            for edit in sorted(self.edits, key=lambda e: e.start, reverse=True):
                data = data[: edit.start] + edit.content + data[edit.end :]
            target = target_path(build(Document(data)))
        if isinstance(legacy, str) or isinstance(target, str):
            reason = legacy if isinstance(legacy, str) else target
            self.undone.append(
                f"not proven to drive the motors as before ({reason}): check each motor's "
                f"value and destination before flying {UNREPORTED}"
            )
            return None
        found = {era: prove_paths(legacy, target, era) for era in self.eras}
        worst = found[self.eras[0]]
        if worst is not None:
            return (
                "the migrated airframe does not drive the motors as the legacy build did "
                f"(commands converted as advised below); worst case: {worst.text()}"
            )
        places = ", ".join(describe(out.destination) for out in target.outputs)
        self.done.append(
            f"proven on {PROOF_COUNT} seeded commands, armed and disarmed, for the code "
            f"{ERA_TEXT[self.eras[0]]}: each motor gets the legacy value within {TOLERANCE} driver units at "
            f"the same place ({places})"
        )
        later = found.get("2012")
        if self.eras == ("2010", "2012"):
            if later is None:
                self.done.append(
                    "for code from 2012-03-22 on (commands in +-9600) the same holds with the "
                    "gains x1"
                )
            else:
                self.undone.append(
                    "for code from 2012-03-22 on (commands in +-9600, gains x1) the result "
                    f"differs; worst case: {later.text()} {UNREPORTED}"
                )
        return None

    def name_notes(self, motors: list[Servo]) -> None:
        """Names the old build never compared with the table, and that check now compares."""
        columns = self.table.columns()
        if columns is None:
            return
        roll, pitch = columns[0], columns[1]
        where = [
            from_signs(roll[i], pitch[i]) if i < len(roll) else None for i in range(len(motors))
        ]
        wrong = []
        for index, servo in enumerate(motors):
            named, placed = name_position(servo.name), where[index]
            if named is not None and placed is not None and named.contradicts(placed):
                wrong.append(f"{servo.name} (motor {index}, {placed.label} by the table)")
        if wrong and self.driver.name == "asctec_v2":
            self.undone.append(
                "AscTec v2 sent supervision.commands[SERVO_<NAME>] to the board's slot of that "
                f"name, and these names contradict the table: {', '.join(wrong)}; each slot "
                "keeps its output, so the motors turn as before: check the table against the "
                "frame [AL304]"
            )
        elif wrong:
            self.undone.append(
                "the old driver never read the servo names, and these contradict the table: "
                f"{', '.join(wrong)}; the wiring by channel is kept, rename the servos or fix "
                "the table [AL304]"
            )
        import html  # noqa: PLC0415 (its entity table costs 9 ms; only this step reads entities)

        names = None
        for section in self.airframe.sections_with_prefix("NPS_"):
            define = section.lookup("ACTUATOR_NAMES")
            if define is not None and define.value:
                text = html.unescape(define.value).strip().strip("{}")
                names = [n.strip().strip('"').strip() for n in text.split(",")]
        if names is None:
            return
        clash = [
            f"{name} (output {index})"
            for index, name in enumerate(names[: len(motors)])
            if (pos := name_position(name)) is not None
            and where[index] is not None
            and pos.contradicts(where[index])  # type: ignore[arg-type]
        ]
        if len(names) != len(motors) or clash:
            detail = ", ".join(clash) if clash else f"{len(names)} names for {len(motors)} motors"
            self.undone.append(
                f"NPS ACTUATOR_NAMES now follow the mixer's outputs and do not match: {detail} "
                "[AL501]"
            )

    # --- what is left -----------------------------------------------------------------------------

    def notes(self, wired: bool) -> None:
        form = V5_ACTUATORS.get(self.driver.name)
        driver_form = f", here {form} for the driver" if form else ""
        if self.driver.era.startswith("booz2"):
            self.undone.append(
                f"the build is a raw booz2 <makefile> ({self.driver.evidence}, 2008-2010): "
                'rewrite it as <firmware name="rotorcraft"> with <subsystem> entries, which the '
                f"target needs{driver_form} {UNREPORTED}"
            )
        elif self.driver.name == "pwm_supervision":
            self.undone.append(
                'replace <subsystem name="actuators" type="pwm_supervision"/> by type="pwm" '
                f"{UNREPORTED}"
            )
        if not self.airframe.has_module("motor_mixing"):
            code = "[AL301]" if wired else UNREPORTED  # AL301 looks at laws that read the mixer
            self.undone.append(f'load the mixer: <subsystem name="motor_mixing"/> {code}')
        for law in self.airframe.laws:
            fun = (law.fun or "").replace(" ", "")
            flag = self.call.partition("(")[2].partition(",")[0]
            if law.kind == "call" and fun.startswith("supervision_run(") and flag not in fun:
                self.undone.append(
                    f"the call keeps its arguments ({law.fun}); the target's first one is "
                    f"{flag} {UNREPORTED}"
                )
        for name in DRIVER_UNIT_DEFINES:
            define = self.section.lookup(name)
            if define is not None:
                self.undone.append(
                    f"{name} {define.value} was kept, but its unit changes from driver units to "
                    f"pprz [0, 9600] {UNREPORTED}"
                )
        if self.motor_count() is None and not self.table.explicit_arrays():
            self.undone.append(
                "the section has no coefficient table: set TYPE or the table [AL102]"
            )
        preset = _equal_preset(self.table)
        if preset is not None:
            reverse = " with REVERSE" if preset[1] else ""
            self.undone.append(
                f"the table equals the {preset[0]} preset{reverse}: TYPE says the same in one "
                "line [AL601]"
            )
        if wired and self.driver.era != MIXER_ERA:
            self.undone.append(self.gain_note())
        self.undone.append(self.module_note())
        if not self.modern:
            self.undone.append(
                "for Paparazzi from 2017-02 on, the call's first argument is "
                f"autopilot_get_motors_on() and <subsystem> entries become <module> {UNREPORTED}"
            )

    def gain_note(self) -> str:
        """The per-axis factor the gains absorb (mixing-math §5): supervision wrote driver units,
        motor_mixing writes 0..9600 mapped onto neutral..max."""
        if self.eras == ("2012",):
            return (
                "the loop gains stay x1 on every axis: the STOP_MOTOR define shows the "
                "supervision.c of 2012-03-22 on, which took the commands in +-9600 and scaled "
                "them onto MIN..MAX_MOTOR as the servo laws now do"
            )
        if self.limits is None:
            return (
                "the loop gains change (supervision wrote driver units, motor_mixing writes "
                "0..9600 over the servo's neutral..max), by a factor the file cannot give "
                f"without MIN/MAX_MOTOR moved {UNREPORTED}"
            )
        low, high = self.limits
        span = high - low
        prescale = 2 if self.driver.name == "pwm_supervision" else 1
        axis = prescale * 9600 / span
        if self.driver.name == "pwm_supervision":
            thrust = 9600 * ((high - low) // 200) / span
            how = (
                "actuators_pwm_supervision.c doubled roll, pitch and yaw and mapped the thrust "
                "through (MAX_MOTOR - MIN_MOTOR) / 200 + MIN_MOTOR"
            )
            thrust_text = f"thrust x{factor_text(thrust)}"
        else:
            how = "supervision.c wrote coef x command / SCALE straight to the driver"
            thrust_text = f"thrust x{factor_text(9600 / span)} above MIN_MOTOR"
        era = (
            "as in every booz2 <makefile> airframe"
            if self.driver.era.startswith("booz2")
            else "if the file predates 2012-03-22, when the commands moved to +-9600 (the file "
            "does not show its date)"
        )
        later = "" if self.driver.era.startswith("booz2") else "; from 2012-03-22 on, x1"
        return (
            f"the loop gains change: {how}; motor_mixing maps 0..9600 onto neutral..max "
            f"({_text(low)}..{_text(high)}), so with commands in driver units, {era}, multiply "
            f"the stabilization gains by roll x{factor_text(axis)}, pitch x{factor_text(axis)}, "
            f"yaw x{factor_text(axis)} and the {thrust_text}{later}"
            f"{self.pwm_gain_caveats(low)} {UNREPORTED}"
        )

    def pwm_gain_caveats(self, low: float) -> str:
        """What the factors of the 2010 pwm_supervision wrappers cannot carry."""
        if self.driver.name != "pwm_supervision":
            return ""
        text = ""
        columns, scale = self.table.columns(), self.table.usable_scale
        if columns and scale:
            off = sorted({c for c in columns[3] if c != scale})
            if off:
                residuals = ", ".join(
                    f"{_text(round(low * (c - scale) / scale, 1))} µs where THRUST_COEF is {c}"
                    for c in off
                )
                text += (
                    "; the wrapper's + MIN_MOTOR went through THRUST_COEF / SCALE, so those "
                    f"motors idled off MIN_MOTOR by {residuals}, which motor_mixing does not add"
                )
        motors = {servo.name for servo in self.motors}
        surfaces = sorted(
            {law.servo or "" for law in self.airframe.laws if law.kind == "set"} - motors
        )
        if surfaces:
            text += (
                f"; the surfaces ({', '.join(surfaces)}) are driven from the same commands, "
                "which the 2010 wrapper of actuators_pwm_supervision.c@101c4113 fed to their "
                "laws x96 (MAX_PPRZ / 100) while the motors got x2: no single factor keeps both"
            )
        return text

    def module_note(self) -> str:
        if self.home is None:
            return (
                "modules that read SUPERVISION_* or supervision.* were not searched: no "
                f"Paparazzi tree given (--paparazzi-home) {UNREPORTED}"
            )
        airborne = self.home / "sw" / "airborne"
        if not airborne.is_dir():
            return (
                f"modules that read SUPERVISION_* or supervision.* were not searched: "
                f"{self.home} has no sw/airborne {UNREPORTED}"
            )
        readers, unread = modules_reading_supervision(self.airframe, self.home)
        if unread and not readers:
            return (
                f"modules that read SUPERVISION_* or supervision.* were searched in {airborne}, "
                f"but not all: {', '.join(unread)} (description or sources not found); none of "
                f"the others reads them {UNREPORTED}"
            )
        if not readers:
            return (
                f"no loaded module's C reads SUPERVISION_* or supervision.* (searched {airborne})"
            )
        listed = "; ".join(
            f"{module} ({', '.join(names)} in {path})" for module, path, names in readers
        )
        rest = f"; not searched: {', '.join(unread)}" if unread else ""
        return f"loaded modules read the old names and stop compiling: {listed}{rest} {UNREPORTED}"


def modules_reading_supervision(
    airframe: Airframe, home: Path
) -> tuple[list[tuple[str, str, list[str]]], list[str]]:
    """(module, file, names) for each loaded module whose C sources use SUPERVISION_* or
    supervision.* names, found through conf/modules/<name>.xml under ``home`` (subfolders
    too: ``ATMOS/hoverPropsOff.xml``); and the modules whose description or sources were not
    read, so that nobody is told no module reads the old names when some were not looked at."""
    found = []
    unread = []
    airborne = home / "sw" / "airborne"
    for module in airframe.modules:
        name = module.name.strip().removesuffix(".xml")
        if module.name == "actuators" or module.element.name == "subsystem":
            continue
        if not _MODULE_NAME_RE.fullmatch(name):
            unread.append(module.name)
            continue
        spec = home / "conf" / "modules" / f"{name}.xml"
        try:
            text = spec.read_bytes()
        except OSError:
            unread.append(module.name)
            continue
        folders = [m.decode() for m in re.findall(rb'\bdir="([^"]+)"', text)]
        files = [m.decode() for m in re.findall(rb'<(?:file|header)[^>]*\bname="([^"]+)"', text)]
        missing = False
        for folder in folders or [name.rpartition("/")[2]]:
            for file in files:
                path = airborne / "modules" / folder / file
                try:
                    source = path.read_bytes()
                except OSError:
                    missing = True
                    continue
                names = sorted({m.decode() for m in _C_NAMES_RE.findall(source)})
                if names:
                    found.append((name, str(path.relative_to(home)), names))
        if missing:
            unread.append(module.name)
    return found, unread


def _equal_preset(table: MixingTable) -> tuple[str, bool] | None:
    """The preset the table equals once it is a MOTOR_MIXING_ table (what AL601 will see)."""
    values = integer_table(table)
    if values is None or (table.nb_motor is not None and table.nb_motor != values.nb_motor):
        return None
    for name in PRESET_NAMES:
        for reverse in (False, True):
            if preset_table(name, reverse) == values:
                return name, reverse
    return None


def _unit_of(value: float) -> str | None:
    """Which driver units a limit can be in: µs (PWM), 0..255 (MKK, AscTec), or both."""
    pwm, byte = 500 <= value <= 2500, 0 <= value <= 255
    return "both" if pwm and byte else "µs" if pwm else "0..255" if byte else None


def _stripped(law: Law) -> str:
    return (law.value or "").strip()


def _number(text: str) -> float | None:
    return float(text) if _NUMBER_RE.fullmatch(text.strip()) else None


def _text(value: float) -> str:
    return str(int(value)) if value == int(value) else str(value)


def _literal_index(index: str, airframe: Airframe) -> int | None:
    text = index.strip()
    if text.isascii() and text.isdigit():
        return int(text)
    return legacy_servo_index(airframe, text)


def _prefix_counts(airframe: Airframe) -> dict[str, int]:
    """How many sections have each prefix, counted once per airframe (not once per section,
    which made a file of thousands of SUPERVISION_ sections quadratic)."""
    cached: tuple[int, dict[str, int]] | None = airframe.__dict__.get("_prefix_counts")
    if cached is None or cached[0] != len(airframe.sections):
        counts: dict[str, int] = {}
        for section in airframe.sections:
            counts[section.prefix] = counts.get(section.prefix, 0) + 1
        cached = (len(airframe.sections), counts)
        airframe.__dict__["_prefix_counts"] = cached
    return cached[1]


def supervision_fix(
    document: Document,
    airframe: Airframe,
    table: MixingTable,
    paparazzi_home: str | Path | None = None,
) -> Fix | None:
    """Migrate a SUPERVISION_ section per docs/design/airframe-format.md §3.2 (None if MOTOR_MIXING_
    exists). Where the legacy build did not run the table, the fix has no edits and its message
    says why. ``paparazzi_home`` lets it search the loaded modules for the old names."""
    counts = _prefix_counts(airframe)
    if counts.get(MIXING_PREFIX) or counts.get(SUPERVISION_PREFIX, 0) > 1:
        return None  # which section the build would keep is a decision for the user
    home = Path(paparazzi_home) if paparazzi_home else None
    return _Migration(document, airframe, table, home).run()
