"""AL109: a SUPERVISION_ section, dead since Paparazzi v5.0."""

from __future__ import annotations

from typing import TYPE_CHECKING

from airlint.findings import Severity
from airlint.migrations.supervision import supervision_fix
from airlint.model.mixing import mixing_tables
from airlint.rules.base import Rule

if TYPE_CHECKING:
    from airlint.rules.base import Context


class LegacySupervisionSection(Rule):
    """A SUPERVISION_ section, which nothing has read since Paparazzi v5.0.

    What it does: reports ``prefix="SUPERVISION_"`` sections.

    Why it matters: the supervision code was replaced by motor_mixing in 2012; its defines are
    dead, so the aircraft flies with whatever MOTOR_MIXING_ settings it has, or fails to build.

    Failing example::

        <section name="SUPERVISION" prefix="SUPERVISION_">

    Passing example::

        <section name="MIXING" prefix="MOTOR_MIXING_">

    Fix safety: unsafe; ``airlint fix --unsafe-fixes`` migrates the section (TRIM_A/E/R to
    TRIM_ROLL/PITCH/YAW, MIN/MAX/STOP_MOTOR into the motor servos, command laws rewritten) and
    lists every step it could not prove.
    """

    code = "AL109"
    name = "legacy-supervision-section"
    severity = Severity.WARNING

    @classmethod
    def check(cls, context: Context) -> None:
        for table in mixing_tables(context.airframe):
            if table.legacy:
                element = table.section.element
                context.report(
                    cls,
                    element.start,
                    element.end,
                    "SUPERVISION_ section is dead since Paparazzi v5.0; migrate it to "
                    'name="MIXING" prefix="MOTOR_MIXING_"',
                    supervision_fix(context.document, context.airframe, table),
                )
