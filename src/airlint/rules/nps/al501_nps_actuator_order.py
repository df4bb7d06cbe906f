"""AL501 nps-actuator-order: NPS ACTUATOR_NAMES[i] names another rotor than output i."""

from __future__ import annotations

from typing import TYPE_CHECKING

from airlint.findings import Severity
from airlint.model.indi import IndiTable
from airlint.model.nps import actuator_names, nps_define, without_mixing
from airlint.model.wiring import Wiring
from airlint.rules.base import Rule
from airlint.rules.indi.shared import indi_of
from airlint.rules.wiring.shared import wiring_of

if TYPE_CHECKING:
    from airlint.model.positions import Position
    from airlint.rules.base import Context


class NpsActuatorOrder(Rule):
    """NPS ACTUATOR_NAMES[i] names a different rotor position than the autopilot's output i.

    What it does: the simulator feeds output i to the model's actuator ACTUATOR_NAMES[i]
    (section prefix ``NPS_``). Output i is ``motor_mixing.commands[i]``, or INDI's
    ``actuators_pprz[i]`` when ``NPS_NO_MOTOR_MIXING`` is set or motor_mixing_run is never called.
    Its position comes from the preset (``MOTOR_<POS>``) or the table's roll and pitch signs
    (INDI: G1_ROLL and G1_PITCH), else from the name of the servo it drives. The position of
    ``nw_motor``, ``front_motor``, ``FL`` … comes from the name (see :mod:`airlint.positions`).
    With motor mixing it also reports a name count that differs from NB_MOTOR (NPS_COMMANDS_NB
    must equal it), and then compares no positions.

    With a declared geometry (``--geometry`` or a sidecar ``<stem>.geometry.toml``) names are
    only given positions by the geometry's rotor ``name``s (case-insensitive); other names are
    not judged. Use this for tail-sitters and rotated frames.

    Why it matters: the simulated vehicle then applies motor i's command to another rotor and
    flips at take-off, or flies while the real one would not.

    Failing example (QUAD_X order is FL, FR, BR, BL)::

        <define name="TYPE" value="QUAD_X"/>
        <define name="ACTUATOR_NAMES" value="ne_motor,se_motor,sw_motor,nw_motor" type="string[]"/>

    Passing example::

        <define name="ACTUATOR_NAMES" value="nw_motor,ne_motor,se_motor,sw_motor" type="string[]"/>

    Fix safety: no automatic fix: the names must match the simulator model's actuators.
    """

    code = "AL501"
    name = "nps-actuator-order"
    severity = Severity.WARNING

    @classmethod
    def check(cls, context: Context) -> None:
        airframe = context.airframe
        define = nps_define(airframe, "ACTUATOR_NAMES")
        if define is None or define.value_attr is None:
            return
        wiring = context.shared(wiring_of)
        indi = context.shared(indi_of)
        array = "actuators_pprz" if without_mixing(airframe) else "motor_mixing"
        if array == "actuators_pprz" and indi is None:
            return
        names = actuator_names(define)
        if (
            array == "motor_mixing"
            and wiring.nb_motor is not None
            and len(names) != wiring.nb_motor
        ):
            context.report(
                NpsActuatorOrder,
                define.value_attr.value_start,
                define.value_attr.value_end,
                f"ACTUATOR_NAMES has {len(names)} names but the mixer has {wiring.nb_motor} motors: "
                "NPS feeds motor_mixing.commands[i] to the i-th name, so the simulator model does not "
                "fit this airframe",
            )
            return
        rotors = [i for i in range(len(names)) if _is_rotor(wiring, indi, array, i)]
        named_positions = wiring.namer.positions(names[i].text for i in rotors)
        servo_positions = (
            indi.rotor_servo_positions(wiring)
            if indi is not None and array == "actuators_pprz"
            else wiring.motor_servo_positions()
        )
        for index in rotors:
            name = names[index]
            named = named_positions.get(name.text)
            if named is None:
                continue
            where = _output_position(wiring, indi, array, index, servo_positions)
            if where is None or not where[0].contradicts(named):
                continue
            output = "motor_mixing.commands" if array == "motor_mixing" else "actuators_pprz"
            context.report(
                NpsActuatorOrder,
                name.start,
                name.end,
                f"ACTUATOR_NAMES[{index}] is {name.text} ({named.label}), but output {index} "
                f"({output}[{index}]) is {where[0].label} by {where[1]}: the simulator applies it "
                "to another rotor",
            )


def _is_rotor(wiring: Wiring, indi: IndiTable | None, array: str, index: int) -> bool:
    if array == "actuators_pprz":
        return indi is not None and indi.is_rotor(index)
    nb_motor = wiring.nb_motor
    return nb_motor is None or index < nb_motor


def _output_position(
    wiring: Wiring,
    indi: IndiTable | None,
    array: str,
    index: int,
    servo_positions: dict[str, Position],
) -> tuple[Position, str] | None:
    """Where output ``index`` is and what says so: the table's signs first, else a servo's name."""
    if array == "motor_mixing":
        position = wiring.motor_position(index)
        if position is not None:
            return position, wiring.motor_source(index)
    elif indi is not None:
        position = indi.position(index)
        if position is not None:
            return position, f"INDI ({indi.describe(index)})"
    for servo in wiring.servos_of(array, index):
        if servo in servo_positions:
            return servo_positions[servo], f"the name of servo {servo} it drives"
    return None
