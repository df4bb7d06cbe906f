"""The command laws as wiring: which servo each mixing index and INDI actuator drives, and where.

The command laws are the only link between a mixing index and a physical motor: ``<set
servo="S" value="motor_mixing.commands[i]"/>`` sends motor i's command to servo S. Three things
give index i a place on the frame: the preset's ``MOTOR_<POS>`` macro, the coefficient signs
(left ⇒ ROLL_COEF > 0, front ⇒ PITCH_COEF > 0), and, heuristically, the name of the servo it
drives (see :mod:`airlint.model.positions`; with a declared geometry, only the geometry's rotor
names).

:class:`Wiring` is that link, shared by the command-law, INDI and simulator rules and by ``show``.
"""

from __future__ import annotations

import functools
import re
from dataclasses import dataclass

from airlint.math.geometry import Preset
from airlint.math.layout import Geometry
from airlint.model.airframe import Airframe, Law, Reference, law_references, servo_indices
from airlint.model.mixing import MixingTable, mixing_tables
from airlint.model.positions import Namer, Position, from_signs, is_surface, sign


@functools.cache
def motor_macro_re() -> re.Pattern[bytes]:
    return re.compile(rb"\bMOTOR_(?!MIXING_)[A-Z0-9_]+\b")


SERVO_MACRO_RE = re.compile(rb"\bSERVO_([A-Za-z0-9_]+)\b")
_INT_RE = re.compile(r"[0-9]+")
_RUN_RE = re.compile(r"\bmotor_mixing_run\s*\(")


@functools.cache
def _servo_idx_re() -> re.Pattern[str]:
    return re.compile(r"SERVO_(\w+?)_(IDX|DRIVER_NO)\Z")


MAX_MOTORS = 64
"""Larger NB_MOTOR values are taken as unknown rather than checked index by index."""


@dataclass(frozen=True)
class Grouping:
    """Servos driven in groups from shared motor indices: a design (a test rig, ganged rotors),
    not a slip of one index.

    ``groups`` are the indices that drive several servos, with those servos in law order;
    ``surfaces`` the control surfaces that read motor_mixing.commands, with their index;
    ``unused`` the indices below NB_MOTOR that drive nothing.
    """

    groups: dict[int, tuple[str, ...]]
    surfaces: dict[str, int]
    unused: tuple[int, ...]


class Wiring:
    """Motor indices and INDI actuators of the command laws, joined to servos and positions."""

    def __init__(self, airframe: Airframe, geometry: Geometry | None = None) -> None:
        self.airframe = airframe
        self.namer = Namer(geometry)
        tables = [table for table in mixing_tables(airframe) if not table.legacy]
        self.table: MixingTable | None = tables[-1] if tables else None
        self.preset = _preset(self.table)
        self.references = law_references(airframe)
        self.servo_idx = servo_indices(airframe)
        self._driven: dict[str, dict[int, list[str]]] = {}
        self.doubted: frozenset[tuple[int, int]] = frozenset()
        """Entries ``(column, index)`` of :attr:`table` that the geometry rules report as a
        probable typo or a broken table (AL202's repairs or whole columns, every entry of a
        rank-deficient table for AL201, the entries AL203 and AL207 name; see
        :attr:`~airlint.analysis.judgements.TableJudgement.doubted`): their signs place and
        spin no motor, so one cause is one finding."""

    @property
    def nb_motor(self) -> int | None:
        if self.preset is not None:
            return len(self.preset.motor_macros)
        if self.table is None or self.table.type_define is not None:
            return None
        number = self.table.nb_motor
        if number is None or not 1 <= number <= MAX_MOTORS or number != int(number):
            return None
        return int(number)

    @property
    def disputed_count(self) -> int | None:
        """The four arrays' common length where it is not NB_MOTOR: which of the two counts
        the file means is AL101's finding, so a count that matches the arrays' is not judged
        against NB_MOTOR again (a wrong NB_MOTOR is one finding, not also every servo, name
        and rotor it then miscounts)."""
        nb_motor, table = self.nb_motor, self.table
        if nb_motor is None or table is None or self.preset is not None:
            return None
        length = table.common_length
        return length if length != nb_motor else None

    @property
    def rows(self) -> int:
        """The motors the table has a row for: NB_MOTOR's, fewer where the arrays are
        shorter (AL101's); 0 without a count."""
        nb_motor = self.nb_motor or 0
        return min(nb_motor, self.disputed_count or nb_motor)

    def motor_references(self, table: MixingTable | None = None) -> list[Reference]:
        """The references to the motor commands of ``table`` (by default of :attr:`table`, the
        last MOTOR_MIXING_ table): ``supervision.commands`` for a legacy table."""
        array = "motor_mixing" if table is None else commands_array(table)
        return [r for r in self.references if r.array == array]

    def actuator_references(self) -> list[Reference]:
        return [r for r in self.references if r.array == "actuators_pprz"]

    def motor_index(self, reference: Reference, table: MixingTable | None = None) -> int | None:
        """The motor a ``commands[...]`` index selects, when it can be told: a number, a
        ``SERVO_<NAME>_IDX``/``_DRIVER_NO`` macro, a motor macro of ``table``'s preset (by
        default :attr:`table`'s), or a ``SERVO_<NAME>`` macro removed in Paparazzi #3206 (AL305
        reports it), as the servo's channel number it stood for (:func:`legacy_servo_index`):
        every rule and ``show`` read the wiring the file meant, which is also what AL305's fix
        writes."""
        text = reference.index.strip()
        preset = self.preset if table is None else _preset(table)
        if preset is not None and text in preset.motor_macros:
            return preset.motor_macros.index(text)
        number = self._number(text)
        if number is None:
            number = legacy_servo_index(self.airframe, text)
        return number

    def actuator_index(self, reference: Reference) -> int | None:
        return self._number(reference.index.strip())

    def _number(self, text: str) -> int | None:
        number = parse_int(text)
        if number is not None:
            return number
        macro = _servo_idx_re().match(text)
        if macro is None:
            return None
        name, kind = macro.groups()
        if kind == "IDX":
            return None if self.airframe.includes else self.servo_idx.get(name)
        servo = self.airframe.servo(name)
        return parse_int(servo.field("no")) if servo is not None else None

    def servos_of(self, array: str, index: int) -> list[str]:
        """The servos that motor ``index`` (``motor_mixing``) or INDI actuator ``index`` drives.

        The command laws are indexed once per array: asking for every motor of a table is
        linear in the laws, not their number times the motors'."""
        driven = self._driven.get(array)
        if driven is None:
            resolve = self.motor_index if array == "motor_mixing" else self.actuator_index
            lists: dict[int, list[str]] = {}
            for reference in self.references:
                if reference.array == array:
                    number = resolve(reference)
                    if number is not None:
                        lists.setdefault(number, []).extend(reference.servos)
            driven = self._driven[array] = {
                number: list(dict.fromkeys(servos)) for number, servos in lists.items()
            }
        return list(driven.get(index, ()))

    def resolved_motor_references(
        self, table: MixingTable | None = None
    ) -> list[tuple[int, Reference]]:
        """The references to ``table``'s motor commands (:meth:`motor_references`) whose index
        resolves (:meth:`motor_index`), each with its motor index, in the order of the command
        laws."""
        resolved = []
        for reference in self.motor_references(table):
            index = self.motor_index(reference, table)
            if index is not None:
                resolved.append((index, reference))
        return resolved

    def servos_by_motor(self, table: MixingTable | None = None) -> dict[int, list[str]]:
        """The servos each resolved motor index of ``table`` (by default :attr:`table`) drives,
        by index, in the order of the command laws (unresolved indices are left out): the one
        map of servos by motor that the rules and ``show`` share."""
        servos: dict[int, list[str]] = {}
        for index, reference in self.resolved_motor_references(table):
            driven = servos.setdefault(index, [])
            driven.extend(servo for servo in reference.servos if servo not in driven)
        return servos

    def slips(self) -> tuple[dict[int, list[str]], list[int]]:
        """Where the laws slipped, outside a :meth:`grouping`: the motor indices that drive
        several servos, with them, and the indices of the table's rows that drive none, when
        those shared indices account for them all (one law's index typed as another's leaves
        its own unused: each servo beyond the first of a shared index took one); else none."""
        if self.grouping() is not None:
            return {}, []
        by_motor = self.servos_by_motor()
        shared = {index: servos for index, servos in by_motor.items() if len(servos) >= 2}
        unused = [index for index in range(self.rows) if index not in by_motor]
        extra = sum(len(servos) - 1 for servos in shared.values())
        return shared, unused if shared and len(unused) <= extra else []

    def grouping(self) -> Grouping | None:
        """The servos grouped on shared motor indices, when that is a pattern: two indices or more
        each drive several servos, or one drives three or more. One index driving two servos
        is left to be reported as a slip."""
        nb_motor = self.nb_motor
        by_motor = self.servos_by_motor()
        groups = {
            index: tuple(servos)
            for index, servos in by_motor.items()
            if len(servos) >= 2 and (nb_motor is None or index < nb_motor)
        }
        if len(groups) < 2 and not any(len(servos) >= 3 for servos in groups.values()):
            return None
        surfaces = {
            servo: index
            for index, servos in by_motor.items()
            for servo in servos
            if is_surface(servo)
        }
        unused = tuple(i for i in range(nb_motor or 0) if i not in by_motor)
        return Grouping(groups, surfaces, unused)

    def not_a_mixer(self) -> str | None:
        """Why the laws that read motor_mixing.commands are not a mixer's, or None when they are:
        a motor index that drives several servos, or a control surface that reads one."""
        by_motor = self.servos_by_motor()
        repeated = [index for index, servos in by_motor.items() if len(servos) >= 2]
        surfaces = [s for servos in by_motor.values() for s in servos if is_surface(s)]
        reasons = []
        if repeated:
            listed = ", ".join(str(index) for index in repeated)
            one = len(repeated) == 1
            reasons.append(
                f"motor {'index' if one else 'indices'} {listed} {'drives' if one else 'drive'} several servos"
            )
        if surfaces:
            one = len(surfaces) == 1
            reasons.append(
                f"{'surface' if one else 'surfaces'} {', '.join(surfaces)} "
                f"{'reads' if one else 'read'} motor_mixing.commands"
            )
        return " and ".join(reasons) or None

    def motor_servo_positions(self) -> dict[str, Position]:
        """Positions of the motor servos that motor_mixing drives, named as a group
        (Namer.positions); control surfaces that read a command are not motors and are left out."""
        return self.namer.positions(
            s for r in self.motor_references() for s in r.servos if not is_surface(s)
        )

    def motor_signs(self, index: int) -> tuple[int, int, int] | None:
        """Signs of motor ``index``'s ROLL, PITCH and YAW coefficients (0 for zero or unknown)."""
        if self.preset is not None:
            rotors = self.preset.geometry.rotors
            if index >= len(rotors):
                return None
            rotor = rotors[index]
            yaw = -rotor.spin if self.table is not None and self.table.reverse else rotor.spin
            return -_snapped(rotor.y), _snapped(rotor.x), yaw
        if self.table is None or self.table.type_define is not None:
            return None
        if self.placement_doubted(index):
            return None
        doubted = self.doubted
        signs = []
        for column, name in enumerate(("ROLL_COEF", "PITCH_COEF", "YAW_COEF")):
            if (column, index) in doubted:
                signs.append(0)  # its spin rests on a probable typo: unknown
                continue
            array = self.table.arrays.get(name)
            entry = (
                array.entries[index] if array is not None and index < len(array.entries) else None
            )
            value = entry.value if entry is not None else None
            signs.append(sign(value) if value is not None and abs(value) >= 1 else 0)  # C truncates
        return signs[0], signs[1], signs[2]

    def placement_doubted(self, index: int) -> bool:
        """Whether where motor ``index`` is rests on a roll or pitch entry that is probably a
        typo (:attr:`doubted`): nothing places it until the entry is repaired."""
        return (0, index) in self.doubted or (1, index) in self.doubted

    def motor_position(self, index: int) -> Position | None:
        signs = self.motor_signs(index)
        return None if signs is None else from_signs(signs[0], signs[1])

    def motor_source(self, index: int) -> str:
        """What places motor ``index``, for messages."""
        if self.preset is not None:
            return f"{self.preset.name} ({self.preset.motor_macros[index]})"
        assert self.table is not None
        values = [_entry_text(self.table, name, index) for name in ("ROLL_COEF", "PITCH_COEF")]
        return f"the table (ROLL_COEF[{index}] = {values[0]}, PITCH_COEF[{index}] = {values[1]})"


def commands_array(table: MixingTable) -> str:
    """The array whose ``commands[i]`` the command laws read for ``table``'s motors:
    ``supervision`` for a legacy SUPERVISION_ table, else ``motor_mixing``."""
    return "supervision" if table.legacy else "motor_mixing"


def legacy_servo_index(airframe: Airframe, text: str) -> int | None:
    """What a ``SERVO_<NAME>`` index, removed in Paparazzi #3206 (AL305), stood for: the
    channel number ``no`` of servo NAME; None when ``text`` is no such macro or ``no`` is not
    a number. The one reading of the macro that the rules, ``show`` and the fixes share."""
    text = text.strip()
    if not text.startswith("SERVO_"):
        return None
    servo = airframe.servo(text[len("SERVO_") :])
    return parse_int(servo.field("no")) if servo is not None else None


def parse_int(text: str | None) -> int | None:
    """A non-negative decimal integer, or None."""
    match = _INT_RE.fullmatch(text.strip()) if text is not None else None
    return int(match.group(0)) if match else None


def _preset(table: MixingTable | None) -> Preset | None:
    if table is None or table.preset_name is None:
        return None
    from airlint.math.geometry import PRESETS  # noqa: PLC0415 (the mixing math, only for a table)

    return PRESETS[table.preset_name]


def _entry_text(table: MixingTable, name: str, index: int) -> str:
    array = table.arrays.get(name)
    return array.entries[index].text if array is not None and index < len(array.entries) else "?"


def _snapped(value: float) -> int:
    return 0 if abs(value) < 1e-9 else sign(value)


def run_calls(airframe: Airframe) -> list[Law]:
    """The ``<call fun="motor_mixing_run(...)"/>`` laws, in document order."""
    return [law for law in airframe.laws if law.kind == "call" and _RUN_RE.search(law.fun or "")]


def mixing_loaded(airframe: Airframe) -> bool:
    """``<module name="motor_mixing"/>``, or the old ``<subsystem>`` and ``<load>`` forms."""
    return any(
        module.name.strip().lower() in ("motor_mixing", "motor_mixing.xml")
        for module in airframe.modules
    )


def servo_label(name: str) -> str:
    """``surface AIL_LEFT`` for a control surface or tilt servo, else ``servo M1``."""
    return f"{'surface' if is_surface(name) else 'servo'} {name}"


def motor_label(wiring: Wiring, index: int) -> str:
    """``2 (MOTOR_BACK_RIGHT)`` with a preset, else ``2``."""
    if wiring.preset is not None and index < len(wiring.preset.motor_macros):
        return f"{index} ({wiring.preset.motor_macros[index]})"
    return str(index)
