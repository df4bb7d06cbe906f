"""AL304 servo-name-contradicts-table: a motor servo named where its motor's signs say it is not."""

from __future__ import annotations

from typing import TYPE_CHECKING

from airlint.findings import Severity
from airlint.model.wiring import Wiring
from airlint.rules.base import Rule
from airlint.rules.wiring.shared import wiring_of

if TYPE_CHECKING:
    from airlint.rules.base import Context


class ServoNameContradictsTable(Rule):
    """A motor servo's name places it where its motor's roll or pitch coefficient says it is not.

    What it does: for each ``<set servo="S" value="motor_mixing.commands[i]"/>`` it reads the
    position from S's name (``FRONT_LEFT``, ``FL``, ``NW``, ``TOP_LEFT``, … see
    :mod:`airlint.positions`) and compares it with the signs of motor i's coefficients (the
    preset's table with a TYPE): a left motor has ROLL_COEF > 0, a right one < 0, a front motor
    PITCH_COEF > 0, a back one < 0. Zero coefficients contradict nothing, and neither do names
    without a position.

    Names are a convention, not a law: tail-sitters and rotated frames name motors in another
    frame. Declare the layout instead of silencing the rule: with ``--geometry`` or a sidecar
    ``<stem>.geometry.toml``, a servo's position comes from the rotor of that ``name``
    (case-insensitive) and servos the geometry does not name are not judged by their names.

    Why it matters: a servo plugged into the wrong mixing index flips the vehicle on take-off.

    Failing example (QUAD_X: motor 1 is front-right)::

        <set servo="FRONT_LEFT" value="motor_mixing.commands[1]"/>

    Passing example::

        <set servo="FRONT_LEFT" value="motor_mixing.commands[MOTOR_FRONT_LEFT]"/>

    Fix safety: no automatic fix: either the name or the wiring is wrong.
    """

    code = "AL304"
    name = "servo-name-contradicts-table"
    severity = Severity.WARNING

    @classmethod
    def check(cls, context: Context) -> None:
        _check_names(context, context.shared(wiring_of))


def _check_names(context: Context, wiring: Wiring) -> None:
    positions = wiring.motor_servo_positions()
    seen: set[tuple[int, str]] = set()
    for reference in wiring.motor_references():
        index = wiring.motor_index(reference)
        if index is None or (reference.start, reference.index) in seen:
            continue
        seen.add((reference.start, reference.index))
        where = wiring.motor_position(index)
        if where is None:
            continue
        for servo in reference.servos:
            named = positions.get(servo)
            if named is not None and named.contradicts(where):
                context.report(
                    ServoNameContradictsTable,
                    reference.start,
                    reference.end,
                    f"servo {servo} is {named.label} {wiring.namer.source}, but it is driven by "
                    f"motor {index}, which {wiring.motor_source(index)} places {where.label}",
                )
