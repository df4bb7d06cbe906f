"""AL302 motor-index-invalid: a motor index beyond NB_MOTOR, or one index driving two servos."""

from __future__ import annotations

from typing import TYPE_CHECKING

from airlint.findings import Severity
from airlint.model.wiring import Wiring
from airlint.rules.base import Rule
from airlint.rules.wiring.shared import wiring_of

if TYPE_CHECKING:
    from airlint.rules.base import Context


class MotorIndexInvalid(Rule):
    """A ``motor_mixing.commands`` index is ≥ NB_MOTOR, or one motor index drives two servos.

    What it does: resolves each index (a number, the preset's ``MOTOR_<POS>`` macro,
    ``SERVO_<name>_IDX`` or ``SERVO_<name>_DRIVER_NO``) and compares it with NB_MOTOR (the
    preset's motor count with a TYPE). It also reports an index that drives more than one servo.
    Indices that drive no servo are AL308.

    Why it matters: ``commands[NB_MOTOR]`` reads past the array; a motor index sent to two ESCs
    means some other motor gets no command.

    Failing example::

        <define name="TYPE" value="QUAD_X"/>
        <set servo="FL" value="motor_mixing.commands[4]"/>

    Passing example::

        <set servo="FL" value="motor_mixing.commands[MOTOR_FRONT_LEFT]"/>

    Fix safety: no automatic fix.
    """

    code = "AL302"
    name = "motor-index-invalid"
    severity = Severity.ERROR

    @classmethod
    def check(cls, context: Context) -> None:
        _check_indices(context, context.shared(wiring_of))


def _check_indices(context: Context, wiring: Wiring) -> None:
    nb_motor = wiring.nb_motor
    drivers: dict[int, list[str]] = {}
    for reference in wiring.motor_references():
        index = wiring.motor_index(reference)
        if index is None:
            continue
        if nb_motor is not None and index >= nb_motor:
            context.report(
                MotorIndexInvalid,
                reference.start,
                reference.end,
                f"motor_mixing.commands[{reference.index}] is index {index}, beyond NB_MOTOR "
                f"{nb_motor} (valid: 0 to {nb_motor - 1})",
            )
            continue
        servos = drivers.setdefault(index, [])
        for servo in reference.servos:
            if servos and servo not in servos:
                context.report(
                    MotorIndexInvalid,
                    reference.start,
                    reference.end,
                    f"motor index {index} drives servo {servo} and also servo {servos[0]}: each "
                    "motor should drive exactly one servo",
                )
            if servo not in servos:
                servos.append(servo)
