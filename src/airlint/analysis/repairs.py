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
from typing import TYPE_CHECKING

from airlint.analysis.tables import Columns
from airlint.findings import Fix
from airlint.math.conventions import ENTRY_TOLERANCE
from airlint.model.mixing import ARRAY_NAMES
from airlint.source.edits import replace_entry
from airlint.source.scanner import Document

if TYPE_CHECKING:
    from airlint.math.mixmath import Readback  # numpy: only for a table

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


def _screened(
    values: Sequence[Sequence[int]], candidates: list[tuple[int, int, int]]
) -> list[bool]:
    """Whether each candidate's implied yaw torques are near enough to one magnitude to try: a
    candidate whose roll, pitch and yaw have rank < 3 is not. All candidates at once, as a stack
    of tables."""
    import numpy as np  # noqa: PLC0415 (the mixing math, only for a table)

    count = len(candidates)
    if not count:
        return []
    stack = np.repeat(np.array(values, dtype=np.float64).T[None], count, axis=0)
    for k, (column, index, value) in enumerate(candidates):
        stack[k, index, column] = value
    rpy = stack[:, :, :3]
    full = np.linalg.matrix_rank(rpy) >= 3
    uniform = (stack[:, :, 3] == stack[:, :1, 3]).all(axis=1)
    four = ~uniform & (np.linalg.matrix_rank(stack) == 4)
    d = np.empty(stack.shape[:2])
    if four.any():
        d[four] = np.abs(np.linalg.pinv(stack[four])[:, 2])
    if not four.all():
        d[~four] = np.abs(np.linalg.pinv(rpy[~four])[:, 2])
    low, high = d.min(axis=1), d.max(axis=1)
    spread = np.divide(high, low, out=np.full(count, np.inf), where=low > 0)
    return [bool(ok) for ok in full & (low > 0) & (spread <= _UNIFORMITY_SCREEN)]


STACKED_DISTANCE = 0.05
"""Two rotors closer than this (in longest arms) are at one place."""


def _stacked(positions: list[list[float]], spins: tuple[int, ...]) -> bool:
    """Whether two rotors of the same spin sit at one place: no vehicle stacks two rotors that
    turn the same way (coaxial pairs turn opposite ways), so such a repair is not a layout."""
    reach = max(math.hypot(x, y) for x, y in positions) or 1.0
    count = len(positions)
    for i in range(count):
        for j in range(i + 1, count):
            if spins[i] != spins[j]:
                continue
            gap = math.hypot(positions[i][0] - positions[j][0], positions[i][1] - positions[j][1])
            if gap < STACKED_DISTANCE * reach:
                return True
    return False


def search(values: Sequence[Sequence[int]], scale: int) -> list[Repair]:
    """Every single-entry repair that makes the table fit a layout exactly, in column order.

    A candidate must pass the cheaper tests (the screen, a full rank, no stacked rotors) before
    the costlier ones: the best fit of every survivor at once, then the hover."""
    import numpy as np  # noqa: PLC0415 (the mixing math, only for a table)

    from airlint.math import mixmath  # noqa: PLC0415 (the mixing math, only for a table)

    candidates = _candidates(values, scale)
    tried = []  # the screened candidates, as tables
    for (column, index, value), screened in zip(candidates, _screened(values, candidates)):
        if screened:
            changed = [list(c) for c in values]
            changed[column][index] = value
            roll, pitch, yaw, thrust = (tuple(c) for c in changed)
            tried.append((column, index, value, mixmath.Table(roll, pitch, yaw, thrust, scale)))
    layouts = []  # those with a full-rank layout and no stacked rotors
    implied = mixmath.implied_layouts([table for *_, table in tried])
    for (column, index, value, _), layout in zip(tried, implied):
        if layout is None:
            continue
        positions = layout.positions
        full = layout.rank == 3 and np.isfinite(positions).all()
        if full and not _stacked(positions.tolist(), layout.spins):
            layouts.append((column, index, value, layout))
    if not layouts:
        return []
    best = mixmath.best_errors(
        np.array([layout.table.as_array() for *_, layout in layouts]),
        np.array([layout.positions[:, 0] for *_, layout in layouts]),
        np.array([layout.positions[:, 1] for *_, layout in layouts]),
        np.array([layout.spins for *_, layout in layouts]),
        scale,
    )
    repairs = []
    for (column, index, value, layout), error in zip(layouts, best):
        if error is None or error > ENTRY_TOLERANCE:
            continue
        alone = mixmath.implied_layout(*layout.table.columns, scale)  # the repair's own reading
        if not alone.hover_feasible():
            continue
        readback = alone.readback(True, alone.fits())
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
