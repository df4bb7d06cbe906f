"""The INDI effectiveness arrays: the per-actuator rows of the STABILIZATION_INDI_ sections.

Actuator j of INDI is ``actuators_pprz[j]``; the command laws tell which servo it drives (see
:class:`airlint.model.wiring.Wiring`). Signs follow the body frame FRD (docs/design/airframe-format.md
§5, §6): a left rotor has G1_ROLL > 0, a front rotor G1_PITCH > 0, a CCW rotor G1_YAW > 0, every
rotor G1_THRUST < 0, and G2 has the sign of G1_YAW.
"""

from __future__ import annotations

from dataclasses import dataclass

from airlint.model.airframe import INDI_PREFIX, Airframe, Reference, Section
from airlint.model.coefs import CoefArray, parse_array
from airlint.model.positions import Position, from_signs, sign
from airlint.model.wiring import Wiring, parse_int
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

    def rotor_references(self, wiring: Wiring) -> list[tuple[Reference, int]]:
        """The command laws' references to the lift rotors (``actuators_pprz[j]``), each with
        its actuator index j, in the order of the laws."""
        found = []
        for reference in wiring.actuator_references():
            index = wiring.actuator_index(reference)
            if index is not None and self.is_rotor(index):
                found.append((reference, index))
        return found

    def rotor_servo_positions(self, wiring: Wiring) -> dict[str, Position]:
        """Positions of the servos that the lift rotors drive, named as a group."""
        servos = [
            servo for reference, _ in self.rotor_references(wiring) for servo in reference.servos
        ]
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
    """The INDI arrays of the airframe, or None when it defines no G1 row.

    Read once per airframe: the INDI rules, AL306 and the outputs all ask."""
    if "_indi_table" not in airframe.__dict__:
        airframe.__dict__["_indi_table"] = _read_indi_table(airframe)
    table: IndiTable | None = airframe.__dict__["_indi_table"]
    return table


def _read_indi_table(airframe: Airframe) -> IndiTable | None:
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
