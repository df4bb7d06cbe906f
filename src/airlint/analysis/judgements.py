"""The geometry judgements of every mixing table of a file, computed once and shared by the
AL2xx rules: which stage a table reaches, and what each stage found.

A table whose all-zero axes are all driven by command laws outside the mixer (a tricopter's tail
servo, a quadshot's elevons) is not judged. A table of rank < 3 is judged no further. A table with
a declared layout is compared with it; otherwise with the layout read back from it, and only a
table that fits its implied layout has its spins and hover judged.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Protocol

from airlint.analysis import readback as fitting
from airlint.analysis import repairs
from airlint.analysis.tables import (
    Columns,
    axes_outside_mixer,
    columns_of,
    declared_layout,
    zero_axes,
)
from airlint.model.mixing import mixing_tables

if TYPE_CHECKING:
    from airlint.math.layout import Geometry
    from airlint.math.mixmath import Fit, Readback
    from airlint.model.airframe import Airframe


class Subject(Protocol):
    """What the judgements need of a lint context."""

    @property
    def airframe(self) -> Airframe: ...

    @property
    def geometry(self) -> Geometry | None: ...


@dataclass
class ColumnSum:
    """A roll, pitch or yaw column that does not sum to zero (beyond half a unit per motor)."""

    axis: int
    total: int
    searched: bool  # whether a single-entry repair was searched
    repair: tuple[int, int] | None  # (index, value) that balances it and fits a layout


@dataclass
class TableJudgement:
    columns: Columns
    declared: Geometry | None
    readback: Readback | None = None  # None: not judged (its zero axes are driven elsewhere)
    comparison: fitting.Comparison | None = None  # with the declared layout, same rotor count
    best: Fit | None = None
    consistent: bool = False  # fits its implied layout
    sums: list[ColumnSum] = field(default_factory=list)

    @property
    def full_rank(self) -> bool:
        return self.readback is not None and self.readback.rank >= 3

    @property
    def implied(self) -> bool:
        """Judged against its implied layout (no declared one)."""
        return self.full_rank and self.declared is None

    @property
    def repaired(self) -> bool:
        return any(s.repair is not None for s in self.sums)

    @property
    def unexplained(self) -> bool:
        """Judged against its implied layout, fits none, and no single-entry repair explains it."""
        return self.implied and not self.consistent and not self.repaired


def judge_tables(subject: Subject) -> list[TableJudgement]:
    """Every judgeable mixing table of the file, in document order."""
    judgements = []
    outside: set[int] | None = None
    for table in mixing_tables(subject.airframe):
        columns = columns_of(table)
        if columns is None:
            continue
        judgement = TableJudgement(columns, declared_layout(subject.geometry, table))
        judgements.append(judgement)
        zero = zero_axes(columns.values)
        if zero:
            if outside is None:
                outside = axes_outside_mixer(subject.airframe)
            if zero <= outside:
                continue
        _judge(judgement)
    return judgements


def _judge(judgement: TableJudgement) -> None:
    columns = judgement.columns
    readback = fitting.read_back(columns.values, columns.scale)
    judgement.readback = readback
    if readback.rank < 3:
        return
    if judgement.declared is not None:
        if len(judgement.declared.rotors) == columns.count:
            judgement.comparison = fitting.Comparison(columns, judgement.declared)
        return
    best = fitting.best_fit(columns, readback)
    judgement.best = best
    judgement.consistent = best is not None and best.max_error <= fitting.implied_tolerance(
        columns.values, columns.scale
    )
    count = columns.count
    for axis in range(3):
        total = sum(columns.values[axis])
        if abs(total) <= count / 2:
            continue
        searched = not judgement.consistent and count <= repairs.MAX_REPAIR_MOTORS
        repair = (
            repairs.balancing_repair(columns.values, columns.scale, axis, total)
            if searched
            else None
        )
        judgement.sums.append(ColumnSum(axis, total, searched, repair))
