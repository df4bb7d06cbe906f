"""AL104: TYPE names no motor-mixing preset."""

from __future__ import annotations

from airlint.findings import Severity, excerpt
from airlint.model.mixing import PRESET_NAMES, mixing_tables
from airlint.rules.base import Context, FixAvailability, Rule


class UnknownMixingType(Rule):
    """TYPE is not one of the six presets (QUAD_PLUS, QUAD_X, HEXA_X, HEXA_PLUS, OCTO_X, OCTO_PLUS) or 1-6.

    What it does: checks the value of MOTOR_MIXING_TYPE.

    Why it matters: an unknown TYPE leaves NB_MOTOR and the arrays undefined and the build fails.
    ``QUAD_X_CCW`` existed only in 2015; ``H120`` and ``HR120`` are swashplate types
    (``SW_MIXING_TYPE``), not motor-mixing presets.

    Failing example::

        <define name="TYPE" value="QUAD_X_CCW"/>

    Passing example::

        <define name="TYPE" value="QUAD_X"/>
        <define name="REVERSE" value="TRUE"/>

    Fix safety: no automatic fix.
    """

    code = "AL104"
    name = "unknown-mixing-type"
    severity = Severity.ERROR
    fix_availability = FixAvailability.NEVER

    @classmethod
    def check(cls, context: Context) -> None:
        for table in mixing_tables(context.airframe):
            define = table.type_define
            if define is None or table.preset_name is not None:
                continue
            value = (define.value or "").strip()
            hint = ""
            if value.upper().startswith("QUAD_X_"):
                hint = "; use QUAD_X with REVERSE TRUE for the opposite spin"
            elif value.upper() in ("H120", "HR120"):
                hint = "; that is a swashplate type, set as SW_MIXING_TYPE"
            span = define.value_attr or define.name_attr
            context.report(
                cls,
                span.value_start,
                span.value_end,
                f"TYPE {excerpt(value)} is not one of {', '.join(PRESET_NAMES)} or 1-6{hint}",
            )
