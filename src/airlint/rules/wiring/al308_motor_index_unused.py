"""AL308 motor-index-unused: a motor index below NB_MOTOR that drives no servo."""

from __future__ import annotations

from airlint.findings import Severity
from airlint.model.wiring import Wiring, motor_label
from airlint.rules.base import Context, FixAvailability, Rule
from airlint.rules.wiring.shared import wiring_of


class MotorIndexUnused(Rule):
    """A motor index 0…NB_MOTOR-1 drives no servo.

    What it does: when every ``motor_mixing.commands`` index of the command laws can be
    resolved (as AL302 resolves them, the removed ``SERVO_<name>`` macro included), it lists
    the indices below NB_MOTOR that none of them uses.

    Why it matters: the mixer computes a command for that motor, but no ESC receives it.

    A law whose index was typed as another's (one index drives two servos, one index drives
    none) is one cause: AL302 reports the shared index and names the unused one, and AL308
    stays silent while the shared indices account for every unused one. Indices beyond the
    arrays' rows, where NB_MOTOR and the arrays disagree, are AL101's.

    Failing example (QUAD_X has 4 motors; MOTOR_BACK_LEFT = 3 drives nothing)::

        <define name="TYPE" value="QUAD_X"/>
        <set servo="FL" value="motor_mixing.commands[0]"/>
        <set servo="FR" value="motor_mixing.commands[1]"/>
        <set servo="BR" value="motor_mixing.commands[2]"/>
        <set servo="BL" value="0"/>

    Passing example::

        <set servo="BL" value="motor_mixing.commands[3]"/>

    When the servos are driven in groups (a test rig; see AL302), the unused indices are part of
    that design and AL302 lists them in its one finding.

    When no command law reads ``motor_mixing.commands`` at all, the whole mixer feeds nothing:
    that is one cause, AL309, and AL308 stays silent.

    The rule is a separate code from AL302 so that its default severity can be a warning.

    Fix safety: no automatic fix.
    """

    code = "AL308"
    name = "motor-index-unused"
    severity = Severity.WARNING
    fix_availability = FixAvailability.NEVER

    @classmethod
    def check(cls, context: Context) -> None:
        _check_unused(context, context.shared(wiring_of))


def _check_unused(context: Context, wiring: Wiring) -> None:
    nb_motor = wiring.nb_motor
    drivers: set[int] = set()
    for reference in wiring.motor_references():
        index = wiring.motor_index(reference)
        if index is None:
            return  # an index that cannot be told may be any of them
        if nb_motor is None or index < nb_motor:
            drivers.add(index)
    if nb_motor is None or not drivers or not context.airframe.laws_elements:
        return
    if wiring.grouping() is not None:
        return
    unused = [index for index in range(wiring.rows) if index not in drivers]  # AL101's beyond
    if wiring.slips()[1]:
        return  # an index typed as another's: AL302 reports the pair and names these
    if unused:
        listed = ", ".join(motor_label(wiring, index) for index in unused)
        element = context.airframe.laws_elements[0]
        one = len(unused) == 1
        context.report(
            MotorIndexUnused,
            element.start,
            element.end,
            f"motor {'index' if one else 'indices'} {listed} of NB_MOTOR {nb_motor} "
            f"{'drives' if one else 'drive'} no servo: the mixer's command for "
            f"{'it' if one else 'them'} goes nowhere",
        )
