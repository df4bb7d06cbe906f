"""AL105: MIN_MOTOR or MAX_MOTOR in a MOTOR_MIXING_ section stops the build."""

from __future__ import annotations

from airlint.findings import Severity
from airlint.model.mixing import mixing_tables
from airlint.rules.base import Context, FixAvailability, Rule


class RemovedDefine(Rule):
    """MOTOR_MIXING_MIN_MOTOR or MOTOR_MIXING_MAX_MOTOR is defined; the build stops with ``#error``.

    What it does: reports MIN_MOTOR and MAX_MOTOR in a MOTOR_MIXING_ section.

    Why it matters: since 2013 motor_mixing.h has ``#error "MIN_MOTOR and MAX_MOTOR have to be
    set via neutral/max of the respective servo"``.

    Failing example::

        <define name="MIN_MOTOR" value="3"/>

    Passing example::

        <servo name="FRONT" no="0" min="0" neutral="3" max="200"/>

    Fix safety: no automatic fix here; the SUPERVISION_ migration moves these values into the
    servos.
    """

    code = "AL105"
    name = "removed-define"
    severity = Severity.ERROR
    fix_availability = FixAvailability.NEVER

    @classmethod
    def check(cls, context: Context) -> None:
        for table in mixing_tables(context.airframe):
            if table.legacy:
                continue  # a dead SUPERVISION_ section is AL109's
            for name in REMOVED_DEFINES:
                define = table.section.lookup(name)
                if define is not None:
                    context.report(
                        cls,
                        define.element.start,
                        define.element.end,
                        f"MOTOR_MIXING_{name} stops the build with #error; set it as the motor "
                        "servos' " + ("neutral" if name == "MIN_MOTOR" else "max"),
                    )


REMOVED_DEFINES = ("MIN_MOTOR", "MAX_MOTOR")
