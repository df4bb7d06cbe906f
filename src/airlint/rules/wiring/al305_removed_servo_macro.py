"""AL305 removed-servo-macro: ``SERVO_<name>`` in a command law, removed in Paparazzi #3206."""

from __future__ import annotations

from airlint.findings import Edit, Fix, Severity
from airlint.model.era import old_era_marker
from airlint.model.wiring import SERVO_MACRO_RE, Wiring, parse_int
from airlint.rules.base import Context, FixAvailability, Rule
from airlint.rules.wiring.shared import wiring_of


class RemovedServoMacro(Rule):
    """``SERVO_<name>`` in a command law: the macro was removed in 2023-12 and no longer compiles.

    What it does: reports ``SERVO_X`` where X is a declared servo, e.g.
    ``motor_mixing.commands[SERVO_FRONT]``. Since Paparazzi #3206 the generator emits only
    ``SERVO_X_DRIVER_NO``, ``SERVO_X_IDX`` and the range macros. In a file of the era before
    Paparazzi v6 (``<subsystem>`` or ``<load>`` elements, ``subsystems/`` paths, the
    ``autopilot_motors_on`` variable) the macro was that era's idiom and compiled: the finding is
    then only informational, since such a file fails on current Paparazzi for older causes first.

    Why it matters: the build fails on Paparazzi since #3206. ``SERVO_X`` was the servo's channel
    number ``no``; airframes converted from SUPERVISION_ used it because the table was then in
    channel order.

    Failing example::

        <servo name="FRONT" no="0" min="0" neutral="20" max="255"/>
        <set servo="FRONT" value="motor_mixing.commands[SERVO_FRONT]"/>

    Passing example::

        <set servo="FRONT" value="motor_mixing.commands[0]"/>

    Fix safety: the macro is replaced by the servo's ``no``, which keeps the old meaning. The fix
    is safe for a motor index when NB_MOTOR is known and the resulting index is below it and
    drives no other servo; otherwise it is unsafe.
    """

    code = "AL305"
    name = "removed-servo-macro"
    severity = Severity.WARNING
    fix_availability = FixAvailability.SOMETIMES
    fix_applicability = "unsafe"
    """Displayed as unsafe, the least safe of its fixes; each fix says its own (some are safe)."""

    @classmethod
    def check(cls, context: Context) -> None:
        _check_removed_macros(context, context.shared(wiring_of))


def _check_removed_macros(context: Context, wiring: Wiring) -> None:
    airframe = context.airframe
    data = context.document.data
    for law in airframe.laws:
        attribute = law.element.attr("fun" if law.kind == "call" else "value")
        if attribute is None:
            continue
        raw = data[attribute.value_start : attribute.value_end]
        for match in SERVO_MACRO_RE.finditer(raw):
            name = match.group(1).decode("ascii")
            servo = airframe.servo(name)
            if servo is None:
                continue
            number = parse_int(servo.field("no"))
            start, end = attribute.value_start + match.start(), attribute.value_start + match.end()
            era = context.shared(_era)
            message = (
                f"SERVO_{name} does not compile on Paparazzi since #3206 (2023-12), which removed it"
                if era is None
                else f"SERVO_{name} only compiles with Paparazzi before #3206 (2023-12); this file "
                f"is of an older era ({era})"
            )
            fix = None
            if number is not None:
                message += (
                    f"; it was servo {name}'s channel number: use {number} to keep the old meaning"
                )
                safe = _removed_macro_fix_is_safe(wiring, start, number, name)
                fix = Fix(
                    "safe" if safe else "unsafe",
                    f"replace SERVO_{name} with {number}",
                    (Edit(start, end, str(number).encode("ascii")),),
                )
            severity = Severity.INFO if era is not None else None
            context.report(RemovedServoMacro, start, end, message, fix, severity)


def _era(context: Context) -> str | None:
    """The file's pre-v6 marker (looked for only once a macro is found)."""
    return old_era_marker(context.document.data)


def _removed_macro_fix_is_safe(wiring: Wiring, start: int, number: int, name: str) -> bool:
    """Safe when the macro is a whole motor index and its number is a free, valid motor index."""
    nb_motor = wiring.nb_motor
    reference = next((r for r in wiring.motor_references() if r.start == start), None)
    if (
        reference is None
        or nb_motor is None
        or number >= nb_motor
        or reference.index != f"SERVO_{name}"
    ):
        return False
    for other in wiring.motor_references():
        if other is reference:
            continue
        index = wiring.motor_index(other)
        if index is None and other.index.startswith("SERVO_"):
            servo = wiring.airframe.servo(other.index[len("SERVO_") :])
            index = parse_int(servo.field("no")) if servo is not None else None
        if index == number and set(other.servos) != set(reference.servos):
            return False
    return True
