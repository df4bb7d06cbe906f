"""AL103: TYPE set together with explicit arrays, which it overrides."""

from __future__ import annotations

from airlint.findings import Severity
from airlint.fixers.table_fixes import prefer_fix
from airlint.model.mixing import mixing_tables
from airlint.rules.base import Context, FixAvailability, Rule


class TypeOverridesTable(Rule):
    """TYPE is set together with explicit arrays; the preset wins and the arrays are ignored.

    What it does: reports explicit coefficient arrays (and NB_MOTOR or SCALE) in a section that
    also selects a preset with TYPE.

    Why it matters: ``motor_mixing_types.h`` redefines the preset's macros after the airframe
    header, so the compiler silently uses the preset and the hand-written table is dead code
    that looks authoritative.

    Failing example::

        <define name="TYPE" value="QUAD_X"/>
        <define name="ROLL_COEF" value="{ 256, -256, -256, 256 }"/>

    Passing example::

        <define name="TYPE" value="QUAD_X"/>

    Fix safety: unsafe; ``airlint fix --unsafe-fixes --prefer type|table`` keeps one of the two.
    """

    code = "AL103"
    name = "type-overrides-table"
    severity = Severity.WARNING
    fix_availability = FixAvailability.SOMETIMES
    fix_applicability = "unsafe"

    @classmethod
    def check(cls, context: Context) -> None:
        for table in mixing_tables(context.airframe):
            define = table.type_define
            if define is None or table.preset_name is None:
                continue
            value = (define.value or "").strip()
            section = table.section
            overridden = table.explicit_arrays() + [
                d for d in (section.lookup("NB_MOTOR"), section.lookup("SCALE")) if d
            ]
            prefer = context.options.fix_request.prefer
            fix = prefer_fix(context.document, context.airframe, table, prefer)
            for item in sorted(overridden, key=lambda d: d.element.start):
                context.report(
                    cls,
                    item.element.start,
                    item.element.end,
                    f"{item.name} is ignored: TYPE {value} redefines it (the preset wins)",
                    fix,
                )
