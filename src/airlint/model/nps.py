"""The simulator sections (prefix ``NPS_``): the names of the actuators NPS feeds."""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import TYPE_CHECKING

from airlint.model.wiring import run_calls

if TYPE_CHECKING:
    from airlint.model.airframe import Airframe, Define

NPS_PREFIX = "NPS_"
_TRUE = ("TRUE", "true", "1")
_NAME_RE = re.compile(rb"[^\s,;{}\"'\\]+")


@dataclass(frozen=True)
class ActuatorName:
    text: str
    start: int
    end: int


def actuator_names(define: Define) -> list[ActuatorName]:
    """The names of an ACTUATOR_NAMES value (a comma list, possibly in braces and quotes)."""
    attribute = define.value_attr
    if attribute is None:
        return []
    raw = define.element.document.data[attribute.value_start : attribute.value_end]
    raw = raw.replace(b"&quot;", b"      ")  # keeps offsets; the entity is only quoting here
    return [
        ActuatorName(
            match.group(0).decode("latin-1"),
            attribute.value_start + match.start(),
            attribute.value_start + match.end(),
        )
        for match in _NAME_RE.finditer(raw)
    ]


def nps_define(airframe: Airframe, name: str) -> Define | None:
    """The last definition of ``name`` in the ``NPS_`` sections."""
    found = None
    for section in airframe.sections_with_prefix(NPS_PREFIX):
        found = section.lookup(name) or found
    return found


def without_mixing(airframe: Airframe) -> bool:
    """Whether NPS feeds INDI's ``actuators_pprz`` rather than ``motor_mixing.commands``:
    ``NPS_NO_MOTOR_MIXING`` is set, or motor_mixing_run is never called."""
    define = nps_define(airframe, "NO_MOTOR_MIXING")
    if define is not None:
        return (define.value or "").strip() in _TRUE
    configure = airframe.configures.get("NPS_NO_MOTOR_MIXING")
    if configure is not None:
        return (configure.get("value") or "TRUE").strip() in _TRUE
    return not run_calls(airframe)
