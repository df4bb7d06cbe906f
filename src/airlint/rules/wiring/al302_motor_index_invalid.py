"""AL302 motor-index-invalid: a motor index beyond NB_MOTOR, or one index driving two servos."""

from __future__ import annotations

from airlint.findings import Severity
from airlint.model.wiring import Grouping, Wiring, run_calls, servo_label
from airlint.rules.base import Context, FixAvailability, Rule
from airlint.rules.wiring.shared import wiring_of


class MotorIndexInvalid(Rule):
    """A ``motor_mixing.commands`` index is ≥ NB_MOTOR, or one motor index drives two servos.

    What it does: resolves each index (a number, the preset's ``MOTOR_<POS>`` macro,
    ``SERVO_<name>_IDX``, ``SERVO_<name>_DRIVER_NO``, or the removed ``SERVO_<name>`` as the
    channel number it stood for, which AL305's fix writes) and compares it with NB_MOTOR (the
    preset's motor count with a TYPE). It also reports an index that drives more than one servo;
    when the table's rows then leave as many indices unused (an index typed as another's), it
    names them, and AL308 and the servo names' check (AL304) leave that slip to this one
    finding. Other indices that drive no servo are AL308. An index beyond NB_MOTOR that the
    arrays still have a row for is AL101's (NB_MOTOR and the arrays disagree).

    Servos driven in groups (two indices or more each driving several servos, or one index
    driving three or more, as on a test rig that runs twelve motors from three commands) are
    one design choice, reported once: at info when motor_mixing_run is not called (something
    else writes the commands), else as a warning. The unused indices and the control surfaces
    that read motor_mixing.commands are then listed in that finding, and AL308 stays silent.
    Control surfaces (ailerons, flaps, elevons, rudders, tilt servos) are called surfaces.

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
    fix_availability = FixAvailability.NEVER

    @classmethod
    def check(cls, context: Context) -> None:
        _check_indices(context, context.shared(wiring_of))


def _check_indices(context: Context, wiring: Wiring) -> None:
    nb_motor = wiring.nb_motor
    grouping = wiring.grouping()
    if grouping is not None:
        _report_grouping(context, wiring, grouping)
    drivers: dict[int, list[str]] = {}
    _, unused = wiring.slips()
    left = ""
    if unused:  # AL308 leaves them to this finding
        one = len(unused) == 1
        listed = ", ".join(str(index) for index in unused)
        left = (
            f"; motor {'index' if one else 'indices'} {listed} "
            f"{'drives' if one else 'drive'} no servo: "
            f"{'it is probably the one' if one else 'they are probably the ones'} meant"
        )
    for reference in wiring.motor_references():
        index = wiring.motor_index(reference)
        if index is None:
            continue
        if nb_motor is not None and index >= nb_motor:
            if index < (wiring.disputed_count or 0):
                continue  # the arrays have a row for it: AL101 reports the count
            context.report(
                MotorIndexInvalid,
                reference.start,
                reference.end,
                f"motor_mixing.commands[{reference.index}]{_read_for(reference.servos)} is index "
                f"{index}, beyond NB_MOTOR {nb_motor} (valid: 0 to {nb_motor - 1})",
            )
            continue
        if grouping is not None:
            continue
        servos = drivers.setdefault(index, [])
        for servo in reference.servos:
            if servos and servo not in servos:
                context.report(
                    MotorIndexInvalid,
                    reference.start,
                    reference.end,
                    f"motor index {index} drives {servo_label(servo)} and also "
                    f"{servo_label(servos[0])}: each motor should drive exactly one servo" + left,
                )
            if servo not in servos:
                servos.append(servo)


def _read_for(servos: tuple[str, ...]) -> str:
    return f" (read for {', '.join(servo_label(s) for s in servos)})" if servos else ""


def _report_grouping(context: Context, wiring: Wiring, grouping: Grouping) -> None:
    """One finding for servos driven in groups: the design, with what it leaves undriven."""
    references = [r for r in wiring.motor_references() if wiring.motor_index(r) in grouping.groups]
    anchor = references[0]
    groups = "; ".join(
        f"index {index} drives {', '.join(servos)}" for index, servos in grouping.groups.items()
    )
    parts = [f"the command laws drive servos in groups from shared motor indices: {groups}"]
    if grouping.surfaces:
        listed = ", ".join(f"{s} (index {i})" for s, i in grouping.surfaces.items())
        one = len(grouping.surfaces) == 1
        parts.append(
            f"{'surface' if one else 'surfaces'} {listed} {'reads' if one else 'read'} "
            "motor_mixing.commands too"
        )
    if grouping.unused:
        listed = ", ".join(str(index) for index in grouping.unused)
        one = len(grouping.unused) == 1
        parts.append(
            f"{'index' if one else 'indices'} {listed} of NB_MOTOR {wiring.nb_motor} "
            f"{'drives' if one else 'drive'} nothing"
        )
    message = "; ".join(parts) + ". Each group moves as one: this is one design choice"
    if run_calls(context.airframe):
        message += (
            " (a test rig, ganged rotors); on a vehicle the mixer flies, each motor should drive "
            "exactly one servo"
        )
        severity = Severity.WARNING
    else:
        message += (
            ", and motor_mixing_run is not called, so something else must write "
            "motor_mixing.commands (the file cannot show what)"
        )
        severity = Severity.INFO
    context.report(MotorIndexInvalid, anchor.start, anchor.end, message, severity=severity)
