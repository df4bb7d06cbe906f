"""The simulator sections (prefix ``NPS_``): the names of the actuators NPS feeds."""

from __future__ import annotations

import re
from dataclasses import dataclass

from airlint.model.airframe import Airframe, Define
from airlint.model.positions import name_level
from airlint.model.wiring import Wiring
from airlint.source.scanner import Element

NPS_PREFIX = "NPS_"
PER_ACTUATOR = ("ACTUATOR_THRUSTS", "ACTUATOR_TORQUES")
"""NPS lists read in the order of ACTUATOR_NAMES (the gazebo model's thrusts and torques)."""
_TRUE = ("TRUE", "true", "1")
_NAME_RE = re.compile(rb"[^\s,;{}\"'\\]+")


@dataclass(frozen=True)
class ActuatorName:
    """One name of an ACTUATOR_NAMES value, with its byte span."""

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


def nps_defines(airframe: Airframe, name: str) -> list[Define]:
    """Every definition of ``name`` in the ``NPS_`` sections, in document order."""
    return [d for s in airframe.sections_with_prefix(NPS_PREFIX) for d in s.all(name)]


def names_in_servo_order(wiring: Wiring, define: Define) -> list[ActuatorName] | None:
    """The ACTUATOR_NAMES of ``define`` when the list was written in the servos' order: for
    every motor i, the name is placed exactly where (and at the coaxial level at which) the
    servos that ``motor_mixing.commands[i]`` drives are named. Else None (a name or servo
    without a place, a sign or level apart, fewer names than motors, no NB_MOTOR)."""
    names = actuator_names(define)
    nb_motor = wiring.nb_motor
    if nb_motor is None or len(names) < nb_motor:
        return None
    placed = wiring.namer.positions(name.text for name in names)
    servos = wiring.motor_servo_positions()
    for index, name in enumerate(names[:nb_motor]):
        position = placed.get(name.text)
        driven = wiring.servos_of("motor_mixing", index)
        if position is None or not driven:
            return None
        for servo in driven:
            if servos.get(servo) != position or name_level(servo) != name_level(name.text):
                return None
    return names


def nps_target(airframe: Airframe) -> Element | None:
    """The firmware's ``<target name="nps">`` (or the older ``sim``)."""
    for element in airframe.firmware_elements:
        for target in element.find_all("target"):
            if (target.get("name") or "").strip() in ("nps", "sim"):
                return target
    return None


def has_nps_target(airframe: Airframe) -> bool:
    """A ``<target name="nps">`` (or the older ``sim``) in the firmware, or includes that may
    bring one."""
    return bool(airframe.includes) or nps_target(airframe) is not None


def no_motor_mixing(airframes: list[Airframe]) -> bool | None:
    """Whether ``NPS_NO_MOTOR_MIXING`` is set (an ``NPS_`` define or a firmware configure) in
    any of ``airframes`` (a file and what its includes bring): NPS then feeds the simulator
    ``actuators_pprz`` instead of ``motor_mixing.commands``. None when it is defined to a
    false value (``#ifdef`` and ``#if`` read that differently across eras)."""
    for airframe in airframes:
        define = nps_define(airframe, "NO_MOTOR_MIXING")
        configure = airframe.configures.get("NPS_NO_MOTOR_MIXING")
        value = (
            define.value
            if define is not None
            else (configure.get("value") or "TRUE")
            if configure is not None
            else None
        )
        if value is not None:
            return True if value.strip() in _TRUE else None
    return False


def without_mixing(airframe: Airframe) -> bool:
    """Whether NPS feeds INDI's ``actuators_pprz`` rather than ``motor_mixing.commands``:
    ``NPS_NO_MOTOR_MIXING`` is set. Without it NPS reads ``motor_mixing.commands`` whether or
    not motor_mixing_run is called (nps_autopilot_rotorcraft.c; AL309 reports a simulator fed
    a mixer that never runs)."""
    return no_motor_mixing([airframe]) is True
