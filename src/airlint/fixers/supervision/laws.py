"""Edits to the command laws: supervision references renamed, or the mixer's call and the
motor servos' laws added."""

from __future__ import annotations

import re

from airlint.findings import Edit
from airlint.fixers.style import append_children, child_indent, encode_lines, style_of
from airlint.fixers.supervision.state import UNREPORTED, Migration, law_value, literal_index
from airlint.model.airframe import Servo
from airlint.source.edits import line_ending, line_indent, replace_value
from airlint.source.scanner import Element

_LEGACY_REF_RE = re.compile(rb"\bsupervision(?=\s*\.\s*commands\b|_run\b)")
_MIXER_REF_RE = re.compile(rb"\b(?:supervision|motor_mixing)(?:_run\b|\s*\.\s*commands\b)")

_COMMANDS_RE = re.compile(rb"\b(?:supervision|motor_mixing)\s*\.\s*commands\s*\[\s*([^\]]*?)\s*\]")


def rewrite_laws(migration: Migration) -> bool:
    """Rename supervision references in the command laws; whether any law uses the mixer."""
    data, referenced, count = migration.document.data, False, 0
    for law in migration.airframe.laws:
        for attribute in law.element.attributes:
            raw = data[attribute.value_start : attribute.value_end]
            base = attribute.value_start
            referenced = referenced or _MIXER_REF_RE.search(raw) is not None
            for match in _LEGACY_REF_RE.finditer(raw):
                migration.edits.append(
                    Edit(base + match.start(), base + match.end(), b"motor_mixing")
                )
                count += 1
            for match in _COMMANDS_RE.finditer(raw):
                index = match.group(1).decode("ascii", "replace")
                number = literal_index(index, migration.airframe)
                if index.startswith("SERVO_") and number is not None:
                    start, end = base + match.start(1), base + match.end(1)
                    migration.edits.append(Edit(start, end, str(number).encode("ascii")))
                    count += 1
    if count:
        migration.done.append(
            "command laws: supervision -> motor_mixing, SERVO_<NAME> indices -> the servo's no"
        )
    return referenced


def add_laws(migration: Migration, motors: list[Servo]) -> bool:
    """Old output i went to channel i: call the mixer and set servo ``no`` i from output i."""
    laws_elements = migration.airframe.laws_elements
    servos_elements = migration.airframe.servos_elements
    if laws_elements and laws_elements[0].start < servos_elements[0].start:
        migration.undone.append(
            "no command laws were added: <command_laws> comes before <servos> [AL307]"
        )
        return False
    if len(laws_elements) > 1:
        migration.undone.append(
            f"no command laws were added: there are several <command_laws> {UNREPORTED}"
        )
        return False
    style = style_of(migration.document, motors[0].element)
    call = style.element("call", ("fun", migration.call))
    stubbed = {law.servo for law in migration.stubs}
    lines = [] if migration.stubs else [call]
    lines += [
        style.element("set", ("servo", servo.name), ("value", f"motor_mixing.commands[{index}]"))
        for index, servo in enumerate(motors)
        if servo.name not in stubbed
    ]
    if migration.stubs:
        wire_stubs(migration, motors, call)
        if lines:
            migration.edits.append(append_children(migration.document, laws_elements[0], lines))
    elif laws_elements:
        migration.edits.append(append_children(migration.document, laws_elements[0], lines))
    else:
        migration.edits.append(new_laws(migration, servos_elements[-1], lines))
    migration.done.append(
        f"command laws: {migration.call} and motor i -> the servo with no i ({len(motors)} motors)"
    )
    return True


def wire_stubs(migration: Migration, motors: list[Servo], call: str) -> None:
    """Constant laws of the motor servos, which pwm_supervision overwrote with its output,
    now read the mixer; the call goes on its own line before the first of them."""
    index = {servo.name: number for number, servo in enumerate(motors)}
    for law in migration.stubs:
        value = law.element.attr("value")
        assert value is not None
        text = f"motor_mixing.commands[{index[law.servo or '']}]"
        migration.edits.append(replace_value(migration.document, value, text))
    first = min(law.element.start for law in migration.stubs)
    indent = line_indent(migration.document, first)
    at = first - len(indent)
    line = encode_lines(migration.document, [call], indent)[0] + line_ending(migration.document)
    migration.edits.append(Edit(at, at, line))
    listed = ", ".join(dict.fromkeys(f"{law.servo} {law_value(law)}" for law in migration.stubs))
    migration.done.append(
        f"constant laws of the motor servos ({listed}), which actuators_pwm_supervision.c "
        "overwrote with the supervision output, now read motor_mixing.commands"
    )


def new_laws(migration: Migration, servos: Element, lines: list[str]) -> Edit:
    eol = line_ending(migration.document)
    indent = line_indent(migration.document, servos.start)
    inner = encode_lines(migration.document, lines, child_indent(migration.document, servos))
    block = [indent + b"<command_laws>", *inner, indent + b"</command_laws>"]
    return Edit(servos.outer_end, servos.outer_end, b"".join(eol + line for line in block))
