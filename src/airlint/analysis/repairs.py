"""Single-entry repairs: one entry of a table changed so that it fits a layout of identical rotors.

A sign typo, an entry zeroed by mistake or a hand-edited entry spoils a table that otherwise comes
from a real layout. Every entry is tried with its sign changed, set to zero, and set to the value
that balances its column (to zero for roll, pitch and yaw; to NB_MOTOR x SCALE for thrust). A
candidate is kept when the changed table fits, within ±1 of every entry, the exact table of the
layout read back from it under a known normalization and model, that layout can hover (a table
fits an all-CCW quad too, which no vehicle is) and stacks no two rotors of one spin, and no entry exceeds SCALE (no normalization
gives more). One repair found is a claim; several are alternatives the file alone
cannot choose between.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

from airlint.analysis.tables import Columns
from airlint.findings import Fix
from airlint.math import linalg
from airlint.math.conventions import ENTRY_TOLERANCE
from airlint.math.mixmath import Readback
from airlint.model.mixing import ARRAY_NAMES
from airlint.source.edits import replace_entry
from airlint.source.scanner import Document

MAX_REPAIR_MOTORS = 32
"""Single-entry repairs (a few read-backs per entry, quadratic in the motor count) are searched
only in tables up to this size."""
MAX_NAMED = 4
"""More alternatives than this are not listed: the hint would no longer help."""
_UNIFORMITY_SCREEN = 2.0
"""A candidate whose implied yaw torques differ by more than this factor cannot fit identical
rotors; it is dropped before the (costlier) full read-back."""


@dataclass(frozen=True)
class Repair:
    """Entry ``index`` of column ``column`` (0-3: roll, pitch, yaw, thrust) set to ``value``."""

    column: int
    index: int
    old: int
    value: int
    readback: Readback = field(compare=False, repr=False)

    @property
    def text(self) -> str:
        return f"{ARRAY_NAMES[self.column]}[{self.index}] = {self.value}"


def _candidates(values: Sequence[Sequence[int]], scale: int) -> list[tuple[int, int, int]]:
    """``(column, index, value)`` for every single-entry change tried, without duplicates."""
    count = len(values[0])
    found = []
    for column in range(4):
        target = count * scale if column == 3 else 0
        excess = sum(values[column]) - target
        for index, old in enumerate(values[column]):
            tried = {-old, 0, old - excess} - {old}
            found += [(column, index, v) for v in sorted(tried) if abs(v) <= scale]
    return found


def _screened(candidate: list[list[int]]) -> bool:
    """Whether the candidate's implied yaw torques are near enough to one magnitude to try."""
    arr = linalg.Matrix.from_columns([tuple(map(float, column)) for column in candidate])
    rpy = arr[:, :3]
    if linalg.matrix_rank(rpy) < 3:
        return False
    uniform = len(set(candidate[3])) == 1
    cols = arr if not uniform and linalg.matrix_rank(arr) == 4 else rpy
    d = [abs(v) for v in linalg.pinv(cols).rows[2]]
    low = min(d)
    return low > 0 and max(d) / low <= _UNIFORMITY_SCREEN


STACKED_DISTANCE = 0.05
"""Two rotors closer than this (in longest arms) are at one place."""


def _stacked(readback: Readback) -> bool:
    """Whether two rotors of the same spin sit at one place: no vehicle stacks two rotors that
    turn the same way (coaxial pairs turn opposite ways), so such a repair is not a layout."""
    positions = readback.positions.rows
    reach = max(math.hypot(x, y) for x, y in positions) or 1.0
    count = len(positions)
    for i in range(count):
        for j in range(i + 1, count):
            if readback.spins[i] != readback.spins[j]:
                continue
            gap = math.hypot(positions[i][0] - positions[j][0], positions[i][1] - positions[j][1])
            if gap < STACKED_DISTANCE * reach:
                return True
    return False


def search(values: Sequence[Sequence[int]], scale: int) -> list[Repair]:
    """Every single-entry repair that makes the table fit a layout exactly, in column order."""
    from airlint.math import mixmath  # noqa: PLC0415 (the mixing math, only for a table)

    repairs = []
    for column, index, value in _candidates(values, scale):
        candidate = [list(c) for c in values]
        candidate[column][index] = value
        if not _screened(candidate):
            continue
        try:
            readback = mixmath.read_back(
                candidate[0], candidate[1], candidate[2], candidate[3], scale
            )
        except ValueError:  # mixmath.LayoutError included
            continue
        if (
            readback.rank == 3
            and readback.hover_feasible
            and readback.fits
            and readback.fits[0].max_error <= ENTRY_TOLERANCE
            and not _stacked(readback)
        ):
            repairs.append(Repair(column, index, values[column][index], value, readback))
    return repairs


def alternatives(repairs: Sequence[Repair]) -> str:
    """The phrase naming several repairs, the same in check and show."""
    if len(repairs) > MAX_NAMED:
        return (
            f"{len(repairs)} different single-entry changes would make it fit a layout, "
            "so none is named"
        )
    listed = ", ".join(r.text for r in repairs)
    return f"one of {listed} would make it fit a layout exactly (the file alone cannot tell which)"


def repair_fix(document: Document, columns: Columns, repair: Repair) -> Fix | None:
    """The one repair found, as an unsafe fix: the layout it restores is inferred from the table,
    not declared. None for arrays that a TYPE overrides (AL103's business)."""
    if columns.table.preset_name is not None:
        return None
    entry = columns.array(repair.column).entries[repair.index]
    return Fix(
        "unsafe",
        f"set {repair.text}, the one entry whose change makes the table fit a layout exactly",
        (replace_entry(document, entry, repair.value),),
    )
