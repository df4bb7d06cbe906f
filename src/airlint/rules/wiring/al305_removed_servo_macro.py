"""AL305 removed-servo-macro: ``SERVO_<name>`` in a command law, removed in Paparazzi #3206."""

from __future__ import annotations

from dataclasses import dataclass

from airlint.findings import Edit, Fix, Severity
from airlint.model.era import old_era_marker
from airlint.model.wiring import SERVO_MACRO_RE, Wiring, parse_int
from airlint.rules.base import Context, FixAvailability, Rule
from airlint.rules.wiring.shared import wiring_of
from airlint.source.scanner import Element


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


@dataclass(frozen=True)
class _Macro:
    """One ``SERVO_<name>`` of a command law, with the servo's ``no`` when it is a number."""

    start: int
    end: int
    name: str
    number: int | None
    message: str
    severity: Severity | None
    block: int | None  # the <command_laws> block, when the macro is a whole motor index
    safe: bool


def _check_removed_macros(context: Context, wiring: Wiring) -> None:
    airframe = context.airframe
    data = context.document.data
    macros: list[_Macro] = []
    whole = {r.start: r for r in wiring.motor_references() if r.index.startswith("SERVO_")}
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
            if number is not None:
                message += (
                    f"; it was servo {name}'s channel number: use {number} to keep the old meaning"
                )
            reference = whole.get(start)
            motor = reference is not None and reference.index == f"SERVO_{name}"
            macros.append(
                _Macro(
                    start,
                    end,
                    name,
                    number,
                    message,
                    Severity.INFO if era is not None else None,
                    _block(airframe.laws_elements, start) if motor else None,
                    number is not None and _removed_macro_fix_is_safe(wiring, start, number, name),
                )
            )
    fixes = _fixes(macros)
    for macro in macros:
        context.report(
            RemovedServoMacro, macro.start, macro.end, macro.message, fixes.get(macro.start),
            macro.severity,
        )  # fmt: skip


def _fixes(macros: list[_Macro]) -> dict[int, Fix]:
    """The fix of each macro, by its start. The motor indices of one ``<command_laws>`` block
    share one fix, applied whole or not at all, so that no block is left half converted: safe
    when each of them is, and when none lacks a number."""
    fixes: dict[int, Fix] = {}
    blocks: dict[int, list[_Macro]] = {}
    for macro in macros:
        if macro.block is not None:
            blocks.setdefault(macro.block, []).append(macro)
        elif macro.number is not None:
            fixes[macro.start] = Fix("unsafe", _replacement([macro]), (_edit(macro),))
    for members in blocks.values():
        fixable = [macro for macro in members if macro.number is not None]
        if not fixable:
            continue
        safe = len(fixable) == len(members) and all(macro.safe for macro in members)
        fix = Fix(
            "safe" if safe else "unsafe",
            _replacement(fixable),
            tuple(_edit(macro) for macro in fixable),
        )
        for macro in fixable:
            fixes[macro.start] = fix
    return fixes


def _edit(macro: _Macro) -> Edit:
    return Edit(macro.start, macro.end, str(macro.number).encode("ascii"))


def _replacement(macros: list[_Macro]) -> str:
    """``replace SERVO_FRONT with 0``, or for a block ``replace SERVO_FRONT with 0, SERVO_BACK
    with 1 (the block's motor indices, together)``."""
    pairs = ", ".join(f"SERVO_{macro.name} with {macro.number}" for macro in macros)
    return f"replace {pairs}" + (
        " (the block's motor indices, together)" if len(macros) > 1 else ""
    )


def _block(blocks: list[Element], offset: int) -> int:
    """The index of the ``<command_laws>`` element that holds ``offset``."""
    return next((i for i, b in enumerate(blocks) if b.start <= offset < b.outer_end), -1)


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
        if index == number and set(other.servos) != set(reference.servos):
            return False
    return True
