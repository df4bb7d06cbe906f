"""AL003: an include names a file that is not in the Paparazzi root."""

from __future__ import annotations

from airlint.findings import Severity
from airlint.rules.base import Context, Rule
from airlint.rules.file.facts import include_walk


class IncludeNotFound(Rule):
    """An ``<include href>`` names a file that is not in the Paparazzi root.

    What it does: resolves each include relative to the Paparazzi root (``--paparazzi-home``,
    ``PAPARAZZI_HOME``, or the nearest folder above the airframe that holds ``conf/airframes``),
    as the build does, and reports the ones that are missing. It reports them only when the root
    is a whole Paparazzi tree (it has ``conf/modules`` and ``sw``): in a partial one, such as a
    copy of ``conf/airframes`` alone, most missing includes exist in Paparazzi, so ``airlint
    check`` says once on standard error which root it used and that it looks partial instead.

    Why it matters: the build stops with ``File not found`` (gen_airframe's include reads the
    file with ExtXml.parse_file); airlint cannot see the servos or sections the include would
    bring.

    Failing example::

        <include href="conf/airframes/mine/calib/imu_missing.xml"/>

    Passing example::

        <include href="conf/airframes/mine/calib/imu_present.xml"/>

    Fix safety: no automatic fix.
    """

    code = "AL003"
    name = "include-not-found"
    severity = Severity.ERROR

    @classmethod
    def check(cls, context: Context) -> None:
        for problem in context.shared(include_walk).problems:
            if problem.kind in ("missing", "invalid"):
                context.report(cls, problem.element.start, problem.element.end, problem.message)
