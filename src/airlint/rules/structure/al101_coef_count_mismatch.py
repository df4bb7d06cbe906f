"""AL101: the arrays' entry counts disagree with NB_MOTOR or each other."""

from __future__ import annotations

from collections import Counter

from airlint.analysis.tables import declared_layout
from airlint.findings import Fix, Severity, excerpt
from airlint.model.airframe import Define
from airlint.model.coefs import evaluate_unbounded, names_something
from airlint.model.mixing import MixingTable, explicit_tables
from airlint.rules.base import Context, FixAvailability, Rule
from airlint.source.edits import replace_value


class CoefCountMismatch(Rule):
    """An array's entry count differs from NB_MOTOR, or the arrays disagree in length.

    What it does: counts the entries of ROLL_COEF, PITCH_COEF, YAW_COEF and THRUST_COEF and
    compares them with NB_MOTOR and with one another. An NB_MOTOR it cannot evaluate (empty,
    not a number, beyond any array size) is reported too, rather than skipped; one that names
    a macro, perhaps defined outside the file, is a warning.

    Why it matters: the arrays are ``static const int32_t x[NB_MOTOR]`` initialisers. Missing
    entries are silently zero-filled, so a motor gets no roll, pitch or thrust; extra entries only
    give a compiler warning.

    Failing example::

        <define name="NB_MOTOR" value="4"/>
        <define name="ROLL_COEF" value="{ 128, -128, -256, -128, 128, 256 }"/>

    Passing example::

        <define name="NB_MOTOR" value="6"/>
        <define name="ROLL_COEF" value="{ 128, -128, -256, -128, 128, 256 }"/>

    With a declared layout (``--geometry`` or a sidecar) the message says whose count it has;
    AL204 compares the rows with it as far as the counts allow.

    Fix safety: when all four arrays agree with one another, setting NB_MOTOR to their length is
    a safe fix (not when NB_MOTOR names a macro, nor when the declared layout has NB_MOTOR
    rotors: the arrays then lack rows, or have rows to spare). Otherwise there is no
    automatic fix.
    """

    code = "AL101"
    name = "coef-count-mismatch"
    severity = Severity.ERROR
    fix_availability = FixAvailability.SOMETIMES
    fix_applicability = "safe"

    @classmethod
    def check(cls, context: Context) -> None:
        for table in explicit_tables(context.airframe):  # a preset's: AL103
            _check_counts(context, table)


def _check_counts(context: Context, table: MixingTable) -> None:
    lengths = {
        name: len(array.entries) for name, array in table.arrays.items() if array is not None
    }
    if not lengths:
        return
    nb_motor = table.nb_motor
    nb_define = table.section.lookup("NB_MOTOR")
    length = table.common_length
    all_agree = length is not None
    if nb_motor is None and nb_define is not None and nb_define.value_attr is not None:
        _unevaluated_nb_motor(context, table, nb_define, lengths, all_agree)
    if length is not None:
        if nb_motor is not None and nb_motor != length and nb_define and nb_define.value_attr:
            attribute = nb_define.value_attr
            message = f"NB_MOTOR is {nb_define.value}, but all four arrays have {length} entries"
            fix: Fix | None = Fix(
                "safe",
                f"set NB_MOTOR to {length}",
                (replace_value(context.document, attribute, str(length)),),
            )
            declared = declared_layout(context.geometry, table)
            if declared is not None:
                source, rotors = declared.source or "the declared layout", len(declared.rotors)
                if rotors == length:
                    message += f"; {source} has {rotors} rotors too"
                elif rotors == nb_motor:  # the layout says the arrays are what is wrong
                    rows = (
                        f"lack rows for motors {length}-{rotors - 1}"
                        if length < rotors
                        else f"have rows to spare (the mixer drops rows {rotors}-{length - 1})"
                    )
                    message += (
                        f"; {source} has {rotors} rotors, as NB_MOTOR says: the arrays {rows}, "
                        "so NB_MOTOR is left as it is"
                    )
                    fix = None
            context.report(
                CoefCountMismatch, attribute.value_start, attribute.value_end, message, fix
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


def _unevaluated_nb_motor(
    context: Context,
    table: MixingTable,
    define: Define,
    lengths: dict[str, int],
    all_agree: bool,
) -> None:
    """NB_MOTOR is defined but airlint cannot evaluate it: say so, rather than skip the check."""
    attribute = define.value_attr
    assert attribute is not None
    text = (define.value or "").strip()
    value = evaluate_unbounded(text.encode("utf-8", "replace"), table.section.resolver())
    counts = sorted(set(lengths.values()))
    entries = (
        f"the arrays have {counts[0]} entries"
        if len(counts) == 1
        else f"the arrays have {' or '.join(map(str, counts))} entries"
    )
    fix = None
    severity = None
    if not text:
        why = "is empty: the arrays' size `[MOTOR_MIXING_NB_MOTOR]` does not compile"
    elif value is not None:
        why = "is beyond any array size: `[MOTOR_MIXING_NB_MOTOR]` does not compile"
    elif names_something(text):
        why = (
            "is not a number airlint can evaluate (a macro defined outside this file, which "
            "airlint cannot see?), so the entry counts cannot be checked against it"
        )
        severity = Severity.WARNING
    else:
        why = "is not a C constant expression: `[MOTOR_MIXING_NB_MOTOR]` does not compile"
    if all_agree and severity is None:
        length = counts[0]
        fix = Fix(
            "safe",
            f"set NB_MOTOR to {length}",
            (replace_value(context.document, attribute, str(length)),),
        )
    shown = f" {excerpt(text)}" if text else ""
    context.report(
        CoefCountMismatch,
        attribute.value_start,
        attribute.value_end,
        f"NB_MOTOR{shown} {why}; {entries}",
        fix,
        severity=severity,
    )
