"""AL201 uncontrollable-table."""

from __future__ import annotations

from airlint.analysis.judgements import judge_tables
from airlint.findings import Severity
from airlint.model.mixing import ARRAY_NAMES
from airlint.rules.base import Context, FixAvailability, Rule


class UncontrollableTable(Rule):
    """The table has rank < 3, so some axis cannot be controlled.

    What it does: computes the rank of the roll, pitch and yaw columns. A table whose all-zero
    axes are driven outside the mixer (a tricopter's yaw servo) is judged on the columns it
    drives with THRUST_COEF, which must be linearly independent; where one of them does not
    sum to zero, AL202 reports the cause.

    Why it matters: an all-zero yaw column, two identical columns or an all-zero table leaves the
    vehicle with no authority on an axis; it will not fly.

    Failing example::

        <define name="YAW_COEF" value="{ 0, 0, 0, 0 }"/>

    Passing example::

        <define name="YAW_COEF" value="{ -128, 128, -128, 128 }"/>

    Fix safety: no automatic fix.
    """

    code = "AL201"
    name = "uncontrollable-table"
    severity = Severity.ERROR
    fix_availability = FixAvailability.NEVER

    @classmethod
    def check(cls, context: Context) -> None:
        for judgement in context.shared(judge_tables):
            readback = judgement.readback
            if judgement.unjudged_dependent and not judgement.unjudged_sums:
                element = judgement.columns.table.section.element
                context.report(
                    cls,
                    element.start,
                    element.end,
                    "the columns the table drives are linearly dependent with THRUST_COEF: "
                    "some axis cannot be controlled (its other axes are driven outside the "
                    "mixer)",
                )
            if readback is None or readback.rank >= 3:
                continue
            values = judgement.columns.values
            zero = [ARRAY_NAMES[i] for i in range(3) if not any(values[i])]
            why = (
                f"{', '.join(zero)} {'is' if len(zero) == 1 else 'are'} all zero"
                if zero
                else "the roll, pitch and yaw columns are linearly dependent"
            )
            element = judgement.columns.table.section.element
            context.report(
                cls,
                element.start,
                element.end,
                f"the table has rank {readback.rank} < 3 ({why}): some axis cannot be controlled",
            )
