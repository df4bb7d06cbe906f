"""Reading the legacy build: which actuators driver ran supervision.c over the table, in which
era, or why the table never ran and nothing may be migrated."""

from __future__ import annotations

import re
from collections.abc import Iterator
from dataclasses import dataclass, replace

from airlint.model.airframe import Airframe, Section
from airlint.model.mixing import RUN_CALL
from airlint.source.scanner import Document, Element

ERA_CALL = "motor_mixing_run(autopilot_motors_on,FALSE,values)"
"""The call of the target era; from 2017-02 on the first argument is autopilot_get_motors_on()."""

MIXER_ERA = "motor_mixing firmware"


SUPERVISION_DRIVERS = ("pwm_supervision", "mkk", "asctec_v2")
"""Drivers whose build ran supervision.c over the table."""

MIXER_DRIVERS = ("pwm", "mkk", "asctec_v2")
"""Servo drivers of a firmware that already runs motor_mixing."""

OTHER_DRIVERS = {
    "skiron": "actuators_skiron.c runs supervision.c but sends output i to byte "
    "ACTUATORS_SKIRON_IDX[i] of one I2C frame; no servo driver is known that keeps that mapping "
    "under motor_mixing, so which servo each motor becomes cannot be proven",
    "heli": "actuators_heli.c sets the actuators from the command laws (SetActuatorsFromCommands) "
    "and never runs supervision.c: the table was not read",
}
"""Drivers whose sources were read and that the migration cannot carry over."""
_NOT_FLIGHT_TARGETS = ("sim", "nps", "hitl", "jsbsim")

_MAKEFILE_DRIVERS = (  # the first that matches a line wins: v2 before v1
    (re.compile(rb"actuators_pwm_supervision"), "pwm_supervision"),
    (re.compile(rb"actuators_asctec_v2|ACTUATORS_ASCTEC_V2_PROTOCOL"), "asctec_v2"),
    (re.compile(rb"actuators_mkk"), "mkk"),
    (re.compile(rb"actuators_asctec"), "asctec"),
    (re.compile(rb"actuators_buss"), "buss"),
)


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
        for driver in legacy_drivers_of(element):
            found.setdefault(driver.name, driver)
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


def legacy_drivers_of(firmware: Element) -> list[Driver]:
    """The actuators drivers that the flight targets of one ``<firmware>`` build."""
    found = []
    for item in _flight_items(firmware):
        if item.name in ("subsystem", "module") and item.get("name") == "actuators":
            kind = (item.get("type") or "").strip()
            evidence = f'<{item.name} name="actuators" type="{kind}"/>'
            found.append(Driver(kind, evidence, "<firmware> with <subsystem>"))
    return found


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


class Refused(Exception):
    """The whole migration is refused; the text says why."""


@dataclass(frozen=True)
class LegacyBuild:
    """The driver that ran the table, and what follows from it: whether the firmware already
    loads motor_mixing as a ``<module>``, the mixer call to write, and the supervision.c eras
    the build may have run."""

    driver: Driver
    modern: bool = False
    call: str = ERA_CALL
    eras: tuple[str, ...] = ("2010", "2012")


def read_legacy(document: Document, airframe: Airframe, section: Section) -> LegacyBuild:
    """What the legacy build did with ``section``, or :class:`Refused` with why it must not be
    migrated."""
    build = _build_of(document, airframe, section)
    if build.driver.era.startswith("booz2"):
        return replace(build, eras=("2010",))
    if section.lookup("STOP_MOTOR") is not None:
        return replace(build, eras=("2012",))  # only the supervision.c of +-9600 reads it
    return build


def _build_of(document: Document, airframe: Airframe, section: Section) -> LegacyBuild:
    rotor_cw = section.lookup("FRONT_ROTOR_CW")
    if rotor_cw is not None:
        raise Refused(
            "FRONT_ROTOR_CW selected the hard-coded plus mixer of booz2_supervision.h "
            "(2008-2009; front, right, back, left with the front rotor clockwise), which has "
            "no MOTOR_MIXING_ counterpart; renaming it would give a define nothing reads. "
            "Write the table for the real layout (TYPE QUAD_PLUS, or --geometry) by hand"
        )
    drivers = legacy_drivers(document, airframe)
    names = sorted({driver.name for driver in drivers})
    board = [d for d in drivers if d.name == "asctec"]
    if board:
        raise Refused(
            f"{board[0].evidence} is AscTec v1: the attitude commands go to the AscTec "
            "board, which mixes; only actuators_asctec_v2 defines "
            "ACTUATORS_ASCTEC_V2_PROTOCOL and builds supervision.c, so this table never ran "
            "and motor_mixing must not be wired in. Its TRIM_A/E/R are trims on the attitude "
            "commands (actuators_asctec.c added SUPERVISION_TRIM_* to the commands until "
            "2012-10), not mixer settings"
        )
    if not drivers:
        raise Refused(
            "the flight targets load no actuators driver, so nothing shows that "
            "supervision.c ran this table (MKK, AscTec v2 and pwm_supervision build it)"
        )
    converted = _mixer_firmware(airframe, drivers)
    if converted is not None:
        return converted
    unknown = [d for d in drivers if d.name not in SUPERVISION_DRIVERS]
    for driver in unknown:
        if driver.name in OTHER_DRIVERS:
            raise Refused(f"{driver.evidence}: {OTHER_DRIVERS[driver.name]}")
    if unknown:
        raise Refused(
            f"{unknown[0].evidence}: that driver is not one known to run supervision.c "
            "(MKK, AscTec v2, pwm_supervision), so the file does not show what read this table"
        )
    if len(names) > 1:
        raise Refused(
            f"the flight targets build several drivers ({', '.join(names)}), whose units "
            "for MIN/MAX_MOTOR differ; which one the section was written for is the user's call"
        )
    return LegacyBuild(drivers[0])


def _mixer_firmware(airframe: Airframe, drivers: list[Driver]) -> LegacyBuild | None:
    """The build of a firmware that already loads motor_mixing (the section was left
    behind when it was converted): its table is what the mixer was meant to read."""
    mixer = [m for m in airframe.modules if m.name == "motor_mixing"]
    if not mixer or len(drivers) != 1 or drivers[0].name not in MIXER_DRIVERS:
        return None
    modern = mixer[0].element.name == "module"
    driver = Driver(drivers[0].name, drivers[0].evidence, MIXER_ERA)
    return LegacyBuild(driver, modern, RUN_CALL) if modern else LegacyBuild(driver)
