"""AL202 thrust-coupling."""

from __future__ import annotations

from airlint.analysis.judgements import judge_tables
from airlint.analysis.repairs import MAX_REPAIR_MOTORS
from airlint.analysis.tables import AXES
from airlint.findings import Severity
from airlint.model.mixing import ARRAY_NAMES
from airlint.rules.base import Context, Rule


class ThrustCoupling(Rule):
    """A roll, pitch or yaw column does not sum to zero, so that axis changes total thrust.

    What it does: sums each of ROLL_COEF, PITCH_COEF and YAW_COEF. Rounding allows half a unit
    per motor; anything beyond is reported. When changing a single entry balances the column and
    makes the whole table fit a layout, the message names that entry and value.

    Why it matters: a roll command then also climbs or sinks. This is the symptom of a sign typo,
    and also of a 3-row table (the seed's method) for a layout whose rotor centroid is off the CG
    or whose spins do not balance; the thrust-decoupled 4-row model avoids it.

    Failing example (the seed's typo)::

        <define name="ROLL_COEF" value="{ 25, -25, 97, -97, 72, 72}"/>

    Passing example::

        <define name="ROLL_COEF" value="{ 25, -25, 97, -97, 72, -72}"/>

    Fix safety: no automatic fix without a declared layout; with one, AL204 fixes the entries.
    """

    code = "AL202"
    name = "thrust-coupling"
    severity = Severity.WARNING

    @classmethod
    def check(cls, context: Context) -> None:
        for judgement in context.shared(judge_tables):
            if not judgement.implied:
                continue
            count = judgement.columns.count
            for column in judgement.sums:
                name = ARRAY_NAMES[column.axis]
                define = judgement.columns.table.entry_define(name)
                message = (
                    f"{name} sums to {column.total}, not 0: a {AXES[column.axis]} command "
                    "changes total thrust"
                )
                if column.repair is not None:
                    index, value = column.repair
                    message += (
                        f"; {name}[{index}] = {value} would balance it and fit a layout exactly"
                    )
                elif judgement.consistent:
                    message += (
                        " (a 3-row table of a layout with the centroid off the CG or unbalanced "
                        "spins)"
                    )
                elif not column.searched:
                    message += (
                        f" (no single-entry repair was searched: the table has {count} motors, "
                        f"more than {MAX_REPAIR_MOTORS})"
                    )
                context.report(cls, define.element.start, define.element.end, message)
