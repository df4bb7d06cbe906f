"""AL204 table-geometry-mismatch."""

from __future__ import annotations

from airlint.analysis.judgements import judge_tables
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
