"""AL602: a table that follows another normalization than the wanted one."""

from __future__ import annotations

from airlint.findings import Severity
from airlint.fixers.renormalize import renormalize
from airlint.model.mixing import mixing_tables
from airlint.rules.base import Context, FixAvailability, Rule


class OtherNormalization(Rule):
    """The table follows another normalization than the configured (or requested) one.

    What it does: with ``normalization = "paparazzi|wiki|per-axis"`` in the configuration, or
    ``airlint fix --normalization``, finds the convention the table follows (against the declared
    layout, else the implied one) and recomputes the table under the wanted one at the file's
    SCALE. Without either it reports nothing.

    Why it matters: the normalization is part of the loop gain: converting a table changes the
    roll, pitch and yaw gains by a factor per axis, which the stabilization gains must absorb.

    Failing example (with ``normalization = "paparazzi"``)::

        <define name="ROLL_COEF" value="{ 25, -25, 97, -97, 72, -72 }"/>

    Passing example (the same hexa under the paparazzi normalization)::

        <define name="ROLL_COEF"  value="{  67,  -67, 256, -256, 189, -189 }"/>
        <define name="PITCH_COEF" value="{ -197, -197,   0,    0, 197,  197 }"/>
        <define name="YAW_COEF"   value="{ -77,   77, 128, -128, -57,   57 }"/>

    Fix safety: unsafe; the message gives the per-axis factors (``roll x1.41, pitch x1.41,
    yaw x0.5``) to multiply the stabilization gains by. There is no fix when the layout is only
    implied and does not determine the new table (paparazzi and per-axis tables lose the
    layout's scale, per-axis also its aspect): declare it with ``--geometry``. From an implied
    layout the new entries carry the old table's rounding (within 1 of the exact values).
    """

    code = "AL602"
    name = "other-normalization"
    severity = Severity.INFO
    fix_availability = FixAvailability.SOMETIMES
    fix_applicability = "unsafe"

    @classmethod
    def check(cls, context: Context) -> None:
        target = context.options.fix_request.normalization or context.options.normalization
        if target is None:
            return
        for table in mixing_tables(context.airframe):
            if table.legacy:
                continue  # AL109 migrates it first
            result = renormalize(context.document, table, context.geometry, target)
            if result is None:
                continue
            element = table.section.element
            context.report(
                cls,
                element.start,
                element.end,
                f"the table follows the {result.current} normalization, not {target}"
                + (f" (no automatic fix: {result.why_not})" if result.why_not else ""),
                result.fix,
            )
