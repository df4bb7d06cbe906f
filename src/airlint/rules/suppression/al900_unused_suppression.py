"""AL900: a suppression comment that suppresses nothing, names no rule, or cannot be read.

The findings are made by :func:`airlint.rules.suppressions.apply` after the other families have
run, because only then is it known which suppressions were used.
"""

from __future__ import annotations

from airlint.findings import Severity
from airlint.rules.base import FixAvailability, Rule


class UnusedSuppression(Rule):
    """A suppression comment suppresses nothing, names an unknown code, or cannot be read.

    What it does: after linting, checks every ``<!-- airlint: disable=CODE -->`` and
    ``<!-- airlint: disable-file=CODE -->`` comment. It reports each code that matched no
    finding (on the comment's line or the next for ``disable``, anywhere in the file for
    ``disable-file``), each code that is not a rule, and comments that start with ``airlint:``
    but are not a valid suppression. Codes of rules that are not enabled for the file are not
    reported, and nothing is reported for a file that could not be read as an airframe.

    Why it matters: a stale suppression hides the next real problem of that code on that line,
    and a misspelt one suppresses nothing while looking as if it did.

    Failing example (the section has no duplicate define)::

        <!-- airlint: disable=AL107 kept from an old table -->
        <define name="SCALE" value="256"/>

    Passing example::

        <define name="SCALE" value="256"/>

    Fix safety: safe. A comment whose codes are all unused is removed (with its line when it
    stands alone); otherwise only the unused codes are removed from its list. Malformed comments
    have no automatic fix.
    """

    code = "AL900"
    name = "unused-suppression"
    severity = Severity.WARNING
    fix_availability = FixAvailability.SOMETIMES
    fix_applicability = "safe"
