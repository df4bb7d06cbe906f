"""INDI rules (AL4xx): the effectiveness arrays of STABILIZATION_INDI_, alone and against the rest.

Actuator j of INDI is ``actuators_pprz[j]``; the command laws tell which servo it drives (see
:class:`airlint.rules.wiring.Wiring`). Signs follow the body frame FRD (paparazzi-airframes.md
§5, §6): a left rotor has G1_ROLL > 0, a front rotor G1_PITCH > 0, a CCW rotor G1_YAW > 0, every
rotor G1_THRUST < 0, and G2 has the sign of G1_YAW.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass
from typing import TYPE_CHECKING

from airlint.findings import Fix, Severity
from airlint.model.airframe import INDI_PREFIX, Airframe, Section
from airlint.model.coefs import CoefArray, parse_array
from airlint.model.positions import Position, from_signs, sign
from airlint.rules.base import Rule
from airlint.rules.wiring import Wiring, motor_label, parse_int
from airlint.source.edits import replace_value

if TYPE_CHECKING:
    from airlint.rules.base import Context
    from airlint.source.scanner import Element

G1_ROWS = ("G1_ROLL", "G1_PITCH", "G1_YAW", "G1_THRUST")
PER_ACTUATOR = (
    *G1_ROWS,
    "G2",
    "ACT_FREQ",
    "ACT_IS_SERVO",
    "ACT_IS_THRUSTER_X",
    "ACT_PREF",
    "ACT_RATE_LIMIT",
    "WLS_WU",
)
AXES = ("roll", "pitch", "yaw")


class IndiCountMismatch(Rule):
    """The per-actuator INDI arrays disagree in length, or with INDI_NUM_ACT.

    What it does: counts the entries of G1_ROLL, G1_PITCH, G1_YAW, G1_THRUST (or the rows of a
    ``G1`` matrix), G2, ACT_FREQ, ACT_IS_SERVO, ACT_IS_THRUSTER_X, ACT_PREF, ACT_RATE_LIMIT and
    WLS_WU, and compares them with INDI_NUM_ACT when a ``<configure>`` sets it, else with one
    another.

    Why it matters: they initialise ``float x[INDI_NUM_ACT]``: missing entries are silently zero,
    so an actuator gets no effectiveness (or a zero preference or rate limit).

    Failing example::

        <configure name="INDI_NUM_ACT" value="4"/>
        <define name="G2" value="{-60, 60, -60}"/>

    Passing example::

        <configure name="INDI_NUM_ACT" value="4"/>
        <define name="G2" value="{-60, 60, -60, 60}"/>

    Fix safety: when every array has the same length and only INDI_NUM_ACT differs, setting
    INDI_NUM_ACT to that length is offered as an unsafe fix (the arrays may be the ones that
    are short). Otherwise no automatic fix.
    """

    code = "AL401"
    name = "indi-count-mismatch"
    severity = Severity.ERROR


class IndiG2Sign(Rule):
    """A rotor's G2 entry has the opposite sign of its G1_YAW entry.

    What it does: for each actuator that is not a servo (ACT_IS_SERVO), compares the signs of
    G2[j] and G1_YAW[j]; zeros are not judged.

    Why it matters: G2 is the reaction torque of the rotor's spin-up, which acts the same way as
    its steady yaw torque. An opposite sign makes INDI fight its own yaw commands.

    Failing example::

        <define name="G1_YAW" value="{-1, 1, -1, 1}"/>
        <define name="G2" value="{60, -60, 60, -60}"/>

    Passing example::

        <define name="G1_YAW" value="{-1, 1, -1, 1}"/>
        <define name="G2" value="{-60, 60, -60, 60}"/>

    Fix safety: no automatic fix: either row may be the wrong one.
    """

    code = "AL402"
    name = "indi-g2-sign"
    severity = Severity.WARNING


class IndiThrustSign(Rule):
    """A rotor's G1_THRUST entry is zero or positive; thrust acts along −z.

    What it does: for each lift rotor, reports G1_THRUST[j] ≥ 0. A lift rotor is an actuator that
    is neither a servo (ACT_IS_SERVO) nor a forward thruster (ACT_IS_THRUSTER_X) and has some
    roll, pitch or yaw effectiveness: a fixed-wing's throttle, with none, pushes forward and may
    well have a positive thrust row.

    Why it matters: body z points down, so more rotor command is a negative specific force. A
    positive entry inverts the thrust loop; a zero one leaves the rotor out of it.

    Failing example::

        <define name="G1_THRUST" value="{0.4, 0.4, 0.4, 0.4}"/>

    Passing example::

        <define name="G1_THRUST" value="{-0.4, -0.4, -0.4, -0.4}"/>

    Fix safety: no automatic fix.
    """

    code = "AL403"
    name = "indi-thrust-sign"
    severity = Severity.WARNING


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


class IndiNameSign(Rule):
    """A rotor's G1_ROLL or G1_PITCH sign contradicts the position named by the servo it drives.

    What it does: for ``<set servo="S" value="… actuators_pprz[j] …"/>`` with j not a servo, the
    position of S's name (see :mod:`airlint.positions`) is compared with G1_ROLL[j] (left > 0)
    and G1_PITCH[j] (front > 0). Zeros and names without a position are not judged.

    Names do not mean body-frame positions on tail-sitters and rotated frames. Declare the layout
    instead of silencing the rule: with ``--geometry`` or a sidecar ``<stem>.geometry.toml``, a
    servo's position comes from the rotor of that ``name`` (case-insensitive), and servos the
    geometry does not name are not judged by their names.

    Why it matters: a sign error in G1 is an immediate flip in INDI.

    Failing example::

        <define name="G1_ROLL" value="{-20, 20, 20, -20}"/>
        <set servo="FL" value="actuators_pprz[0]"/>

    Passing example::

        <define name="G1_ROLL" value="{20, -20, -20, 20}"/>
        <set servo="FL" value="actuators_pprz[0]"/>

    Fix safety: no automatic fix.
    """

    code = "AL405"
    name = "indi-name-sign"
    severity = Severity.WARNING


@dataclass(frozen=True)
class IndiArray:
    """One per-actuator array and the element holding it (a define, or a row of the G1 matrix)."""

    name: str
    element: Element
    array: CoefArray


class IndiTable:
    """The per-actuator arrays of the STABILIZATION_INDI_ sections (the last definition wins)."""

    def __init__(
        self,
        arrays: dict[str, IndiArray],
        num_act: int | None,
        num_act_element: Element | None,
    ) -> None:
        self.arrays = arrays
        self.num_act = num_act
        self.num_act_element = num_act_element

    def value(self, name: str, index: int) -> float | None:
        found = self.arrays.get(name)
        if found is None or index >= len(found.array.entries):
            return None
        return found.array.entries[index].value

    def is_servo(self, index: int) -> bool | None:
        """ACT_IS_SERVO[index], or None when the array does not say."""
        flag = self.value("ACT_IS_SERVO", index)
        return None if flag is None else flag != 0

    def is_rotor(self, index: int) -> bool:
        """A lift rotor: not a servo (ACT_IS_SERVO), not a forward thruster (ACT_IS_THRUSTER_X),
        and with some roll, pitch or yaw effectiveness (a motor with none, like a fixed-wing's
        throttle, pushes forward rather than lifts)."""
        if self.is_servo(index) or self.value("ACT_IS_THRUSTER_X", index):
            return False
        return any(self.signs(index))

    def rotor_servo_positions(self, wiring: Wiring) -> dict[str, Position]:
        """Positions of the servos that the lift rotors drive, named as a group."""
        servos: list[str] = []
        for reference in wiring.actuator_references():
            index = wiring.actuator_index(reference)
            if index is not None and self.is_rotor(index):
                servos.extend(reference.servos)
        return wiring.namer.positions(servos)

    def signs(self, index: int) -> tuple[int, int, int]:
        return (
            sign(self.value("G1_ROLL", index)),
            sign(self.value("G1_PITCH", index)),
            sign(self.value("G1_YAW", index)),
        )

    def position(self, index: int) -> Position | None:
        return from_signs(self.value("G1_ROLL", index), self.value("G1_PITCH", index))

    def describe(self, index: int) -> str:
        """``G1_ROLL[j] = 20, G1_PITCH[j] = 14``, for messages."""
        texts = []
        for name in ("G1_ROLL", "G1_PITCH"):
            found = self.arrays.get(name)
            if found is not None and index < len(found.array.entries):
                texts.append(f"{name}[{index}] = {found.array.entries[index].text}")
        return ", ".join(texts)


def indi_table(airframe: Airframe) -> IndiTable | None:
    """The INDI arrays of the airframe, or None when it defines no G1 row."""
    arrays: dict[str, IndiArray] = {}
    for section in airframe.sections_with_prefix(INDI_PREFIX):
        for name in PER_ACTUATOR:
            define = section.lookup(name)
            array = section.array(name)
            if define is not None and array is not None:
                arrays[name] = IndiArray(name, define.element, array)
        arrays.update(_matrix_rows(section))
    if not any(name in arrays for name in G1_ROWS):
        return None
    configure = airframe.configures.get("INDI_NUM_ACT")
    num_act = parse_int(configure.get("value")) if configure is not None else None
    return IndiTable(arrays, num_act, configure)


def _matrix_rows(section: Section) -> dict[str, IndiArray]:
    """The rows of a ``G1`` matrix define (``<field>`` children: roll, pitch, yaw, thrust)."""
    define = section.lookup("G1")
    if define is None:
        return {}
    rows: dict[str, IndiArray] = {}
    fields = [child for child in define.element.children if child.name == "field"]
    data = section.element.document.data
    for name, field in zip(G1_ROWS, fields):
        attribute = field.attr("value")
        if attribute is None:
            continue
        raw = data[attribute.value_start : attribute.value_end]
        array = parse_array(raw, attribute.value_start, section.resolver())
        if array is not None:
            rows[name] = IndiArray(name, field, array)
    return rows


def check(context: Context) -> None:
    table = indi_table(context.airframe)
    if table is None:
        return
    _check_counts(context, table)
    _check_rotor_signs(context, table)
    wiring = Wiring(context.airframe, context.geometry)
    _check_against_mixing(context, table, wiring)
    _check_names(context, table, wiring)


def _check_counts(context: Context, table: IndiTable) -> None:
    lengths = {name: len(found.array.entries) for name, found in table.arrays.items()}
    agreed = set(lengths.values())
    if table.num_act is not None and len(agreed) == 1 and table.num_act not in agreed:
        length = agreed.pop()
        element = table.num_act_element
        assert element is not None
        attribute = element.attr("value")
        fix = (
            None
            if attribute is None
            else Fix(
                "unsafe",
                f"set INDI_NUM_ACT to {length}",
                (replace_value(context.document, attribute, str(length)),),
            )
        )
        context.report(
            IndiCountMismatch,
            element.start,
            element.end,
            f"INDI_NUM_ACT is {table.num_act}, but all INDI arrays ({', '.join(lengths)}) have "
            f"{length} entries: the missing ones are zero",
            fix,
        )
        return
    reference = table.num_act
    if reference is None:
        if len(agreed) <= 1:
            return
        reference = Counter(lengths.values()).most_common(1)[0][0]
    against = (
        f"INDI_NUM_ACT is {table.num_act}"
        if table.num_act is not None
        else f"the other arrays have {reference}"
    )
    for name, length in lengths.items():
        if length != reference:
            array = table.arrays[name].array
            context.report(
                IndiCountMismatch,
                array.start,
                array.end,
                f"{name} has {length} entries; {against}",
            )


def _check_rotor_signs(context: Context, table: IndiTable) -> None:
    yaw, g2, thrust = (table.arrays.get(name) for name in ("G1_YAW", "G2", "G1_THRUST"))
    if yaw is not None and g2 is not None:
        for index, entry in enumerate(g2.array.entries):
            g1_yaw = table.value("G1_YAW", index)
            if table.is_servo(index) or sign(entry.value) * sign(g1_yaw) >= 0:
                continue
            wanted = "negative" if sign(entry.value) > 0 else "positive"
            context.report(
                IndiG2Sign,
                entry.start,
                entry.end,
                f"G2[{index}] is {entry.text} but G1_YAW[{index}] is "
                f"{yaw.array.entries[index].text}: a rotor's spin-up torque has the sign of its "
                f"yaw effectiveness, so G2[{index}] should be {wanted}",
            )
    if thrust is not None:
        for index, entry in enumerate(thrust.array.entries):
            if entry.value is None or entry.value < 0 or not table.is_rotor(index):
                continue
            context.report(
                IndiThrustSign,
                entry.start,
                entry.end,
                f"G1_THRUST[{index}] is {entry.text} for a rotor (ACT_IS_SERVO[{index}] is not "
                "set): thrust acts along -z, so it should be negative",
            )


def _check_against_mixing(context: Context, table: IndiTable, wiring: Wiring) -> None:
    for reference in wiring.actuator_references():
        actuator = wiring.actuator_index(reference)
        if actuator is None or not table.is_rotor(actuator):
            continue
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


def _check_names(context: Context, table: IndiTable, wiring: Wiring) -> None:
    positions = table.rotor_servo_positions(wiring)
    for reference in wiring.actuator_references():
        actuator = wiring.actuator_index(reference)
        if actuator is None or not table.is_rotor(actuator):
            continue
        where = table.position(actuator)
        if where is None:
            continue
        for servo in reference.servos:
            named = positions.get(servo)
            if named is not None and named.contradicts(where):
                context.report(
                    IndiNameSign,
                    reference.start,
                    reference.end,
                    f"servo {servo} is {named.label} {wiring.namer.source}, but it is INDI "
                    f"actuator {actuator}, which {table.describe(actuator)} place {where.label}",
                )
