"""AL101: the arrays' entry counts disagree with NB_MOTOR or each other."""

from __future__ import annotations

from collections import Counter
from typing import TYPE_CHECKING

from airlint.findings import Fix, Severity
from airlint.model.mixing import ARRAY_NAMES, MixingTable, mixing_tables
from airlint.rules.base import FixAvailability, Rule
from airlint.source.edits import replace_value

if TYPE_CHECKING:
    from airlint.rules.base import Context


class CoefCountMismatch(Rule):
    """An array's entry count differs from NB_MOTOR, or the arrays disagree in length.

    What it does: counts the entries of ROLL_COEF, PITCH_COEF, YAW_COEF and THRUST_COEF and
    compares them with NB_MOTOR and with one another.

    Why it matters: the arrays are ``static const int32_t x[NB_MOTOR]`` initialisers. Missing
    entries are silently zero-filled, so a motor gets no roll, pitch or thrust; extra entries only
    give a compiler warning.

    Failing example::

        <define name="NB_MOTOR" value="4"/>
        <define name="ROLL_COEF" value="{ 128, -128, -256, -128, 128, 256 }"/>

    Passing example::

        <define name="NB_MOTOR" value="6"/>
        <define name="ROLL_COEF" value="{ 128, -128, -256, -128, 128, 256 }"/>

    Fix safety: when all four arrays agree with one another, setting NB_MOTOR to their length is
    a safe fix. Otherwise there is no automatic fix.
    """

    code = "AL101"
    name = "coef-count-mismatch"
    severity = Severity.ERROR
    fix_availability = FixAvailability.SOMETIMES
    fix_applicability = "safe"

    @classmethod
    def check(cls, context: Context) -> None:
        for table in mixing_tables(context.airframe):
            if table.type_define is not None and table.preset_name is not None:
                continue  # the arrays are ignored (AL103)
            _check_counts(context, table)


def _check_counts(context: Context, table: MixingTable) -> None:
    lengths = {
        name: len(array.entries) for name, array in table.arrays.items() if array is not None
    }
    if not lengths:
        return
    nb_motor = table.nb_motor
    agreed = set(lengths.values())
    nb_define = table.section.lookup("NB_MOTOR")
    if len(agreed) == 1 and len(lengths) == len(ARRAY_NAMES):
        length = agreed.pop()
        if nb_motor is not None and nb_motor != length and nb_define and nb_define.value_attr:
            attribute = nb_define.value_attr
            context.report(
                CoefCountMismatch,
                attribute.value_start,
                attribute.value_end,
                f"NB_MOTOR is {nb_define.value}, but all four arrays have {length} entries",
                Fix(
                    "safe",
                    f"set NB_MOTOR to {length}",
                    (replace_value(context.document, attribute, str(length)),),
                ),
            )
        return
    reference = nb_motor if nb_motor is not None else Counter(lengths.values()).most_common(1)[0][0]
    for name, length in lengths.items():
        if length != reference:
            define = table.entry_define(name)
            assert define.value_attr is not None
            against = (
                f"NB_MOTOR is {int(reference)}"
                if nb_motor is not None
                else f"the other arrays have {int(reference)}"
            )
            context.report(
                CoefCountMismatch,
                define.value_attr.value_start,
                define.value_attr.value_end,
                f"{name} has {length} entries; {against}",
            )
