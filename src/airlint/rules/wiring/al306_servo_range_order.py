"""AL306 servo-range-order: a motor servo whose min, neutral and max are out of order."""

from __future__ import annotations

from collections.abc import Iterator

from airlint.findings import Severity
from airlint.model.coefs import evaluate
from airlint.model.indi import indi_table
from airlint.model.positions import is_surface
from airlint.model.wiring import Wiring
from airlint.rules.base import Context, FixAvailability, Rule
from airlint.rules.wiring.shared import wiring_of


class ServoRangeOrder(Rule):
    """A motor servo whose min, neutral and max are not ordered stopped ≤ idle < full.

    What it does: for servos that a set drives with ``motor_mixing.commands`` or with an INDI
    thrust actuator (``actuators_pprz[j]`` where ACT_IS_SERVO[j] is not set), it checks
    min ≤ neutral < max, or the fully reversed min ≥ neutral > max. Control surfaces and tilt
    servos (``AIL_LEFT``, ``FLAP_RIGHT``, ``TILT_FRONT`` …) that read such a command are not
    motors (their neutral is mid-travel) and are not judged.

    Why it matters: motor_mixing maps disarmed to min, zero thrust to neutral and full thrust to
    max. With neutral = max the motor never gets more than idle; with neutral outside min…max
    the idle command is beyond the stop value.

    Failing example::

        <servo name="FRONT" no="0" min="1000" neutral="1900" max="1100"/>

    Passing example::

        <servo name="FRONT" no="0" min="1000" neutral="1100" max="1900"/>

    Fix safety: no automatic fix.
    """

    code = "AL306"
    name = "servo-range-order"
    severity = Severity.WARNING
    fix_availability = FixAvailability.NEVER

    @classmethod
    def check(cls, context: Context) -> None:
        _check_ranges(context, context.shared(wiring_of))


def _motor_servos(context: Context, wiring: Wiring) -> Iterator[str]:
    for reference in wiring.motor_references():
        yield from reference.servos
    actuators = wiring.actuator_references()
    indi = indi_table(context.airframe) if actuators else None
    for reference in actuators:
        index = wiring.actuator_index(reference)
        if index is not None and (indi is None or indi.is_servo(index) is not True):
            yield from reference.servos


def _check_ranges(context: Context, wiring: Wiring) -> None:
    for name in dict.fromkeys(_motor_servos(context, wiring)):
        if is_surface(name):
            continue
        servo = context.airframe.servo(name)
        if servo is None:
            continue
        values = [_number_of(servo.field(key)) for key in ("min", "neutral", "max")]
        if any(value is None for value in values):
            continue
        low, idle, high = (float(value or 0) for value in values)
        if low <= idle < high or low >= idle > high:
            continue
        context.report(
            ServoRangeOrder,
            servo.element.start,
            servo.element.end,
            f"motor servo {name} has min {low:g}, neutral {idle:g}, max {high:g}: expected "
            "stopped ≤ idle < full (min ≤ neutral < max) or fully reversed (min ≥ neutral > max)",
        )


def _number_of(text: str | None) -> float | None:
    return None if text is None else evaluate(text.encode("utf-8", "replace"), lambda name: None)
