"""Edits to the SUPERVISION_ section and what reads it: the section renamed, the limits moved
into the motor servos, the trims converted, and the references to its defines renamed."""

from __future__ import annotations

import re
from bisect import bisect_right

from airlint.findings import Edit
from airlint.fixers.style import factor_text, remove_define, rename_name
from airlint.fixers.supervision.motors import check_stopped, set_field, unit_mismatch
from airlint.fixers.supervision.state import (
    NUMBER_RE,
    UNREPORTED,
    Migration,
    number_text,
    parse_number,
)
from airlint.model.airframe import MIXING_PREFIX, Define, Servo
from airlint.source.edits import replace_value
from airlint.source.scanner import Document, Element

TRIMS = {"TRIM_A": "TRIM_ROLL", "TRIM_E": "TRIM_PITCH", "TRIM_R": "TRIM_YAW"}
MOVED = (("MIN_MOTOR", "neutral"), ("MAX_MOTOR", "max"), ("STOP_MOTOR", "min"))

_SUPERVISION_NAME_RE = re.compile(rb"\bSUPERVISION_([A-Za-z0-9_]+)")


def rename_section(migration: Migration) -> None:
    element = migration.section.element
    prefix = element.attr("prefix")
    assert prefix is not None
    migration.edits.append(replace_value(migration.document, prefix, MIXING_PREFIX))
    name = element.attr("name")
    if name is None:
        q = prefix.quote.decode("ascii")
        migration.edits.append(
            Edit(prefix.start, prefix.start, f"name={q}MIXING{q} ".encode("ascii"))
        )
    elif name.value != "MIXING":
        migration.edits.append(replace_value(migration.document, name, "MIXING"))
    migration.done.append(
        f'section renamed to name="MIXING" prefix="MOTOR_MIXING_" (driver {migration.driver.name}, '
        f"from {migration.driver.evidence})"
    )


def move_limits(migration: Migration, motors: list[Servo]) -> None:
    """MIN/MAX/STOP_MOTOR (driver units) become the motor servos' neutral, max and min, where
    their values and the servos' are in the driver's units."""
    values = {}
    for name, _ in MOVED:
        define = migration.section.lookup(name)
        if define is not None:
            values[name] = (define.value or "").strip()
    mismatch = unit_mismatch(migration, motors, values)
    if mismatch:
        migration.refused.append(mismatch)
    usable = bool(motors) and mismatch is None
    kept = []
    for name, field in MOVED:
        defines = migration.section.all(name)
        if not defines:
            continue
        value = values[name]
        reason = f" ({value!r} is not a number)" if usable else ""
        migration.gone.update(define.element.start for define in defines)
        if usable and NUMBER_RE.fullmatch(value):
            for servo in motors:
                set_field(migration, servo, field, value)
            migration.edits += [remove_define(migration.document, d.element) for d in defines]
            names = ", ".join(servo.name for servo in motors)
            migration.done.append(f"{name} {value} -> {field} of {names}")
        elif name == "STOP_MOTOR":  # kept, it would be read in pprz units: a spinning stop
            migration.edits += [
                comment_out(migration, define, f"motor servos' {field}") for define in defines
            ]
            migration.undone.append(
                f"STOP_MOTOR {value} (driver units) became a comment: set it as the motor "
                f"servos' min{reason} {UNREPORTED}"
            )
        else:
            kept.append((name, value, field, reason))
    if kept:
        listed = ", ".join(f"{name} {value}" for name, value, _, _ in kept)
        fields = " and ".join(field for _, _, field, _ in kept)
        migration.undone.append(
            f"{listed} not moved into the motor servos' {fields}{kept[0][3]}: "
            "the build stops with #error until they are [AL105]"
        )
    if usable and "STOP_MOTOR" not in values:
        check_stopped(migration, motors, parse_number(values.get("MIN_MOTOR", "")))
    low = parse_number(values.get("MIN_MOTOR", ""))
    high = parse_number(values.get("MAX_MOTOR", ""))
    if usable and low is not None and high is not None and high > low:
        migration.limits = (low, high)


def convert_trims(migration: Migration) -> None:
    """TRIM_A/E/R were added at supervision.c's output, in driver units: a zero is renamed,
    another value is scaled into pprz units by 9600 / (MAX_MOTOR - MIN_MOTOR)."""
    renamed: list[str] = []
    for define in (d for d in migration.section.defines if d.name in TRIMS):
        new = TRIMS[define.name]
        value = (define.value or "").strip()
        number = parse_number(value)
        if number == 0:
            migration.edits.append(rename_name(migration.document, define, new))
            renamed.append(f"{define.name} -> {new}")
            continue
        migration.gone.add(define.element.start)
        if number is None or migration.limits is None or define.value_attr is None:
            why = (
                f"{value!r} is not a number"
                if number is None
                else "MIN/MAX_MOTOR were not moved, so the scale is unknown"
            )
            migration.edits.append(comment_out(migration, define, f"{new} (pprz units)"))
            migration.refused.append(
                f"{define.name} {value} became a comment: it is in driver units, {new} is in "
                f"pprz units (x9600 / (MAX_MOTOR - MIN_MOTOR)) and {why}"
            )
            continue
        if migration.eras == ("2012",):
            migration.edits.append(rename_name(migration.document, define, new))
            migration.done.append(
                f"{define.name} {value} -> {new} {value} (pprz units already: the "
                "supervision.c that reads STOP_MOTOR took the commands in +-9600)"
            )
            continue
        low, high = migration.limits
        factor = 9600 / (high - low)
        scaled = round(number * factor)
        migration.edits.append(rename_name(migration.document, define, new))
        migration.edits.append(replace_value(migration.document, define.value_attr, str(scaled)))
        migration.done.append(
            f"{define.name} {value} -> {new} {scaled} (driver units to pprz: "
            f"x{factor_text(factor)} = 9600 / (MAX_MOTOR {number_text(high)} - MIN_MOTOR {number_text(low)}))"
        )
    if renamed:
        migration.done.append(", ".join(dict.fromkeys(renamed)) + " (0 in any unit)")


def comment_out(migration: Migration, define: Define, what: str) -> Edit:
    """A comment that keeps the define; it does not start with ``airlint:`` (a suppression)."""
    element = define.element
    original = migration.document.data[element.start : element.outer_end].replace(b"--", b"- -")
    text = f"<!-- not migrated, set the {what} from ".encode("ascii")
    return Edit(element.start, element.outer_end, text + original + b" -->")


def _start_tags_holding(document: Document, text: bytes) -> list[Element]:
    """The elements of the root whose start tag holds ``text``, in document order: found from
    where ``text`` is, not by reading every element's attributes."""
    root, data, table = document.root, document.data, document.table
    if root is None:
        return []
    indices: dict[int, None] = {}
    at = data.find(text, root.start)
    while at >= 0:
        index = bisect_right(table.starts, at) - 1
        if root.index <= index < table.after[root.index] and at < table.ends[index]:
            indices[index] = None
        at = data.find(text, at + len(text))
    return [Element(document, index) for index in indices]


def rewrite_references(migration: Migration) -> None:
    """``SUPERVISION_X`` in attribute values becomes ``MOTOR_MIXING_X`` where this section
    alone defines X; references to the defines moved into the servos are listed."""
    own = {d.name: d for d in migration.section.defines}
    others = [s for s in migration.airframe.sections if s is not migration.section]
    elsewhere: dict[str, bool] = {}

    def defined_elsewhere(full: str) -> bool:
        """Whether another section defines ``full`` (its prefix and a define's name)."""
        if full not in elsewhere:
            elsewhere[full] = any(
                full.startswith(s.prefix) and s.lookup(full[len(s.prefix) :]) is not None
                for s in others
            )
        return elsewhere[full]

    document, data = migration.document, migration.document.data
    stale: dict[str, None] = {}
    count = 0
    for element in _start_tags_holding(document, b"SUPERVISION_"):
        if element.start in migration.gone or element == migration.section.element:
            continue
        for attribute in element.attributes:
            raw = data[attribute.value_start : attribute.value_end]
            for match in _SUPERVISION_NAME_RE.finditer(raw):
                name = match.group(1).decode("ascii")
                define = own.get(name)
                if define is None or defined_elsewhere(f"SUPERVISION_{name}"):
                    continue
                if define.element.start in migration.gone:
                    stale[f"SUPERVISION_{name}"] = None
                    continue
                edit = Edit(
                    attribute.value_start + match.start(),
                    attribute.value_start + match.end(),
                    (MIXING_PREFIX + TRIMS.get(name, name)).encode("ascii"),
                )
                if not any(e.start < edit.end and edit.start < e.end for e in migration.edits):
                    migration.edits.append(edit)
                    count += 1
    if count:
        migration.done.append("SUPERVISION_<NAME> references -> MOTOR_MIXING_<NAME>")
    if stale:
        verb = "is" if len(stale) == 1 else "are"
        migration.undone.append(
            f"{', '.join(stale)} {verb} still referenced but no longer defined {UNREPORTED}"
        )
