"""What one SUPERVISION_ section's migration knows and has made so far, shared by its steps."""

from __future__ import annotations

import re
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

from airlint.findings import Edit
from airlint.fixers.supervision.legacy import Driver
from airlint.model.airframe import Airframe, Law, Section, Servo
from airlint.model.mixing import MixingTable
from airlint.model.wiring import legacy_servo_index
from airlint.source.scanner import Document

UNREPORTED = "[check does not report this]"
NUMBER_RE = re.compile(r"-?\d+(\.\d*)?")


@dataclass
class Migration:
    """The section, the legacy build read from the file, and the edits and the steps done,
    refused and left undone so far."""

    document: Document
    airframe: Airframe
    table: MixingTable
    home: Path | None
    driver: Driver
    modern: bool  # the firmware already loads motor_mixing as a <module>
    eras: tuple[str, ...]  # the supervision.c the build may have run
    call: str
    edits: list[Edit] = field(default_factory=list)
    done: list[str] = field(default_factory=list)
    refused: list[str] = field(default_factory=list)
    undone: list[str] = field(default_factory=list)
    gone: set[int] = field(default_factory=set)  # starts of the defines removed or commented out
    limits: tuple[float, float] | None = None  # MIN_MOTOR, MAX_MOTOR once moved
    motors: list[Servo] = field(default_factory=list)
    stubs: list[Law] = field(default_factory=list)  # constant laws the old driver overwrote
    included: Sequence[Airframe] | None = None  # what the includes bring; None: not all read

    @property
    def section(self) -> Section:
        return self.table.section


def law_value(law: Law) -> str:
    return (law.value or "").strip()


def parse_number(text: str) -> float | None:
    return float(text) if NUMBER_RE.fullmatch(text.strip()) else None


def number_text(value: float) -> str:
    return str(int(value)) if value == int(value) else str(value)


def literal_index(index: str, airframe: Airframe) -> int | None:
    text = index.strip()
    if text.isascii() and text.isdigit():
        return int(text)
    return legacy_servo_index(airframe, text)
