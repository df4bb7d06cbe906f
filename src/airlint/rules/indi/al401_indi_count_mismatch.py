"""AL401 indi-count-mismatch: per-actuator INDI arrays of different lengths, or not INDI_NUM_ACT."""

from __future__ import annotations

from collections import Counter

from airlint.findings import Fix, Severity
from airlint.model.indi import IndiTable
from airlint.rules.base import Context, FixAvailability, Rule
from airlint.rules.indi.shared import indi_of
from airlint.source.edits import replace_value


class IndiCountMismatch(Rule):
    """The per-actuator INDI arrays disagree in length, or with INDI_NUM_ACT.

    What it does: counts the entries of G1_ROLL, G1_PITCH, G1_YAW, G1_THRUST (or the rows of a
    ``G1`` matrix), G2, ACT_FREQ, ACT_IS_SERVO, ACT_IS_THRUSTER_X, ACT_PREF, ACT_RATE_LIMIT and
    WLS_WU, and compares them with INDI_NUM_ACT when a ``<configure>`` sets it, else with one
    another.

    Why it matters: they initialise ``float x[INDI_NUM_ACT]``: missing entries are silently zero,
    so an actuator gets no effectiveness (or a zero preference or rate limit); extra entries are
    dropped with a compiler warning. The build passes either way, hence a warning.

    Failing example::

        <configure name="INDI_NUM_ACT" value="4"/>
        <define name="G2" value="{-60, 60, -60}"/>

    Passing example::

        <configure name="INDI_NUM_ACT" value="4"/>
        <define name="G2" value="{-60, 60, -60, 60}"/>

    Fix safety: when every array has the same length and only INDI_NUM_ACT differs, setting
    INDI_NUM_ACT to that length is offered as an unsafe fix (the arrays may be the ones that
    are short). Otherwise no automatic fix.
    """

    code = "AL401"
    name = "indi-count-mismatch"
    severity = Severity.WARNING
    fix_availability = FixAvailability.SOMETIMES
    fix_applicability = "unsafe"

    @classmethod
    def check(cls, context: Context) -> None:
        table = context.shared(indi_of)
        if table is not None:
            _check_counts(context, table)


def _check_counts(context: Context, table: IndiTable) -> None:
    lengths = {name: len(found.array.entries) for name, found in table.arrays.items()}
    agreed = set(lengths.values())
    if table.num_act is not None and len(agreed) == 1 and table.num_act not in agreed:
        length = agreed.pop()
        element = table.num_act_element
        assert element is not None
        attribute = element.attr("value")
        fix = (
            None
            if attribute is None
            else Fix(
                "unsafe",
                f"set INDI_NUM_ACT to {length}",
                (replace_value(context.document, attribute, str(length)),),
            )
        )
        context.report(
            IndiCountMismatch,
            element.start,
            element.end,
            f"INDI_NUM_ACT is {table.num_act}, but all INDI arrays ({', '.join(lengths)}) have "
            f"{length} entries: the missing ones are zero",
            fix,
        )
        return
    reference = table.num_act
    if reference is None:
        if len(agreed) <= 1:
            return
        reference = Counter(lengths.values()).most_common(1)[0][0]
    against = (
        f"INDI_NUM_ACT is {table.num_act}"
        if table.num_act is not None
        else f"the other arrays have {reference}"
    )
    for name, length in lengths.items():
        if length != reference:
            array = table.arrays[name].array
            context.report(
                IndiCountMismatch,
                array.start,
                array.end,
                f"{name} has {length} entries; {against}",
            )
