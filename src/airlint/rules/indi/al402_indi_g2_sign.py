"""AL402 indi-g2-sign: a rotor's G2 entry has the opposite sign of its G1_YAW entry."""

from __future__ import annotations

from airlint.findings import Severity
from airlint.model.indi import IndiTable
from airlint.model.positions import sign
from airlint.rules.base import Context, FixAvailability, Rule
from airlint.rules.indi.shared import indi_of


class IndiG2Sign(Rule):
    """A rotor's G2 entry has the opposite sign of its G1_YAW entry.

    What it does: for each actuator that is not a servo (ACT_IS_SERVO), compares the signs of
    G2[j] and G1_YAW[j]; zeros are not judged. When every judged pair disagrees (and there are
    at least two), the whole row has the wrong sign convention: that one cause is reported once,
    on the G2 define.

    Why it matters: G2 is the reaction torque of the rotor's spin-up, which acts the same way as
    its steady yaw torque. An opposite sign makes INDI fight its own yaw commands.

    Failing example::

        <define name="G1_YAW" value="{-1, 1, -1, 1}"/>
        <define name="G2" value="{60, -60, 60, -60}"/>

    Passing example::

        <define name="G1_YAW" value="{-1, 1, -1, 1}"/>
        <define name="G2" value="{-60, 60, -60, 60}"/>

    Fix safety: no automatic fix: either row may be the wrong one.
    """

    code = "AL402"
    name = "indi-g2-sign"
    severity = Severity.WARNING
    fix_availability = FixAvailability.NEVER

    @classmethod
    def check(cls, context: Context) -> None:
        table = context.shared(indi_of)
        if table is not None:
            _check_g2(context, table)


def _check_g2(context: Context, table: IndiTable) -> None:
    yaw, g2 = table.arrays.get("G1_YAW"), table.arrays.get("G2")
    if yaw is None or g2 is None:
        return
    products = [
        (index, entry, sign(entry.value) * sign(table.value("G1_YAW", index)))
        for index, entry in enumerate(g2.array.entries)
        if not table.is_servo(index)
    ]
    judged = [(index, entry) for index, entry, product in products if product]
    wrong = [(index, entry) for index, entry, product in products if product < 0]
    if len(wrong) >= 2 and len(wrong) == len(judged):
        indices = ", ".join(str(index) for index, _ in wrong)
        context.report(
            IndiG2Sign,
            g2.element.start,
            g2.element.end,
            f"every rotor's G2 entry has the opposite sign of its G1_YAW entry (actuators "
            f"{indices}): a rotor's spin-up torque has the sign of its yaw effectiveness, so the "
            "G2 row (or the G1_YAW row) has the wrong sign",
        )
        return
    for index, entry in wrong:
        wanted = "negative" if sign(entry.value) > 0 else "positive"
        context.report(
            IndiG2Sign,
            entry.start,
            entry.end,
            f"G2[{index}] is {entry.text} but G1_YAW[{index}] is "
            f"{yaw.array.entries[index].text}: a rotor's spin-up torque has the sign of its "
            f"yaw effectiveness, so G2[{index}] should be {wanted}",
        )
