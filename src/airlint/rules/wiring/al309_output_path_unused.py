"""AL309 output-path-unused: a control path computes outputs that no servo (or simulator) gets."""

from __future__ import annotations

from airlint.findings import Severity
from airlint.model.outputs import Outputs, outputs
from airlint.model.wiring import Wiring, run_calls
from airlint.rules.base import Context, FixAvailability, Rule
from airlint.rules.wiring.shared import wiring_of


class OutputPathUnused(Rule):
    """A control path (the mixer, full INDI, the simulator's input) feeds nothing.

    What it does: follows which outputs really reach the servos (see
    :mod:`airlint.model.outputs`): ``motor_mixing.commands[i]``, which ``motor_mixing_run``
    computes, and ``actuators_pprz[j]``, which full INDI (``stabilization`` ``type="indi"``
    with per-actuator G1 rows) computes; and which of them NPS feeds its model
    (``actuators_pprz`` with ``NPS_NO_MOTOR_MIXING``, else ``motor_mixing.commands``). It
    reports, once per file, the path whose outputs go nowhere, with a severity that follows
    what that does:

    * **The mixer runs for nothing** (info): ``motor_mixing_run`` is called but no command law
      reads ``motor_mixing.commands``; the servos are driven by INDI's ``actuators_pprz`` or
      from the commands directly. Harmless, unless a module reads the commands (the file
      cannot show it). When NPS feeds the mixer's commands to its model, the simulator flies
      the mixer while the aircraft flies the other path: a warning.
    * **Full INDI's outputs drive no servo** (error): the stabilization is full INDI, no law
      reads ``actuators_pprz``, and the servos read the mixer. INDI sets the roll, pitch and
      yaw commands the mixer mixes to the constant 42, so the motors get thrust but no
      attitude control. Whether or not ``motor_mixing_run`` is called: calling it would not
      help, so AL301 then leaves the missing call to this finding.
    * **The simulator is fed by no path** (warning): the servos read ``actuators_pprz``,
      ``motor_mixing_run`` is never called, and NPS (a ``nps`` target, without
      ``NPS_NO_MOTOR_MIXING``) feeds its model ``motor_mixing.commands``, which nothing
      computes: the simulated rotors get 0 (idle), or the simulator does not link when the
      motor_mixing module is not loaded either.

    Motor indices of a mixer that drives some servos but not all are AL308; sets that read
    ``motor_mixing.commands`` without the call are AL301. Files whose includes could not all
    be read are not judged on what NPS feeds; a path whose array a law names otherwise (a
    ``<call>`` that hands it to a module) is taken as read.

    Why it matters: the controller the aircraft flies is not the one configured, or the
    simulator flies another one than the aircraft.

    Failing example (a quad on full INDI whose servos read the mixer)::

        <firmware name="rotorcraft">
          <module name="stabilization" type="indi"/>
          <module name="motor_mixing"/>
        </firmware>
        <section name="STABILIZATION_ATTITUDE_INDI" prefix="STABILIZATION_INDI_">
          <define name="G1_ROLL" value="{20, -20, -20, 20}"/>
        </section>
        <section name="MIXING" prefix="MOTOR_MIXING_">
          <define name="TYPE" value="QUAD_X"/>
        </section>
        <command_laws>
          <call fun="motor_mixing_run(autopilot_get_motors_on(),FALSE,values)"/>
          <set servo="FL" value="motor_mixing.commands[MOTOR_FRONT_LEFT]"/>
        </command_laws>

    Passing example::

        <command_laws>
          <set servo="FL" value="autopilot_get_motors_on() ? actuators_pprz[0] : -MAX_PPRZ"/>
        </command_laws>

    Fix safety: no automatic fix: which path is meant is the author's choice.
    """

    code = "AL309"
    name = "output-path-unused"
    severity = Severity.WARNING
    fix_availability = FixAvailability.NEVER

    @classmethod
    def check(cls, context: Context) -> None:
        airframe = context.airframe
        if not airframe.laws_elements:
            return
        wiring = context.shared(wiring_of)
        if not wiring.references and not run_calls(airframe):
            return  # no mixer runs and no law reads a path's commands: no path to judge
        paths = outputs(airframe, context.included, wiring.references)
        if paths.run is not None and not paths.mixer_named:
            _mixer_feeds_nothing(context, wiring, paths)
        elif paths.mixer_reads and paths.indi is not None and not paths.indi_named:
            _indi_feeds_nothing(context, paths)
        elif paths.run is None and paths.indi_reads and not paths.mixer_reads:
            _simulator_fed_nothing(context, paths)


def _mixer_feeds_nothing(context: Context, wiring: Wiring, paths: Outputs) -> None:
    assert paths.run is not None
    count = wiring.nb_motor
    commands = f"the mixer's {count} motor commands" if count else "the mixer's motor commands"
    if paths.indi_reads:
        other = "INDI's outputs, actuators_pprz"
    elif any(law.kind == "set" for law in context.airframe.laws):
        other = "the commands directly"
    else:
        other = ""
    driven = f" (the servos are driven by {other})" if other else ""
    message = (
        "motor_mixing_run is called, but no command law reads motor_mixing.commands: "
        f"{commands} drive no servo{driven}"
    )
    severity = Severity.INFO
    if paths.simulator == "motor_mixing":
        severity = Severity.WARNING
        message += (
            ". Only the simulator reads them (NPS feeds its model motor_mixing.commands, "
            "NPS_NO_MOTOR_MIXING is not set), so it flies the mixer while the aircraft flies "
            + (other or "another path")
        )
    else:
        message += (
            ": the mixer runs for nothing (harmless, unless a module of the firmware reads "
            "motor_mixing.commands, which the file cannot show)"
        )
    element = paths.run.element
    context.report(OutputPathUnused, element.start, element.end, message, severity=severity)


def _indi_feeds_nothing(context: Context, paths: Outputs) -> None:
    assert paths.indi is not None
    first = paths.mixer_reads[0].law.element
    kind = paths.indi.type or ""
    module = f'{paths.indi.name} type="{kind}"' if kind else paths.indi.name
    context.report(
        OutputPathUnused,
        first.start,
        first.end,
        f"the servos read motor_mixing.commands, but the stabilization is full INDI ({module}, "
        "with per-actuator G1 rows), whose outputs (actuators_pprz) no command law reads: "
        "INDI sets the roll, pitch and yaw commands that the mixer mixes to the constant 42, so "
        "the motors get thrust but no attitude control; drive each servo from actuators_pprz[j], "
        "INDI's actuator j",
        severity=Severity.ERROR,
    )


def _simulator_fed_nothing(context: Context, paths: Outputs) -> None:
    element = paths.simulator_element
    if paths.simulator != "motor_mixing" or element is None:
        return
    effect = (
        "the simulated rotors get 0 (idle) while the aircraft flies INDI's outputs"
        if paths.mixer_loaded
        else "the motor_mixing module is not loaded either, so the simulator does not link"
    )
    context.report(
        OutputPathUnused,
        element.start,
        element.end,
        "NPS feeds its model motor_mixing.commands (NPS_NO_MOTOR_MIXING is not set), but "
        "motor_mixing_run is never called and the servos read actuators_pprz: "
        f"{effect}; set NO_MOTOR_MIXING to TRUE in the NPS_ section so that the simulator gets "
        "actuators_pprz",
        severity=Severity.WARNING,
    )
