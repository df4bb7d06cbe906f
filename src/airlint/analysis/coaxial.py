"""Coaxial pairs as ``show`` and AL203 name them: which motors share one position, which rotor
of each pair is the upper one, and how the thrust factors a table implies are said.

A table alone does not say which rotor of a pair is above the other. :func:`pair_levels` takes,
pair by pair, the first answer of: the declared layout's levels, the servo names (``A1U``,
``FL_BOTTOM``: :func:`airlint.model.positions.name_level`), the implied thrust factors (the
weaker rotor is the lower one, in the upper one's wake), and last the motor order (the lower
index is the upper rotor, as ``airlint mix`` numbers X8 and Y6).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from airlint.math.layout import LOWER, UPPER
from airlint.model.positions import name_level

if TYPE_CHECKING:
    from airlint.math.mixmath import ImpliedRotors  # numpy: only for a table

Pair = tuple[int, int]

SOURCES = {
    "declared": "as declared",
    "names": "from the servo names",
    "factors": "the weaker rotor is the lower one",
    "order": "the table does not say which is above: the lower motor index is called upper",
}
"""Why a pair's levels are what they are, for messages, in order of precedence."""


@dataclass(frozen=True)
class Levels:
    """``level`` of each paired motor (``"upper"`` or ``"lower"``) and, for each pair in order,
    the key of :data:`SOURCES` that decided it."""

    level: dict[int, str]
    sources: tuple[str, ...]

    def reason(self) -> str:
        """What decided the levels: one reason, or each in order of precedence."""
        return "; ".join(SOURCES[key] for key in SOURCES if key in self.sources)


def pair_levels(
    pairs: Sequence[Pair],
    *,
    declared: Sequence[str | None] = (),
    servos: Mapping[int, Sequence[str]] | None = None,
    thrust: Sequence[float] = (),
) -> Levels:
    """The upper and lower rotor of each pair (see the module docstring). ``declared`` are the
    declared layout's levels by motor, ``servos`` the servo names by motor, ``thrust`` the
    implied thrust factors by motor (each may be empty)."""
    level: dict[int, str] = {}
    sources = []
    for i, j in pairs:
        upper, source = _upper(i, j, declared, servos or {}, thrust)
        lower = j if upper == i else i
        level[upper], level[lower] = UPPER, LOWER
        sources.append(source)
    return Levels(level, tuple(sources))


def _upper(
    i: int,
    j: int,
    declared: Sequence[str | None],
    servos: Mapping[int, Sequence[str]],
    thrust: Sequence[float],
) -> tuple[int, str]:
    if len(declared) > max(i, j) and {declared[i], declared[j]} == {UPPER, LOWER}:
        return (i if declared[i] == UPPER else j), "declared"
    named = {motor: _named_level(servos.get(motor, ())) for motor in (i, j)}
    if named[i] != named[j] and UPPER in named.values():
        return (i if named[i] == UPPER else j), "names"
    if named[i] != named[j] and LOWER in named.values():
        return (j if named[i] == LOWER else i), "names"
    if len(thrust) > max(i, j):
        from airlint.math.mixmath import FACTOR_TOLERANCE  # noqa: PLC0415 (the mixing math, only for a table)

        if abs(thrust[i] - thrust[j]) > FACTOR_TOLERANCE:
            return (i if thrust[i] > thrust[j] else j), "factors"
    return min(i, j), "order"


def _named_level(names: Sequence[str]) -> str | None:
    """The level the servo names of one motor agree on, else None."""
    levels = {name_level(name) for name in names} - {None}
    return levels.pop() if len(levels) == 1 else None


def indices_text(indices: Sequence[int]) -> str:
    """``4-7`` for a run of three or more, ``4, 6`` otherwise."""
    ordered = sorted(indices)
    if len(ordered) > 2 and ordered == list(range(ordered[0], ordered[-1] + 1)):
        return f"{ordered[0]}-{ordered[-1]}"
    return ", ".join(str(i) for i in ordered)


def weaker_groups(rotors: ImpliedRotors) -> list[tuple[str, list[int]]]:
    """The weaker rotors grouped by their share of their coaxial partners' thrust (``"0.80"``)."""
    from airlint.math.mixmath import FACTOR_TOLERANCE  # noqa: PLC0415 (the mixing math, only for a table)

    partner = partners(rotors.pairs)
    groups: dict[str, list[int]] = {}
    for i, thrust in enumerate(rotors.thrust):
        if thrust < 1 - FACTOR_TOLERANCE:
            groups.setdefault(f"{thrust / rotors.thrust[partner[i]]:.2f}", []).append(i)
    return list(groups.items())


def weaker_rotors(rotors: ImpliedRotors) -> str:
    """The weaker rotor of each coaxial pair with its share of its partner's thrust, grouped by
    share: ``motors 4-7 give 0.80 of their coaxial partners' thrust (motors 0-3)``."""
    partner = partners(rotors.pairs)
    parts = []
    for ratio, weak in weaker_groups(rotors):
        if len(weak) == 1:
            subject, verb, whose, others = "motor", "gives", "its coaxial partner's", "motor"
        else:
            subject, verb, whose, others = "motors", "give", "their coaxial partners'", "motors"
        strong = indices_text([partner[i] for i in weak])
        parts.append(
            f"{subject} {indices_text(weak)} {verb} {ratio} of {whose} thrust ({others} {strong})"
        )
    return "; ".join(parts)


def partners(pairs: Sequence[Pair]) -> dict[int, int]:
    """Each paired motor's partner."""
    return {i: j for pair in pairs for i, j in (pair, pair[::-1])}
