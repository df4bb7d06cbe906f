"""AL202 thrust-coupling."""

from __future__ import annotations

from airlint.analysis.judgements import judge_tables
from airlint.analysis.repairs import MAX_REPAIR_MOTORS, alternatives, repair_fix
from airlint.analysis.tables import AXES
from airlint.findings import Severity
from airlint.model.mixing import ARRAY_NAMES
from airlint.rules.base import Context, FixAvailability, Rule


class ThrustCoupling(Rule):
    """A roll, pitch or yaw column does not sum to zero, so that axis changes total thrust.

    What it does: sums each of ROLL_COEF, PITCH_COEF and YAW_COEF. Rounding allows half a unit
    per motor; anything beyond is reported. When the table fits no layout, every single-entry
    change (sign, zero, the value that balances the column) is tried: when exactly one makes the
    whole table fit a layout of identical rotors, the message names it; when several do, it names
    them all; it never guesses. When none does (or none is searched), but the column has one
    entry beyond SCALE and the others within it, that entry is named as the probable typo (and
    AL106 leaves it to this finding). A table that coaxial rotors with thrust factors explain is
    AL203's, at info (with unequal rotors a column need not sum to zero).

    A table whose all-zero axes the command laws drive outside the mixer (a tricopter's yaw
    servo, a tailsitter's elevons) is not read back, but the columns it does drive must still
    sum to zero: those that do not are reported, with no repair named; at error when the
    columns it drives and THRUST_COEF are then linearly dependent (an axis has no moment of
    its own, whatever the layout).

    Why it matters: a roll command then also climbs or sinks. This is the symptom of a sign typo,
    and also of a 3-row table (the seed's method) for a layout whose rotor centroid is off the CG
    or whose spins do not balance; the thrust-decoupled 4-row model avoids it.

    Severity: an error when exactly one single-entry change makes the table fit a layout
    exactly: the evidence is then exact, one rotor pushes the wrong way on that axis, and the
    aircraft flips on take-off; and when the four columns (or, for a table not read back, the
    columns it drives with thrust) are linearly dependent: an axis then has no moment of its
    own whatever the layout, as in a ``+`` quad whose two side motors share their roll sign. A warning otherwise (several repairs fit, none does, or a 3-row
    table of a real layout: the axis only couples with thrust).

    Failing example (the seed's typo)::

        <define name="ROLL_COEF" value="{ 25, -25, 97, -97, 72, 72}"/>

    Passing example::

        <define name="ROLL_COEF" value="{ 25, -25, 97, -97, 72, -72}"/>

    Fix safety: unsafe, and only when exactly one single-entry change makes the table fit: the
    layout is inferred from the table, not declared. With a declared layout AL204 fixes the
    entries (safe).
    """

    code = "AL202"
    name = "thrust-coupling"
    severity = Severity.WARNING
    fix_availability = FixAvailability.SOMETIMES
    fix_applicability = "unsafe"

    @classmethod
    def check(cls, context: Context) -> None:
        for judgement in context.shared(judge_tables):
            for column in judgement.unjudged_sums:  # a table whose other axes are elsewhere
                name = ARRAY_NAMES[column.axis]
                define = judgement.columns.table.entry_define(name)
                message = (
                    f"{name} sums to {column.total}, not 0: a {AXES[column.axis]} command "
                    "changes total thrust"
                )
                severity = None
                if judgement.unjudged_dependent:
                    message += (
                        ", and the columns the table drives are linearly dependent with "
                        "THRUST_COEF: some axis cannot be controlled, whatever the layout"
                    )
                    severity = Severity.ERROR
                message += (
                    " (no layout is read back from this table: its other axes are driven "
                    "outside the mixer)"
                )
                context.report(
                    cls, define.element.start, define.element.end, message, None, severity
                )
            implied = judgement.implied
            if implied is None or implied.coaxial is not None:
                continue  # a table of coaxial thrust factors: AL203 reports them
            count = judgement.columns.count
            relevant = implied.relevant_repairs
            for column in implied.sums:
                name = ARRAY_NAMES[column.axis]
                define = judgement.columns.table.entry_define(name)
                message = (
                    f"{name} sums to {column.total}, not 0: a {AXES[column.axis]} command "
                    "changes total thrust"
                )
                fix, severity = None, None
                mine = [r for r in relevant if r.column == column.axis]
                if mine and len(relevant) == 1:
                    repair = mine[0]
                    balanced = abs(column.total - repair.old + repair.value) <= count / 2
                    effect = "balance it and fit" if balanced else "make the table fit"
                    message += f"; {repair.text} would {effect} a layout exactly"
                    fix = repair_fix(context.document, judgement.columns, repair)
                    severity = Severity.ERROR  # one entry is wrong, and which one is known
                elif mine:
                    message += "; " + alternatives(relevant)
                elif column.axis in judgement.beyond_scale:
                    index = judgement.beyond_scale[column.axis]
                    value = judgement.columns.values[column.axis][index]
                    message += (
                        f"; {name}[{index}] = {value} is beyond SCALE "
                        f"{judgement.columns.scale}, the column's other entries within it: "
                        "probably the typo"
                    )
                elif implied.consistent:
                    message += (
                        " (a 3-row table of a layout with the centroid off the CG or unbalanced "
                        "spins)"
                    )
                elif not implied.searched:
                    message += (
                        f" (no single-entry repair was searched: the table has {count} motors, "
                        f"more than {MAX_REPAIR_MOTORS})"
                    )
                if judgement.dependent:
                    message += (
                        "; the four columns are linearly dependent: some axis cannot be "
                        "controlled, whatever the layout"
                    )
                    severity = Severity.ERROR
                context.report(
                    cls, define.element.start, define.element.end, message, fix, severity
                )
