"""The SUPERVISION_ -> MOTOR_MIXING_ migration (AL109)."""

from __future__ import annotations

import re
from typing import TYPE_CHECKING

from airlint.findings import Edit, Fix
from airlint.migrations.style import (
    append_children,
    child_indent,
    encode_lines,
    remove_all,
    style_of,
)
from airlint.model.airframe import MIXING_PREFIX, SUPERVISION_PREFIX, Airframe, Define, Servo
from airlint.model.mixing import RUN_CALL, MixingTable
from airlint.source.edits import (
    line_ending,
    line_indent,
    replace_value,
)
from airlint.source.scanner import Document, Element

if TYPE_CHECKING:
    pass

TRIMS = {"TRIM_A": "TRIM_ROLL", "TRIM_E": "TRIM_PITCH", "TRIM_R": "TRIM_YAW"}
MOVED = (("MIN_MOTOR", "neutral"), ("MAX_MOTOR", "max"), ("STOP_MOTOR", "min"))
DRIVER_UNIT_DEFINES = ("MIN_MOTOR_STARTUP", "MAX_NEGATIVE_MOTOR_STEP", "MAX_POSITIVE_MOTOR_STEP")
_LEGACY_REF_RE = re.compile(rb"\bsupervision(?=\s*\.\s*commands\b|_run\b)")
_MIXER_REF_RE = re.compile(rb"\b(?:supervision|motor_mixing)(?:_run\b|\s*\.\s*commands\b)")
_SUPERVISION_NAME_RE = re.compile(rb"\bSUPERVISION_([A-Za-z0-9_]+)")
_COMMANDS_RE = re.compile(rb"\b(?:supervision|motor_mixing)\s*\.\s*commands\s*\[\s*([^\]]*?)\s*\]")


class _Migration:
    """Collects the edits, the steps done and the steps left undone of one section's migration."""

    def __init__(self, document: Document, airframe: Airframe, table: MixingTable) -> None:
        self.document = document
        self.airframe = airframe
        self.table = table
        self.section = table.section
        self.edits: list[Edit] = []
        self.done: list[str] = []
        self.undone: list[str] = []
        self.gone: set[int] = set()  # starts of the defines removed or commented out

    def run(self) -> Fix:
        self.rename_section()
        self.rename_trims()
        referenced = self.rewrite_laws()
        motors, why = self.motor_servos(referenced)
        if why and (not referenced or any(self.section.all(name) for name, _ in MOVED)):
            laws = "" if referenced else ", so no command laws were added"
            self.undone.append(f"the motor servos are unknown ({why}){laws}")
        self.move_limits(motors)
        if not referenced and motors:
            self.add_laws(motors)
        self.rewrite_references()
        self.notes()
        message = (
            "migrate SUPERVISION_ to MOTOR_MIXING_ (the dead section becomes the mixer's "
            "configuration): " + "; ".join(self.done)
        )
        if self.undone:
            message += "; left undone: " + "; ".join(self.undone)
        return Fix("unsafe", message, tuple(sorted(self.edits, key=lambda edit: edit.start)))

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
        self.done.append('section renamed to name="MIXING" prefix="MOTOR_MIXING_"')

    def rename_trims(self) -> None:
        renamed = [d for d in self.section.defines if d.name in TRIMS]
        for define in renamed:
            self.edits.append(replace_value(self.document, define.name_attr, TRIMS[define.name]))
        if renamed:
            names = dict.fromkeys(f"{d.name} -> {TRIMS[d.name]}" for d in renamed)
            self.done.append(", ".join(names))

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
            if element.start in self.gone or element is self.section.element:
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
            self.undone.append(f"{', '.join(stale)} {verb} still referenced but no longer defined")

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
        taken = {law.servo for law in self.airframe.laws if law.kind == "set"}
        motors = [found[0] for found in servos]
        busy = [servo.name for servo in motors if servo.name in taken]
        if busy:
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
        """MIN/MAX/STOP_MOTOR (driver units) become the motor servos' neutral, max and min."""
        kept = []
        for name, field in MOVED:
            defines = self.section.all(name)
            if not defines:
                continue
            value = (defines[-1].value or "").strip()
            reason = f" ({value!r} is not a number)" if motors else ""
            self.gone.update(define.element.start for define in defines)
            if motors and re.fullmatch(r"-?\d+(\.\d*)?", value):
                for servo in motors:
                    self._set_field(servo, field, value)
                self.edits += remove_all(self.document, defines)
                names = ", ".join(servo.name for servo in motors)
                self.done.append(f"{name} {value} -> {field} of {names}")
            elif name == "STOP_MOTOR":  # kept, it would be read in pprz units: a spinning stop
                self.edits += [self._comment_out(define, field) for define in defines]
                self.undone.append(
                    f"STOP_MOTOR {value} (driver units) became a comment: set it as the motor "
                    f"servos' min{reason}"
                )
            else:
                kept.append((name, value, field, reason))
        if kept:
            listed = ", ".join(f"{name} {value}" for name, value, _, _ in kept)
            fields = " and ".join(field for _, _, field, _ in kept)
            self.undone.append(
                f"{listed} not moved into the motor servos' {fields}{kept[0][3]}: "
                "the build stops with #error until they are"
            )

    def _set_field(self, servo: Servo, field: str, value: str) -> None:
        attribute = servo.element.attr(field)
        if attribute is None:
            anchor = servo.element.attributes[-1] if servo.element.attributes else None
            q = anchor.quote.decode("ascii") if anchor else '"'
            at = anchor.end if anchor else servo.element.start + 1 + len(servo.element.name)
            self.edits.append(Edit(at, at, f" {field}={q}{value}{q}".encode("ascii")))
        elif attribute.value.strip() != value:
            self.edits.append(replace_value(self.document, attribute, value))

    def _comment_out(self, define: Define, field: str) -> Edit:
        element = define.element
        original = self.document.data[element.start : element.outer_end].replace(b"--", b"- -")
        text = f"<!-- airlint: set the motor servos' {field} from ".encode("ascii")
        return Edit(element.start, element.outer_end, text + original + b" -->")

    def add_laws(self, motors: list[Servo]) -> None:
        """Old output i went to channel i: call the mixer and set servo ``no`` i from output i."""
        laws_elements = self.airframe.laws_elements
        servos_elements = self.airframe.servos_elements
        if laws_elements and laws_elements[0].start < servos_elements[0].start:
            self.undone.append("no command laws were added: <command_laws> comes before <servos>")
            return
        if len(laws_elements) > 1:
            self.undone.append("no command laws were added: there are several <command_laws>")
            return
        style = style_of(self.document, motors[0].element)
        lines = [style.element("call", ("fun", RUN_CALL))] + [
            style.element(
                "set", ("servo", servo.name), ("value", f"motor_mixing.commands[{index}]")
            )
            for index, servo in enumerate(motors)
        ]
        if laws_elements:
            self.edits.append(append_children(self.document, laws_elements[0], lines))
        else:
            self.edits.append(self._new_laws(servos_elements[-1], lines))
        self.done.append(
            f"command laws: motor_mixing_run and motor i -> the servo with no i ({len(motors)} motors)"
        )

    def _new_laws(self, servos: Element, lines: list[str]) -> Edit:
        eol = line_ending(self.document)
        indent = line_indent(self.document, servos.start)
        inner = encode_lines(self.document, lines, child_indent(self.document, servos))
        block = [indent + b"<command_laws>", *inner, indent + b"</command_laws>"]
        return Edit(servos.outer_end, servos.outer_end, b"".join(eol + line for line in block))

    def notes(self) -> None:
        if any(
            m.name == "actuators" and m.type == "pwm_supervision" for m in self.airframe.modules
        ):
            self.undone.append(
                'replace the actuators subsystem type="pwm_supervision" by the motor_mixing module '
                'and actuators "pwm"'
            )
        elif not self.airframe.has_module("motor_mixing"):
            self.undone.append("load the motor_mixing module")
        for law in self.airframe.laws:
            fun = (law.fun or "").replace(" ", "")
            if (
                law.kind == "call"
                and fun.startswith("supervision_run(")
                and ("autopilot_get_motors_on()" not in fun)
            ):
                self.undone.append(
                    f"the call keeps its arguments ({law.fun}); today's first one is "
                    "autopilot_get_motors_on()"
                )
        for name in DRIVER_UNIT_DEFINES:
            define = self.section.lookup(name)
            if define is not None:
                self.undone.append(
                    f"{name} {define.value} was kept, but its unit changes from driver units to pprz [0, 9600]"
                )
        if self.motor_count() is None and not self.table.explicit_arrays():
            self.undone.append("the section has no coefficient table: set TYPE or the table")


def _literal_index(index: str, airframe: Airframe) -> int | None:
    text = index.strip()
    if text.isascii() and text.isdigit():
        return int(text)
    if text.startswith("SERVO_"):
        servo = airframe.servo(text[len("SERVO_") :])
        number = (servo.field("no") or "").strip() if servo else ""
        return int(number) if number.isascii() and number.isdigit() else None
    return None


def supervision_fix(document: Document, airframe: Airframe, table: MixingTable) -> Fix | None:
    """Migrate a SUPERVISION_ section per docs/design/airframe-format.md §3.2 (None if a
    MOTOR_MIXING_ section exists)."""
    if (
        airframe.sections_with_prefix(MIXING_PREFIX)
        or len(airframe.sections_with_prefix(SUPERVISION_PREFIX)) > 1
    ):
        return None  # which section the build would keep is a decision for the user
    return _Migration(document, airframe, table).run()
