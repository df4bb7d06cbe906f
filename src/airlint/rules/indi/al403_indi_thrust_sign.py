"""AL403 indi-thrust-sign: a rotor's G1_THRUST entry is zero or positive."""

from __future__ import annotations

from airlint.findings import Severity
from airlint.model.indi import IndiTable
from airlint.rules.base import Context, FixAvailability, Rule
from airlint.rules.indi.shared import indi_of


class IndiThrustSign(Rule):
    """A rotor's G1_THRUST entry is zero or positive; thrust acts along −z.

    What it does: for each lift rotor, reports G1_THRUST[j] ≥ 0. A lift rotor is an actuator that
    is neither a servo (ACT_IS_SERVO) nor a forward thruster (ACT_IS_THRUSTER_X) and has some
    roll, pitch or yaw effectiveness: a fixed-wing's throttle, with none, pushes forward and may
    well have a positive thrust row.

    Why it matters: body z points down, so more rotor command is a negative specific force. A
    positive entry inverts the thrust loop; a zero one leaves the rotor out of it.

    Failing example::

        <define name="G1_THRUST" value="{0.4, 0.4, 0.4, 0.4}"/>

    Passing example::

        <define name="G1_THRUST" value="{-0.4, -0.4, -0.4, -0.4}"/>

    Fix safety: no automatic fix.
    """

    code = "AL403"
    name = "indi-thrust-sign"
    severity = Severity.WARNING
    fix_availability = FixAvailability.NEVER

    @classmethod
    def check(cls, context: Context) -> None:
        table = context.shared(indi_of)
        if table is not None:
            _check_thrust(context, table)


def _check_thrust(context: Context, table: IndiTable) -> None:
    thrust = table.arrays.get("G1_THRUST")
    if thrust is not None:
        for index, entry in enumerate(thrust.array.entries):
            if entry.value is None or entry.value < 0 or not table.is_rotor(index):
                continue
            context.report(
                IndiThrustSign,
                entry.start,
                entry.end,
                f"G1_THRUST[{index}] is {entry.text} for a rotor (ACT_IS_SERVO[{index}] is not "
                "set): thrust acts along -z, so it should be negative",
            )
