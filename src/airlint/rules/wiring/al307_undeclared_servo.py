"""AL307 undeclared-servo: a set names no declared servo, or the laws precede the servos."""

from __future__ import annotations

from airlint.findings import Severity, excerpt
from airlint.rules.base import Context, FixAvailability, Rule
from airlint.rules.wiring.shared import line_of


class UndeclaredServo(Rule):
    """A ``<set servo="X">`` names no declared servo, or ``<command_laws>`` precedes ``<servos>``.

    What it does: compares each set's servo with the ``<servo>`` names (case-sensitive, as the
    generated C is), and checks that the first ``<servos>`` block precedes ``<command_laws>``.
    When the airframe has ``<include>``s, a servo may be declared in an included file, so
    unknown names are then not reported.

    Why it matters: the generator does not check the name; the C build then fails on undefined
    ``SERVO_X_*`` macros. Laws before the servos produce ``ACTUATORS_NB 0`` and no ``Set_*``
    macros.

    Failing example::

        <servos><servo name="FRONT" no="0" min="0" neutral="20" max="255"/></servos>
        <command_laws><set servo="FONT" value="motor_mixing.commands[0]"/></command_laws>

    Passing example::

        <command_laws><set servo="FRONT" value="motor_mixing.commands[0]"/></command_laws>

    Fix safety: no automatic fix.
    """

    code = "AL307"
    name = "undeclared-servo"
    severity = Severity.ERROR
    fix_availability = FixAvailability.NEVER

    @classmethod
    def check(cls, context: Context) -> None:
        _check_servos(context)


def _check_servos(context: Context) -> None:
    airframe = context.airframe
    if airframe.laws_elements and airframe.servos_elements:
        laws, servos = airframe.laws_elements[0], airframe.servos_elements[0]
        if laws.start < servos.start:
            context.report(
                UndeclaredServo,
                laws.start,
                laws.end,
                f"<command_laws> comes before <servos> (line {line_of(context, servos.start)}): the "
                "generator then emits ACTUATORS_NB 0 and no Set_*_Servo macros; move it after",
            )
    if airframe.includes:
        return  # an included file may declare the servos
    names = {servo.name for servo in airframe.servos}
    for law in airframe.laws:
        attribute = law.element.attr("servo")
        if law.kind != "set" or attribute is None or attribute.value in names:
            continue
        hint = next((n for n in sorted(names) if n.lower() == attribute.value.lower()), None)
        context.report(
            UndeclaredServo,
            attribute.value_start,
            attribute.value_end,
            f"servo {excerpt(attribute.value)} is not declared in <servos>"
            + (f"; names are case-sensitive: {hint!r}" if hint else ""),
        )
