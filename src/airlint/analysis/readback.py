"""How well a table fits the layout read back from it, or the layout declared for it.

A table is judged as mixing-math.md §4 describes: the layout it implies is read back, its spins
are snapped to ±1, the table is recomputed under every normalization and model, and the best fit
is kept. With a declared layout the table is compared with that layout instead.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Sequence
from typing import TYPE_CHECKING

from airlint.analysis.tables import Columns
from airlint.math.conventions import ENTRY_TOLERANCE
from airlint.math.layout import Geometry

if TYPE_CHECKING:
    from airlint.math.mixmath import Fit, FloatArray, Readback  # numpy: only for a table

"""A table agrees with a layout when every entry is within ±1 of the exact value."""


def implied_tolerance(values: Sequence[Sequence[int]], scale: int) -> float:
    """How far a table may be from its refit to the layout read back from it.

    Rounding each entry by up to 0.5 perturbs the implied layout too: the more so the smaller a
    column's entries are next to the largest entry of the table, and the worse the layout is
    conditioned, which a slack of 1% of SCALE covers. A sign typo or a hand-edited entry is off
    by tens of units.
    """
    peaks = [max(abs(v) for v in column) for column in values[:3]]
    return 1.0 + 0.5 * max(peaks) / max(min(peaks), 1) + 0.01 * scale


def read_back(values: Sequence[Sequence[int]], scale: int) -> Readback:
    """The layout the four columns imply (:func:`airlint.math.mixmath.read_back`)."""
    from airlint.math import mixmath  # noqa: PLC0415 (the mixing math, only for a table)

    return mixmath.read_back(values[0], values[1], values[2], values[3], scale)


def best_fit(values: Sequence[Sequence[int]], scale: int, readback: Readback) -> Fit | None:
    """The best fit over readbacks from all four columns and from roll/pitch/yaw alone."""
    from airlint.math import mixmath  # noqa: PLC0415 (the mixing math, only for a table)

    candidates = list(readback.fits)
    roll, pitch, yaw, thrust = values
    if len(set(thrust)) > 1:
        uniform = mixmath.read_back(roll, pitch, yaw, [scale] * len(thrust), scale)
        for fit in uniform.fits:
            errors = errors_against(values, fit.expected)
            candidates.append(
                mixmath.Fit(
                    fit.normalization, fit.model, fit.expected, errors, float(abs(errors).max())
                )
            )
    return min(candidates, key=lambda fit: fit.max_error, default=None)


def errors_against(values: Sequence[Sequence[int]], expected: FloatArray) -> FloatArray:
    """The table (columns) minus an n×4 ``expected`` table."""
    errors: FloatArray = table_rows(values) - expected
    return errors


def table_rows(values: Sequence[Sequence[int]]) -> FloatArray:
    """The n×4 table of the four columns, as floats."""
    import numpy as np  # noqa: PLC0415 (the mixing math, only for a table)

    rows: FloatArray = np.array(values, dtype=np.float64).T
    return rows


def uniform_thrust_fits(columns: Columns) -> bool:
    """Whether roll, pitch and yaw fit a layout of identical rotors with uniform thrust."""
    from airlint.math import mixmath  # noqa: PLC0415 (the mixing math, only for a table)

    roll, pitch, yaw, thrust = columns.values
    scale = columns.scale
    uniform = mixmath.read_back(roll, pitch, yaw, [scale] * len(thrust), scale)
    return bool(uniform.fits) and uniform.fits[0].max_error <= implied_tolerance(
        columns.values, columns.scale
    )


class Comparison:
    """A table compared with a declared layout of as many rotors (with ``first``, of at least
    as many: the table's rows with the layout's first rotors), with its rotors' thrust and
    torque factors.

    ``best`` is the file's convention: the fit that most entries agree with (a typo spoils the
    max error), ``rounded`` that fit's integer table, ``wrong`` the entries off by more than
    :data:`ENTRY_TOLERANCE`, by column.
    """

    def __init__(self, columns: Columns, declared: Geometry, first: bool = False) -> None:
        from airlint.math import mixmath  # noqa: PLC0415 (the mixing math, only for a table)

        roll, pitch, yaw, thrust = columns.values
        table = mixmath.Table(tuple(roll), tuple(pitch), tuple(yaw), tuple(thrust), columns.scale)
        ct, km = mixmath.geometry_factors(declared)
        self.fits = mixmath.fits_for(
            table, declared.xs, declared.ys, declared.spins, ct=ct, km=km, first=first
        )
        self.hover_feasible = mixmath.hover_feasible(
            declared.xs, declared.ys, declared.spins, km=km
        )
        self.best: Fit | None = None
        self.rounded: tuple[tuple[int, ...], ...] = ()
        self.wrong: list[list[int]] = [[], [], [], []]
        if not self.fits or self.fits[0].max_error <= ENTRY_TOLERANCE:
            return
        natural = "3dof" if len(set(thrust)) == 1 else "4dof"
        best = min(
            self.fits,
            key=lambda fit: (
                int((abs(fit.errors) > ENTRY_TOLERANCE).sum()),
                fit.max_error,
                fit.model != natural,
            ),
        )
        self.best = best
        self.rounded = mixmath.compute_table(
            declared.xs,
            declared.ys,
            declared.spins,
            best.normalization,
            columns.scale,
            best.model,
            ct=ct,
            km=km,
        ).columns
        count = columns.count
        self.wrong = [
            [index for index in range(count) if abs(best.errors[index, column]) > ENTRY_TOLERANCE]
            for column in range(4)
        ]


REFINE_ITERATIONS = 20
REFINE_MAX_MOTORS = 32
"""The refinement's Jacobian has two columns per rotor: bigger tables are not refined."""


def refined(values: Sequence[Sequence[int]], scale: int, readback: Readback) -> Readback:
    """The read-back with its positions refined to fit the table as closely as possible.

    The implied layout comes from the pseudo-inverse of the rounded table; on a badly conditioned
    layout (rotors bunched on one side, the CG outside them) rounding moves it far enough that
    even the table it came from no longer fits. A few Levenberg-Marquardt steps on the rotor
    positions, spins fixed, under the best fit's normalization and model, undo that. Returns
    ``readback`` itself when it has no fit or the refinement does not improve it.
    """

    import numpy as np  # noqa: PLC0415 (the mixing math, only for a table)

    from airlint.math import mixmath  # noqa: PLC0415 (the mixing math, only for a table)

    if readback.rank < 3 or not readback.fits or len(values[0]) > REFINE_MAX_MOTORS:
        return readback
    start = readback.fits[0]
    normalization, model = start.normalization, start.model
    actual = table_rows(values)
    spins = readback.spins
    count = actual.shape[0]

    def residual(point: FloatArray) -> FloatArray | None:
        try:
            table = mixmath.exact_table(
                point[:count], point[count:], spins, normalization, scale, model
            )
        except ValueError:
            return None
        flat: FloatArray = (table - actual).reshape(-1)
        return flat

    point = np.concatenate([readback.positions[:, 0], readback.positions[:, 1]])
    current = residual(point)
    if current is None:
        return readback
    damping = 1e-3
    step = 1e-6 * (float(np.abs(point).max()) or 1.0)
    moves = np.eye(point.size) * step
    for _ in range(REFINE_ITERATIONS):
        moved = point + moves  # row k: point with coordinate k moved by step
        try:
            tables = mixmath.exact_tables(
                moved[:, :count], moved[:, count:], spins, normalization, scale, model
            )
            jacobian = ((tables - actual).reshape(point.size, -1) - current).T / step
        except ValueError:  # some move has no mixer: tell which, one move at a time
            columns = []
            for k in range(point.size):
                value = residual(moved[k])
                if value is None:
                    return readback
                columns.append((value - current) / step)
            jacobian = np.column_stack(columns)
        normal = jacobian.T @ jacobian
        gradient = jacobian.T @ current
        improved = False
        for _ in range(8):
            damped = normal + damping * np.diag(np.diag(normal) + 1e-12)
            trial_point = point + np.linalg.solve(damped, -gradient)
            trial = residual(trial_point)
            if trial is not None and float(trial @ trial) < float(current @ current):
                point, current, damping, improved = trial_point, trial, damping / 3, True
                break
            damping *= 10
        if not improved or float(np.abs(current).max()) <= ENTRY_TOLERANCE / 2:
            break
    xs, ys = point[:count], point[count:]
    fits = mixmath.fits_for(mixmath.Table.from_array(actual, scale), xs, ys, spins)
    if not fits or fits[0].max_error >= start.max_error:
        return readback
    return dataclasses.replace(
        readback,
        positions=np.column_stack([xs, ys]),
        hover_feasible=mixmath.hover_feasible(xs, ys, spins),
        fits=fits,
    )
