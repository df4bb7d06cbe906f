"""Edits to the command laws: supervision references renamed, or the mixer's call and the
motor servos' laws added."""

from __future__ import annotations

import re

from airlint.findings import Edit
from airlint.fixers.style import append_children, child_indent, encode_lines, style_of
from airlint.fixers.supervision.legacy import SUPERVISION_DRIVERS, legacy_drivers_of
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


def load_mixer(migration: Migration) -> bool:
    """Load motor_mixing where supervision.c was built: v5's ``<subsystem
    name="motor_mixing"/>`` after each ``<subsystem name="actuators">`` of a driver that built
    it (MKK, AscTec v2, pwm_supervision), in the firmwares whose flight targets load the legacy
    driver: their sim and nps targets too, whose driver may be another (an AscTec v2 airframe
    simulated with MKK), since the command laws now call the mixer in every target. Whether
    it was loaded."""
    driver = migration.driver
    if not driver.era.startswith("<firmware>") or mixer_loaded(migration) is not False:
        return False  # a booz2 <makefile> has no subsystems; the mixer is loaded, or may be
    places = [
        item
        for firmware in migration.airframe.firmware_elements
        if any(built.name == driver.name for built in legacy_drivers_of(firmware))
        for item in firmware.iter("subsystem")
        if item.get("name") == "actuators"
        and (item.get("type") or "").strip() in SUPERVISION_DRIVERS
    ]
    document, eol = migration.document, line_ending(migration.document)
    for place in places:
        line = style_of(document, place).element("subsystem", ("name", "motor_mixing"))
        indent = line_indent(document, place.start)
        at = _line_end_after(document.data, place.outer_end)
        migration.edits.append(Edit(at, at, eol + indent + line.encode("ascii")))
    if places:
        kinds = {(place.get("type") or "").strip() for place in places}
        drivers = " or ".join(
            f'<subsystem name="actuators" type="{kind}"/>' for kind in sorted(kinds)
        )
        where = "each" if len(places) > 1 else "the"
        migration.done.append(
            f'mixer loaded: <subsystem name="motor_mixing"/> after {where} {drivers} '
            f"({len(places)}), where supervision.c was built"
        )
    return bool(places)


def mixer_loaded(migration: Migration) -> bool | None:
    """Whether the airframe or a file it includes loads motor_mixing; None when an include
    could not be read (it might, and loading it twice would build it twice)."""
    included = migration.included
    if migration.airframe.has_module("motor_mixing"):
        return True
    if not migration.airframe.includes:
        return False
    if included is None:
        return None
    return any(airframe.has_module("motor_mixing") for airframe in included)


def _line_end_after(data: bytes, offset: int) -> int:
    """Where a line goes after the element ending at ``offset``: the end of its line when only
    blanks or one comment follow it there, else right after it."""
    line_end = data.find(b"\n", offset)
    line_end = len(data) if line_end < 0 else line_end
    if data[line_end - 1 : line_end] == b"\r":
        line_end -= 1
    rest = data[offset:line_end].strip()
    whole_comment = rest.startswith(b"<!--") and rest.endswith(b"-->") and rest.count(b"<") == 1
    return line_end if not rest or whole_comment else offset
