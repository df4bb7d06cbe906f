"""AL005: an include's path depends on $AC_ID."""

from __future__ import annotations

from airlint.findings import Severity
from airlint.rules.base import Context, Rule
from airlint.rules.file.facts import include_walk


class IncludeUsesAcId(Rule):
    """An include's path depends on ``$AC_ID``, which only the build knows.

    What it does: reports includes whose ``href`` contains ``$AC_ID``; airlint does not guess an
    aircraft id and does not follow them.

    Why it matters: what the airframe contains then depends on the aircraft it is built for, so
    the checks of airlint cover only the part they can see.

    Failing example::

        <include href="conf/airframes/mine/calib/imu_$AC_ID.xml"/>

    Passing example::

        <include href="conf/airframes/mine/calib/imu_7.xml"/>

    Fix safety: no automatic fix.
    """

    code = "AL005"
    name = "include-uses-ac-id"
    severity = Severity.INFO

    @classmethod
    def check(cls, context: Context) -> None:
        for problem in context.shared(include_walk).problems:
            if problem.kind in ("ac-id",):
                context.report(cls, problem.element.start, problem.element.end, problem.message)
