"""The motor servos: which servos the motors are, whether their units fit the driver's, and
the edits that set their fields and their ``<servos driver>`` block."""

from __future__ import annotations

from airlint.findings import Edit
from airlint.fixers.supervision.legacy import MIXER_ERA
from airlint.fixers.supervision.state import (
    NUMBER_RE,
    UNREPORTED,
    Migration,
    law_value,
    literal_index,
    number_text,
    parse_number,
)
from airlint.model.airframe import Servo
from airlint.model.mixing import MixingTable
from airlint.source.edits import replace_value

DRIVER_UNITS = {"pwm_supervision": "µs", "pwm": "µs", "mkk": "0..255", "asctec_v2": "0..255"}

SERVO_DRIVERS = {"mkk": "Mkk", "asctec_v2": "Asctec_v2"}
"""The ``<servos driver>`` that v5 gives each I2C ESC driver (``Actuator<driver>Set``)."""


def motor_count(table: MixingTable) -> int | None:
    """How many motors the table drives: a whole NB_MOTOR (None when the coefficient rows
    have another length), else the rows' length (None without rows)."""
    columns = table.columns()
    if table.nb_motor is not None and table.nb_motor == int(table.nb_motor):
        count = int(table.nb_motor)
        return count if columns is None or len(columns[0]) == count else None
    return len(columns[0]) if columns else None


def motor_servos(migration: Migration, referenced: bool) -> tuple[list[Servo], str]:
    """The servos of motors 0..N-1, or [] and why they cannot be proven."""
    count = motor_count(migration.table)
    if count is None:
        return [], "the section gives no motor count"
    if not migration.airframe.servos:
        return [], "no <servos> declare the motors"
    if referenced:
        return _servos_from_laws(migration, count)
    by_channel: dict[int, list[Servo]] = {}
    for servo in migration.airframe.servos:
        number = (servo.field("no") or "").strip()
        if number.isascii() and number.isdigit():
            by_channel.setdefault(int(number), []).append(servo)
    servos = [by_channel.get(index, []) for index in range(count)]
    if any(len(found) != 1 for found in servos):
        return [], f"servos no 0-{count - 1} are not each declared exactly once"
    motors = [found[0] for found in servos]
    names = {servo.name for servo in motors}
    sets = [law for law in migration.airframe.laws if law.kind == "set"]
    if migration.driver.name == "pwm_supervision":  # its PWM loop overwrote channels 0..N-1
        migration.stubs = [
            law for law in sets if law.servo in names and NUMBER_RE.fullmatch(law_value(law))
        ]
    taken = {law.servo for law in sets if law not in migration.stubs}
    busy = [servo.name for servo in motors if servo.name in taken]
    if busy:
        migration.stubs = []
        return [], f"the command laws already set {', '.join(busy)}"
    return motors, ""


def _servos_from_laws(migration: Migration, count: int) -> tuple[list[Servo], str]:
    mapping: dict[int, Servo] = {}
    for law in migration.airframe.laws:
        index = law.motor_index() if law.kind == "set" else None
        if index is None:
            continue
        servo = migration.airframe.servo(law.servo or "")
        resolved = literal_index(index, migration.airframe)
        if servo is None or resolved is None or resolved in mapping:
            return [], "the command laws do not map each motor to one declared servo"
        mapping[resolved] = servo
    if sorted(mapping) != list(range(count)):
        return [], f"the command laws do not set motors 0-{count - 1} each once"
    return [mapping[index] for index in range(count)], ""


def unit_mismatch(migration: Migration, motors: list[Servo], values: dict[str, str]) -> str | None:
    """Why the limits cannot be copied into these servos, or None."""
    unit = DRIVER_UNITS[migration.driver.name]
    for name, value in values.items():
        number = parse_number(value)
        if number is not None and _unit_of(number) not in (unit, "both"):
            return (
                f"MIN/MAX/STOP_MOTOR not moved: {name} {value} is not in {unit}, the unit of "
                f"driver {migration.driver.name}"
            )
    for servo in motors:
        for field in ("min", "neutral", "max"):
            number = parse_number((servo.field(field) or "").strip())
            if number is not None and _unit_of(number) not in (unit, "both"):
                return (
                    f"MIN/MAX/STOP_MOTOR not moved: servo {servo.name} has {field} "
                    f"{number_text(number)}, not in {unit} like driver {migration.driver.name}'s "
                    "MIN/MAX_MOTOR; copying across units would set a wrong idle"
                )
    return None


def set_field(migration: Migration, servo: Servo, field: str, value: str) -> None:
    attribute = servo.element.attr(field)
    if attribute is None:
        anchor = servo.element.attributes[-1] if servo.element.attributes else None
        q = anchor.quote.decode("ascii") if anchor else '"'
        at = anchor.end if anchor else servo.element.name_end
        migration.edits.append(Edit(at, at, f" {field}={q}{value}{q}".encode("ascii")))
    elif attribute.value.strip() != value:
        migration.edits.append(replace_value(migration.document, attribute, value))


def check_stopped(migration: Migration, motors: list[Servo], idle: float | None) -> None:
    """Disarmed, supervision.c wrote 0 (pwm_supervision: PWM_OFF 1000 µs); motor_mixing
    writes STOP_MOTOR -9600, which the laws map to the servo's min: the min becomes the
    old value, so the motors stay stopped as before."""
    if migration.driver.era == MIXER_ERA:
        return
    stopped = 1000.0 if migration.driver.name == "pwm_supervision" else 0.0
    changed = []
    if idle is not None and idle < stopped:
        migration.undone.append(
            f"disarmed, the old driver sent {number_text(stopped)}, above the idle MIN_MOTOR "
            f"{number_text(idle)}: one servo min cannot give both {UNREPORTED}"
        )
        return
    for servo in motors:
        number = parse_number((servo.field("min") or "").strip())
        if number != stopped:
            set_field(migration, servo, "min", number_text(stopped))
            was = servo.field("min")
            changed.append(f"{servo.name} (was {was.strip()})" if was else servo.name)
    if changed:
        migration.done.append(
            f"min {number_text(stopped)} for {', '.join(changed)}: disarmed, the old driver sent "
            f"{number_text(stopped)} and motor_mixing's stop now sends the servo min"
        )


def set_driver(migration: Migration, motors: list[Servo]) -> None:
    """The I2C ESC drivers read only the servos of a ``<servos driver="...">`` block of their
    name; v5 gives a block without one the board's Default driver (PWM on the Lisa boards)."""
    want = SERVO_DRIVERS.get(migration.driver.name)
    if want is None:
        return
    blocks = {
        element.start: element
        for servo in motors
        for element in migration.airframe.servos_elements
        if element.start <= servo.element.start < element.outer_end
    }
    starts = {servo.element.start for servo in motors}
    block = next(iter(blocks.values())) if len(blocks) == 1 else None
    others = [c for c in block.children if c.name == "servo"] if block else []
    if block is None or {c.start for c in others} != starts:
        migration.undone.append(
            f"the motor servos share their <servos> block with other servos, or span several: "
            f'move {", ".join(s.name for s in motors)} into their own <servos driver="{want}"> '
            f"block {UNREPORTED}"
        )
        return
    current = block.attr("driver")
    if current is not None and current.value == want:
        return
    if current is not None:
        migration.edits.append(replace_value(migration.document, current, want))
    else:
        at = block.start + 1 + len(block.name)
        q = block.attributes[0].quote.decode("ascii") if block.attributes else '"'
        migration.edits.append(Edit(at, at, f" driver={q}{want}{q}".encode("ascii")))
    migration.done.append(
        f'motor servos under <servos driver="{want}"> ({migration.driver.name}: without it v5 sends '
        "them to the board's Default driver, PWM on the Lisa boards, and the ESCs get nothing)"
    )


def _unit_of(value: float) -> str | None:
    """Which driver units a limit can be in: µs (PWM), 0..255 (MKK, AscTec), or both."""
    pwm, byte = 500 <= value <= 2500, 0 <= value <= 255
    return "both" if pwm and byte else "µs" if pwm else "0..255" if byte else None
