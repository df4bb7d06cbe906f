"""AL404 indi-contradicts-mixing: a rotor's G1 signs disagree with its mixing-table row."""

from __future__ import annotations

from airlint.analysis.tables import AXES
from airlint.findings import Severity
from airlint.model.indi import IndiTable
from airlint.model.wiring import Wiring, motor_label
from airlint.rules.base import Context, FixAvailability, Rule
from airlint.rules.indi.shared import indi_of
from airlint.rules.wiring.shared import wiring_of


class IndiContradictsMixing(Rule):
    """The same rotor has opposite roll, pitch or yaw signs in INDI's G1 and in the mixing table.

    What it does: joins INDI actuator j (``actuators_pprz[j]``) and mixing index i
    (``motor_mixing.commands[i]``) through the servo that both drive, then compares the signs of
    G1_ROLL/G1_PITCH/G1_YAW[j] with ROLL/PITCH/YAW_COEF[i] (the preset's with a TYPE, with
    REVERSE). Zeros are not judged; magnitudes are not comparable.

    Why it matters: for a symmetric frame the mixer is a scaled transpose of the effectiveness.
    Opposite signs mean that one of the two controllers drives that rotor the wrong way; the
    vehicle flips when switching between them.

    Failing example::

        <define name="TYPE" value="QUAD_X"/>
        <define name="G1_YAW" value="{1, -1, 1, -1}"/>
        <set servo="FL" value="$indi ? actuators_pprz[0] : motor_mixing.commands[0]"/>

    Passing example::

        <define name="G1_YAW" value="{-1, 1, -1, 1}"/>

    Fix safety: no automatic fix.
    """

    code = "AL404"
    name = "indi-contradicts-mixing"
    severity = Severity.WARNING
    fix_availability = FixAvailability.NEVER

    @classmethod
    def check(cls, context: Context) -> None:
        table = context.shared(indi_of)
        if table is not None:
            _check_against_mixing(context, table, context.shared(wiring_of))


def _check_against_mixing(context: Context, table: IndiTable, wiring: Wiring) -> None:
    for reference, actuator in table.rotor_references(wiring):
        for servo in reference.servos:
            for motor in _motors_of(wiring, servo):
                mixing = wiring.motor_signs(motor)
                if mixing is None:
                    continue
                indi = table.signs(actuator)
                wrong = [
                    f"G1_{axis.upper()}[{actuator}] {_sign_text(a)} but "
                    f"{axis.upper()}_COEF[{motor}] {_sign_text(b)}"
                    for axis, a, b in zip(AXES, indi, mixing)
                    if a * b < 0
                ]
                if wrong:
                    context.report(
                        IndiContradictsMixing,
                        reference.start,
                        reference.end,
                        f"servo {servo} is INDI actuator {actuator} and mixing motor "
                        f"{motor_label(wiring, motor)}, whose signs disagree: {'; '.join(wrong)}",
                    )


def _sign_text(value: int) -> str:
    return "> 0" if value > 0 else "< 0"


def _motors_of(wiring: Wiring, servo: str) -> list[int]:
    motors = []
    for reference in wiring.motor_references():
        index = wiring.motor_index(reference)
        if index is not None and servo in reference.servos and index not in motors:
            motors.append(index)
    return motors
