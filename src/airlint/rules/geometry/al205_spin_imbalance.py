"""AL205 spin-imbalance."""

from __future__ import annotations

from airlint.analysis.judgements import judge_tables
from airlint.findings import Severity
from airlint.rules.base import Context, FixAvailability, Rule


class SpinImbalance(Rule):
    """The implied or declared layout has unequal numbers of CW and CCW rotors.

    What it does: counts the spins the yaw column implies (or the declared layout states).

    Why it matters: with unbalanced spins hovering needs a permanent yaw correction, and a 3-row
    table couples yaw with thrust.

    Failing example (a hexa with four CW rotors and two CCW, from the 3-row model)::

        <section name="MIXING" prefix="MOTOR_MIXING_">
          <define name="NB_MOTOR" value="6"/>
          <define name="SCALE" value="256"/>
          <define name="ROLL_COEF" value="{ 128, -128, -256, -128, 128, 256 }"/>
          <define name="PITCH_COEF" value="{ 222, 222, 0, -222, -222, 0 }"/>
          <define name="YAW_COEF" value="{ -128, 128, -128, -128, 128, -128 }"/>
          <define name="THRUST_COEF" value="{ 256, 256, 256, 256, 256, 256 }"/>
        </section>

    Passing example::

        <section name="MIXING" prefix="MOTOR_MIXING_">
          <define name="NB_MOTOR" value="6"/>
          <define name="SCALE" value="256"/>
          <define name="ROLL_COEF" value="{ 128, -128, -256, -128, 128, 256 }"/>
          <define name="PITCH_COEF" value="{ 222, 222, 0, -222, -222, 0 }"/>
          <define name="YAW_COEF" value="{ -128, 128, -128, 128, -128, 128 }"/>
          <define name="THRUST_COEF" value="{ 256, 256, 256, 256, 256, 256 }"/>
        </section>

    Fix safety: no automatic fix.
    """

    code = "AL205"
    name = "spin-imbalance"
    severity = Severity.WARNING
    fix_availability = FixAvailability.NEVER

    @classmethod
    def check(cls, context: Context) -> None:
        for judgement in context.shared(judge_tables):
            if judgement.comparison is not None and judgement.declared is not None:
                spins, source = judgement.declared.spins, "declared"
            elif judgement.implied is not None and judgement.implied.consistent:
                spins, source = judgement.implied.readback.spins, "implied"
            else:
                continue
            ccw = sum(1 for spin in spins if spin > 0)
            cw = len(spins) - ccw
            if ccw != cw:
                define = judgement.columns.table.entry_define("YAW_COEF")
                context.report(
                    cls,
                    define.element.start,
                    define.element.end,
                    f"the {source} layout has {cw} CW and {ccw} CCW rotors",
                )
