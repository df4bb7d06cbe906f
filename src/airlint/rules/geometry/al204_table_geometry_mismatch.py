"""AL204 table-geometry-mismatch."""

from __future__ import annotations

from airlint.analysis.judgements import CountJudgement, judge_miscounted, judge_tables
from airlint.findings import Fix, Severity
from airlint.model.mixing import ARRAY_NAMES
from airlint.rules.base import Context, FixAvailability, Rule
from airlint.source.edits import replace_entry


class TableGeometryMismatch(Rule):
    """An entry differs by more than ±1 from the table recomputed from the declared layout.

    What it does: with a declared layout (``--geometry``, a sidecar ``<stem>.geometry.toml``, or
    the preset that TYPE names) it recomputes the table under the normalization and model that fit
    the file best, at the file's SCALE, with the declared rotors' ``thrust`` and ``torque``
    factors (coaxial lower rotors in a wake, different propellers), and reports each array with
    wrong entries, giving the expected value of each.

    Where NB_MOTOR disagrees with the arrays (AL101), it compares what the counts allow, and
    says which: all the rows with a layout of as many rotors as the arrays, or, with a layout of
    NB_MOTOR rotors, the rows the mixer has (the first ones) with its first rotors; with a
    layout of neither count, it says so. These findings carry no fix: AL101's comes first.

    Why it matters: a wrong sign or a swapped motor in the table is a crash on take-off.

    Failing example (seed hexa declared)::

        <define name="ROLL_COEF" value="{ 25, -25, 97, -97, 72, 72}"/>

    Passing example::

        <define name="ROLL_COEF" value="{ 25, -25, 97, -97, 72, -72}"/>

    Fix safety: safe; the wrong entries (and only those) are replaced by the recomputed values
    under the file's own convention and SCALE, keeping the column widths.
    """

    code = "AL204"
    name = "table-geometry-mismatch"
    severity = Severity.ERROR
    fix_availability = FixAvailability.SOMETIMES
    fix_applicability = "safe"

    @classmethod
    def check(cls, context: Context) -> None:
        for miscounted in context.shared(judge_miscounted):
            _check_miscounted(context, miscounted)
        for judgement in context.shared(judge_tables):
            declared = judgement.declared
            if declared is None or not judgement.full_rank:
                continue
            columns = judgement.columns
            count = columns.count
            source = declared.source or "the declared layout"
            if len(declared.rotors) != count:
                define = columns.table.entry_define("ROLL_COEF")
                context.report(
                    cls,
                    define.element.start,
                    define.element.end,
                    f"the table has {count} motors; {source} has {len(declared.rotors)} rotors",
                )
                continue
            comparison = judgement.comparison
            if comparison is None or comparison.best is None:
                continue
            best = comparison.best
            convention = (
                f"{best.normalization} normalization, {best.model} model, SCALE {columns.scale}"
            )
            for column in range(4):
                wrong = comparison.wrong[column]
                if not wrong:
                    continue
                name = ARRAY_NAMES[column]
                array = columns.array(column)
                entries = [array.entries[index] for index in wrong]
                expected = [comparison.rounded[column][index] for index in wrong]
                listed = "; ".join(
                    f"{name}[{index}] is {entry.text}, the layout implies {value}"
                    for index, entry, value in zip(wrong, entries, expected)
                )
                fix = None
                if columns.table.preset_name is None:  # arrays a TYPE overrides: AL103's
                    edits = tuple(
                        replace_entry(context.document, e, v) for e, v in zip(entries, expected)
                    )
                    plural = "y" if len(wrong) == 1 else "ies"
                    fix = Fix("safe", f"set {len(wrong)} {name} entr{plural} from {source}", edits)
                context.report(
                    cls,
                    entries[0].start,
                    entries[-1].end,
                    f"{listed} (from {source}, {convention})",
                    fix,
                )


def _check_miscounted(context: Context, judgement: CountJudgement) -> None:
    """A table that AL101 reports, compared with its layout as far as the counts allow."""
    columns, declared = judgement.columns, judgement.declared
    count, rotors, nb_motor = columns.count, len(declared.rotors), judgement.nb_motor
    source = declared.source or "the declared layout"
    counts = f"NB_MOTOR is {nb_motor} but the arrays have {count} entries, AL101"
    comparison = judgement.comparison
    if comparison is None:
        define = columns.table.entry_define("ROLL_COEF")
        context.report(
            TableGeometryMismatch,
            define.element.start,
            define.element.end,
            f"{counts}; {source} has {rotors} rotors, neither count: the table cannot be "
            "compared with it",
        )
        return
    if comparison.best is None:
        return
    rows = judgement.rows
    if judgement.against == "arrays":
        which = (
            f"the {count} rows compared with the {rotors} rotors of {source}, as many as the arrays"
        )
    elif count < nb_motor:
        which = (
            f"rows 0-{rows - 1} compared with the first {rows} of the {rotors} rotors of "
            f"{source}, as many as NB_MOTOR; motors {rows}-{rotors - 1} have no row"
        )
    else:
        which = (
            f"the first {rows} rows, which the mixer reads, compared with the {rotors} rotors "
            f"of {source}, as many as NB_MOTOR"
        )
    best = comparison.best
    convention = f"{best.normalization} normalization, {best.model} model, SCALE {columns.scale}"
    for column in range(4):
        wrong = comparison.wrong[column]
        if not wrong:
            continue
        name = ARRAY_NAMES[column]
        entries = [columns.array(column).entries[index] for index in wrong]
        listed = "; ".join(
            f"{name}[{index}] is {entry.text}, the layout implies {comparison.rounded[column][index]}"
            for index, entry in zip(wrong, entries)
        )
        context.report(
            TableGeometryMismatch,
            entries[0].start,
            entries[-1].end,
            f"{listed} ({counts}: {which}; {convention})",
        )
