"""Is a motor servo wired to the mixing index its name says? One judgement per cause.

The motor servos' names (``FRONT``, ``BACK_LEFT``, ``nw_motor`` …) place them on the frame; the
mixing table places the motor each of them is driven by. This module compares the two and
groups the disagreements by cause, so that a rule reports each cause once:

* **Signs.** A name contradicts its motor when one axis points opposite ways in both.
* **Zeros on an axis-aligned frame.** When every row of the table has exactly one non-zero of
  ROLL_COEF and PITCH_COEF (a ``+`` frame), a zero is information: that rotor lies on an axis.
  A single-axis name (``BACK``, ``RIGHT``) then contradicts a rotor on the perpendicular axis.
  Diagonal names on such a frame are not judged this way: a frame flown 45° rotated names its
  rotors ``NE`` … on a ``+`` table on purpose.
* **Spins of opposite rotors.** On a quad (and an octo) the rotors opposite each other spin the
  same way, so two servos named opposite (``FRONT``/``BACK``, ``FL``/``BR``) whose motors have
  YAW_COEF of opposite signs are cross-wired, whatever frame the names are in. On a coaxial
  frame (an X8: ``FL_TOP``/``FL_BOTTOM``, see :func:`airlint.model.positions.name_level`) the
  upper and lower rotor of a pair are one position and spin opposite ways by design: only
  opposite rotors of one level are compared (upper with upper).

Causes: two servos that each fit the other's motor are one swap (and when each one's right index
is its channel ``no``, the table is in channel order, the SUPERVISION-era layout, and the repair
is known). When one transform maps every servo's name onto its motor's position, that is one
cause: a rotation by 90°, 180° or 270° (or the x-flip of a tail-sitter named TOP/BOTTOM) means
the names are in another frame (information only); a flipped ROLL_COEF or PITCH_COEF column
against all the names is one defect.

Names are slots, not positions, for some drivers: the AscTec v2 driver sends its FRONT, BACK,
LEFT and RIGHT servos to fixed bus slots ("keep this naming"), so on a frame that is not
axis-aligned those names say nothing. With the MKK drivers servo ``no`` selects the controller
address ``ACTUATORS_MKK_ADDR[no]``, which decides the rotor: a name that disagrees with the table
is then only a label, unless the spins of opposite rotors also disagree.
"""

from __future__ import annotations

import functools
import re
from collections.abc import Callable
from dataclasses import dataclass, field

from airlint.findings import Edit, Fix, Severity
from airlint.model.airframe import Reference
from airlint.model.positions import Position, name_level
from airlint.model.wiring import Wiring, parse_int


@functools.cache
def _top_bottom_re() -> re.Pattern[str]:
    return re.compile(r"top|bottom", re.IGNORECASE)


@dataclass(frozen=True)
class Judged:
    """One motor servo: its name's position and the position of the motor it is driven by."""

    servo: str
    index: int
    named: Position
    where: Position
    reference: Reference


@dataclass
class Cause:
    """One reason to report: the servos it concerns, where to report it and what to say."""

    servos: tuple[Judged, ...]
    message: str
    severity: Severity = Severity.WARNING
    fix: Fix | None = None

    @property
    def anchor(self) -> Reference:
        return min((judged.reference for judged in self.servos), key=lambda r: r.start)


@dataclass
class Crosswiring:
    """The causes found in one airframe's motor wiring."""

    axis_aligned: bool = False
    causes: list[Cause] = field(default_factory=list)

    def wrong_servos(self) -> set[str]:
        """Servos that a cause at warning or above finds wired against the table."""
        return {
            judged.servo
            for cause in self.causes
            if cause.severity >= Severity.WARNING
            for judged in cause.servos
        }


def contradicts(named: Position, where: Position, axis_aligned: bool) -> bool:
    """Whether a name's position contradicts a motor's: opposite signs, or, on an axis-aligned
    frame, a single-axis name stated on the axis where the rotor is exactly 0."""
    if named.contradicts(where):
        return True
    if not axis_aligned or (named.x == 0) == (named.y == 0):
        return False
    return (named.x != 0 and where.x == 0) or (named.y != 0 and where.y == 0)


def is_axis_aligned(wiring: Wiring) -> bool:
    """Every motor row has exactly one non-zero of ROLL_COEF and PITCH_COEF (a ``+`` frame),
    the rows of motors whose place rests on a probable typo left out (the others tell)."""
    placed = [i for i in range(wiring.rows) if not wiring.placement_doubted(i)]
    if not placed:
        return False
    for index in placed:
        signs = wiring.motor_signs(index)
        if signs is None or (signs[0] == 0) == (signs[1] == 0):
            return False
    return True


def _driver(wiring: Wiring, servo: str) -> str:
    found = wiring.airframe.servo(servo)
    return (found.driver or "").strip().lower() if found is not None else ""


def _opposite(a: Position, b: Position) -> bool:
    return a.x == -b.x and a.y == -b.y


def _yaw(wiring: Wiring, index: int) -> int:
    signs = wiring.motor_signs(index)
    return signs[2] if signs is not None else 0


_TRANSFORMS: tuple[tuple[str, Callable[[Position], Position]], ...] = (
    ("rot180", lambda p: Position(-p.x, -p.y)),
    ("rot90", lambda p: Position(-p.y, p.x)),
    ("rot270", lambda p: Position(p.y, -p.x)),
    ("flip_x", lambda p: Position(-p.x, p.y)),
    ("flip_y", lambda p: Position(p.x, -p.y)),
)


def analyse(wiring: Wiring) -> Crosswiring:
    """The causes of name/table disagreements among the servos that motor_mixing drives."""
    aligned = is_axis_aligned(wiring)
    result = Crosswiring(axis_aligned=aligned)
    positions = wiring.motor_servo_positions()
    judged: list[Judged] = []
    seen: set[tuple[int, str]] = set()
    unplaced: list[tuple[str, Position]] = []  # named motor servos the table does not place
    shared, _ = wiring.slips()  # an index typed as another's: AL302's, whichever law slipped
    for reference in wiring.motor_references():
        index = wiring.motor_index(reference)
        if index is None:
            continue
        where = None if index in shared else wiring.motor_position(index)
        for servo in reference.servos:
            named = positions.get(servo)
            if named is None or (reference.start, servo) in seen:
                continue
            seen.add((reference.start, servo))
            if where is None:
                unplaced.append((servo, named))
                continue
            if not aligned and _driver(wiring, servo).startswith("asctec"):
                continue  # bus slot names, not positions
            judged.append(Judged(servo, index, named, where, reference))
    wrong = [j for j in judged if contradicts(j.named, j.where, aligned)]
    spins = _spin_pairs(wiring, judged, unplaced)
    if not wrong and not spins:
        return result
    whole = _whole_frame(wiring, judged, wrong, spins, aligned, len(unplaced))
    if whole is not None:
        result.causes.append(whole)
        return result
    mkk = all(_driver(wiring, j.servo).startswith("mkk") for j in wrong) and not spins
    result.causes.extend(_pairs_and_singles(wiring, wrong, spins, aligned, mkk))
    return result


def _spin_pairs(
    wiring: Wiring, judged: list[Judged], unplaced: list[tuple[str, Position]]
) -> list[tuple[Judged, Judged]]:
    """Servos named opposite whose motors spin opposite ways (quads and octos only): each the
    one servo named opposite the other, among all the named motor servos (the ``unplaced``
    too, so that a motor left unplaced by a probable typo makes no pair look unique)."""
    if wiring.nb_motor not in (4, 8):
        return []
    pairs = []
    for position, a in enumerate(judged):
        level = name_level(a.servo)
        partners = [
            b for b in judged if _opposite(a.named, b.named) and name_level(b.servo) == level
        ]
        others = [
            servo
            for servo, named in unplaced
            if _opposite(a.named, named) and name_level(servo) == level
        ]
        if len(partners) != 1 or others or judged.index(partners[0]) < position:
            continue
        b = partners[0]
        if _yaw(wiring, a.index) * _yaw(wiring, b.index) < 0:
            pairs.append((a, b))
    return pairs


def _whole_frame(
    wiring: Wiring,
    judged: list[Judged],
    wrong: list[Judged],
    spins: list[tuple[Judged, Judged]],
    aligned: bool,
    unplaced: int,
) -> Cause | None:
    """One transform of the names that explains every motor servo the table places (the
    ``unplaced`` others: none, or those whose motor rests on a probable typo), as one cause."""
    if len(wrong) < 2 or len(judged) < 3:
        return None
    for kind, transform in _TRANSFORMS:
        if any(contradicts(transform(j.named), j.where, aligned) for j in judged):
            continue
        servos = f"all {len(judged)} motor servos"
        if unplaced:
            servos = f"the {len(judged)} motor servos that the table places"
        top_bottom = all(_top_bottom_re().search(j.servo) for j in judged)
        if kind.startswith("rot") and not spins:
            return Cause(
                tuple(judged),
                f"the names of {servos} are in a frame rotated "
                f"{kind[3:]}° from the table's: each name maps to its motor's position by that "
                "rotation, so the names are not body-frame positions (declare the layout to "
                "check them)",
                Severity.INFO,
            )
        if kind == "flip_x" and top_bottom and not spins:
            return Cause(
                tuple(judged),
                f"the names of {servos} use TOP/BOTTOM in a tail-sitter's frame: "
                "each name maps to its motor's position with front and back exchanged, so the "
                "names are not body-frame positions (declare the layout to check them)",
                Severity.INFO,
            )
        if kind.startswith("flip") and len(wrong) == len(judged):
            column = "PITCH_COEF" if kind == "flip_x" else "ROLL_COEF"
            axis = "front/back" if kind == "flip_x" else "left/right"
            return Cause(
                tuple(judged),
                f"the {column} signs are opposite to the names of {servos} "
                f"(every {axis} is exchanged): either the {column} column or the names are "
                "reversed",
            )
    return None


def _pairs_and_singles(
    wiring: Wiring,
    wrong: list[Judged],
    spins: list[tuple[Judged, Judged]],
    aligned: bool,
    mkk: bool,
) -> list[Cause]:
    causes: list[Cause] = []
    singles: list[Judged] = []
    left = list(wrong)
    while left:
        a = left.pop(0)
        partner = next(
            (
                b
                for b in left
                if not contradicts(a.named, b.where, aligned)
                and not contradicts(b.named, a.where, aligned)
            ),
            None,
        )
        if partner is None:
            singles.append(a)
            continue
        left.remove(partner)
        causes.append(_swap(wiring, a, partner, mkk))
    cycles = _cycles(singles, aligned)
    in_cycles = {j.servo for cycle in cycles for j in cycle}
    causes.extend(_cycle(wiring, cycle, mkk) for cycle in cycles)
    causes.extend(_single(wiring, j, mkk) for j in singles if j.servo not in in_cycles)
    causes.sort(key=lambda cause: cause.anchor.start)
    explained = {j.servo for cause in causes for j in cause.servos}
    for a, b in spins:
        if a.servo in explained or b.servo in explained:
            continue
        other = _other_level(spins, a, b, explained)
        if other is not None:
            c, d = other
            explained.update(j.servo for j in (a, b, c, d))
            causes.append(
                Cause(
                    (a, b, c, d),
                    f"on the coaxial pairs {a.servo}/{c.servo} ({a.named.label}) and "
                    f"{b.servo}/{d.servo} ({b.named.label}), the opposite {name_level(a.servo)} "
                    f"rotors spin opposite ways (motors {a.index} and {b.index}) and so do the "
                    f"{name_level(c.servo)} ones (motors {c.index} and {d.index}): the upper and "
                    "lower rotor of one of these pairs look exchanged (a coaxial pair itself spins "
                    "opposite ways by design)",
                )
            )
            continue
        causes.append(
            Cause(
                (a, b),
                f"servos {a.servo} and {b.servo} are opposite by their names, but their motors "
                f"{a.index} and {b.index} spin opposite ways (YAW_COEF signs "
                f"{_yaw(wiring, a.index):+d} and {_yaw(wiring, b.index):+d}): opposite rotors of "
                + (
                    f"one level ({name_level(a.servo)}) of a coaxial frame"
                    if name_level(a.servo)
                    else "a quad"
                )
                + " spin the same way, so one of them is wired to another motor",
            )
        )
    return causes


def _other_level(
    spins: list[tuple[Judged, Judged]], a: Judged, b: Judged, explained: set[str]
) -> tuple[Judged, Judged] | None:
    """The spin pair of the other level at the same two places: one coaxial pair upside down."""
    level = name_level(a.servo)
    if level is None:
        return None
    for c, d in spins:
        if c is a or {c.servo, d.servo} & explained or name_level(c.servo) in (None, level):
            continue
        if (c.named, d.named) == (a.named, b.named):
            return c, d
        if (c.named, d.named) == (b.named, a.named):
            return d, c
    return None


def _cycles(singles: list[Judged], aligned: bool) -> list[list[Judged]]:
    """Servos whose names each fit the motor of exactly one other: wired round a cycle."""
    fits = {
        a.servo: [b for b in singles if b is not a and not contradicts(a.named, b.where, aligned)]
        for a in singles
    }
    cycles: list[list[Judged]] = []
    done: set[str] = set()
    for start in singles:
        cycle = [start]
        while True:
            following = fits[cycle[-1].servo]
            if len(following) != 1 or following[0].servo in done:
                break
            if following[0] is start:
                if len(cycle) >= 3:
                    cycles.append(cycle)
                    done.update(j.servo for j in cycle)
                break
            if following[0] in cycle:
                break
            cycle.append(following[0])
    return cycles


def _cycle(wiring: Wiring, cycle: list[Judged], mkk: bool) -> Cause:
    names = [j.servo for j in cycle]
    listed = ", ".join(names[:-1]) + f" and {names[-1]}"
    steps = "; ".join(f"{j.servo} gets motor {j.index}, placed {j.where.label}" for j in cycle)
    return Cause(
        tuple(cycle),
        f"servos {listed} are wired round a cycle, each name fitting another one's motor: "
        f"{steps} (by {wiring.motor_source(cycle[0].index).split(' (')[0]})" + _mkk_note(mkk),
        Severity.INFO if mkk else Severity.WARNING,
    )


def _mkk_note(mkk: bool) -> str:
    return (
        "; with the MKK driver the rotor is ACTUATORS_MKK_ADDR[no], so the label may be all "
        "that is off"
        if mkk
        else ""
    )


def _single(wiring: Wiring, judged: Judged, mkk: bool) -> Cause:
    return Cause(
        (judged,),
        f"servo {judged.servo} is {judged.named.label} {wiring.namer.source}, but it is driven "
        f"by motor {judged.index}, which {wiring.motor_source(judged.index)} places "
        f"{judged.where.label}" + _mkk_note(mkk),
        Severity.INFO if mkk else Severity.WARNING,
    )


def _swap(wiring: Wiring, a: Judged, b: Judged, mkk: bool) -> Cause:
    first, second = sorted((a, b), key=lambda j: j.reference.start)
    message = (
        f"servos {first.servo} and {second.servo} look swapped: {first.servo} is "
        f"{first.named.label} {wiring.namer.source} but gets motor {first.index}, which "
        f"{wiring.motor_source(first.index)} places {first.where.label}, and {second.servo} "
        f"gets motor {second.index}, placed {second.where.label}"
    )
    fix = None
    numbers = [parse_int(_field(wiring, j.servo, "no")) for j in (first, second)]
    if numbers == [second.index, first.index]:
        message += (
            f"; each one's right index is its channel no ({first.servo} no={second.index}, "
            f"{second.servo} no={first.index}): the table is in channel order (SUPERVISION layout)"
        )
        fix = _swap_fix(wiring, first, second)
    return Cause(
        (first, second),
        message + _mkk_note(mkk),
        Severity.INFO if mkk else Severity.WARNING,
        fix,
    )


def _field(wiring: Wiring, servo: str, name: str) -> str | None:
    found = wiring.airframe.servo(servo)
    return found.field(name) if found is not None else None


def _swap_fix(wiring: Wiring, first: Judged, second: Judged) -> Fix | None:
    """Exchange the two indices, when each servo is driven by exactly one reference."""
    for judged in (first, second):
        driving = [r for r in wiring.motor_references() if judged.servo in r.servos]
        if driving != [judged.reference] or len(judged.reference.servos) != 1:
            return None
    edits = (
        Edit(first.reference.start, first.reference.end, str(second.index).encode("ascii")),
        Edit(second.reference.start, second.reference.end, str(first.index).encode("ascii")),
    )
    return Fix(
        "unsafe",
        f"exchange the motor indices of servos {first.servo} and {second.servo}",
        edits,
    )
