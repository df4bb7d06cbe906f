"""AL108: a coefficient entry airlint cannot evaluate."""

from __future__ import annotations

from airlint.analysis.scale import thrust_spreads_around_scale
from airlint.findings import Severity, excerpt
from airlint.model.mixing import explicit_tables
from airlint.rules.base import Context, FixAvailability, Rule


class UnevaluatedCoef(Rule):
    """A coefficient entry is an expression airlint cannot evaluate.

    What it does: reports entries that are neither numbers (decimal, hexadecimal such as
    ``0x10``, octal such as ``010``, or floating) nor simple expressions of numbers, the
    section's own defines (``MOTOR_MIXING_SCALE``) and ``MAX_PPRZ``. Numbers beyond an
    ``int32_t`` are AL111's.

    Why it matters: airlint cannot check a table it cannot evaluate; the geometry rules skip it.

    Failing example::

        <define name="ROLL_COEF" value="{ MY_ROLL_GAIN, -256, 0, 256 }"/>

    Passing example::

        <define name="ROLL_COEF" value="{ MOTOR_MIXING_SCALE, -256, 0, 256 }"/>

    Fix safety: no automatic fix.
    """

    code = "AL108"
    name = "unevaluated-coef"
    severity = Severity.INFO
    fix_availability = FixAvailability.NEVER

    @classmethod
    def check(cls, context: Context) -> None:
        for table in explicit_tables(context.airframe):  # a preset's: AL103
            for name, array in table.arrays.items():
                if name == "THRUST_COEF" and thrust_spreads_around_scale(array, table.scale):
                    continue  # a thrust-decoupled column (AL106 leaves it alone too)
                define = table.section.lookup(name)
                if define is None or define.value_attr is None:
                    continue
                if array is None:
                    attribute = define.value_attr
                    context.report(
                        cls,
                        attribute.value_start,
                        attribute.value_end,
                        f"{name} is not a C array initialiser",
                    )
                    continue
                for index, entry in enumerate(array.entries):
                    if entry.value is None and not entry.overflow:  # an overflow: AL111
                        context.report(
                            cls,
                            entry.start,
                            entry.end,
                            f"{name}[{index}] {excerpt(entry.text)} cannot be evaluated",
                        )
