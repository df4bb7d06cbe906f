"""Geometry rules (AL2xx): does the table come from a real rotor layout, and from the declared one?

A table is judged as mixing-math.md §4 describes: the layout it implies is read back, its spins
are snapped to ±1, the table is recomputed under every normalization and model, and the best fit
is kept. With a declared layout (``--geometry``, a sidecar ``<stem>.geometry.toml``, or the preset
that TYPE names) the table is compared with that layout instead.
"""

from __future__ import annotations

import re
from collections.abc import Iterator, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from airlint.findings import Fix, Severity
from airlint.model.mixing import ARRAY_NAMES, MixingTable, mixing_tables
from airlint.rules.base import Rule
from airlint.source.edits import replace_entry

if TYPE_CHECKING:
    from airlint.math.layout import Geometry
    from airlint.math.mixmath import Fit, FloatArray, Readback
    from airlint.model.coefs import CoefArray
    from airlint.rules.base import Context

TOLERANCE = 1.0 + 1e-6
"""A table agrees with a layout when every entry is within ±1 of the exact value."""
YAW_UNIFORMITY_LIMIT = 1.1
MAX_REPAIR_MOTORS = 32
"""AL202 looks for a single-entry repair (one read-back per entry, quadratic in the motor count)
only in tables up to this size; beyond it the message says that the search was skipped."""
AXES = ("roll", "pitch", "yaw")


class UncontrollableTable(Rule):
    """The table has rank < 3, so some axis cannot be controlled.

    What it does: computes the rank of the roll, pitch and yaw columns.

    Why it matters: an all-zero yaw column, two identical columns or an all-zero table leaves the
    vehicle with no authority on an axis; it will not fly.

    Failing example::

        <define name="YAW_COEF" value="{ 0, 0, 0, 0 }"/>

    Passing example::

        <define name="YAW_COEF" value="{ -128, 128, -128, 128 }"/>

    Fix safety: no automatic fix.
    """

    code = "AL201"
    name = "uncontrollable-table"
    severity = Severity.ERROR


class ThrustCoupling(Rule):
    """A roll, pitch or yaw column does not sum to zero, so that axis changes total thrust.

    What it does: sums each of ROLL_COEF, PITCH_COEF and YAW_COEF. Rounding allows half a unit
    per motor; anything beyond is reported. When changing a single entry balances the column and
    makes the whole table fit a layout, the message names that entry and value.

    Why it matters: a roll command then also climbs or sinks. This is the symptom of a sign typo,
    and also of a 3-row table (the seed's method) for a layout whose rotor centroid is off the CG
    or whose spins do not balance; the thrust-decoupled 4-row model avoids it.

    Failing example (the seed's typo)::

        <define name="ROLL_COEF" value="{ 25, -25, 97, -97, 72, 72}"/>

    Passing example::

        <define name="ROLL_COEF" value="{ 25, -25, 97, -97, 72, -72}"/>

    Fix safety: no automatic fix without a declared layout; with one, AL204 fixes the entries.
    """

    code = "AL202"
    name = "thrust-coupling"
    severity = Severity.WARNING


class InconsistentYaw(Rule):
    """The implied yaw row is not of uniform magnitude: no layout of identical rotors gives this table.

    What it does: reads the layout back from the table; each rotor's implied reaction torque
    must have the same magnitude. It reports when it does not and no layout fits the table.

    Why it matters: hand-edited yaw entries (a motor given half the yaw authority, a swapped
    pair) make yaw commands leak into roll and pitch.

    Failing example::

        <define name="YAW_COEF" value="{ -128, 128, -64, 128 }"/>

    Passing example::

        <define name="YAW_COEF" value="{ -128, 128, -128, 128 }"/>

    Fix safety: no automatic fix without a declared layout.
    """

    code = "AL203"
    name = "inconsistent-yaw"
    severity = Severity.WARNING


class TableGeometryMismatch(Rule):
    """An entry differs by more than ±1 from the table recomputed from the declared layout.

    What it does: with a declared layout (``--geometry``, a sidecar ``<stem>.geometry.toml``, or
    the preset that TYPE names) it recomputes the table under the normalization and model that fit
    the file best, at the file's SCALE, and reports each array with wrong entries, giving the
    expected value of each.

    Why it matters: a wrong sign or a swapped motor in the table is a crash on take-off.

    Failing example (seed hexa declared)::

        <define name="ROLL_COEF" value="{ 25, -25, 97, -97, 72, 72}"/>

    Passing example::

        <define name="ROLL_COEF" value="{ 25, -25, 97, -97, 72, -72}"/>

    Fix safety: safe; the wrong entries (and only those) are replaced by the recomputed values
    under the file's own convention and SCALE, keeping the column widths.
    """

    code = "AL204"
    name = "table-geometry-mismatch"
    severity = Severity.ERROR


class SpinImbalance(Rule):
    """The implied or declared layout has unequal numbers of CW and CCW rotors.

    What it does: counts the spins the yaw column implies (or the declared layout states).

    Why it matters: with unbalanced spins hovering needs a permanent yaw correction, and a 3-row
    table couples yaw with thrust.

    Failing example::

        <define name="YAW_COEF" value="{ -128, 128, -128, -128 }"/>

    Passing example::

        <define name="YAW_COEF" value="{ -128, 128, -128, 128 }"/>

    Fix safety: no automatic fix.
    """

    code = "AL205"
    name = "spin-imbalance"
    severity = Severity.WARNING


class HoverInfeasible(Rule):
    """No set of non-negative rotor thrusts holds the layout level in hover.

    What it does: solves for thrusts t ≥ 0 that give zero roll, pitch and yaw moment on the
    implied (or declared) layout. None exist when the CG lies outside the rotors' support.

    Why it matters: the vehicle cannot hover; the mixer saturates from take-off.

    Failing example (every rotor ahead of the CG)::

        <define name="PITCH_COEF" value="{ 256, 256, 128, 128 }"/>

    Passing example::

        <define name="PITCH_COEF" value="{ 256, 256, -256, -256 }"/>

    Fix safety: no automatic fix.
    """

    code = "AL206"
    name = "hover-infeasible"
    severity = Severity.ERROR


class ThrustInconsistent(Rule):
    """THRUST_COEF entries that no layout of identical rotors explains with the other columns.

    What it does: under the uniform-thrust convention every entry must be SCALE; under the 4-row
    model the thrust column must match the one the implied layout gives. It names the entries
    that do not, and what they should be.

    Why it matters: a hand-lowered pair (``{256, 256, 230, 230}``) tilts the vehicle at every
    thrust change and fights the attitude loop.

    Failing example::

        <define name="THRUST_COEF" value="{ 256, 256, 230, 230 }"/>

    Passing example::

        <define name="THRUST_COEF" value="{ 256, 256, 256, 256 }"/>

    Fix safety: no automatic fix without a declared layout.
    """

    code = "AL207"
    name = "thrust-inconsistent"
    severity = Severity.WARNING


@dataclass
class _Columns:
    table: MixingTable
    values: list[list[int]]
    scale: int

    def array(self, column: int) -> CoefArray:
        array = self.table.arrays[ARRAY_NAMES[column]]
        assert array is not None
        return array


def check(context: Context) -> None:
    for table in mixing_tables(context.airframe):
        columns = _columns(table)
        if columns is None:
            continue
        declared = _declared_layout(context, table)
        _check_table(context, columns, declared)


def _columns(table: MixingTable) -> _Columns | None:
    if table.type_define is not None and table.preset_name is None:
        return None  # AL104
    values = table.columns()
    scale = table.scale
    if values is None or scale is None or scale <= 0 or scale != int(scale):
        return None
    if table.nb_motor is not None and table.nb_motor != len(values[0]):
        return None  # AL101
    return _Columns(table, values, int(scale))


def _declared_layout(context: Context, table: MixingTable) -> Geometry | None:
    if context.geometry is not None:
        return context.geometry
    if table.preset_name is not None:
        from airlint.math.geometry import PRESETS
        from airlint.math.layout import Geometry, Rotor

        geometry = PRESETS[table.preset_name].geometry
        if table.reverse:
            rotors = tuple(Rotor(r.x, r.y, -r.spin, r.name) for r in geometry.rotors)
            return Geometry(rotors, source=f"{table.preset_name} with REVERSE")
        return geometry
    return None


def _check_table(context: Context, columns: _Columns, declared: Geometry | None) -> None:
    from airlint.math import mixmath

    roll, pitch, yaw, thrust = columns.values
    zero = {axis for axis in range(3) if not any(columns.values[axis])}
    if zero and zero <= _axes_outside_mixer(context):
        return  # e.g. a tricopter's tail servo or a quadshot's elevons take that axis
    readback = mixmath.read_back(roll, pitch, yaw, thrust, columns.scale)
    if readback.rank < 3:
        _report_rank(context, columns, readback.rank)
        return
    if declared is not None:
        _check_declared(context, columns, declared)
        return
    best = _best_fit(columns, readback)
    consistent = best is not None and best.max_error <= implied_tolerance(
        columns.values, columns.scale
    )
    repaired = _check_sums(context, columns, consistent)
    if consistent:  # the implied layout is only worth judging when the table fits it
        _check_spins(context, columns, readback.spins, "implied")
        if not readback.hover_feasible:
            _report_hover(context, columns, "implied")
    if consistent or repaired:
        return  # a fitting table, or one whose cause AL202 has named
    if readback.yaw_uniformity > YAW_UNIFORMITY_LIMIT:
        _report_yaw(context, columns, readback.yaw_uniformity)
    _check_thrust(context, columns)


def _report_yaw(context: Context, columns: _Columns, uniformity: float) -> None:
    yaw = columns.values[2]
    silent = [str(i) for i, value in enumerate(yaw) if value == 0]
    if silent:
        one = len(silent) == 1
        detail = (
            f"YAW_COEF[{', '.join(silent)}] {'is' if one else 'are'} 0, so "
            f"{'that rotor makes' if one else 'those rotors make'} no reaction torque"
        )
    else:
        factor = f"{uniformity:.2f}" if uniformity < 100 else "more than 100"
        detail = f"the implied yaw torques differ by a factor {factor} between rotors"
    define = columns.table.entry_define("YAW_COEF")
    context.report(
        InconsistentYaw,
        define.element.start,
        define.element.end,
        f"{detail}; identical rotors all give the same yaw torque magnitude",
    )


def implied_tolerance(values: Sequence[Sequence[int]], scale: int) -> float:
    """How far a table may be from its refit to the layout read back from it.

    Rounding each entry by up to 0.5 perturbs the implied layout too: the more so the smaller a
    column's entries are next to the largest entry of the table, and the worse the layout is
    conditioned, which a slack of 1% of SCALE covers. A sign typo or a hand-edited entry is off
    by tens of units.
    """
    peaks = [max(abs(v) for v in column) for column in values[:3]]
    return 1.0 + 0.5 * max(peaks) / max(min(peaks), 1) + 0.01 * scale


def _axes_outside_mixer(context: Context) -> set[int]:
    """Axes whose command the command laws use directly: ``@YAW``, ``values[COMMAND_YAW]``, or a
    command of the axis's own for control surfaces such as ``@YAW_AERO``."""
    text = " ".join(law.value or "" for law in context.airframe.laws if law.kind in ("set", "let"))
    return {
        axis
        for axis, name in enumerate(("ROLL", "PITCH", "YAW"))
        if re.search(rf"(@|COMMAND_){name}\w*\b", text)
    }


def _best_fit(columns: _Columns, readback: Readback) -> Fit | None:
    """The best fit over readbacks from all four columns and from roll/pitch/yaw alone."""
    import numpy as np

    from airlint.math import mixmath

    candidates = list(readback.fits)
    roll, pitch, yaw, thrust = columns.values
    if len(set(thrust)) > 1:
        uniform = mixmath.read_back(roll, pitch, yaw, [columns.scale] * len(thrust), columns.scale)
        for fit in uniform.fits:
            errors = _errors_against(columns, fit.expected)
            candidates.append(
                mixmath.Fit(
                    fit.normalization, fit.model, fit.expected, errors, float(np.abs(errors).max())
                )
            )
    return min(candidates, key=lambda fit: fit.max_error, default=None)


def _errors_against(columns: _Columns, expected: FloatArray) -> FloatArray:
    import numpy as np

    actual = np.array(columns.values, dtype=float).T
    return np.asarray(actual - expected, dtype=np.float64)


def _report_rank(context: Context, columns: _Columns, rank: int) -> None:
    zero = [ARRAY_NAMES[i] for i in range(3) if not any(columns.values[i])]
    why = (
        f"{', '.join(zero)} {'is' if len(zero) == 1 else 'are'} all zero"
        if zero
        else "the roll, pitch and yaw columns are linearly dependent"
    )
    element = columns.table.section.element
    context.report(
        UncontrollableTable,
        element.start,
        element.end,
        f"the table has rank {rank} < 3 ({why}): some axis cannot be controlled",
    )


def _check_sums(context: Context, columns: _Columns, consistent: bool) -> bool:
    """Report columns that do not sum to zero; returns whether a single-entry repair was named."""
    repaired = False
    count = len(columns.values[0])
    for axis in range(3):
        total = sum(columns.values[axis])
        if abs(total) <= count / 2:
            continue
        name = ARRAY_NAMES[axis]
        define = columns.table.entry_define(name)
        message = f"{name} sums to {total}, not 0: a {AXES[axis]} command changes total thrust"
        searched = not consistent and count <= MAX_REPAIR_MOTORS
        repair = _single_entry_repair(columns, axis, total) if searched else None
        if repair is not None:
            repaired = True
            index, value = repair
            message += f"; {name}[{index}] = {value} would balance it and fit a layout exactly"
        elif consistent:
            message += (
                " (a 3-row table of a layout with the centroid off the CG or unbalanced spins)"
            )
        elif not searched:
            message += (
                f" (no single-entry repair was searched: the table has {count} motors, "
                f"more than {MAX_REPAIR_MOTORS})"
            )
        context.report(ThrustCoupling, define.element.start, define.element.end, message)
    return repaired


def _single_entry_repair(columns: _Columns, axis: int, total: int) -> tuple[int, int] | None:
    """The one entry whose change balances the column and makes the table fit a layout."""
    for index, value, candidate, readback in single_entry_repairs(
        columns.values, columns.scale, axis, total
    ):
        if readback.fits[0].max_error <= implied_tolerance(candidate, columns.scale):
            return index, value
    return None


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


def _check_spins(context: Context, columns: _Columns, spins: Sequence[int], source: str) -> None:
    ccw = sum(1 for spin in spins if spin > 0)
    cw = len(spins) - ccw
    if ccw != cw:
        define = columns.table.entry_define("YAW_COEF")
        context.report(
            SpinImbalance,
            define.element.start,
            define.element.end,
            f"the {source} layout has {cw} CW and {ccw} CCW rotors",
        )


def _report_hover(context: Context, columns: _Columns, source: str) -> None:
    element = columns.table.section.element
    context.report(
        HoverInfeasible,
        element.start,
        element.end,
        f"the {source} layout cannot hover: no non-negative thrusts balance it "
        "(the CG lies outside the rotors' support)",
    )


def _check_thrust(context: Context, columns: _Columns) -> None:
    from airlint.math import mixmath

    roll, pitch, yaw, thrust = columns.values
    scale = columns.scale
    if len(set(thrust)) == 1:
        return
    uniform = mixmath.read_back(roll, pitch, yaw, [scale] * len(thrust), scale)
    define = columns.table.entry_define("THRUST_COEF")
    if uniform.fits and uniform.fits[0].max_error <= implied_tolerance(
        columns.values, columns.scale
    ):
        wrong = ", ".join(f"THRUST_COEF[{i}] is {v}" for i, v in enumerate(thrust) if v != scale)
        message = (
            f"{wrong}; roll, pitch and yaw fit a layout of identical rotors with uniform thrust, "
            f"so {'it' if wrong.count(',') == 0 else 'they'} should be {scale} (SCALE)"
        )
    else:
        message = (
            "no layout of identical rotors explains THRUST_COEF together with the other columns"
        )
    context.report(ThrustInconsistent, define.element.start, define.element.end, message)


def _check_declared(context: Context, columns: _Columns, declared: Geometry) -> None:
    from airlint.math import mixmath

    count = len(columns.values[0])
    source = declared.source or "the declared layout"
    if len(declared.rotors) != count:
        define = columns.table.entry_define("ROLL_COEF")
        context.report(
            TableGeometryMismatch,
            define.element.start,
            define.element.end,
            f"the table has {count} motors; {source} has {len(declared.rotors)} rotors",
        )
        return
    roll, pitch, yaw, thrust = columns.values
    table = mixmath.Table(tuple(roll), tuple(pitch), tuple(yaw), tuple(thrust), columns.scale)
    fits = mixmath.fits_for(table, declared.xs, declared.ys, declared.spins)
    _check_spins(context, columns, declared.spins, "declared")
    if not mixmath.hover_feasible(declared.xs, declared.ys, declared.spins):
        _report_hover(context, columns, "declared")
    if not fits or fits[0].max_error <= TOLERANCE:
        return
    # the file's convention: the one that most entries agree with (a typo spoils the max error)
    natural = "3dof" if len(set(thrust)) == 1 else "4dof"
    best = min(
        fits,
        key=lambda fit: (
            int((abs(fit.errors) > TOLERANCE).sum()),
            fit.max_error,
            fit.model != natural,
        ),
    )
    convention = f"{best.normalization} normalization, {best.model} model, SCALE {columns.scale}"
    rounded = mixmath.compute_table(
        declared.xs, declared.ys, declared.spins, best.normalization, columns.scale, best.model
    ).columns
    for column in range(4):
        wrong = [index for index in range(count) if abs(best.errors[index][column]) > TOLERANCE]
        if not wrong:
            continue
        name = ARRAY_NAMES[column]
        array = columns.array(column)
        entries = [array.entries[index] for index in wrong]
        expected = [rounded[column][index] for index in wrong]
        listed = "; ".join(
            f"{name}[{index}] is {entry.text}, the layout implies {value}"
            for index, entry, value in zip(wrong, entries, expected)
        )
        fix = None
        if columns.table.preset_name is None:  # arrays a TYPE overrides are AL103's business
            edits = tuple(replace_entry(context.document, e, v) for e, v in zip(entries, expected))
            plural = "y" if len(wrong) == 1 else "ies"
            fix = Fix("safe", f"set {len(wrong)} {name} entr{plural} from {source}", edits)
        context.report(
            TableGeometryMismatch,
            entries[0].start,
            entries[-1].end,
            f"{listed} (from {source}, {convention})",
            fix,
        )
