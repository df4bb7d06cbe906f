"""AL304 servo-name-contradicts-table: a motor servo named where its motor's signs say it is not."""

from __future__ import annotations

from airlint.analysis.crosswiring import Cause
from airlint.findings import Edit, Fix, Severity
from airlint.model.nps import (
    PER_ACTUATOR,
    actuator_names,
    names_in_servo_order,
    nps_define,
    nps_defines,
    without_mixing,
)
from airlint.model.positions import name_level
from airlint.model.wiring import Wiring
from airlint.rules.base import Context, FixAvailability, Rule
from airlint.rules.wiring.shared import crosswiring_of, wiring_of


class ServoNameContradictsTable(Rule):
    """A motor servo's name places it where its motor's roll or pitch coefficient says it is not.

    What it does: for each ``<set servo="S" value="motor_mixing.commands[i]"/>`` it reads the
    position from S's name (``FRONT_LEFT``, ``FL``, ``NW``, ``TOP_LEFT``, … see
    :mod:`airlint.model.positions`) and compares it with the signs of motor i's coefficients
    (the preset's table with a TYPE; an index written as the removed ``SERVO_<name>`` macro is
    the channel number it stood for, as AL305's fix writes it): a left motor has ROLL_COEF > 0, a right one < 0, a front
    motor PITCH_COEF > 0, a back one < 0. On a ``+`` frame (every row has exactly one non-zero
    of ROLL_COEF and PITCH_COEF) a zero is information: ``BACK`` driven by a row with
    PITCH_COEF = 0 is on the roll axis, not at the back. Diagonal names on a ``+`` frame are not
    judged by its zeros (a frame flown 45° rotated), and neither are names without a position,
    nor a motor whose row holds an entry that AL202 names as a repair of the table, or an
    entry of a column AL202 reports with no repair to name (a sign typo is AL202's finding;
    the motor is judged once the entry is repaired), nor any motor of a table whose columns
    are dependent (AL201's), nor a motor whose roll or pitch entry AL203 names off the best
    fit.
    On a quad or an octo, two servos named opposite whose motors spin opposite ways (YAW_COEF)
    are cross-wired too. Coaxial names (``FL_TOP``/``FL_BOTTOM``, ``A1U``/``A1L``, ``neu``/``nwl``)
    put both rotors of a pair at one position; their spins are opposite by design, so only
    opposite rotors of one level are compared, and a pair fed upside down is one finding.

    One cause gives one finding (see :mod:`airlint.analysis.crosswiring`): two servos that fit
    each other's motor are reported as a swap (with an unsafe fix when each one's right index is
    its channel ``no``: the table is then in channel order); servos wired round a cycle once; a
    ROLL_COEF or PITCH_COEF column opposite to every name once. When one rotation (90°, 180°,
    270°) or a tail-sitter's TOP/BOTTOM front/back exchange maps every name onto its motor, the
    names are in another frame: one finding at info. The AscTec v2 driver's FRONT/BACK/LEFT/RIGHT
    are bus slots, not positions, on a frame that is not ``+``; with the MKK drivers the rotor is
    ``ACTUATORS_MKK_ADDR[no]``, so a name is only a label (info) unless the spins disagree too.
    When the NPS ACTUATOR_NAMES follow the same wiring, the message says so (AL501 then stays
    silent on those names).

    Names are a convention, not a law. Declare the layout instead of silencing the rule: with
    ``--geometry`` or a sidecar ``<stem>.geometry.toml``, a servo's position comes from the rotor
    of that ``name`` (case-insensitive) and servos the geometry does not name are not judged by
    their names.

    Why it matters: a servo plugged into the wrong mixing index flips the vehicle on take-off.

    Failing example (QUAD_X: motor 1 is front-right, motor 0 front-left)::

        <set servo="FRONT_LEFT" value="motor_mixing.commands[1]"/>
        <set servo="FRONT_RIGHT" value="motor_mixing.commands[0]"/>

    Failing example (a ``+`` table in channel order, F R B L, with sets of an F B R L template)::

        <define name="ROLL_COEF" value="{ 0, -256, 0, 256 }"/>
        <define name="PITCH_COEF" value="{ 256, 0, -256, 0 }"/>
        <set servo="BACK" value="motor_mixing.commands[1]"/>
        <set servo="RIGHT" value="motor_mixing.commands[2]"/>

    Passing example::

        <set servo="FRONT_LEFT" value="motor_mixing.commands[MOTOR_FRONT_LEFT]"/>

    Fix safety: a swap whose right indices are the servos' channel numbers gets an unsafe fix
    that exchanges the two indices. Otherwise no automatic fix: either the name or the wiring is
    wrong. NPS feeds ``motor_mixing.commands[i]`` to ACTUATOR_NAMES[i], so a list written in
    the servos' order (each motor's name placed exactly where the servos it drives are named)
    moves with them: the same fix exchanges the two names' bytes, keeping quotes and spacing,
    and AL501 stays clean. Where that cannot be shown, the names are left as they are and the
    fixer judges the swap alone: a name or servo without a place, a sign or level apart, a list
    already out of order, several ACTUATOR_NAMES, or ACTUATOR_THRUSTS/TORQUES (read in the
    names' order). If the names then newly contradict the table, the fix brings AL501 and is
    refused, with that finding on standard error; names that already follow the table need no
    change, and a list already out of order keeps its AL501 (the simulator flies as before).
    When an included file defines ACTUATOR_NAMES (check cannot see them), there is no fix and
    the message says so. Includes that could not be read are not searched.
    """

    code = "AL304"
    name = "servo-name-contradicts-table"
    severity = Severity.WARNING
    fix_availability = FixAvailability.SOMETIMES
    fix_applicability = "unsafe"

    @classmethod
    def check(cls, context: Context) -> None:
        _check_names(context)


def _check_names(context: Context) -> None:
    causes = context.shared(crosswiring_of).causes
    if not causes:
        return
    wiring = context.shared(wiring_of)
    mirrored = _nps_mirrors(context, wiring)
    for cause in causes:
        anchor = cause.anchor
        message = cause.message
        indices = {judged.index for judged in cause.servos}
        if cause.severity >= Severity.WARNING and indices <= mirrored:
            message += (
                "; NPS ACTUATOR_NAMES follow the same wiring, so the simulator flies it the "
                "same way"
            )
        fix = cause.fix
        if fix is not None:
            fix, note = _with_nps_names(context, wiring, cause, fix)
            message += note
        context.report(
            ServoNameContradictsTable,
            anchor.start,
            anchor.end,
            message,
            fix,
            cause.severity,
        )


def _with_nps_names(
    context: Context, wiring: Wiring, cause: Cause, fix: Fix
) -> tuple[Fix | None, str]:
    """The swap fix, with the two motors' NPS ACTUATOR_NAMES exchanged too when the list was
    written in the servos' order; no fix when an included file brings the names; else the swap
    alone, which the fixer refuses if it leaves the names out of order (AL501)."""
    airframe = context.airframe
    if without_mixing(airframe):
        return fix, ""  # NPS feeds actuators_pprz: the swap does not move what it simulates
    if any(nps_define(included, "ACTUATOR_NAMES") for included in context.included):
        return None, (
            "; no fix: an included file defines NPS ACTUATOR_NAMES, which a fix of this file "
            "cannot reorder with the servos"
        )
    defines = nps_defines(airframe, "ACTUATOR_NAMES")
    if len(defines) != 1 or any(nps_define(airframe, name) for name in PER_ACTUATOR):
        return fix, ""
    names = names_in_servo_order(wiring, defines[0])
    if names is None:
        return fix, ""
    data = context.document.data
    first, second = (names[judged.index] for judged in cause.servos)
    edits = (
        *fix.edits,
        Edit(first.start, first.end, data[second.start : second.end]),
        Edit(second.start, second.end, data[first.start : first.end]),
    )
    a, b = (judged.index for judged in cause.servos)
    return Fix(
        fix.applicability,
        f"{fix.message}, and NPS ACTUATOR_NAMES[{a}] {first.text} and [{b}] {second.text}, "
        "listed in the servos' order: the simulator then flies the table as the aircraft does",
        tuple(sorted(edits, key=lambda edit: edit.start)),
    ), ""


def _nps_mirrors(context: Context, wiring: Wiring) -> set[int]:
    """Motor indices whose NPS ACTUATOR_NAMES entry is named like the servo the motor drives."""
    define = nps_define(context.airframe, "ACTUATOR_NAMES")
    if define is None or without_mixing(context.airframe):
        return set()
    names = actuator_names(define)
    named = wiring.namer.positions(name.text for name in names)
    servos = wiring.motor_servo_positions()
    mirrored = set()
    for index, name in enumerate(names):
        position = named.get(name.text)
        level = name_level(name.text)
        driven = [
            servos[s]
            for s in wiring.servos_of("motor_mixing", index)
            if s in servos and name_level(s) in (None, level)
        ]
        if position is not None and driven and not any(position.contradicts(d) for d in driven):
            mirrored.add(index)
    return mirrored
