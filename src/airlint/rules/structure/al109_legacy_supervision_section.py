"""AL109: a SUPERVISION_ section, dead since Paparazzi v5.0."""

from __future__ import annotations

import re
from dataclasses import replace

from airlint.findings import Severity
from airlint.model.airframe import Airframe, items
from airlint.model.includes import UNREADABLE, find_home
from airlint.model.mixing import MixingTable, mixing_tables
from airlint.rules.base import Context, FixAvailability, Rule
from airlint.rules.file.facts import include_walk


class LegacySupervisionSection(Rule):
    """A SUPERVISION_ section, which nothing has read since Paparazzi v5.0.

    What it does: reports ``prefix="SUPERVISION_"`` sections. A section that only holds the
    trims of an AscTec v1 driver (which mixes on the speed controllers and read nothing else),
    or that no driver of the airframe ran even in its era (heli actuators, a passthrough
    firmware, and no NPS target running supervision), is info: there is nothing to migrate,
    and the message says to delete it.

    Why it matters: the supervision code was replaced by motor_mixing in 2012; its defines are
    dead, so the aircraft flies with whatever MOTOR_MIXING_ settings it has, or fails to build.

    Failing example::

        <section name="SUPERVISION" prefix="SUPERVISION_">

    Passing example::

        <section name="MIXING" prefix="MOTOR_MIXING_">

    Fix safety: unsafe, and only where the file shows the legacy build ran the table (its
    actuators driver is one whose table the migration knows); ``airlint fix --unsafe-fixes``
    then migrates the section (TRIM_A/E/R to TRIM_ROLL/PITCH/YAW with the unit factor,
    MIN/MAX/STOP_MOTOR into the motor servos when the units agree, command laws rewritten) and
    lists every step it did, refused or left undone, each with the code ``check`` will report
    for it. Where the migration is refused (a driver that mixes on the speed controllers,
    ``FRONT_ROTOR_CW``, an unknown driver), the message says why and there is no fix. The
    sections that are info have no fix.
    """

    code = "AL109"
    name = "legacy-supervision-section"
    severity = Severity.WARNING
    fix_availability = FixAvailability.SOMETIMES
    fix_applicability = "unsafe"

    @classmethod
    def check(cls, context: Context) -> None:
        legacy = [table for table in mixing_tables(context.airframe) if table.legacy]
        if not legacy:
            return
        from airlint.fixers.supervision import supervision_fix  # noqa: PLC0415 (legacy only)

        makefile = _makefile_text(context.airframe)  # once per file, not once per section
        nps = "NPS_NO_SUPERVISION" not in makefile and _runs_nps(context.airframe, makefile)
        home = find_home(context.path, context.options.paparazzi_home)
        included = _included(context)
        for table in legacy:
            element = table.section.element
            dead = _dead_in_its_era(context.airframe, table, makefile, nps)
            before = len(context.findings)
            if dead is None:
                message = (
                    "SUPERVISION_ section is dead since Paparazzi v5.0; migrate it to "
                    'name="MIXING" prefix="MOTOR_MIXING_"'
                )
                fix = supervision_fix(context.document, context.airframe, table, home, included)
                if fix is not None and not fix.edits:  # a refusal: its reason, and no fix
                    message, fix = f"{message} by hand ({fix.message})", None
                context.report(cls, element.start, element.end, message, fix)
                continue
            context.report(
                cls,
                element.start,
                element.end,
                f"SUPERVISION_ section {dead}; MOTOR_MIXING_ has no equivalent: delete it "
                "rather than migrate it",
            )
            configured = cls.code in context.options.severities
            if not configured and len(context.findings) > before:
                context.findings[-1] = replace(context.findings[-1], severity=Severity.INFO)


_TABLE_DEFINES = ("NB_MOTOR", "FRONT_ROTOR_CW")
_ASCTEC_V1_RE = re.compile(r"booz2_actuators_asctec\.makefile|\bactuators_asctec\.c\b")
_NPS_RE = re.compile(r"simulator_nps\.makefile|\bnps\b", re.IGNORECASE)


def _makefile_text(airframe: Airframe) -> str:
    """The raw ``<makefile>`` text of the airframe, its ``#`` comment lines left out."""
    root = airframe.root
    if root is None:
        return ""
    document = airframe.document
    parts: list[str] = []
    for element in (item for item in items(root) if item.name == "makefile"):
        if element.close is not None:
            text = document.text(element.end, element.close[0])
            parts.extend(line for line in text.splitlines() if not line.lstrip().startswith("#"))
    return "\n".join(parts)


def _dead_in_its_era(
    airframe: Airframe, table: MixingTable, makefile: str, nps: bool
) -> str | None:
    """Why the section was read by nothing even before v5.0 (None when its driver read it).

    Only the trims of an AscTec v1 driver, which mixes on the speed controllers and read
    SUPERVISION_TRIM_A/E/R alone (until 2012); or no actuators driver that ran supervision at
    all (heli, or a passthrough firmware) and no NPS target that ran it. ``makefile`` is
    :func:`_makefile_text` and ``nps`` whether an NPS target ran supervision, both per file.
    """
    names = [define.name for define in table.section.defines]
    has_table = any(name in _TABLE_DEFINES or name.endswith("_COEF") for name in names)
    actuators = [module for module in airframe.modules if module.name == "actuators"]
    if not has_table:
        asctec_v1 = any((module.type or "").lower() == "asctec" for module in actuators) or bool(
            _ASCTEC_V1_RE.search(makefile)
        )
        if asctec_v1 and "ASCTEC_V2" not in makefile.upper():
            return "holds only trims for the AscTec v1 driver, which mixes on the speed controllers"
    if nps:
        return None  # the booz-era simulator ran supervision
    firmwares = {(element.get("name") or "").lower() for element in airframe.firmware_elements}
    if actuators and all((module.type or "").lower() == "heli" for module in actuators):
        return "was read by nothing even in its era: the heli actuators never ran supervision"
    if not actuators and "actuators" not in makefile and firmwares & _NO_MIXER_FIRMWARES:
        return "was read by nothing even in its era: its firmware runs no mixer"
    return None


_NO_MIXER_FIRMWARES = {"lisa_passthrough", "fixedwing"}


def _runs_nps(airframe: Airframe, makefile: str) -> bool:
    """Whether a target of the airframe is the NPS simulator."""
    if _NPS_RE.search(makefile):
        return True
    root = airframe.root
    if root is None:
        return False
    return any(
        (element.get("name") or "").lower() == "nps" or (element.get("type") or "") == "nps"
        for element in root.iter()
        if element.name in ("target", "subsystem", "module")
    )


def _included(context: Context) -> list[Airframe] | None:
    """The airframes the file's includes bring, or None when one of them could not be read."""
    if not context.airframe.includes:
        return []
    walk = context.shared(include_walk)
    looks = walk.trace.looks
    if walk.problems or not looks:
        return None
    if any(look.resolution.kind != "ok" or look.digest == UNREADABLE for look in looks):
        return None  # missing from a partial tree, or unreadable: it may load anything
    return walk.airframes
