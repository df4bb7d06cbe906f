"""AL303 motor-macro-undefined: a ``MOTOR_<POS>`` macro the selected TYPE does not define."""

from __future__ import annotations

from airlint.findings import Edit, Fix, Severity
from airlint.model.positions import name_position
from airlint.model.wiring import Wiring, motor_macro_re
from airlint.rules.base import Context, FixAvailability, Rule
from airlint.rules.wiring.shared import wiring_of


class MotorMacroUndefined(Rule):
    """A ``MOTOR_<POS>`` index macro that the selected TYPE does not define, or used without a TYPE.

    What it does: the presets define ``MOTOR_FRONT_LEFT`` etc. only for their own positions
    (QUAD_X has FRONT_LEFT, FRONT_RIGHT, BACK_RIGHT, BACK_LEFT); explicit tables define none.
    It reports each macro in a ``motor_mixing.commands[...]`` index that is not defined. (With a
    TYPE that is not a preset, AL104 reports the cause instead.)

    Why it matters: the build fails with ``'MOTOR_FRONT' undeclared``.

    Failing example::

        <define name="TYPE" value="QUAD_X"/>
        <set servo="FRONT" value="motor_mixing.commands[MOTOR_FRONT]"/>

    Passing example::

        <define name="TYPE" value="QUAD_PLUS"/>
        <set servo="FRONT" value="motor_mixing.commands[MOTOR_FRONT]"/>

    Fix safety: without a TYPE, when the macro names a position that exactly one motor of the
    explicit table has, it is replaced by that index (unsafe: the table's signs, not a preset,
    give the position). Otherwise no automatic fix.
    """

    code = "AL303"
    name = "motor-macro-undefined"
    severity = Severity.ERROR
    fix_availability = FixAvailability.SOMETIMES
    fix_applicability = "unsafe"

    @classmethod
    def check(cls, context: Context) -> None:
        _check_macros(context, context.shared(wiring_of))


def _check_macros(context: Context, wiring: Wiring) -> None:
    table = wiring.table
    if table is not None and table.type_define is not None and wiring.preset is None:
        return  # an unknown TYPE: AL104 reports the cause
    data = context.document.data
    for reference in wiring.motor_references():
        for match in motor_macro_re().finditer(data, reference.start, reference.end):
            macro = match.group(0).decode("ascii")
            if wiring.preset is not None and macro in wiring.preset.motor_macros:
                continue
            start, end = match.span()
            fix = None
            if wiring.preset is not None:
                defined = ", ".join(wiring.preset.motor_macros)
                message = (
                    f"{macro} is not defined by TYPE {wiring.preset.name} (it defines {defined})"
                )
            else:
                message = (
                    f"{macro} is defined only by a preset TYPE, and this airframe selects "
                    "none: use the motor's numeric index"
                )
                index = _index_by_position(wiring, macro)
                if index is not None:
                    message += f" (index {index} by the table's signs)"
                    fix = Fix(
                        "unsafe",
                        f"replace {macro} with {index}",
                        (Edit(start, end, str(index).encode("ascii")),),
                    )
            context.report(MotorMacroUndefined, start, end, message, fix)


def _index_by_position(wiring: Wiring, macro: str) -> int | None:
    """The one motor of the explicit table whose signs give exactly the macro's position; none
    when a motor whose place rests on a probable typo (AL202's) could be it as well."""
    wanted = name_position(macro)
    nb_motor = wiring.nb_motor
    if wanted is None or nb_motor is None:
        return None
    matches = [
        index
        for index in range(nb_motor)
        if wiring.placement_doubted(index) or wiring.motor_position(index) == wanted
    ]
    if len(matches) != 1 or wiring.placement_doubted(matches[0]):
        return None
    return matches[0]
