"""AL110: a SCALE the mixer cannot divide by as intended."""

from __future__ import annotations

import math

from airlint.findings import Severity, excerpt
from airlint.model.coefs import INT32_MAX, evaluate_unbounded, names_something
from airlint.model.mixing import MixingTable, explicit_tables
from airlint.rules.base import Context, FixAvailability, Rule

GEOMETRY_NOTE = " (until SCALE is fixed, the geometry rules check only the table's rank)"


class BadScale(Rule):
    """SCALE is empty, not a number, zero, negative, not an integer, or beyond an ``int32_t``.

    What it does: evaluates the SCALE of every explicit table (a TYPE preset brings its own) and
    reports one that the mixer cannot divide by as intended. It is an error when the build
    fails or the motors certainly get wrong commands; a warning when SCALE is a name airlint
    cannot see the value of, or a positive number that is not an integer.

    Why it matters: ``motor_mixing_run`` computes each motor's command as the coefficients times
    the roll, pitch, yaw and thrust commands, then ``commands[i] /= MOTOR_MIXING_SCALE`` (an
    ``int32_t``). An empty SCALE does not compile; 0 is an integer division by zero, undefined
    in C; a negative SCALE flips the sign of every command, so throttle drives the motors down
    and roll, pitch and yaw act reversed; a SCALE beyond an ``int32_t`` divides every command
    to 0. A non-integer SCALE makes the division floating-point: it works, but tables are
    normalized to an integer SCALE, so it is probably a typo. The geometry rules cannot judge
    the gains of a table without its SCALE; they still judge its shape (rank, motor count).

    Failing example::

        <define name="SCALE" value="-256"/>

    Passing example::

        <define name="SCALE" value="256"/>

    Fix safety: no automatic fix; which SCALE the table was normalized to is the author's call.
    """

    code = "AL110"
    name = "bad-scale"
    severity = Severity.ERROR
    fix_availability = FixAvailability.NEVER

    @classmethod
    def check(cls, context: Context) -> None:
        for table in explicit_tables(context.airframe):  # a preset's SCALE: AL103
            if table.type_define is not None:
                continue  # an unknown TYPE: AL104
            problem = scale_problem(table)
            if problem is None:
                continue
            message, severity = problem
            define = table.section.lookup("SCALE")
            assert define is not None
            attribute = define.value_attr
            start, end = (
                (attribute.value_start, attribute.value_end)
                if attribute is not None
                else (define.element.start, define.element.end)
            )
            context.report(cls, start, end, message + GEOMETRY_NOTE, severity=severity)


def scale_problem(table: MixingTable) -> tuple[str, Severity] | None:
    """What is wrong with the table's SCALE, and how bad it is; None when it is usable or
    absent (AL102)."""
    define = table.section.lookup("SCALE")
    if define is None or table.usable_scale is not None:
        return None
    text = (define.value or "").strip()
    if not text:
        return (
            "SCALE has no value: the mixer's `/= MOTOR_MIXING_SCALE` does not compile",
            Severity.ERROR,
        )
    shown = excerpt(text)
    number = excerpt(text, quoted=False)
    value = evaluate_unbounded(text.encode("utf-8", "replace"), table.section.resolver())
    if value is None:
        if names_something(text):
            return (
                f"SCALE {shown} is not a number airlint can evaluate: the build fails unless "
                "it names a macro defined outside this file, which airlint cannot see",
                Severity.WARNING,
            )
        return (
            f"SCALE {shown} is not a number: the mixer's `commands[i] /= MOTOR_MIXING_SCALE` "
            "will not compile, or not divide by what was meant",
            Severity.ERROR,
        )
    if not math.isfinite(value) or value > INT32_MAX:
        return (
            f"SCALE {number} is beyond an int32_t: the mixer divides each int32_t motor command "
            "by it, which gives 0, so the motors never leave their minimum",
            Severity.ERROR,
        )
    if value == 0:
        return (
            f"SCALE is {number}: the mixer divides each motor command by SCALE, and an integer "
            "division by zero is undefined in C (a crash or garbage motor commands)",
            Severity.ERROR,
        )
    if value < 0:
        return (
            f"SCALE is {number}: the mixer divides each motor command by SCALE, so every "
            "command changes sign: throttle drives the motors down and roll, pitch and yaw act "
            "reversed",
            Severity.ERROR,
        )
    return (
        f"SCALE {number} is not an integer: the mixer then divides in floating point, which "
        "works, but a table is normalized to an integer SCALE: a typo?",
        Severity.WARNING,
    )
