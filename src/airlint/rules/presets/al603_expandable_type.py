"""AL603: a TYPE that --expand-type writes out as an explicit table."""

from __future__ import annotations

from airlint.findings import Severity
from airlint.fixers.presets import expand_fix
from airlint.model.mixing import mixing_tables
from airlint.rules.base import Context, FixAvailability, Rule


class ExpandableType(Rule):
    """TYPE selects a preset that ``airlint fix --expand-type`` writes out as an explicit table.

    What it does: with ``--expand-type``, reports each section whose TYPE names a preset and
    that has no table of its own.

    Why it matters: a preset cannot be edited; its explicit table (as ``airlint mix`` prints it)
    can, e.g. to move a motor or change the normalization.

    Failing example (with ``--expand-type``)::

        <define name="TYPE" value="QUAD_X"/>

    Passing example::

        <define name="NB_MOTOR" value="4"/>
        <define name="SCALE"    value="256"/>
        <define name="ROLL_COEF" value="{  181, -181, -181,  181 }"/>

    Fix safety: unsafe. The coefficients are the same, but the ``MOTOR_<POS>`` index macros
    exist only with TYPE, so the fix rewrites them in the command laws as numbers.
    """

    code = "AL603"
    name = "expandable-type"
    severity = Severity.INFO
    fix_availability = FixAvailability.SOMETIMES
    fix_applicability = "unsafe"

    @classmethod
    def check(cls, context: Context) -> None:
        if not context.options.fix_request.expand_type:
            return
        for table in mixing_tables(context.airframe):
            if table.legacy:
                continue  # AL109 migrates it first
            fix = expand_fix(context.document, context.airframe, table)
            define = table.type_define
            if fix is None or define is None:
                continue
            context.report(
                cls,
                define.element.start,
                define.element.end,
                f"TYPE {table.preset_name} can be expanded into its explicit table",
                fix,
            )
