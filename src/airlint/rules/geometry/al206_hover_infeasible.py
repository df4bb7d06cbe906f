"""AL206 hover-infeasible."""

from __future__ import annotations

from airlint.analysis.judgements import judge_tables
from airlint.findings import Severity
from airlint.rules.base import Context, FixAvailability, Rule


class HoverInfeasible(Rule):
    """No set of non-negative rotor thrusts holds the layout level in hover.

    What it does: solves for thrusts t ≥ 0 that give zero roll, pitch and yaw moment on the
    implied (or declared) layout. None exist when the CG lies outside the rotors' support.

    Why it matters: the vehicle cannot hover; the mixer saturates from take-off.

    Failing example (every rotor ahead of the CG)::

        <define name="PITCH_COEF" value="{ 256, 256, 128, 128 }"/>

    Passing example::

        <define name="PITCH_COEF" value="{ 256, 256, -256, -256 }"/>

    Fix safety: no automatic fix.
    """

    code = "AL206"
    name = "hover-infeasible"
    severity = Severity.ERROR
    fix_availability = FixAvailability.NEVER

    @classmethod
    def check(cls, context: Context) -> None:
        for judgement in context.shared(judge_tables):
            comparison = judgement.comparison
            if comparison is not None:
                if comparison.hover_feasible:
                    continue
                source = "declared"
            elif judgement.implied is not None and judgement.implied.consistent:
                if judgement.implied.readback.hover_feasible:
                    continue
                source = "implied"
            else:
                continue
            element = judgement.columns.table.section.element
            context.report(
                cls,
                element.start,
                element.end,
                f"the {source} layout cannot hover: no non-negative thrusts balance it "
                "(the CG lies outside the rotors' support)",
            )
