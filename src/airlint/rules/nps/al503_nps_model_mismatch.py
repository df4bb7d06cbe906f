"""AL503 nps-model-mismatch: the JSBSim model NPS flies is not the aircraft the mixer drives."""

from __future__ import annotations

from airlint.findings import Severity
from airlint.model.jsbsim import rotors, simulated_outputs
from airlint.model.nps import actuator_names, has_nps_target, nps_define, without_mixing
from airlint.model.positions import Position
from airlint.model.wiring import parse_int, run_calls
from airlint.rules.base import Context, FixAvailability, Rule
from airlint.rules.indi.shared import indi_of
from airlint.rules.nps.shared import lookup_of, model_of
from airlint.rules.wiring.shared import wiring_of
from airlint.source.jsbsim import JsbsimModel


class NpsModelMismatch(Rule):
    """The JSBSim model that NPS flies does not fit the aircraft the mixer drives.

    What it does: reads the model the airframe names (``NPS_JSBSIM_MODEL``, in the tree's
    ``conf/simulator/jsbsim/aircraft``; see AL502) with its flight-control components and
    external reactions, and finds what a unit command of each ``fcs/<name>`` does to the body
    in steady state: its lift, roll, pitch and yaw moments (``airlint.model.jsbsim``). NPS sets
    ``fcs/<ACTUATOR_NAMES[i]>`` to output ``i`` (``feed_jsbsim`` in
    ``sw/simulator/nps/nps_fdm_jsbsim.cpp``). One finding per file, for the first cause that
    holds:

    - a name the model does not define (only judged when the model reads no other file): NPS
      looks the property up and uses it, and the simulator crashes;
    - a model whose number of rotors (actuators that lift it) is not the number of motors the
      mixer drives (NB_MOTOR), or that INDI drives (its lift rotors), as a 4-motor quad flown
      with a 12-rotor model (for INDI, whose actuators may include a tilted pusher that also
      lifts, only when one count is at least twice the other);
    - with motor mixing, outputs whose rotor in the model rolls, pitches or yaws the other way
      than the mixing table's row (or the preset's) for that output: the rotor is named, with
      where the model has it and where the table does. An output whose name already
      contradicts the table by its spelling is left to AL501, which reports it, and a row or
      spin that rests on a broken table (a probable typo AL202 names, dependent columns AL201
      reports, entries AL203 names off the best fit; as for AL304) is not judged.

    What it cannot know: a model whose reactions use tables, engines or other properties is
    not evaluated, and nothing is reported; INDI outputs (``NPS_NO_MOTOR_MIXING``) are checked
    for names only. Without a ``<target name="nps">`` the findings are informational.

    Why it matters: the simulated aircraft is another aircraft than the real one; a test
    flight in simulation then proves nothing, or flips at take-off.

    Failing example::

        <define name="TYPE" value="QUAD_X"/>
        <define name="JSBSIM_MODEL" value="example_octo"/>
        <define name="ACTUATOR_NAMES" value="m1,m2,m3,m4" type="string[]"/>

    Passing example::

        <define name="TYPE" value="QUAD_X"/>
        <define name="JSBSIM_MODEL" value="example_x_quad"/>
        <define name="ACTUATOR_NAMES" value="nw_motor,ne_motor,se_motor,sw_motor" type="string[]"/>

    Fix safety: no automatic fix: the model or the names must change, and only the user knows
    which.
    """

    code = "AL503"
    name = "nps-model-mismatch"
    severity = Severity.WARNING
    fix_availability = FixAvailability.NEVER

    @classmethod
    def check(cls, context: Context) -> None:
        model = context.shared(model_of)
        lookup = context.shared(lookup_of)
        define = nps_define(context.airframe, "ACTUATOR_NAMES")
        if not isinstance(model, JsbsimModel) or lookup is None or define is None:
            return
        names = actuator_names(define)
        if not names:
            return
        wiring = context.shared(wiring_of)
        commands = nps_define(context.airframe, "COMMANDS_NB")
        reached_count = (parse_int(commands.value) if commands is not None else None) or (
            wiring.nb_motor
        )
        reached = names[:reached_count] if reached_count else names
        severity = None if has_nps_target(context.airframe) else Severity.INFO
        dead = "" if severity is None else " (no nps target compiles this section)"
        if model.complete:
            undefined = [name for name in reached if name.text not in model.properties]
            if undefined:
                listed = ", ".join(name.text for name in undefined)
                context.report(
                    cls,
                    undefined[0].start,
                    undefined[0].end,
                    f"model {lookup.name} defines no fcs/ propert{'ies' if len(undefined) > 1 else 'y'} "
                    f"{listed}: NPS sets fcs/<name> for each ACTUATOR_NAMES entry it feeds, and "
                    "the simulator crashes on one that does not exist" + dead,
                    severity=severity,
                )
                return
        lifting = rotors(model)
        if lifting is None:
            return
        value = lookup.define.value_attr
        assert value is not None
        if without_mixing(context.airframe):
            indi = context.shared(indi_of)
            if indi is None or indi.num_act is None:
                return
            motors, what = sum(indi.is_rotor(i) for i in range(indi.num_act)), "INDI"
            if not motors or max(len(lifting), motors) < 2 * min(len(lifting), motors):
                return  # an extra lifting actuator may be a tilted pusher: only twice is sure
        elif wiring.nb_motor is None or not run_calls(context.airframe):
            return  # a mixer that never runs feeds NPS zeros: AL301's or AL309's
        else:
            motors, what = wiring.nb_motor, "the mixer"
            if len(lifting) == wiring.disputed_count:
                return  # the model has the arrays' rows: AL101 reports NB_MOTOR; judged once settled
        if len(lifting) != motors:
            context.report(
                cls,
                value.value_start,
                value.value_end,
                f"model {lookup.name} has {len(lifting)} rotors "
                f"({_summary([effect.name for effect in lifting])}), {what} drives "
                f"{motors}: NPS flies another aircraft than this one" + dead,
                severity=severity,
            )
            return
        if without_mixing(context.airframe) or wiring.nb_motor is None:
            return
        spelled = wiring.namer.positions(name.text for name in reached)
        outputs = simulated_outputs(lifting, [name.text for name in reached[: wiring.nb_motor]])
        wrong: list[str] = []
        first = None
        for output, name in zip(outputs, reached):
            signs = wiring.motor_signs(output.index)
            table_position = wiring.motor_position(output.index)
            if signs is None or not output.against(signs):
                continue
            named = spelled.get(name.text)
            if (
                named is not None
                and table_position is not None
                and named.contradicts(table_position)
            ):
                continue  # the spelling already says so: AL501's finding
            if output.signs is None:
                wrong.append(f"[{output.index}] {name.text} drives no rotor of the model")
            else:
                wrong.append(
                    f"[{output.index}] {name.text} is the model's {describe(output.signs)} rotor, "
                    f"output {output.index} the table's {describe(signs)} one"
                )
            first = first or name
        if first is None:
            return
        context.report(
            cls,
            first.start,
            first.end,
            f"model {lookup.name} has its rotors elsewhere than the mixer's outputs: "
            + "; ".join(wrong)
            + ": the simulator applies these commands to other rotors"
            + dead,
            severity=severity,
        )


def describe(signs: tuple[int, int, int]) -> str:
    """``front-left CW``: a place and a spin from roll, pitch and yaw signs."""
    place = Position(signs[1], -signs[0]).label
    spin = {1: " CCW", -1: " CW"}.get(signs[2], "")
    return place + spin


def _summary(names: list[str]) -> str:
    return ", ".join(names) if len(names) <= 4 else f"{', '.join(names[:3])}, … {names[-1]}"
