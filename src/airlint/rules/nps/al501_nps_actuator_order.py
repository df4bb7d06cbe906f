"""AL501 nps-actuator-order: NPS ACTUATOR_NAMES[i] names another rotor than output i."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

from airlint.analysis.crosswiring import contradicts
from airlint.findings import Severity
from airlint.model.airframe import Airframe
from airlint.model.indi import IndiTable
from airlint.model.nps import (
    ActuatorName,
    actuator_names,
    has_nps_target,
    nps_define,
    without_mixing,
)
from airlint.model.positions import Position, name_level
from airlint.model.wiring import Wiring, parse_int, run_calls
from airlint.rules.base import Context, FixAvailability, Rule
from airlint.rules.indi.shared import indi_of
from airlint.rules.wiring.shared import crosswiring_of, wiring_of


class NpsActuatorOrder(Rule):
    """NPS ACTUATOR_NAMES[i] names a different rotor position than the autopilot's output i.

    What it does: the simulator feeds output i to the model's actuator ACTUATOR_NAMES[i]
    (section prefix ``NPS_``). Output i is ``motor_mixing.commands[i]``, or INDI's
    ``actuators_pprz[i]`` when ``NPS_NO_MOTOR_MIXING`` is set (without it NPS reads the mixer
    even where motor_mixing_run is never called: AL309's).
    Its position comes from the preset (``MOTOR_<POS>``) or the table's roll and pitch signs
    (INDI: G1_ROLL and G1_PITCH), else from the name of the servo it drives (the command laws'
    indices resolved as the wiring rules resolve them, the removed ``SERVO_<name>`` macro
    included). An output whose roll or pitch entry AL202 names as a repair of the table, or
    lies in a column AL202 reports with no repair to name, is not judged: a probable typo
    places no motor, by the table or by its servo's name. The position of
    ``nw_motor``, ``front_motor``, ``FL`` … comes from the name (see
    :mod:`airlint.model.positions`). On a ``+`` table (every row has exactly one non-zero of
    ROLL_COEF and PITCH_COEF) a zero is information: ``back_motor`` fed a row with PITCH_COEF = 0
    is on the roll axis, not at the back (diagonal names are not judged this way).

    Several names out of order are one cause, reported once per define, at the first of them:
    the message lists them and the orders of the names that fit the outputs (each name exactly
    on its rotor, else by sign only). One order: it is named, with "names in channel order?"
    when the names are listed by the servos' channel ``no`` (a common slip: the names follow
    the physical wiring rather than the mixer's indices). Several: they are named (up to
    three) and the message says that the file cannot tell which is meant. None: the model
    may be of another frame.

    With motor mixing it also reports fewer names than NB_MOTOR (or than NPS_COMMANDS_NB when
    set: NPS then reads past the list), and then compares no positions; names beyond it are
    never read and are not reported. A name that follows the servo its output drives, where
    that servo is itself wired against the table, is the servo's defect: AL304 reports it once,
    and says that the simulator follows the same wiring. Without a ``<target name="nps">`` (or
    the older ``sim``) in the firmware, the section is never compiled: the findings are then
    informational.

    With a declared geometry (``--geometry`` or a sidecar ``<stem>.geometry.toml``) names are
    only given positions by the geometry's rotor ``name``s (case-insensitive); other names are
    not judged. Use this for tail-sitters and rotated frames.

    Why it matters: the simulated vehicle then applies motor i's command to another rotor and
    flips at take-off, or flies while the real one would not.

    QUAD_X's order is FL, FR, BR, BL, so the example below gives one finding, which names the
    order that fits: nw_motor, ne_motor, se_motor, sw_motor.

    Failing example::

        <define name="TYPE" value="QUAD_X"/>
        <define name="ACTUATOR_NAMES" value="ne_motor,se_motor,sw_motor,nw_motor" type="string[]"/>

    Passing example::

        <define name="ACTUATOR_NAMES" value="nw_motor,ne_motor,se_motor,sw_motor" type="string[]"/>

    Fix safety: no automatic fix: the names must match the simulator model's actuators.
    """

    code = "AL501"
    name = "nps-actuator-order"
    severity = Severity.WARNING
    fix_availability = FixAvailability.NEVER

    @classmethod
    def check(cls, context: Context) -> None:
        airframe = context.airframe
        define = nps_define(airframe, "ACTUATOR_NAMES")
        if define is None or define.value_attr is None:
            return
        wiring = context.shared(wiring_of)
        array = "actuators_pprz" if without_mixing(airframe) else "motor_mixing"
        indi = context.shared(indi_of) if array == "actuators_pprz" else None  # INDI's outputs
        if array == "actuators_pprz" and indi is None:
            return
        if array == "motor_mixing" and not run_calls(airframe):
            return  # a mixer that never runs feeds NPS zeros, in no order: AL301's or AL309's
        names = actuator_names(define)
        severity = None if has_nps_target(airframe) else Severity.INFO
        dead = "" if severity is None else " (no nps target compiles this section)"
        expected = _commands_nb(airframe) or wiring.nb_motor
        disputed = wiring.disputed_count
        if disputed is not None and len(names) == disputed and expected == wiring.nb_motor:
            expected = disputed  # the names count the arrays' rows: AL101 reports NB_MOTOR
        if array == "motor_mixing" and expected is not None and len(names) < expected:
            context.report(
                NpsActuatorOrder,
                define.value_attr.value_start,
                define.value_attr.value_end,
                f"ACTUATOR_NAMES has {len(names)} names but the mixer has {expected} motors: "
                "NPS feeds motor_mixing.commands[i] to the i-th name, so the simulator model "
                "does not fit this airframe" + dead,
                severity=severity,
            )
            return
        rotors = [i for i in range(len(names)) if _is_rotor(wiring, indi, array, i)]
        named_positions = wiring.namer.positions(names[i].text for i in rotors)
        servo_positions = (
            indi.rotor_servo_positions(wiring)
            if indi is not None and array == "actuators_pprz"
            else wiring.motor_servo_positions()
        )
        crosswiring = context.shared(crosswiring_of)
        wrong_servos = crosswiring.wrong_servos() if array == "motor_mixing" else set()
        slots: list[_Slot] = []
        for index in rotors:
            name = names[index]
            named = named_positions.get(name.text)
            where = _output_position(wiring, indi, array, index, servo_positions)
            if named is None or where is None:
                continue
            exact = crosswiring.axis_aligned and where[2]
            off = contradicts(named, where[0], exact) and not _mirrors_wrong_servo(
                wiring, index, named, servo_positions, wrong_servos
            )  # a name that follows a servo wired against the table: AL304 reports it
            levels = {name_level(s) for s in wiring.servos_of(array, index)}
            level = levels.pop() if len(levels) == 1 else None
            slots.append(_Slot(index, name, named, where[0], where[1], exact, off, level))
        wrong = [slot for slot in slots if slot.wrong]
        output = "motor_mixing.commands" if array == "motor_mixing" else "actuators_pprz"
        if len(wrong) == 1:
            slot = wrong[0]
            context.report(
                NpsActuatorOrder,
                slot.name.start,
                slot.name.end,
                f"ACTUATOR_NAMES[{slot.index}] is {slot.name.text} ({slot.named.label}), but "
                f"output {slot.index} ({output}[{slot.index}]) is {slot.where.label} by "
                f"{slot.source}: the simulator applies it to another rotor" + dead,
                severity=severity,
            )
        elif wrong:
            first = wrong[0]
            context.report(
                NpsActuatorOrder,
                first.name.start,
                wrong[-1].name.end,
                _reorder_message(wiring, array, output, slots, wrong) + dead,
                severity=severity,
            )


@dataclass(frozen=True)
class _Slot:
    """One simulator name and the output it is fed: where each says the rotor is."""

    index: int
    name: ActuatorName
    named: Position
    where: Position
    source: str
    exact: bool
    wrong: bool
    servo_level: str | None = None


_MAX_ORDERS = 24
"""Orders of the names that fit are counted up to this many."""


def _reorder_message(
    wiring: Wiring, array: str, output: str, slots: list[_Slot], wrong: list[_Slot]
) -> str:
    """Several names out of order: one message, with the orders of the names that fit."""
    steps = "; ".join(
        f"[{slot.index}] {slot.name.text} ({slot.named.label}) gets output {slot.index}, "
        f"{slot.where.label}"
        for slot in wrong
    )
    sources = list(dict.fromkeys(slot.source.split(" (")[0] for slot in wrong))
    head = (
        f"{len(wrong)} of the ACTUATOR_NAMES are out of order for {output}: {steps} (by "
        f"{', '.join(sources)}); the simulator applies their commands to other rotors"
    )
    exact = _orders(slots, lambda name, out: name.named == out.where and _same_level(name, out))
    if exact:
        fits, how = exact, ""
    else:
        fits = _orders(slots, lambda name, out: not contradicts(name.named, out.where, out.exact))
        how = " by sign only" + _frames_note(slots)
    if not fits:
        return (
            head
            + "; no order of these names fits the table: the simulator model may be of another frame"
        )
    listed = [", ".join(slots[j].name.text for j in order) for order in fits[:3]]
    if len(fits) == 1:
        text = f"; the order that fits{how} is {listed[0]}"
        if _channel_order(wiring, array, slots, fits[0]):
            text += " (names in channel order? each name is at its servo's channel no)"
        return head + text
    if exact and len({tuple(slots[j].named for j in order) for order in fits}) == 1:
        return head + (
            f"; the order that fits is {listed[0]}, up to the upper and lower names of a coaxial "
            "pair, which only the spins (YAW_COEF) tell apart"
        )
    count = f"{len(fits)}" if len(fits) < _MAX_ORDERS else f"{_MAX_ORDERS} or more"
    return (
        head + f"; {count} orders of the names fit{how}, so the file cannot tell which one is "
        f"meant: " + " or ".join(listed) + (" …" if len(fits) > 3 else "")
    )


def _same_level(name: _Slot, output: _Slot) -> bool:
    """A coaxial name's level (upper, lower) agrees with the servo's that output drives, when
    both are told."""
    named, servo = name_level(name.name.text), output.servo_level
    return named is None or servo is None or named == servo


def _frames_note(slots: list[_Slot]) -> str:
    """Why no order fits exactly, when the names and the table are of different frames."""
    names_on_axes = all((slot.named.x == 0) != (slot.named.y == 0) for slot in slots)
    rotors_diagonal = all(slot.where.x != 0 and slot.where.y != 0 for slot in slots)
    if names_on_axes and rotors_diagonal:
        return (
            " (the names are a + frame's and the table's rotors are diagonal, an X frame: the "
            "simulator model may be of the other frame)"
        )
    return " (no order places every name exactly on its rotor)"


def _orders(slots: list[_Slot], fits: Callable[[_Slot, _Slot], bool]) -> list[tuple[int, ...]]:
    """Orders of the names (order[k] is the slot whose name output slots[k] should have) in
    which every name fits its output, up to :data:`_MAX_ORDERS`, in the order a search that
    tries names by their index finds them.

    The search is an enumeration of the perfect matchings of names to outputs. It keeps one
    perfect matching of the outputs still open, and takes a name for the next output only
    when the others can still be matched (one augmenting path, found by a search over the
    open outputs): no branch is a dead end, so the work is polynomial, at most
    :data:`_MAX_ORDERS` orders times the outputs times the names tried for each, each tried
    in time linear in the pairs that fit, and nothing recurses.
    """
    count = len(slots)
    allowed = [[j for j, name in enumerate(slots) if fits(name, output)] for output in slots]
    partner = _perfect_matching(allowed, count)
    if partner is None:
        return []
    if count == 0:
        return [()]
    found: list[tuple[int, ...]] = []
    order: list[int] = []
    used = [False] * count
    stack: list[tuple[int, list[int]]] = [(0, partner)]  # (next name to try, the matching)
    while stack and len(found) < _MAX_ORDERS:
        k = len(order)
        if k == count:
            found.append(tuple(order))
            stack.pop()
            used[order.pop()] = False
            continue
        position, matching = stack[-1]
        choices = allowed[k]
        while position < len(choices) and used[choices[position]]:
            position += 1
        if position == len(choices):  # every name tried for output k: back up
            stack.pop()
            if order:
                used[order.pop()] = False
            continue
        name = choices[position]
        stack[-1] = (position + 1, matching)
        below = _rematched(allowed, matching, used, k, name)
        if below is not None:
            order.append(name)
            used[name] = True
            stack.append((0, below))
    return found


def _perfect_matching(allowed: list[list[int]], count: int) -> list[int] | None:
    """A name for every output (``partner[output]``), each name once, among the ``allowed``
    ones; None when there is none. Augmenting paths, searched without recursion."""
    partner = [-1] * count
    owner = [-1] * count
    for start in range(count):
        if not _augment(allowed, partner, owner, start, lambda name: True):
            return None
    return partner


def _augment(
    allowed: list[list[int]],
    partner: list[int],
    owner: list[int],
    start: int,
    usable: Callable[[int], bool],
    target: int | None = None,
) -> bool:
    """Give output ``start`` a name by an augmenting path through usable names (ending at a
    free one, or at ``target``), updating ``partner`` and ``owner``; False when none exists."""
    came: dict[int, tuple[int, int]] = {}  # output -> (the output before it, the name between)
    queue, seen = [start], {start}
    for output in queue:
        for name in allowed[output]:
            if not usable(name):
                continue
            holder = owner[name]
            if (holder == -1) if target is None else (name == target):
                while True:  # flip the path: each output takes the name after it
                    previous = partner[output]
                    partner[output], owner[name] = name, output
                    if output == start:
                        return True
                    output, name = came[output][0], previous
            if holder != -1 and holder not in seen:
                seen.add(holder)
                came[holder] = (output, name)
                queue.append(holder)
    return False


def _rematched(
    allowed: list[list[int]], matching: list[int], used: list[bool], k: int, name: int
) -> list[int] | None:
    """A perfect matching of the outputs after ``k`` to the names still free once output
    ``k`` takes ``name`` (``matching`` matches outputs ``k`` on); None when there is none."""
    freed = matching[k]
    if freed == name:
        return matching
    partner = list(matching)
    owner = [-1] * len(partner)
    for output in range(k, len(partner)):
        owner[partner[output]] = output
    holder = owner[name]  # the output that had ``name``: it needs another one
    partner[k], owner[name] = name, k
    owner[freed] = -1
    partner[holder] = -1

    def usable(candidate: int) -> bool:
        return not used[candidate] and candidate != name

    if not _augment(allowed, partner, owner, holder, usable, freed):
        return None
    return partner


def _channel_order(wiring: Wiring, array: str, slots: list[_Slot], order: tuple[int, ...]) -> bool:
    """The names are listed by servo channel: output k's right name is at the index that is the
    channel ``no`` of the servo output k drives."""
    for k, j in enumerate(order):
        servos = wiring.servos_of(array, slots[k].index)
        found = wiring.airframe.servo(servos[0]) if len(servos) == 1 else None
        if found is None or parse_int(found.field("no")) != slots[j].index:
            return False
    return True


def _commands_nb(airframe: Airframe) -> int | None:
    """NPS_COMMANDS_NB when the airframe sets it (it defaults to NB_MOTOR)."""
    define = nps_define(airframe, "COMMANDS_NB")
    return parse_int(define.value) if define is not None else None


def _mirrors_wrong_servo(
    wiring: Wiring,
    index: int,
    named: Position,
    servo_positions: dict[str, Position],
    wrong_servos: set[str],
) -> bool:
    """The name follows the servo that output ``index`` drives, and that servo is wired against
    the table: one cause, reported at the servo."""
    servos = [s for s in wiring.servos_of("motor_mixing", index) if s in servo_positions]
    return bool(servos) and all(
        s in wrong_servos and not servo_positions[s].contradicts(named) for s in servos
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
) -> tuple[Position, str, bool] | None:
    """Where output ``index`` is, what says so and whether it is the mixing table (whose zeros
    are exact on an axis-aligned frame): the table's signs first, else a servo's name; nothing
    where the table's entries that place the motor are probably a typo (AL202's)."""
    if array == "motor_mixing":
        if wiring.placement_doubted(index):
            return None
        position = wiring.motor_position(index)
        if position is not None:
            return position, wiring.motor_source(index), True
    elif indi is not None:
        position = indi.position(index)
        if position is not None:
            return position, f"INDI ({indi.describe(index)})", False
    for servo in wiring.servos_of(array, index):
        if servo in servo_positions:
            return servo_positions[servo], f"the name of servo {servo} it drives", False
    return None
