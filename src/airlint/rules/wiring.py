"""Command-law and servo rules (AL3xx): do the ``<set>`` lines drive the motors the table means?

The command laws are the only link between a mixing index and a physical motor: ``<set
servo="S" value="motor_mixing.commands[i]"/>`` sends motor i's command to servo S. Three things
give index i a place on the frame: the preset's ``MOTOR_<POS>`` macro, the coefficient signs
(left ⇒ ROLL_COEF > 0, front ⇒ PITCH_COEF > 0), and, heuristically, the name of the servo it
drives (see :mod:`airlint.positions`; with a declared geometry, only the geometry's rotor names).

:class:`Wiring` is that link, shared with the INDI and simulator rules.
"""

from __future__ import annotations

import re
from collections.abc import Iterator
from typing import TYPE_CHECKING

from airlint.findings import Edit, Fix, Severity
from airlint.model.airframe import Airframe, Law, Reference, law_references, servo_indices
from airlint.model.coefs import evaluate
from airlint.model.mixing import RUN_CALL, MixingTable, mixing_tables
from airlint.model.positions import Namer, Position, from_signs, name_position, sign
from airlint.rules.base import Rule
from airlint.source.edits import line_ending, line_indent, remove_element

if TYPE_CHECKING:
    from airlint.math.geometry import Preset
    from airlint.math.layout import Geometry
    from airlint.rules.base import Context
    from airlint.source.scanner import Element

MOTOR_MACRO_RE = re.compile(rb"\bMOTOR_(?!MIXING_)[A-Z0-9_]+\b")
SERVO_MACRO_RE = re.compile(rb"\bSERVO_([A-Za-z0-9_]+)\b")
_INT_RE = re.compile(r"[0-9]+")
_RUN_RE = re.compile(r"\bmotor_mixing_run\s*\(")
_SERVO_IDX_RE = re.compile(r"SERVO_(\w+?)_(IDX|DRIVER_NO)\Z")
MAX_MOTORS = 64
"""Larger NB_MOTOR values are taken as unknown rather than checked index by index."""


class MixingNotRun(Rule):
    """Sets read ``motor_mixing.commands`` without one ``motor_mixing_run`` call before them.

    What it does: in ``<command_laws>``, reports sets that read ``motor_mixing.commands[...]`` when
    no ``<call fun="motor_mixing_run(...)"/>`` exists, a call that comes after the first such
    set, a second call, and command laws that use motor_mixing while the module is not loaded
    (``<module name="motor_mixing"/>``, or the old ``<subsystem>`` and ``<load>`` forms). When the
    airframe has ``<include>``s the module may be loaded by an included file, so the not-loaded
    case is then not reported.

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

    Fix safety: unsafe: a missing call is inserted before the first set (its ``motors_on``
    argument depends on the Paparazzi version); a late call is moved before the first set; a
    repeated identical call is removed.
    """

    code = "AL301"
    name = "mixing-not-run"
    severity = Severity.ERROR


class MotorIndexInvalid(Rule):
    """A ``motor_mixing.commands`` index is ≥ NB_MOTOR, or one motor index drives two servos.

    What it does: resolves each index (a number, the preset's ``MOTOR_<POS>`` macro,
    ``SERVO_<name>_IDX`` or ``SERVO_<name>_DRIVER_NO``) and compares it with NB_MOTOR (the
    preset's motor count with a TYPE). It also reports an index that drives more than one servo.
    Indices that drive no servo are AL308.

    Why it matters: ``commands[NB_MOTOR]`` reads past the array; a motor index sent to two ESCs
    means some other motor gets no command.

    Failing example::

        <define name="TYPE" value="QUAD_X"/>
        <set servo="FL" value="motor_mixing.commands[4]"/>

    Passing example::

        <set servo="FL" value="motor_mixing.commands[MOTOR_FRONT_LEFT]"/>

    Fix safety: no automatic fix.
    """

    code = "AL302"
    name = "motor-index-invalid"
    severity = Severity.ERROR


class MotorMacroUndefined(Rule):
    """A ``MOTOR_<POS>`` index macro that the selected TYPE does not define, or used without a TYPE.

    What it does: the presets define ``MOTOR_FRONT_LEFT`` etc. only for their own positions
    (QUAD_X has FRONT_LEFT, FRONT_RIGHT, BACK_RIGHT, BACK_LEFT); explicit tables define none.
    It reports each macro in a ``motor_mixing.commands[...]`` index that is not defined. (With a
    TYPE that is not a preset, AL104 reports the cause instead.)

    Why it matters: the build fails with ``'MOTOR_FRONT' undeclared``.

    Failing example::

        <define name="TYPE" value="QUAD_X"/>
        <set servo="FRONT" value="motor_mixing.commands[MOTOR_FRONT]"/>

    Passing example::

        <define name="TYPE" value="QUAD_PLUS"/>
        <set servo="FRONT" value="motor_mixing.commands[MOTOR_FRONT]"/>

    Fix safety: without a TYPE, when the macro names a position that exactly one motor of the
    explicit table has, it is replaced by that index (unsafe: the table's signs, not a preset,
    give the position). Otherwise no automatic fix.
    """

    code = "AL303"
    name = "motor-macro-undefined"
    severity = Severity.ERROR


class ServoNameContradictsTable(Rule):
    """A motor servo's name places it where its motor's roll or pitch coefficient says it is not.

    What it does: for each ``<set servo="S" value="motor_mixing.commands[i]"/>`` it reads the
    position from S's name (``FRONT_LEFT``, ``FL``, ``NW``, ``TOP_LEFT``, … see
    :mod:`airlint.positions`) and compares it with the signs of motor i's coefficients (the
    preset's table with a TYPE): a left motor has ROLL_COEF > 0, a right one < 0, a front motor
    PITCH_COEF > 0, a back one < 0. Zero coefficients contradict nothing, and neither do names
    without a position.

    Names are a convention, not a law: tail-sitters and rotated frames name motors in another
    frame. Declare the layout instead of silencing the rule: with ``--geometry`` or a sidecar
    ``<stem>.geometry.toml``, a servo's position comes from the rotor of that ``name``
    (case-insensitive) and servos the geometry does not name are not judged by their names.

    Why it matters: a servo plugged into the wrong mixing index flips the vehicle on take-off.

    Failing example (QUAD_X: motor 1 is front-right)::

        <set servo="FRONT_LEFT" value="motor_mixing.commands[1]"/>

    Passing example::

        <set servo="FRONT_LEFT" value="motor_mixing.commands[MOTOR_FRONT_LEFT]"/>

    Fix safety: no automatic fix: either the name or the wiring is wrong.
    """

    code = "AL304"
    name = "servo-name-contradicts-table"
    severity = Severity.WARNING


class RemovedServoMacro(Rule):
    """``SERVO_<name>`` in a command law: the macro was removed in 2023-12 and no longer compiles.

    What it does: reports ``SERVO_X`` where X is a declared servo, e.g.
    ``motor_mixing.commands[SERVO_FRONT]``. Since Paparazzi #3206 the generator emits only
    ``SERVO_X_DRIVER_NO``, ``SERVO_X_IDX`` and the range macros.

    Why it matters: the build fails. ``SERVO_X`` was the servo's channel number ``no``; airframes
    converted from SUPERVISION_ used it because the table was then in channel order.

    Failing example::

        <servo name="FRONT" no="0" min="0" neutral="20" max="255"/>
        <set servo="FRONT" value="motor_mixing.commands[SERVO_FRONT]"/>

    Passing example::

        <set servo="FRONT" value="motor_mixing.commands[0]"/>

    Fix safety: the macro is replaced by the servo's ``no``, which keeps the old meaning. The fix
    is safe for a motor index when NB_MOTOR is known and the resulting index is below it and
    drives no other servo; otherwise it is unsafe.
    """

    code = "AL305"
    name = "removed-servo-macro"
    severity = Severity.ERROR


class ServoRangeOrder(Rule):
    """A motor servo whose min, neutral and max are not ordered stopped ≤ idle < full.

    What it does: for servos that a set drives with ``motor_mixing.commands`` or with an INDI
    thrust actuator (``actuators_pprz[j]`` where ACT_IS_SERVO[j] is not set), it checks
    min ≤ neutral < max, or the fully reversed min ≥ neutral > max.

    Why it matters: motor_mixing maps disarmed to min, zero thrust to neutral and full thrust to
    max. With neutral = max the motor never gets more than idle; with neutral outside min…max
    the idle command is beyond the stop value.

    Failing example::

        <servo name="FRONT" no="0" min="1000" neutral="1900" max="1100"/>

    Passing example::

        <servo name="FRONT" no="0" min="1000" neutral="1100" max="1900"/>

    Fix safety: no automatic fix.
    """

    code = "AL306"
    name = "servo-range-order"
    severity = Severity.WARNING


class UndeclaredServo(Rule):
    """A ``<set servo="X">`` names no declared servo, or ``<command_laws>`` precedes ``<servos>``.

    What it does: compares each set's servo with the ``<servo>`` names (case-sensitive, as the
    generated C is), and checks that the first ``<servos>`` block precedes ``<command_laws>``.
    When the airframe has ``<include>``s, a servo may be declared in an included file, so
    unknown names are then not reported.

    Why it matters: the generator does not check the name; the C build then fails on undefined
    ``SERVO_X_*`` macros. Laws before the servos produce ``ACTUATORS_NB 0`` and no ``Set_*``
    macros.

    Failing example::

        <servos><servo name="FRONT" no="0" min="0" neutral="20" max="255"/></servos>
        <command_laws><set servo="FONT" value="motor_mixing.commands[0]"/></command_laws>

    Passing example::

        <command_laws><set servo="FRONT" value="motor_mixing.commands[0]"/></command_laws>

    Fix safety: no automatic fix.
    """

    code = "AL307"
    name = "undeclared-servo"
    severity = Severity.ERROR


class MotorIndexUnused(Rule):
    """A motor index 0…NB_MOTOR-1 drives no servo.

    What it does: when every ``motor_mixing.commands`` index of the command laws can be
    resolved, it lists the indices below NB_MOTOR that none of them uses.

    Why it matters: the mixer computes a command for that motor, but no ESC receives it; often a
    typo that sends another index twice (AL302).

    Failing example (QUAD_X has 4 motors; MOTOR_BACK_LEFT = 3 drives nothing)::

        <define name="TYPE" value="QUAD_X"/>
        <set servo="FL" value="motor_mixing.commands[0]"/>
        <set servo="FR" value="motor_mixing.commands[1]"/>
        <set servo="BR" value="motor_mixing.commands[2]"/>
        <set servo="BL" value="motor_mixing.commands[2]"/>

    Passing example::

        <set servo="BL" value="motor_mixing.commands[3]"/>

    The rule is a separate code from AL302 so that its default severity can be a warning.

    Fix safety: no automatic fix.
    """

    code = "AL308"
    name = "motor-index-unused"
    severity = Severity.WARNING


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

    def motor_references(self) -> list[Reference]:
        return [r for r in self.references if r.array == "motor_mixing"]

    def actuator_references(self) -> list[Reference]:
        return [r for r in self.references if r.array == "actuators_pprz"]

    def motor_index(self, reference: Reference) -> int | None:
        """The motor a ``motor_mixing.commands[...]`` index selects, when it can be told."""
        text = reference.index.strip()
        if self.preset is not None and text in self.preset.motor_macros:
            return self.preset.motor_macros.index(text)
        return self._number(text)

    def actuator_index(self, reference: Reference) -> int | None:
        return self._number(reference.index.strip())

    def _number(self, text: str) -> int | None:
        number = parse_int(text)
        if number is not None:
            return number
        macro = _SERVO_IDX_RE.match(text)
        if macro is None:
            return None
        name, kind = macro.groups()
        if kind == "IDX":
            return None if self.airframe.includes else self.servo_idx.get(name)
        servo = self.airframe.servo(name)
        return parse_int(servo.field("no")) if servo is not None else None

    def servos_of(self, array: str, index: int) -> list[str]:
        """The servos that motor ``index`` (``motor_mixing``) or INDI actuator ``index`` drives."""
        resolve = self.motor_index if array == "motor_mixing" else self.actuator_index
        servos = [
            servo
            for reference in self.references
            if reference.array == array and resolve(reference) == index
            for servo in reference.servos
        ]
        return list(dict.fromkeys(servos))

    def motor_servo_positions(self) -> dict[str, Position]:
        """Positions of the servos that motor_mixing drives, named as a group (Namer.positions)."""
        return self.namer.positions(s for r in self.motor_references() for s in r.servos)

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
        signs = []
        for name in ("ROLL_COEF", "PITCH_COEF", "YAW_COEF"):
            array = self.table.arrays.get(name)
            entry = (
                array.entries[index] if array is not None and index < len(array.entries) else None
            )
            value = entry.value if entry is not None else None
            signs.append(sign(value) if value is not None and abs(value) >= 1 else 0)  # C truncates
        return signs[0], signs[1], signs[2]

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


def parse_int(text: str | None) -> int | None:
    """A non-negative decimal integer, or None."""
    match = _INT_RE.fullmatch(text.strip()) if text is not None else None
    return int(match.group(0)) if match else None


def _preset(table: MixingTable | None) -> Preset | None:
    if table is None or table.preset_name is None:
        return None
    from airlint.math.geometry import PRESETS

    return PRESETS[table.preset_name]


def _entry_text(table: MixingTable, name: str, index: int) -> str:
    array = table.arrays.get(name)
    return array.entries[index].text if array is not None and index < len(array.entries) else "?"


def _snapped(value: float) -> int:
    return 0 if abs(value) < 1e-9 else sign(value)


def check(context: Context) -> None:
    airframe = context.airframe
    wiring = Wiring(airframe, context.geometry)
    _check_run(context, wiring)
    _check_indices(context, wiring)
    _check_macros(context, wiring)
    _check_names(context, wiring)
    _check_removed_macros(context, wiring)
    _check_ranges(context, wiring)
    _check_servos(context)


def _line(context: Context, offset: int) -> int:
    return context.document.position(offset)[0]


def run_calls(airframe: Airframe) -> list[Law]:
    return [law for law in airframe.laws if law.kind == "call" and _RUN_RE.search(law.fun or "")]


def _mixing_loaded(airframe: Airframe) -> bool:
    """``<module name="motor_mixing"/>``, or the old ``<subsystem>`` and ``<load>`` forms."""
    return any(
        module.name.strip().lower() in ("motor_mixing", "motor_mixing.xml")
        for module in airframe.modules
    )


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
        call = f'<call fun="{RUN_CALL}"/>'.encode("ascii")
        context.report(
            MixingNotRun,
            first.start,
            first.end,
            "motor_mixing.commands is read but motor_mixing_run(...) is never called: the motors "
            f'get 0 (idle, even disarmed); add <call fun="{RUN_CALL}"/> before the sets',
            Fix(
                "unsafe",
                "call motor_mixing_run before the first set",
                (_insert_before(context, first.start, call),),
            ),
        )
    if first is not None and calls and calls[0].element.start > first.start:
        call_element = calls[0].element
        moved = context.document.data[call_element.start : call_element.outer_end]
        context.report(
            MixingNotRun,
            call_element.start,
            call_element.end,
            f"motor_mixing_run is called after the first set that reads its commands (line "
            f"{_line(context, first.start)}): those sets use the previous cycle's commands; "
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
            f"{_line(context, calls[0].element.start)}): the mixer should run once per cycle",
            removal if same else None,
        )
    user = first if first is not None else (calls[0].element if calls else None)
    if user is not None:
        _check_loaded(context, user)


def _check_loaded(context: Context, user: Element) -> None:
    """The module must be loaded, unless an included file may load it."""
    airframe = context.airframe
    if _mixing_loaded(airframe) or airframe.includes:
        return
    context.report(
        MixingNotRun,
        user.start,
        user.end,
        "the command laws use motor_mixing but the module is not loaded: add "
        '<module name="motor_mixing"/> to the firmware',
    )


def _check_indices(context: Context, wiring: Wiring) -> None:
    nb_motor = wiring.nb_motor
    drivers: dict[int, list[str]] = {}
    resolved = True
    for reference in wiring.motor_references():
        index = wiring.motor_index(reference)
        if index is None:
            resolved = False
            continue
        if nb_motor is not None and index >= nb_motor:
            context.report(
                MotorIndexInvalid,
                reference.start,
                reference.end,
                f"motor_mixing.commands[{reference.index}] is index {index}, beyond NB_MOTOR "
                f"{nb_motor} (valid: 0 to {nb_motor - 1})",
            )
            continue
        servos = drivers.setdefault(index, [])
        for servo in reference.servos:
            if servos and servo not in servos:
                context.report(
                    MotorIndexInvalid,
                    reference.start,
                    reference.end,
                    f"motor index {index} drives servo {servo} and also servo {servos[0]}: each "
                    "motor should drive exactly one servo",
                )
            if servo not in servos:
                servos.append(servo)
    if nb_motor is None or not drivers or not resolved or not context.airframe.laws_elements:
        return
    unused = [index for index in range(nb_motor) if index not in drivers]
    if unused:
        listed = ", ".join(motor_label(wiring, index) for index in unused)
        element = context.airframe.laws_elements[0]
        one = len(unused) == 1
        context.report(
            MotorIndexUnused,
            element.start,
            element.end,
            f"motor {'index' if one else 'indices'} {listed} of NB_MOTOR {nb_motor} "
            f"{'drives' if one else 'drive'} no servo: the mixer's command for "
            f"{'it' if one else 'them'} goes nowhere",
        )


def motor_label(wiring: Wiring, index: int) -> str:
    """``2 (MOTOR_BACK_RIGHT)`` with a preset, else ``2``."""
    if wiring.preset is not None and index < len(wiring.preset.motor_macros):
        return f"{index} ({wiring.preset.motor_macros[index]})"
    return str(index)


def _check_macros(context: Context, wiring: Wiring) -> None:
    table = wiring.table
    if table is not None and table.type_define is not None and wiring.preset is None:
        return  # an unknown TYPE: AL104 reports the cause
    data = context.document.data
    for reference in wiring.motor_references():
        for match in MOTOR_MACRO_RE.finditer(data, reference.start, reference.end):
            macro = match.group(0).decode("ascii")
            if wiring.preset is not None and macro in wiring.preset.motor_macros:
                continue
            start, end = match.span()
            fix = None
            if wiring.preset is not None:
                defined = ", ".join(wiring.preset.motor_macros)
                message = (
                    f"{macro} is not defined by TYPE {wiring.preset.name} (it defines {defined})"
                )
            else:
                message = (
                    f"{macro} is defined only by a preset TYPE, and this airframe selects "
                    "none: use the motor's numeric index"
                )
                index = _index_by_position(wiring, macro)
                if index is not None:
                    message += f" (index {index} by the table's signs)"
                    fix = Fix(
                        "unsafe",
                        f"replace {macro} with {index}",
                        (Edit(start, end, str(index).encode("ascii")),),
                    )
            context.report(MotorMacroUndefined, start, end, message, fix)


def _index_by_position(wiring: Wiring, macro: str) -> int | None:
    """The one motor of the explicit table whose signs give exactly the macro's position."""
    wanted = name_position(macro)
    nb_motor = wiring.nb_motor
    if wanted is None or nb_motor is None:
        return None
    matches = [index for index in range(nb_motor) if wiring.motor_position(index) == wanted]
    return matches[0] if len(matches) == 1 else None


def _check_names(context: Context, wiring: Wiring) -> None:
    positions = wiring.motor_servo_positions()
    seen: set[tuple[int, str]] = set()
    for reference in wiring.motor_references():
        index = wiring.motor_index(reference)
        if index is None or (reference.start, reference.index) in seen:
            continue
        seen.add((reference.start, reference.index))
        where = wiring.motor_position(index)
        if where is None:
            continue
        for servo in reference.servos:
            named = positions.get(servo)
            if named is not None and named.contradicts(where):
                context.report(
                    ServoNameContradictsTable,
                    reference.start,
                    reference.end,
                    f"servo {servo} is {named.label} {wiring.namer.source}, but it is driven by "
                    f"motor {index}, which {wiring.motor_source(index)} places {where.label}",
                )


def _check_removed_macros(context: Context, wiring: Wiring) -> None:
    airframe = context.airframe
    data = context.document.data
    for law in airframe.laws:
        attribute = law.element.attr("fun" if law.kind == "call" else "value")
        if attribute is None:
            continue
        raw = data[attribute.value_start : attribute.value_end]
        for match in SERVO_MACRO_RE.finditer(raw):
            name = match.group(1).decode("ascii")
            servo = airframe.servo(name)
            if servo is None:
                continue
            number = parse_int(servo.field("no"))
            start, end = attribute.value_start + match.start(), attribute.value_start + match.end()
            message = (
                f"SERVO_{name} no longer exists (removed in Paparazzi #3206, 2023-12) and "
                "does not compile"
            )
            fix = None
            if number is not None:
                message += (
                    f"; it was servo {name}'s channel number: use {number} to keep the old meaning"
                )
                safe = _removed_macro_fix_is_safe(wiring, start, number, name)
                fix = Fix(
                    "safe" if safe else "unsafe",
                    f"replace SERVO_{name} with {number}",
                    (Edit(start, end, str(number).encode("ascii")),),
                )
            context.report(RemovedServoMacro, start, end, message, fix)


def _removed_macro_fix_is_safe(wiring: Wiring, start: int, number: int, name: str) -> bool:
    """Safe when the macro is a whole motor index and its number is a free, valid motor index."""
    nb_motor = wiring.nb_motor
    reference = next((r for r in wiring.motor_references() if r.start == start), None)
    if (
        reference is None
        or nb_motor is None
        or number >= nb_motor
        or reference.index != f"SERVO_{name}"
    ):
        return False
    for other in wiring.motor_references():
        if other is reference:
            continue
        index = wiring.motor_index(other)
        if index is None and other.index.startswith("SERVO_"):
            servo = wiring.airframe.servo(other.index[len("SERVO_") :])
            index = parse_int(servo.field("no")) if servo is not None else None
        if index == number and set(other.servos) != set(reference.servos):
            return False
    return True


def _motor_servos(context: Context, wiring: Wiring) -> Iterator[str]:
    from airlint.rules.indi import indi_table  # the INDI family builds on this one

    for reference in wiring.motor_references():
        yield from reference.servos
    indi = indi_table(context.airframe)
    for reference in wiring.actuator_references():
        index = wiring.actuator_index(reference)
        if index is not None and (indi is None or indi.is_servo(index) is not True):
            yield from reference.servos


def _check_ranges(context: Context, wiring: Wiring) -> None:
    for name in dict.fromkeys(_motor_servos(context, wiring)):
        servo = context.airframe.servo(name)
        if servo is None:
            continue
        values = [_number_of(servo.field(key)) for key in ("min", "neutral", "max")]
        if any(value is None for value in values):
            continue
        low, idle, high = (float(value or 0) for value in values)
        if low <= idle < high or low >= idle > high:
            continue
        context.report(
            ServoRangeOrder,
            servo.element.start,
            servo.element.end,
            f"motor servo {name} has min {low:g}, neutral {idle:g}, max {high:g}: expected "
            "stopped ≤ idle < full (min ≤ neutral < max) or fully reversed (min ≥ neutral > max)",
        )


def _number_of(text: str | None) -> float | None:
    return None if text is None else evaluate(text.encode("utf-8", "replace"), lambda name: None)


def _check_servos(context: Context) -> None:
    airframe = context.airframe
    if airframe.laws_elements and airframe.servos_elements:
        laws, servos = airframe.laws_elements[0], airframe.servos_elements[0]
        if laws.start < servos.start:
            context.report(
                UndeclaredServo,
                laws.start,
                laws.end,
                f"<command_laws> comes before <servos> (line {_line(context, servos.start)}): the "
                "generator then emits ACTUATORS_NB 0 and no Set_*_Servo macros; move it after",
            )
    if airframe.includes:
        return  # an included file may declare the servos
    names = {servo.name for servo in airframe.servos}
    for law in airframe.laws:
        attribute = law.element.attr("servo")
        if law.kind != "set" or attribute is None or attribute.value in names:
            continue
        hint = next((n for n in sorted(names) if n.lower() == attribute.value.lower()), None)
        context.report(
            UndeclaredServo,
            attribute.value_start,
            attribute.value_end,
            f"servo {attribute.value!r} is not declared in <servos>"
            + (f"; names are case-sensitive: {hint!r}" if hint else ""),
        )
