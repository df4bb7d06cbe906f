"""AL004: an include leads outside the Paparazzi root, or into a cycle."""

from __future__ import annotations

from airlint.findings import Severity
from airlint.rules.base import Context, Rule
from airlint.rules.file.facts import include_walk


class IncludeEscapesRoot(Rule):
    """An include leads outside the Paparazzi root, through ``..`` or a symlink, or into a cycle.

    What it does: refuses to follow an include whose real path is not under the Paparazzi root,
    and a chain of includes that comes back to a file already on it.

    Why it matters: a cycle makes the generator recurse forever; a path outside the tree builds
    on one machine only, and airlint never reads files beyond the tree it was given.

    Failing example::

        <include href="../../../etc/passwd"/>

    Passing example::

        <include href="conf/airframes/mine/calib/imu.xml"/>

    Fix safety: no automatic fix.
    """

    code = "AL004"
    name = "include-escapes-root"
    severity = Severity.ERROR

    @classmethod
    def check(cls, context: Context) -> None:
        for problem in context.shared(include_walk).problems:
            if problem.kind in ("escapes", "cycle"):
                context.report(cls, problem.element.start, problem.element.end, problem.message)
