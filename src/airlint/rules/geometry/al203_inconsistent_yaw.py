"""AL203 inconsistent-yaw."""

from __future__ import annotations

from airlint.analysis.judgements import judge_tables
from airlint.findings import Severity
from airlint.rules.base import Context, Rule

YAW_UNIFORMITY_LIMIT = 1.1


class InconsistentYaw(Rule):
    """The implied yaw row is not of uniform magnitude: no layout of identical rotors gives this table.

    What it does: reads the layout back from the table; each rotor's implied reaction torque
    must have the same magnitude. It reports when it does not and no layout fits the table.

    Why it matters: hand-edited yaw entries (a motor given half the yaw authority, a swapped
    pair) make yaw commands leak into roll and pitch.

    Failing example::

        <define name="YAW_COEF" value="{ -128, 128, -64, 128 }"/>

    Passing example::

        <define name="YAW_COEF" value="{ -128, 128, -128, 128 }"/>

    Fix safety: no automatic fix without a declared layout.
    """

    code = "AL203"
    name = "inconsistent-yaw"
    severity = Severity.WARNING

    @classmethod
    def check(cls, context: Context) -> None:
        for judgement in context.shared(judge_tables):
            implied = judgement.implied
            if implied is None or not implied.unexplained:
                continue
            uniformity = implied.readback.yaw_uniformity
            if uniformity <= YAW_UNIFORMITY_LIMIT:
                continue
            yaw = judgement.columns.values[2]
            silent = [str(i) for i, value in enumerate(yaw) if value == 0]
            if silent:
                one = len(silent) == 1
                detail = (
                    f"YAW_COEF[{', '.join(silent)}] {'is' if one else 'are'} 0, so "
                    f"{'that rotor makes' if one else 'those rotors make'} no reaction torque"
                )
            else:
                factor = f"{uniformity:.2f}" if uniformity < 100 else "more than 100"
                detail = f"the implied yaw torques differ by a factor {factor} between rotors"
            define = judgement.columns.table.entry_define("YAW_COEF")
            context.report(
                cls,
                define.element.start,
                define.element.end,
                f"{detail}; identical rotors all give the same yaw torque magnitude",
            )
