"""AL301 mixing-not-run: motor_mixing_run missing, late, repeated, or its module not loaded."""

from __future__ import annotations

from airlint.findings import Edit, Fix, Severity
from airlint.model.mixing import RUN_CALL
from airlint.model.outputs import full_indi
from airlint.model.wiring import Wiring, mixing_loaded, run_calls
from airlint.rules.base import Context, FixAvailability, Rule
from airlint.rules.wiring.shared import line_of, wiring_of
from airlint.source.edits import line_ending, line_indent, remove_element
from airlint.source.scanner import Element


class MixingNotRun(Rule):
    """Sets read ``motor_mixing.commands`` without one ``motor_mixing_run`` call before them.

    What it does: in ``<command_laws>``, reports sets that read ``motor_mixing.commands[...]`` when
    no ``<call fun="motor_mixing_run(...)"/>`` exists, a call that comes after the first such
    set, a second call, and command laws that use motor_mixing while the module is not loaded
    (``<module name="motor_mixing"/>``, or the old ``<subsystem>`` and ``<load>`` forms). When the
    airframe has ``<include>``s the module may be loaded by an included file, and a file without
    ``<firmware>`` is a fragment that other airframes include (they load the modules), so the
    not-loaded case is then not reported.

    Why it matters: the laws are emitted in document order. Without the call the commands stay
    at 0, which is idle even when disarmed; after the sets, the sets use the previous cycle's
    commands; a second call runs the saturation and step limiter twice. Without the module the
    build fails.

    Failing example::

        <command_laws>
          <set servo="FRONT" value="motor_mixing.commands[MOTOR_FRONT]"/>
        </command_laws>

    Passing example::

        <command_laws>
          <call fun="motor_mixing_run(autopilot_get_motors_on(),FALSE,values)"/>
          <set servo="FRONT" value="motor_mixing.commands[MOTOR_FRONT]"/>
        </command_laws>

    Where the laws are not a mixer's (a motor index drives several servos, or a control surface
    reads ``motor_mixing.commands``, as on a test rig whose own module writes the commands) a
    missing call is reported as a warning with no fix: running the mixer there would drive
    those servos with the table's motor commands. Servos driven in groups are reported once, by
    AL302.

    Sets that read ``motor_mixing.commands`` under full INDI, whose outputs no law reads, are
    AL309's (the call would not help).

    Fix safety: unsafe: a missing call is inserted before the first set, only where the laws are
    a mixer's (its ``motors_on`` argument depends on the Paparazzi version; the motors then get
    the mixer's commands instead of 0); a late call is moved before the first set; a
    repeated identical call is removed.
    """

    code = "AL301"
    name = "mixing-not-run"
    severity = Severity.ERROR
    fix_availability = FixAvailability.SOMETIMES
    fix_applicability = "unsafe"

    @classmethod
    def check(cls, context: Context) -> None:
        _check_run(context, context.shared(wiring_of))


def _insert_before(context: Context, element_start: int, text: bytes) -> Edit:
    """Insert ``text`` as a line of its own before the line that holds ``element_start``."""
    document = context.document
    line_start = document.data.rfind(b"\n", 0, element_start) + 1
    indent = line_indent(document, element_start)
    return Edit(line_start, line_start, indent + text + line_ending(document))


def _check_run(context: Context, wiring: Wiring) -> None:
    calls = run_calls(context.airframe)
    reads = wiring.motor_references()
    first = reads[0].law.element if reads else None
    if first is not None and not calls:
        _report_not_called(context, wiring, first)
    if first is not None and calls and calls[0].element.start > first.start:
        call_element = calls[0].element
        moved = context.document.data[call_element.start : call_element.outer_end]
        context.report(
            MixingNotRun,
            call_element.start,
            call_element.end,
            f"motor_mixing_run is called after the first set that reads its commands (line "
            f"{line_of(context, first.start)}): those sets use the previous cycle's commands; "
            "call it before them",
            Fix(
                "unsafe",
                "move the motor_mixing_run call before the first set",
                (
                    _insert_before(context, first.start, moved),
                    remove_element(context.document, call_element),
                ),
            ),
        )
    for later in calls[1:]:
        same = (later.fun or "").replace(" ", "") == (calls[0].fun or "").replace(" ", "")
        removal = Fix(
            "unsafe", "remove the repeated call", (remove_element(context.document, later.element),)
        )
        context.report(
            MixingNotRun,
            later.element.start,
            later.element.end,
            f"motor_mixing_run is called again (first at line "
            f"{line_of(context, calls[0].element.start)}): the mixer should run once per cycle",
            removal if same else None,
        )
    user = first if first is not None else (calls[0].element if calls else None)
    if user is not None:
        _check_loaded(context, user)


def _report_not_called(context: Context, wiring: Wiring, first: Element) -> None:
    """No call: a fix where the laws are a mixer's, else no fix and at most a warning. Under
    full INDI with no law naming actuators_pprz, the sets read the wrong path, which running
    the mixer would not mend: AL309 reports that."""
    if full_indi(context.airframe) is not None and not any(
        "actuators_pprz" in (law.value or law.fun or "") for law in context.airframe.laws
    ):
        return
    not_a_mixer = wiring.not_a_mixer()
    if not_a_mixer is None:
        call = f'<call fun="{RUN_CALL}"/>'.encode("ascii")
        context.report(
            MixingNotRun,
            first.start,
            first.end,
            "motor_mixing.commands is read but motor_mixing_run(...) is never called: the motors "
            f'get 0 (idle, even disarmed); add <call fun="{RUN_CALL}"/> before the sets',
            Fix(
                "unsafe",
                "call motor_mixing_run before the first set: the motors then get the mixer's "
                "commands (the table's mix of roll, pitch, yaw and thrust, and spin when armed) "
                "instead of 0; its motors_on argument, autopilot_get_motors_on(), needs "
                "Paparazzi 2017 or later",
                (_insert_before(context, first.start, call),),
            ),
        )
        return
    if wiring.grouping() is not None:
        return  # AL302 reports the grouped design once, and says that the mixer does not run
    context.report(
        MixingNotRun,
        first.start,
        first.end,
        "motor_mixing.commands is read but motor_mixing_run(...) is never called, and these "
        f"laws are not a mixer's ({not_a_mixer}): unless something else writes "
        "motor_mixing.commands (the file cannot show it), the servos get 0; no call is proposed, "
        "since running the mixer would drive those servos with the table's motor commands",
        severity=Severity.WARNING,
    )


def _check_loaded(context: Context, user: Element) -> None:
    """The module must be loaded, unless an included file may load it or the file is a fragment
    (no ``<firmware>``: the airframes that include it load the modules)."""
    airframe = context.airframe
    if mixing_loaded(airframe) or airframe.includes or not airframe.firmware_elements:
        return
    context.report(
        MixingNotRun,
        user.start,
        user.end,
        "the command laws use motor_mixing but the module is not loaded: add "
        '<module name="motor_mixing"/> to the firmware',
    )
