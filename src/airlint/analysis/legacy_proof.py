"""What a legacy SUPERVISION_ build and its MOTOR_MIXING_ migration send to each motor, in the
integer arithmetic of the C they ran (docs/migration-review.md, "The proof").

The old path is ``supervision.c`` of its era behind the actuators driver that ran it:

- era ``2010`` (``firmwares/rotorcraft/actuators/supervision.c@13a3a357``, ``@fd607c39``, and
  ``booz_supervision.c``): ``out[i] = (coef . cmd + trim[i]) / SCALE``, shifted into and bounded
  to ``MIN_MOTOR..MAX_MOTOR``; 0 when disarmed. ``actuators_pwm_supervision.c@ef66af35`` first
  doubled roll, pitch and yaw and mapped the thrust ``T * ((MAX - MIN) / 200) + MIN``; it wrote
  ``PWM_OFF`` 1000 when disarmed.
- era ``2012`` (commands in +-9600 from 2012-03-22 to the rename of 2012-10-18):
  ``out[i] = MIN + (coef . cmd + trim[i]) / SCALE * (MAX - MIN) / MAX_PPRZ``, shifted and
  bounded the same way; ``STOP_MOTOR`` (0 unless defined) when disarmed;
  ``actuators_pwm_supervision.c@5705689b`` passes the commands unchanged.

Output i then reaches MKK bus address ``ACTUATORS_MKK_ADDR[i]``, PWM channel i, or for AscTec v2
the FRONT/BACK/LEFT/RIGHT slot X, which got ``out[SERVO_X]``.

The new path is ``motor_mixing.c@cdbdf91b`` (0..9600, ``STOP_MOTOR`` -9600 when disarmed), the
servo law gen_airframe writes for ``<set servo value>`` (``NEUTRAL + v * TRAVEL_UP/DOWN`` with the
travel as its 16-bit continued fraction, then ``Clip(MIN, MAX)``), and the driver of the servo's
``<servos driver>`` block: ``Mkk`` sends servo ``no`` n to address n, ``Asctec_v2`` sends servo X
to slot X, and a block without a driver goes to the board's Default driver, PWM channel n on the
Lisa boards.
"""

from __future__ import annotations

import functools
import math
import random
import re
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
import numpy.typing as npt

from airlint.math.mixmath import Table
from airlint.model.airframe import MIXING_PREFIX, Airframe, Section
from airlint.model.mixing import MixingTable, mixing_tables

MAX_PPRZ = 9600
PWM_OFF = 1000
ASCTEC_SLOTS = ("FRONT", "BACK", "LEFT", "RIGHT")
TOLERANCE = 3
"""Driver units two paths may differ by: each truncates in its own places. The old one divides
by SCALE in driver units, once for the motor and once for the lowest motor that sets the shift
(up to 2 units, opposite ways); the new one truncates the product by the travel (1 more)."""

Destination = tuple[str, str]
"""(driver, channel): ("mkk", "0") is MKK address ACTUATORS_MKK_ADDR[0], ("pwm", "3") is PWM
channel 3, ("asctec_v2", "FRONT") is the AscTec v2 FRONT slot."""
Command = tuple[int, int, int, int]
"""thrust, roll, pitch, yaw."""
Ints = npt.NDArray[np.int64]
"""Integers per command (rows) and motor or destination (columns); commands are rows of
thrust, roll, pitch, yaw. Every path is computed for all commands at once."""


def cdiv(a: int, b: int) -> int:
    """C integer division: the quotient truncated toward zero."""
    quotient = abs(a) // abs(b)
    return quotient if (a >= 0) == (b > 0) else -quotient


def cdivs(a: Ints, b: Ints | int) -> Ints:
    """:func:`cdiv` elementwise."""
    quotient = np.abs(a) // np.abs(b)
    return np.where((a >= 0) == (np.asarray(b) > 0), quotient, -quotient)


def _shift_and_bound(values: Ints, low: int, high: int) -> Ints:
    """supervision.c / motor_mixing.c: offset by the pre-offset extremes, then Bound."""
    smallest = values.min(axis=1, keepdims=True)
    largest = values.max(axis=1, keepdims=True)
    values = values + np.where(smallest < low, low - smallest, 0)
    values = values - np.where(largest > high, largest - high, 0)
    bounded: Ints = np.clip(values, low, high)
    return bounded


@dataclass(frozen=True)
class Legacy:
    """A SUPERVISION_ section as its driver ran it; ``slots`` is SERVO_X per AscTec v2 slot."""

    driver: str  # mkk | asctec_v2 | pwm_supervision
    table: Table
    trims: tuple[int, int, int]
    low: int
    high: int
    stop: int | None
    slots: tuple[tuple[str, int], ...]  # (slot, SERVO_<slot>) for AscTec v2

    def supervision(self, era: str, commands: Ints, armed: bool) -> Ints:
        """Each motor's value per command, as supervision.c of ``era`` computed it."""
        shape = (len(commands), len(self.table.thrust))
        if not armed:
            return np.full(shape, 0 if era == "2010" or self.stop is None else self.stop)
        if self.driver == "pwm_supervision" and era == "2010":
            step = cdiv(self.high - self.low, 200)
            commands = commands * np.array([step, 2, 2, 2]) + np.array([self.low, 0, 0, 0])
        sums = self.table.mix(commands, self.trims)
        values = cdivs(sums, self.table.scale)
        if era != "2010":
            values = self.low + cdivs(values * (self.high - self.low), MAX_PPRZ)
        return _shift_and_bound(values, self.low, self.high)

    def outputs(self, era: str, commands: Ints, armed: bool) -> dict[Destination, Ints]:
        """What each destination receives, per command."""
        values = self.supervision(era, commands, armed)
        if self.driver == "pwm_supervision":
            if not armed and era == "2010":
                values = np.full_like(values, PWM_OFF)
            return {("pwm", str(i)): values[:, i] for i in range(values.shape[1])}
        if self.driver == "asctec_v2":
            return {("asctec_v2", slot): values[:, number] for slot, number in self.slots}
        return {("mkk", str(i)): values[:, i] for i in range(values.shape[1])}


@functools.cache
def travel_fraction(value: float, bits: int = 16) -> tuple[int, int]:
    """gen_airframe's ``define_integer``: the continued fraction of ``value`` whose terms stay
    within ``2**bits``, as (NUM, DEN) with the sign on DEN. An integral value is (value, 1)."""
    limit = 1 << bits
    sign, value = (1, value) if value >= 0 else (-1, -value)
    whole = math.trunc(value)
    if value == whole:
        return whole, sign
    term, x = whole, value
    num, den = (1, whole), (0, 1)
    while True:
        rest = x - term
        if rest == 0:
            return num[1], sign * den[1]
        x = 1.0 / rest
        term = math.trunc(x)
        num3, den3 = term * num[1] + num[0], term * den[1] + den[0]
        if num3 > limit or den3 > limit:
            return num[1], sign * den[1]
        if num3 / den3 == value:
            return num3, sign * den3
        num, den = (num[1], num3), (den[1], den3)


@dataclass(frozen=True)
class Output:
    """One ``<set servo value="motor_mixing.commands[motor]">`` and the servo it sets."""

    servo: str
    motor: int
    destination: Destination
    neutral: int
    low: int
    high: int

    def scaled(self, commands: Ints) -> Ints:
        """The servo's value for each motor_mixing command (gen_airframe's servo law)."""
        up = travel_fraction((self.high - self.neutral) / MAX_PPRZ)
        down = travel_fraction((self.neutral - self.low) / MAX_PPRZ)
        value = commands * np.where(commands > 0, up[0], down[0])
        value = cdivs(value, np.where(value > 0, up[1], down[1]))
        low, high = min(self.low, self.high), max(self.low, self.high)
        scaled: Ints = np.clip(self.neutral + value, low, high)
        return scaled


def destination_of(driver: str | None, servo: str, number: int) -> Destination:
    """Where gen_airframe's ``Actuator<driver>Set(SERVO_<servo>, v)`` sends the value."""
    name = (driver or "Default").lower()
    if name == "asctec_v2":
        return "asctec_v2", servo
    if name in ("default", "pwm"):
        return "pwm", str(number)
    return name, str(number)


@dataclass(frozen=True)
class Target:
    """The migrated MOTOR_MIXING_ section and the servos its laws set."""

    table: Table
    trims: tuple[int, int, int]
    stop: int
    outputs: tuple[Output, ...]

    def motor_mixing(self, commands: Ints, armed: bool) -> Ints:
        """motor_mixing.commands per command."""
        if not armed:
            return np.full((len(commands), len(self.table.thrust)), self.stop)
        values = cdivs(self.table.mix(commands, self.trims), self.table.scale)
        return _shift_and_bound(values, 0, MAX_PPRZ)

    def sent(self, commands: Ints, armed: bool) -> dict[Destination, Ints]:
        """What each destination receives, per command (a later law for the same destination
        wins, as the later assignment in the generated code does)."""
        values = self.motor_mixing(commands, armed)
        return {
            out.destination: out.scaled(values[:, out.motor])
            for out in self.outputs
            if 0 <= out.motor < values.shape[1]
        }


@dataclass(frozen=True)
class Conversion:
    """The commands the migrated build needs for the old ones: each axis times its factor,
    the thrust less ``offset`` first (driver units, the old MIN_MOTOR the mixer now adds)."""

    roll: float
    pitch: float
    yaw: float
    thrust: float
    offset: float

    def __call__(self, commands: Ints) -> Ints:
        """The commands, converted (rounded half to even, as Python's ``round``)."""
        shifted = commands - np.array([self.offset, 0, 0, 0])
        factors = np.array([self.thrust, self.roll, self.pitch, self.yaw])
        converted: Ints = np.round(shifted * factors).astype(np.int64)
        return converted


def conversion(legacy: Legacy, era: str) -> Conversion:
    """The per-axis factors a migration must give for this era (mixing-math section 5)."""
    if era == "2012":
        return Conversion(1, 1, 1, 1, 0)
    span = legacy.high - legacy.low
    thrusts = set(legacy.table.thrust)
    common = (
        thrusts.pop() if len(thrusts) == 1 else sum(legacy.table.thrust) / len(legacy.table.thrust)
    )
    if legacy.driver == "pwm_supervision":
        attitude = 2 * MAX_PPRZ / span
        step = cdiv(span, 200)
        # the wrapper's + MIN went through thrust_coef / SCALE; motor_mixing adds MIN itself
        offset = legacy.low * (legacy.table.scale / common - 1) / step if common else 0
        return Conversion(attitude, attitude, attitude, MAX_PPRZ * step / span, offset)
    factor = MAX_PPRZ / span
    offset = legacy.low * legacy.table.scale / common if common else 0
    return Conversion(factor, factor, factor, factor, offset)


@dataclass(frozen=True)
class Mismatch:
    """A command on which the legacy and migrated builds drive a motor apart."""

    era: str
    armed: bool
    command: Command
    destination: Destination
    old: int | None
    new: int | None

    @property
    def size(self) -> float:
        if self.old is None or self.new is None:
            return math.inf
        return abs(self.old - self.new)

    def text(self) -> str:
        where = describe(self.destination)
        state = "armed" if self.armed else "disarmed"
        thrust, roll, pitch, yaw = self.command
        old = "nothing" if self.old is None else str(self.old)
        new = "nothing" if self.new is None else str(self.new)
        return (
            f"{where}: the legacy build sent {old}, the migrated one sends {new} ({state}, "
            f"{self.era} era, thrust {thrust} roll {roll} pitch {pitch} yaw {yaw})"
        )


def describe(destination: Destination) -> str:
    driver, channel = destination
    if driver == "mkk":
        return f"MKK address ACTUATORS_MKK_ADDR[{channel}]"
    if driver == "pwm":
        return f"PWM channel {channel}"
    if driver == "asctec_v2":
        return f"AscTec v2 slot {channel}"
    return f"{driver} output {channel}"


@functools.cache
def commands(era: str, count: int, seed: int) -> Ints:
    """Seeded commands over the era's range, with the corners (the same for every file: made
    once per process, and read-only)."""
    thrust, attitude = (255, 255) if era == "2010" else (MAX_PPRZ, MAX_PPRZ)
    rng = random.Random(seed)
    corners: list[Command] = [
        (0, 0, 0, 0),
        (thrust, 0, 0, 0),
        (thrust // 2, attitude, -attitude, attitude),
    ]
    drawn = [
        (
            rng.randint(0, thrust),
            rng.randint(-attitude, attitude),
            rng.randint(-attitude, attitude),
            rng.randint(-attitude, attitude),
        )
        for _ in range(count)
    ]
    table = np.array(corners + drawn, dtype=np.int64)
    table.setflags(write=False)
    return table


@functools.lru_cache(maxsize=256)
def prove(
    legacy: Legacy,
    target: Target,
    era: str,
    convert: Callable[[Ints], Ints] | None = None,
    count: int = 2000,
    seed: int = 26,
) -> Mismatch | None:
    """The worst disagreement beyond TOLERANCE of value or destination, or None: the first one
    of the largest size, commands taken armed then (the first eight) disarmed, destinations in
    order."""
    convert = convert or conversion(legacy, era)
    samples = commands(era, count, seed)
    differences = []
    for armed, rows in ((True, samples), (False, samples[:8])):
        old, new = legacy.outputs(era, rows, armed), target.sent(convert(rows), armed)
        places = sorted(old.keys() | new.keys())
        if old.keys() != new.keys():  # a destination only one path reaches: from the first
            place = next(place for place in places if (place in old) != (place in new))
            sent = [old.get(place), new.get(place)]
            values = [None if column is None else int(column[0]) for column in sent]
            return Mismatch(era, armed, _command(rows[0]), place, values[0], values[1])
        differences.append(
            (armed, rows, places, np.abs(np.stack([old[p] - new[p] for p in places], axis=1)))
        )
    worst = max(int(difference.max()) for *_, difference in differences)
    if worst <= TOLERANCE:
        return None
    for armed, rows, places, difference in differences:
        if difference.max() == worst:
            row, column = divmod(int(difference.argmax()), difference.shape[1])
            place = places[column]
            old_value = int(legacy.outputs(era, rows[row : row + 1], armed)[place][0])
            new_value = int(target.sent(convert(rows[row : row + 1]), armed)[place][0])
            return Mismatch(era, armed, _command(rows[row]), place, old_value, new_value)
    return None


def _command(row: Ints) -> Command:
    return int(row[0]), int(row[1]), int(row[2]), int(row[3])


# --- the two paths, read from the airframe model ---------------------------------------------------

_COMMAND_RE = re.compile(r"\s*motor_mixing\s*\.\s*commands\s*\[\s*(\d+)\s*\]\s*")


def _integer(text: str | None) -> int | None:
    try:
        return int((text or "").strip(), 0)
    except ValueError:
        return None


def _table(table: MixingTable) -> Table | str:
    columns = table.columns()
    scale = table.usable_scale
    if columns is None or scale is None:
        return "the table does not evaluate to integer arrays and SCALE"
    roll, pitch, yaw, thrust = (tuple(column) for column in columns)
    return Table(roll, pitch, yaw, thrust, scale)


def _numbers(section: Section, names: Sequence[str], default: int | None) -> list[int] | str:
    found = []
    for name in names:
        value = section.number(name)
        if value is None and default is not None and section.lookup(name) is None:
            value = default
        if value is None or value != int(value):
            return f"{section.prefix}{name} is not an integer"
        found.append(int(value))
    return found


def legacy_path(airframe: Airframe, table: MixingTable, driver: str) -> Legacy | str:
    """The old path of a SUPERVISION_ section, or why it cannot be read."""
    if driver not in ("mkk", "asctec_v2", "pwm_supervision"):
        return f"driver {driver} is not modelled"
    values = _table(table)
    if isinstance(values, str):
        return values
    section = table.section
    limits = _numbers(section, ("MIN_MOTOR", "MAX_MOTOR"), None)
    trims = _numbers(section, ("TRIM_A", "TRIM_E", "TRIM_R"), 0)
    if isinstance(limits, str) or isinstance(trims, str):
        return limits if isinstance(limits, str) else str(trims)
    stop = None
    if section.lookup("STOP_MOTOR") is not None:
        found = _numbers(section, ("STOP_MOTOR",), None)
        if isinstance(found, str):
            return found
        stop = found[0]
    slots: dict[str, int] = {}
    if driver == "asctec_v2":
        for slot in ASCTEC_SLOTS:
            servo = airframe.servo(slot)
            number = _integer(servo.field("no")) if servo else None
            if number is None or not 0 <= number < len(values.thrust):
                return (
                    f"SERVO_{slot} is not a motor output, so the AscTec v2 slot {slot} is unknown"
                )
            slots[slot] = number
    if limits[1] <= limits[0]:
        return "MAX_MOTOR is not above MIN_MOTOR"
    trim = (trims[0], trims[1], trims[2])
    return Legacy(driver, values, trim, limits[0], limits[1], stop, tuple(slots.items()))


def target_path(airframe: Airframe) -> Target | str:
    """The new path of a migrated airframe, or why it cannot be read."""
    tables = [t for t in mixing_tables(airframe) if t.section.prefix == MIXING_PREFIX]
    if len(tables) != 1 or tables[0].overridden:
        return "the migrated airframe has no single explicit MOTOR_MIXING_ table"
    values = _table(tables[0])
    if isinstance(values, str):
        return values
    section = tables[0].section
    trims = _numbers(section, ("TRIM_ROLL", "TRIM_PITCH", "TRIM_YAW"), 0)
    stop = _numbers(section, ("STOP_MOTOR",), -MAX_PPRZ)
    if isinstance(trims, str) or isinstance(stop, str):
        return trims if isinstance(trims, str) else str(stop)
    outputs: dict[str, Output] = {}
    for law in airframe.laws:
        match = _COMMAND_RE.fullmatch(law.value or "") if law.kind == "set" else None
        if match is None:
            continue
        servo = airframe.servo(law.servo or "")
        if servo is None:
            return f"the law for {law.servo} sets no declared servo"
        fields = [_integer(servo.field(name)) for name in ("no", "neutral", "min", "max")]
        if None in fields:
            return f"servo {servo.name} has no integer no, neutral, min and max"
        number, neutral, low, high = (int(f or 0) for f in fields)
        place = destination_of(servo.driver, servo.name, number)
        outputs[servo.name] = Output(servo.name, int(match.group(1)), place, neutral, low, high)
    return Target(values, (trims[0], trims[1], trims[2]), stop[0], tuple(outputs.values()))
