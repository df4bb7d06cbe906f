"""AL111: a coefficient entry that no ``int32_t`` holds."""

from __future__ import annotations

import math

from airlint.findings import Severity, excerpt
from airlint.model.coefs import evaluate_unbounded
from airlint.model.mixing import explicit_tables
from airlint.rules.base import Context, FixAvailability, Rule


class CoefOutOfRange(Rule):
    """A coefficient entry is a number beyond what an ``int32_t`` holds.

    What it does: reports entries of the four arrays that evaluate to a number beyond the
    ``int32_t`` range (such as ``3e9`` or ``1e308``), or beyond a double (``1e999``). airlint
    does not compute with them: the geometry rules skip the table, rather than report the rank
    an overflowing computation would give.

    Why it matters: the arrays are ``static const int32_t`` initialisers. The compiler wraps an
    integer beyond the range, and a floating value beyond it is undefined in C (gcc saturates
    it), with only a warning; either way the motor gets a coefficient nobody wrote, and its
    products with the commands overflow.

    Failing example::

        <define name="ROLL_COEF" value="{ 1e308, -256, 0, 256 }"/>

    Passing example::

        <define name="ROLL_COEF" value="{ 256, -256, 0, 256 }"/>

    Fix safety: no automatic fix.
    """

    code = "AL111"
    name = "coef-out-of-range"
    severity = Severity.ERROR
    fix_availability = FixAvailability.NEVER

    @classmethod
    def check(cls, context: Context) -> None:
        for table in explicit_tables(context.airframe):  # a preset's: AL103
            resolve = table.section.resolver()
            for name, array in table.arrays.items():
                if array is None:
                    continue
                for index, entry in enumerate(array.entries):
                    if not entry.overflow:
                        continue
                    value = evaluate_unbounded(entry.text.encode("latin-1"), resolve)
                    beyond = (
                        "a double" if value is None or not math.isfinite(value) else "an int32_t"
                    )
                    context.report(
                        cls,
                        entry.start,
                        entry.end,
                        f"{name}[{index}] {excerpt(entry.text)} is beyond {beyond}: the "
                        "compiler wraps or saturates it, so the motor gets a coefficient "
                        "nobody wrote",
                    )
