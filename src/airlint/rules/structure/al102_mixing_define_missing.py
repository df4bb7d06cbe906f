"""AL102: a mixing section without TYPE lacks a define of its table."""

from __future__ import annotations

from airlint.findings import Severity
from airlint.model.mixing import ARRAY_NAMES, mixing_tables
from airlint.rules.base import Context, FixAvailability, Rule


class MixingDefineMissing(Rule):
    """A section without TYPE lacks NB_MOTOR, SCALE or one of the four coefficient arrays.

    What it does: without a preset TYPE, motor_mixing needs NB_MOTOR, SCALE, ROLL_COEF,
    PITCH_COEF, YAW_COEF and THRUST_COEF. It reports each one that is missing.

    Why it matters: the build fails with ``'MOTOR_MIXING_NB_MOTOR' undeclared`` or similar.

    Failing example::

        <section name="MIXING" prefix="MOTOR_MIXING_">
          <define name="NB_MOTOR" value="4"/>
          <define name="ROLL_COEF" value="{ 181, -181, -181, 181 }"/>
        </section>

    Passing example::

        <section name="MIXING" prefix="MOTOR_MIXING_">
          <define name="TYPE" value="QUAD_X"/>
        </section>

    Fix safety: no automatic fix.
    """

    code = "AL102"
    name = "mixing-define-missing"
    severity = Severity.ERROR
    fix_availability = FixAvailability.NEVER

    @classmethod
    def check(cls, context: Context) -> None:
        for table in mixing_tables(context.airframe):
            if table.type_define is not None or table.legacy:
                continue  # a dead SUPERVISION_ section often held only trims (AL109)
            missing = [
                name
                for name in ("NB_MOTOR", "SCALE", *ARRAY_NAMES)
                if table.section.lookup(name) is None
            ]
            if missing:
                element = table.section.element
                context.report(
                    cls,
                    element.start,
                    element.end,
                    f"section has no TYPE and lacks {', '.join(missing)}",
                )
