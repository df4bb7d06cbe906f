"""Single-entry repairs: one entry of a table changed so that it fits a layout of identical rotors.

A sign typo or a hand-edited entry spoils a table that otherwise comes from a real layout. When
changing one entry makes the whole table fit, that change is the likely repair.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence
from typing import TYPE_CHECKING

from airlint.analysis.readback import TOLERANCE, implied_tolerance

if TYPE_CHECKING:
    from airlint.math.mixmath import Readback

MAX_REPAIR_MOTORS = 32
"""Single-entry repairs (one read-back per entry, quadratic in the motor count) are searched only
in tables up to this size."""


def single_entry_repairs(
    values: Sequence[Sequence[int]], scale: int, axis: int, total: int
) -> Iterator[tuple[int, int, list[list[int]], Readback]]:
    """For each entry of column ``axis`` (which sums to ``total``): the value that balances the
    column, the table with it, and that table's read-back, when it has rank 3 and fits."""
    from airlint.math import mixmath

    for index, value in enumerate(values[axis]):
        candidate = [list(column) for column in values]
        candidate[axis][index] = value - total
        try:
            readback = mixmath.read_back(
                candidate[0], candidate[1], candidate[2], candidate[3], scale
            )
        except ValueError:  # mixmath.LayoutError included
            continue
        if readback.rank == 3 and readback.fits:
            yield index, value - total, candidate, readback


def balancing_repair(
    values: Sequence[Sequence[int]], scale: int, axis: int, total: int
) -> tuple[int, int] | None:
    """The first entry whose change balances column ``axis`` and makes the table fit a layout
    within :func:`implied_tolerance`: ``(index, value)``."""
    for index, value, candidate, readback in single_entry_repairs(values, scale, axis, total):
        if readback.fits[0].max_error <= implied_tolerance(candidate, scale):
            return index, value
    return None


def exact_repair(values: list[list[int]], scale: int) -> tuple[int, int, int, Readback] | None:
    """One entry whose change balances its column and makes the table fit a layout exactly:
    ``(column, index, value, readback)``, or None."""
    count = len(values[0])
    for axis in range(3):
        total = sum(values[axis])
        if abs(total) <= count / 2:
            continue
        for index, value, _, readback in single_entry_repairs(values, scale, axis, total):
            if readback.fits[0].max_error <= TOLERANCE:
                return axis, index, value, readback
    return None
