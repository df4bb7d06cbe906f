"""The geometry judgements of every mixing table of a file, computed once and shared by the
AL2xx rules: which stage a table reaches, and what each stage found.

A table whose all-zero axes are all driven by command laws outside the mixer (a tricopter's tail
servo, a quadshot's elevons) is not judged. A table of rank < 3, or whose SCALE is unusable
(AL110), is judged no further. A table with a declared layout is compared with it; otherwise with
the layout read back from it, and only a table that fits its implied layout has its spins and
hover judged.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from functools import cached_property, lru_cache
from typing import TYPE_CHECKING, Protocol

from airlint.analysis import readback as fitting
from airlint.analysis import repairs
from airlint.analysis.repairs import Repair
from airlint.analysis.tables import (
    Columns,
    axes_outside_mixer,
    columns_of,
    declared_layout,
    miscounted_columns,
    yaw_subset,
    zero_axes,
)
from airlint.math.conventions import ENTRY_TOLERANCE
from airlint.math.layout import Geometry
from airlint.model.airframe import Airframe
from airlint.model.mixing import mixing_tables

if TYPE_CHECKING:
    from airlint.math.mixmath import Fit, ImpliedRotors, Readback  # numpy: only for a table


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


def unbalanced(values: list[list[int]]) -> list[ColumnSum]:
    """The roll, pitch and yaw columns of ``values`` that do not sum to zero, beyond the half a
    unit per motor that rounding allows."""
    count = len(values[0])
    return [
        ColumnSum(axis, sum(values[axis]))
        for axis in range(3)
        if abs(sum(values[axis])) > count / 2
    ]


def driven_dependent(values: list[list[int]], zero: set[int]) -> bool:
    """Whether the roll, pitch and yaw columns not in ``zero`` and the thrust column are
    linearly dependent: a command on one of those axes then moves the motors as some mix of
    the others does, and has no moment of its own whatever the layout."""
    from airlint.math.mixmath import rank_and_condition  # noqa: PLC0415 (numpy: only for a table)

    driven = [values[axis] for axis in range(3) if axis not in zero] + [values[3]]
    rank, _ = rank_and_condition(driven)
    return rank < len(driven)


@dataclass
class Implied:
    """A full-rank table judged against the layout read back from it."""

    values: list[list[int]]
    readback: Readback
    best: Fit | None
    consistent: bool  # fits its implied layout within implied_tolerance
    sums: list[ColumnSum]
    searched: bool  # whether single-entry repairs were searched
    repairs: list[Repair] = field(default_factory=list)
    coaxial: ImpliedRotors | None = None  # per-rotor factors that explain an inconsistent table

    @property
    def reported_columns(self) -> set[int]:
        """Columns a finding points at: unbalanced roll/pitch/yaw, and a non-uniform thrust."""
        columns = {s.axis for s in self.sums}
        if len(set(self.values[3])) > 1:
            columns.add(3)
        return columns

    @property
    def relevant_repairs(self) -> list[Repair]:
        """The repairs in columns that a finding points at: those a message can name."""
        return [r for r in self.repairs if r.column in self.reported_columns]

    @property
    def unique_repair(self) -> Repair | None:
        relevant = self.relevant_repairs
        return relevant[0] if len(relevant) == 1 else None

    @property
    def unexplained(self) -> bool:
        """Fits no layout, neither coaxial thrust factors nor a single-entry repair explain why."""
        return not self.consistent and self.coaxial is None and not self.relevant_repairs


def judge_implied(values: list[list[int]], scale: int, readback: Readback) -> Implied:
    """Judge a full-rank table against its implied layout: fit, column sums, repairs."""
    tolerance = fitting.implied_tolerance(values, scale)
    best = fitting.best_fit(values, scale, readback)
    if best is None or best.max_error > tolerance:
        readback = fitting.refined(values, scale, readback)
        if readback.fits and (best is None or readback.fits[0].max_error < best.max_error):
            best = readback.fits[0]
    consistent = best is not None and best.max_error <= tolerance
    count = len(values[0])
    sums = unbalanced(values)
    coaxial = (  # coaxial frames are small; the factor fit is quadratic in the motors
        None
        if consistent or count > repairs.MAX_REPAIR_MOTORS
        else coaxial_factors(values, scale, tolerance)
    )
    searched = not consistent and coaxial is None and count <= repairs.MAX_REPAIR_MOTORS
    implied = Implied(values, readback, best, consistent, sums, searched, coaxial=coaxial)
    if searched and implied.reported_columns:
        implied.repairs = repairs.search(values, scale)
    return implied


def coaxial_factors(values: list[list[int]], scale: int, tolerance: float) -> ImpliedRotors | None:
    """The rotors the table implies when coaxial rotors in a wake explain it
    (:meth:`~airlint.math.mixmath.ImpliedRotors.coaxial_explained`) within ``tolerance``."""
    from airlint.math import mixmath  # noqa: PLC0415 (the mixing math, only for a table)

    rotors = mixmath.implied_rotors(values[0], values[1], values[2], values[3], scale)
    if rotors is None or not rotors.fits or rotors.fits[0].max_error > tolerance:
        return None
    return rotors if rotors.coaxial_explained() else None


@dataclass
class TableJudgement:
    """What the geometry rules read of one table: its columns, and its read-back and fits."""

    columns: Columns
    declared: Geometry | None
    readback: Readback | None = None  # None: not judged (its zero axes are driven elsewhere)
    comparison: fitting.Comparison | None = None  # with the declared layout, same rotor count
    implied: Implied | None = None  # with the implied layout, when none is declared
    unjudged_sums: list[ColumnSum] = field(default_factory=list)
    """For a table not judged because its zero axes are driven outside the mixer: the axes it
    drives whose column does not sum to zero (thrust changes with them, whatever the layout)."""
    unjudged_dependent: bool = False
    """For such a table: the columns it drives and THRUST_COEF are linearly dependent, so one
    of those axes makes no moment of its own, whatever the layout."""

    @property
    def full_rank(self) -> bool:
        return self.readback is not None and self.readback.rank >= 3

    @cached_property
    def dependent(self) -> bool:
        """For a table read back with full rank: its four columns are linearly dependent, so
        an axis makes no moment of its own whatever the layout (a ``+`` quad whose side motors
        share their roll sign rolls with thrust and yaw only)."""
        return self.full_rank and driven_dependent(self.columns.values, set())

    @property
    def repaired(self) -> Repair | None:
        """The one single-entry repair that AL202 or AL207 names (it makes the table fit a
        layout exactly), or None."""
        implied = self.implied
        return None if implied is None or implied.coaxial is not None else implied.unique_repair

    @property
    def beyond_scale(self) -> dict[int, int]:
        """For each column that AL202 (roll, pitch, yaw) or AL207 (thrust) reports with no
        repair to name: the index of its one entry beyond SCALE, when every other entry is
        within it (a digit typo, 526 for 256): that finding names it, and AL106 leaves it."""
        implied = self.implied
        if implied is None or implied.coaxial is not None:
            return {}
        named = {repair.column for repair in implied.relevant_repairs}
        axes = [column.axis for column in implied.sums if column.axis not in named]
        thrust = self.columns.values[3]
        if implied.unexplained and not implied.sums and len(set(thrust)) > 1:
            axes += [] if self.thrust_typos else [3]  # AL207's own words, no entry named
        scale, found = self.columns.scale, {}
        for axis in axes:
            values = self.columns.values[axis]
            beyond = [index for index, value in enumerate(values) if abs(value) > scale]
            if len(beyond) == 1:
                found[axis] = beyond[0]
        return found

    @cached_property
    def thrust_typos(self) -> list[int]:
        """The THRUST_COEF entries that AL207 says should be SCALE: in a table that no layout
        gives and no single-entry repair explains, whose roll, pitch and yaw columns sum to
        zero and fit a layout of identical rotors with uniform thrust, those not SCALE."""
        implied = self.implied
        thrust, scale = self.columns.values[3], self.columns.scale
        if implied is None or not implied.unexplained or implied.sums or len(set(thrust)) == 1:
            return []
        if not fitting.uniform_thrust_fits(self.columns):
            return []
        return [index for index, value in enumerate(thrust) if value != scale]

    @property
    def off_fit(self) -> list[tuple[int, int]]:
        """The entries ``(column, index)`` AL203 names: those off the best fit by more than
        ENTRY_TOLERANCE, in a table that no layout of identical rotors gives (and no coaxial
        pairs with thrust factors), whose columns sum to zero, whose implied yaw torques differ
        in magnitude beyond YAW_UNIFORMITY_LIMIT, and whose yaw is not left to some rotors on
        purpose."""
        implied = self.implied
        if implied is None or implied.coaxial is not None or not implied.unexplained:
            return []
        if implied.sums or implied.readback.yaw_uniformity <= YAW_UNIFORMITY_LIMIT:
            return []  # a column that does not sum to zero: AL202 reports the table once
        if self.thrust_typos:
            return []  # uniform thrust makes it fit: AL207 names the thrust entries
        best = implied.best
        if best is None or yaw_subset(self.columns.values):
            return []
        errors = best.errors
        return [
            (column, index)
            for column in range(4)
            for index in range(errors.shape[0])
            if abs(errors[index][column]) > ENTRY_TOLERANCE
        ]

    @property
    def doubted(self) -> frozenset[tuple[int, int]]:
        """The entries ``(column, index)`` that AL202's findings on this table make doubtful:
        those its repairs would change, and every entry of a column it reports with no repair
        to name (the table fits no layout, or is not read back: any entry may be the typo);
        every roll, pitch and yaw entry of a table AL201 reports (its columns are dependent:
        which of them is wrong is not known); and the entries AL203 names (:attr:`off_fit`)
        and AL207 names (:attr:`thrust_typos`)."""
        count = self.columns.count
        doubted = {(c.axis, i) for c in self.unjudged_sums for i in range(count)}
        values = self.columns.values
        if self.unjudged_dependent:  # AL201's: which driven column is wrong is not known
            driven = [axis for axis in range(3) if any(values[axis])]
            doubted.update((axis, i) for axis in driven for i in range(count))
        if self.readback is not None and self.readback.rank < 3:  # AL201's, as above
            doubted.update((axis, i) for axis in range(3) for i in range(count))
        doubted.update(self.off_fit)  # AL203's
        doubted.update((3, index) for index in self.thrust_typos)  # AL207's
        implied = self.implied
        if implied is not None:
            repairs = implied.relevant_repairs  # those its findings name
            doubted.update((r.column, r.index) for r in repairs)
            if not implied.consistent and implied.coaxial is None:
                named = {r.column for r in repairs}
                for column in implied.sums:  # AL202's columns
                    if column.axis not in named:
                        doubted.update((column.axis, i) for i in range(count))
        return frozenset(doubted)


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
                judgement.unjudged_sums = unbalanced(columns.values)
                judgement.unjudged_dependent = driven_dependent(columns.values, zero)
                continue
        _judge(judgement)
    return judgements


@dataclass
class CountJudgement:
    """A table whose arrays agree in length but not with NB_MOTOR (AL101), against its declared
    layout. ``against`` says which rows meet which rotors: ``arrays`` (the layout has as many
    rotors as the arrays: all rows, all rotors), ``nb_motor`` (the layout has NB_MOTOR rotors:
    the first rows, as many as both have, with the first rotors) or ``neither`` (no count
    matches: ``comparison`` is None)."""

    columns: Columns
    declared: Geometry
    nb_motor: int
    against: str
    comparison: fitting.Comparison | None

    @property
    def rows(self) -> int:
        """How many rows are compared."""
        return min(self.columns.count, len(self.declared.rotors))


def judge_miscounted(subject: Subject) -> list[CountJudgement]:
    """The tables with a declared layout whose NB_MOTOR the arrays contradict (AL101), each
    compared with it as far as the counts allow, in document order.

    The mixer compiles NB_MOTOR rows: missing ones are zero, extra ones are dropped. Rows that
    the layout has rotors for are compared with them: which rows is the layout's choice, not
    airlint's guess of which count is right. The rank is not judged (AL201 judges it once the
    count is settled): an entry the layout contradicts is wrong whatever the rank."""
    judgements = []
    for table in mixing_tables(subject.airframe):
        columns = miscounted_columns(table)
        declared = None if columns is None else declared_layout(subject.geometry, table)
        if columns is None or declared is None:
            continue
        zero = zero_axes(columns.values)
        if zero and zero <= axes_outside_mixer(subject.airframe):
            continue
        assert table.nb_motor is not None  # a miscounted table has one
        nb_motor, rotors = int(table.nb_motor), len(declared.rotors)
        if rotors == columns.count:
            against, comparison = "arrays", fitting.Comparison(columns, declared)
        elif rotors == nb_motor:
            rows = min(columns.count, rotors)
            first = Columns(table, [column[:rows] for column in columns.values], columns.scale)
            against, comparison = "nb_motor", fitting.Comparison(first, declared, first=True)
        else:
            against, comparison = "neither", None
        judgements.append(CountJudgement(columns, declared, nb_motor, against, comparison))
    return judgements


def _judge(judgement: TableJudgement) -> None:
    columns = judgement.columns
    key = tuple(tuple(column) for column in columns.values)
    readback = _read_back(key, columns.scale)
    judgement.readback = readback
    if readback.rank < 3 or not columns.scale_known:
        return  # a bad SCALE (AL110): the shape is judged, the gains are not
    if judgement.declared is not None:
        if len(judgement.declared.rotors) == columns.count:
            judgement.comparison = fitting.Comparison(columns, judgement.declared)
        return
    judgement.implied = _implied(key, columns.scale)


YAW_UNIFORMITY_LIMIT = 1.1
"""The largest ratio of the implied rotors' yaw torque magnitudes that a layout of identical
rotors is taken to give (AL203)."""


TABLES_KEPT = 256
"""How many distinct tables' judgements a process keeps. A fleet's airframes share a few tables
(the corpus's 205 are 42 distinct ones): each is read back and judged once, not once per file."""


@lru_cache(maxsize=TABLES_KEPT)
def _read_back(values: tuple[tuple[int, ...], ...], scale: int) -> Readback:
    """:func:`fitting.read_back` of a table, its arrays made read-only: it is shared."""
    readback = fitting.read_back(values, scale)
    _freeze(readback)
    return readback


@lru_cache(maxsize=TABLES_KEPT)
def _implied(values: tuple[tuple[int, ...], ...], scale: int) -> Implied:
    """:func:`judge_implied` of a full-rank table, its arrays made read-only: it is shared."""
    implied = judge_implied([list(column) for column in values], scale, _read_back(values, scale))
    _freeze(implied.readback, implied.best)
    return implied


def _freeze(readback: Readback, *fits: Fit | None) -> None:
    """Make the arrays of ``readback`` and of ``fits`` read-only."""
    arrays = [readback.positions]
    for fit in (*readback.fits, *fits):
        if fit is not None:
            arrays += [fit.expected, fit.errors]
    for array in arrays:
        array.setflags(write=False)
