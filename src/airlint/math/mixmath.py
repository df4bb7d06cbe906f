"""Motor-mixing math: effectiveness, pseudo-inverse, normalizations and read-back.

Conventions (body frame FRD, spins seen from above): a rotor at ``(x, y)`` with spin ``d``
(+1 CCW, -1 CW) makes roll ``-y``, pitch ``+x`` and yaw ``k*d`` per unit thrust. Pure Python (:mod:`airlint.math.linalg`), no I/O.

Per-rotor factors (keyword arguments ``ct`` and ``km``, default 1 for every rotor; PX4's
``CA_ROTORn_CT`` and ``KM`` relative to a nominal rotor) weight the effectiveness matrix: rotor i's
column is ``ct_i * (-y_i, x_i, k*km_i*d_i[, 1])``. ``ct`` is the thrust per unit command, ``km``
the reaction torque per unit thrust. A lower coaxial rotor in the upper one's wake has ``ct`` of
about 0.7-0.85.
"""

from __future__ import annotations

import math
from collections.abc import Iterable, Sequence
from dataclasses import dataclass, field
from typing import Optional

from airlint.math import linalg
from airlint.math.conventions import NORMALIZATIONS
from airlint.math.layout import Geometry
from airlint.math.linalg import Matrix, Vector

Values = Iterable[float]
"""Per-rotor numbers: any iterable of floats."""
OptionalValues = Optional[Values]

MODELS = ("4dof", "3dof")
YAW_RATIO = 0.1
"""Cm/Ct, the yaw torque per unit thrust used by the seed and ``motor_mixing.py``."""
COND_LIMIT = 1e3
"""Largest accepted condition number of the scale-free position matrix ``[x; y; 1]`` and of
the row-equilibrated effectiveness matrix: beyond it the gains are huge."""
_RANK_TOL = 1e-9
_CLEAN_DECIMALS = 9


class LayoutError(ValueError):
    """The rotor layout has no usable mixer; the message says why."""


def _floats(values: Values) -> tuple[float, ...]:
    return tuple(map(float, values))


def _arrays(
    x: Values, y: Values, spin: Values
) -> tuple[tuple[float, ...], tuple[float, ...], tuple[float, ...]]:
    xa, ya, da = _floats(x), _floats(y), _floats(spin)
    if not len(xa) == len(ya) == len(da):
        raise ValueError("x, y and spin must have the same length")
    if not (all(map(math.isfinite, xa + ya)) and all(d != 0 and d == d for d in da)):
        raise ValueError("positions must be finite and spins non-zero")
    return xa, ya, tuple(1.0 if d > 0 else -1.0 for d in da)


MAX_FACTOR = 10.0
"""Largest accepted thrust or torque factor (and 1/MAX_FACTOR the smallest)."""


def factors(n: int, values: OptionalValues, what: str = "factor") -> tuple[float, ...]:
    """Per-rotor factors as ``n`` positive finite floats (ones for ``None``)."""
    if values is None:
        return (1.0,) * n
    f = _floats(values)
    if len(f) != n:
        raise ValueError(f"{what}s: {len(f)} values for {n} rotors")
    if not all(math.isfinite(v) and v > 0 for v in f):
        raise ValueError(f"{what}s must be finite and positive")
    return f


def _check_model(model: str) -> None:
    if model not in MODELS:
        raise ValueError(f"unknown model {model!r} (one of {', '.join(MODELS)})")


def effectiveness(
    x: Values,
    y: Values,
    spin: Values,
    model: str = "3dof",
    k: float = YAW_RATIO,
    *,
    ct: OptionalValues = None,
    km: OptionalValues = None,
) -> Matrix:
    """The effectiveness matrix ``[-y; x; k*d]`` (3×n), with a row of ones for ``4dof``;
    each rotor's column times its thrust factor, its yaw entry also times its torque factor."""
    _check_model(model)
    xa, ya, da = _arrays(x, y, spin)
    n = len(xa)
    rows = [tuple(-v for v in ya), xa, tuple(k * d for d in da)]
    if model == "4dof":
        rows.append((1.0,) * n)
    if ct is None and km is None:
        return Matrix.of(rows, n)
    rows[2] = tuple(map(float.__mul__, rows[2], factors(n, km, "torque factor")))
    thrust = factors(n, ct, "thrust factor")
    return Matrix.of([tuple(map(float.__mul__, row, thrust)) for row in rows], n)


def _rows(matrix: Iterable[Iterable[float]]) -> list[tuple[float, ...]]:
    if isinstance(matrix, Matrix):
        return list(matrix.rows)
    return [tuple(map(float, row)) for row in matrix]


def rank_and_condition(matrix: Iterable[Iterable[float]]) -> tuple[int, float]:
    """Numerical rank and 2-norm condition number (``inf`` when rank-deficient)."""
    rows = _rows(matrix)
    if not rows or not rows[0]:
        return 0, float("inf")
    s = linalg.singular_values(rows)
    rank = sum(1 for v in s if v > s[0] * _RANK_TOL) if s[0] > 0 else 0
    if rank < len(s):
        return rank, float("inf")
    return rank, s[0] / s[-1]


def check_layout(
    x: Values,
    y: Values,
    spin: Values,
    model: str = "4dof",
    *,
    ct: OptionalValues = None,
    km: OptionalValues = None,
) -> None:
    """Raise :class:`LayoutError` unless the layout has a well-conditioned mixer under ``model``.

    Coaxial rotors (one position, opposite spins) are fine: duplicate positions add nothing to
    the position matrix, and the opposite spins keep yaw apart from thrust.
    """
    _check_model(model)
    xa, ya, da = _arrays(x, y, spin)
    n, need = len(xa), (4 if model == "4dof" else 3)
    if n < 3:
        raise LayoutError(f"fewer than 3 rotors ({n})")
    if n < need:
        raise LayoutError(f"fewer than 4 rotors ({n})")
    radius = [math.hypot(a, b) for a, b in zip(xa, ya)]
    reach = max(radius)
    on_cg = [i + 1 for i in range(n) if radius[i] <= reach * _RANK_TOL]
    cg_note = "".join(f"; rotor {i} is on the CG" for i in on_cg)
    if reach == 0:
        raise LayoutError("all rotors are on the CG")
    prank, pcond = rank_and_condition([[v / reach for v in xa], [v / reach for v in ya], [1.0] * n])
    if prank < 3:
        raise LayoutError(f"rotors are collinear{cg_note}")
    a = effectiveness(xa, ya, da, model, ct=ct, km=km)
    # row equilibration: scale-free condition
    norms = [linalg.norm(row) for row in a.rows]
    rank, cond = rank_and_condition([[v / d for v in row] for row, d in zip(a.rows, norms)])
    if rank < need:
        if model == "4dof" and all(d == da[0] for d in da):
            why = "all rotors spin the same way, so yaw cannot be separated from thrust"
        else:
            axes = "roll, pitch and thrust" if model == "4dof" else "roll and pitch"
            why = f"the spins are a linear function of position, so yaw is tied to {axes}"
        raise LayoutError(f"rank {rank} < {need} in the {model} model: {why}{cg_note}")
    for c, what in ((pcond, "rotors nearly collinear"), (cond, "spins nearly tied to position")):
        if c > COND_LIMIT:
            raise LayoutError(
                f"ill-conditioned ({what}: condition number {c:.3g} > "
                f"{COND_LIMIT:.0g}, huge gains){cg_note}"
            )


def mixing_matrix(
    x: Values,
    y: Values,
    spin: Values,
    model: str,
    k: float = YAW_RATIO,
    *,
    ct: OptionalValues = None,
    km: OptionalValues = None,
) -> Matrix:
    """``pinv`` of the (weighted) effectiveness matrix: n×3 (``3dof``) or n×4 (``4dof``)."""
    xa, ya, da = _arrays(x, y, spin)
    check_layout(xa, ya, da, model, ct=ct, km=km)
    return linalg.pinv(effectiveness(xa, ya, da, model, k, ct=ct, km=km))


def _half_away(v: float) -> float:
    return (1.0 if v > 0 else -1.0 if v < 0 else 0.0) * math.floor(abs(v) + 0.5)


def round_half_away(values: Values) -> Vector:
    """Round halves away from zero (octave's ``round``)."""
    return Vector(_half_away(float(v)) for v in values)


def _round(values: Matrix, normalization: str) -> Matrix:
    op = (lambda v: float(round(v))) if normalization == "paparazzi" else _half_away
    return Matrix.of([tuple(map(op, row)) for row in values.rows], values.shape[1])


_CLEAN_FACTOR = 10.0**_CLEAN_DECIMALS


def _clean(v: float) -> float:
    """``v`` rounded to ``_CLEAN_DECIMALS`` decimals as numpy rounds (``rint(v * 1e9) / 1e9``,
    halves to even), with -0.0 made 0.0."""
    scaled = v * _CLEAN_FACTOR
    return round(scaled) / _CLEAN_FACTOR if math.isfinite(scaled) else scaled / _CLEAN_FACTOR


def exact_table(
    x: Values,
    y: Values,
    spin: Values,
    normalization: str,
    scale: float,
    model: str,
    k: float = YAW_RATIO,
    *,
    ct: OptionalValues = None,
    km: OptionalValues = None,
) -> Matrix:
    """The n×4 (roll, pitch, yaw, thrust) table before rounding (docs/design/mixing-math.md §3).

    Values are cleaned to 9 decimals so that floating noise does not decide rounding ties. With
    factors, the table is the pseudo-inverse of the weighted effectiveness matrix, normalized as
    without them (the paparazzi lever arms use unit directions, which factors do not change).
    """
    if normalization not in NORMALIZATIONS:
        raise ValueError(f"unknown normalization {normalization!r} ({', '.join(NORMALIZATIONS)})")
    b4 = mixing_matrix(x, y, spin, model, k, ct=ct, km=km).rows
    return _normalized(b4, x, y, normalization, scale, model)


def _normalized(
    b4: Sequence[tuple[float, ...]],
    x: Values,
    y: Values,
    normalization: str,
    scale: float,
    model: str,
) -> Matrix:
    """:func:`exact_table` from the rows ``b4`` of the layout's mixing matrix."""
    b = [row[:3] for row in b4]
    if normalization == "wiki":
        top = max(max(row) for row in b)
        if top <= 0:
            raise LayoutError("no positive coefficient: the wiki normalization is undefined")
        rpy = [[v * scale / top for v in row] for row in b]
    elif normalization == "per-axis":
        peaks = [max(map(abs, col)) for col in zip(*b)]
        rpy = [[v * scale / p for v, p in zip(row, peaks)] for row in b]
    else:
        xa, ya = _floats(x), _floats(y)  # checked by mixing_matrix
        norms = [math.sqrt(b_ * b_ + a_ * a_) for a_, b_ in zip(xa, ya)]
        floor = max(norms) * _RANK_TOL
        levers = [
            v / d if d > floor else 0.0 for a_, b_, d in zip(xa, ya, norms) for v in (-b_, a_)
        ]
        max_lever = max(levers)
        if max_lever <= 0:
            raise LayoutError("no rotor ahead of or left of the CG: paparazzi lever arm undefined")
        rp = max(max(abs(row[0]), abs(row[1])) for row in b) / max_lever
        yw = 2 * max(abs(row[2]) for row in b)
        divisors = (rp, rp, yw)
        rpy = [[scale * v / d for v, d in zip(row, divisors)] for row in b]
    if model == "4dof":
        column = [row[3] for row in b4]
        mean = sum(column) / len(column)
        thrust = [v * scale / mean for v in column]
    else:
        thrust = [float(scale)] * len(b)
    return Matrix.of([tuple(map(_clean, (*row, t))) for row, t in zip(rpy, thrust)], 4)


@dataclass(frozen=True)
class Table:
    """An integer mixing table, as the four ``MOTOR_MIXING_*_COEF`` arrays and ``SCALE``."""

    roll: tuple[int, ...]
    pitch: tuple[int, ...]
    yaw: tuple[int, ...]
    thrust: tuple[int, ...]
    scale: int

    @property
    def columns(self) -> tuple[tuple[int, ...], tuple[int, ...], tuple[int, ...], tuple[int, ...]]:
        """``(roll, pitch, yaw, thrust)``."""
        return (self.roll, self.pitch, self.yaw, self.thrust)

    @property
    def nb_motor(self) -> int:
        return len(self.roll)

    def as_array(self) -> Matrix:
        """The n×4 table as floats."""
        return Matrix.from_columns([tuple(map(float, c)) for c in self.columns], len(self.roll))

    @classmethod
    def from_array(cls, table: Iterable[Iterable[float]], scale: int) -> Table:
        """Build from n×4 rows of (already rounded) values."""
        rows = _rows(table)
        cols = [tuple(int(row[j]) for row in rows) for j in range(4)]
        return cls(cols[0], cols[1], cols[2], cols[3], int(scale))


def compute_table(
    x: Values,
    y: Values,
    spin: Values,
    normalization: str = "paparazzi",
    scale: int = 256,
    model: str = "4dof",
    k: float = YAW_RATIO,
    *,
    ct: OptionalValues = None,
    km: OptionalValues = None,
) -> Table:
    """The rounded integer table of a layout."""
    exact = exact_table(x, y, spin, normalization, scale, model, k, ct=ct, km=km)
    return Table.from_array(_round(exact, normalization), scale)


def table_for(
    geometry: Geometry,
    normalization: str | None = None,
    scale: int | None = None,
    model: str = "4dof",
) -> Table:
    """The table of a geometry (with its rotors' thrust and torque factors); options default to
    the geometry's, then paparazzi and 256."""
    ct, km = geometry_factors(geometry)
    return compute_table(
        [r.x for r in geometry.rotors],
        [r.y for r in geometry.rotors],
        [r.spin for r in geometry.rotors],
        normalization or geometry.normalization or "paparazzi",
        scale if scale is not None else (geometry.scale if geometry.scale is not None else 256),
        model,
        ct=ct,
        km=km,
    )


def geometry_factors(
    geometry: Geometry,
) -> tuple[tuple[float, ...] | None, tuple[float, ...] | None]:
    """``(ct, km)`` of a geometry for the keyword arguments here: ``None`` where all are 1."""
    ct = geometry.thrusts if any(v != 1.0 for v in geometry.thrusts) else None
    km = geometry.torques if any(v != 1.0 for v in geometry.torques) else None
    return ct, km


def _nnls(m: Matrix, b: Sequence[float], tol: float = 1e-12) -> tuple[list[float], float]:
    """Lawson–Hanson non-negative least squares: ``argmin ||m t - b||, t >= 0``."""
    n = m.shape[1]
    mt = m.columns
    t = [0.0] * n
    passive = [False] * n
    for _ in range(3 * n + 3):
        r = [bi - fi for bi, fi in zip(b, linalg.matvec(m.rows, t))]
        w = [linalg.dot(col, r) for col in mt]
        if all(passive) or max(wi for wi, p in zip(w, passive) if not p) <= tol:
            break
        passive[max((i for i in range(n) if not passive[i]), key=w.__getitem__)] = True
        while True:
            chosen = [i for i in range(n) if passive[i]]
            z = [0.0] * n
            solution = linalg.lstsq(Matrix.from_columns([mt[i] for i in chosen]), b)
            for i, v in zip(chosen, solution):
                z[i] = v
            if all(z[i] > tol for i in chosen):
                t = z
                break
            alpha = min(t[i] / (t[i] - z[i]) for i in chosen if z[i] <= tol)
            t = [ti + alpha * (zi - ti) for ti, zi in zip(t, z)]
            passive = [p and ti > tol for p, ti in zip(passive, t)]
            t = [ti if p else 0.0 for ti, p in zip(t, passive)]
    residual = [fi - bi for fi, bi in zip(linalg.matvec(m.rows, t), b)]
    return t, linalg.norm(residual)


HOVER_MIN_SHARE = 1e-3
"""In hover every rotor must lift at least this share of an even split: a rotor that has to
stop (the zero entry of a 4-row thrust column, docs/design/mixing-math.md §4) leaves no margin
to control."""


def hover_feasible(
    x: Values,
    y: Values,
    spin: Values,
    *,
    km: OptionalValues = None,
) -> bool:
    """Whether thrusts ``t > 0``, ``sum(t) = 1`` exist with zero roll, pitch and yaw moment.

    Solved as NNLS on ``t = floor + s, s >= 0``, with ``floor`` a small share of ``1/n``. Thrust
    factors do not matter (any positive thrust is reachable); torque factors weight the yaw row.
    """
    xa, ya, da = _arrays(x, y, spin)
    if km is not None:
        da = tuple(map(float.__mul__, da, factors(len(xa), km, "torque factor")))
    n = len(xa)
    reach = max(map(math.hypot, xa, ya)) if n else 0.0
    if reach == 0:
        return bool(n and any(d > 0 for d in da) and any(d < 0 for d in da))
    m = Matrix.of([[-v / reach for v in ya], [v / reach for v in xa], da, [1.0] * n], n)
    floor = HOVER_MIN_SHARE / n
    lifted = linalg.matvec(m.rows, [floor] * n)
    target = [want - v for want, v in zip((0.0, 0.0, 0.0, 1.0), lifted)]
    _, residual = _nnls(m, target)
    return residual < 1e-7


@dataclass(frozen=True)
class Fit:
    """How well a table matches a layout under one normalization and model."""

    normalization: str
    model: str
    expected: Matrix  # n×4 exact table at the table's SCALE
    errors: Matrix  # n×4, table - expected
    max_error: float


def fits_for(
    table: Table,
    x: Values,
    y: Values,
    spin: Values,
    k: float = YAW_RATIO,
    *,
    ct: OptionalValues = None,
    km: OptionalValues = None,
) -> list[Fit]:
    """Compare a table with a layout (and its rotors' factors) under every normalization × model,
    best fit first.

    Combinations that have no mixer for the layout are left out.
    """
    actual = table.as_array()
    fits = []
    mixers: dict[str, Sequence[tuple[float, ...]] | None] = {}  # one per model, not per fit
    for normalization in NORMALIZATIONS:
        for model in MODELS:
            if model not in mixers:
                try:
                    mixers[model] = mixing_matrix(x, y, spin, model, k, ct=ct, km=km).rows
                except LayoutError:
                    mixers[model] = None
            b4 = mixers[model]
            if b4 is None:
                continue
            try:
                expected = _normalized(b4, x, y, normalization, table.scale, model)
            except LayoutError:
                continue
            if expected.shape != actual.shape:
                raise ValueError("table and layout have different rotor counts")
            errors = actual - expected
            fits.append(Fit(normalization, model, expected, errors, abs(errors).max()))
    return sorted(fits, key=lambda f: round(f.max_error, 6))


@dataclass
class Readback:
    """What a table implies about its layout (docs/design/mixing-math.md §4).

    ``positions`` (x, y per rotor) are scaled so that the yaw column's size relative to the
    roll and pitch columns matches ``YAW_RATIO``: metres for a wiki table; for the others known
    only up to scale (per-axis: also up to aspect). ``yaw_uniformity`` is max|d|/min|d| of the
    raw implied yaw row (1 for identical rotors); ``fits`` compare the table with the implied
    layout, spins snapped to ±1, best first.
    """

    positions: Matrix
    spins: tuple[int, ...]
    yaw_uniformity: float
    spin_sum: int
    column_sums: tuple[int, int, int]
    hover_feasible: bool
    rank: int
    condition: float
    uniform_thrust: bool
    fits: list[Fit] = field(default_factory=list)


def _orth(m: Matrix) -> Matrix:
    return linalg.orth(m, _RANK_TOL)


def _snap_rows(cols: Matrix, rows: Matrix, known: Matrix) -> Matrix:
    """Project implied position rows onto a space that contains the snapped known rows.

    A table's columns span the effectiveness rows ``(-y, x, d[, 1])``. After snapping ``d``
    to ±1, replace the directions of ``span(cols)`` closest to the known rows by those rows
    exactly, so that rounding noise in the yaw (and thrust) column does not leak into x, y.
    """
    q = _orth(cols)
    v = _orth(q @ (q.T @ known))
    rest = _orth(q - v @ (v.T @ q))[:, : q.shape[1] - known.shape[1]]
    basis = _orth(Matrix.from_columns([*rest.columns, *known.columns]))
    return (basis @ (basis.T @ rows.T)).T


def _arm_scale(
    cols: Matrix,
    shape: Matrix,
    spins: tuple[int, ...],
    model: str,
    *,
    ct: OptionalValues = None,
    km: OptionalValues = None,
) -> float:
    """The layout scale, relative to ``YAW_RATIO``, that best explains the yaw column's size
    relative to the roll and pitch columns (columns ``B * (a, a, b)`` give a scale ``b / a``).
    """
    try:
        b = mixing_matrix(shape.column(0), shape.column(1), spins, model, ct=ct, km=km).rows
    except LayoutError:
        return 1.0
    c = cols.rows
    a_rp = sum(ci[j] * bi[j] for ci, bi in zip(c, b) for j in (0, 1)) / sum(
        bi[j] * bi[j] for bi in b for j in (0, 1)
    )
    a_y = linalg.dot([ci[2] for ci in c], [bi[2] for bi in b]) / sum(bi[2] * bi[2] for bi in b)
    return a_y / a_rp if a_rp > 0 and a_y > 0 else 1.0


def _unit_reach(points: list[list[float]]) -> list[list[float]]:
    """Points divided by the largest distance from the origin."""
    reach = max(math.hypot(x, y) for x, y in points)
    return [[x / reach, y / reach] for x, y in points]


def read_back(
    roll: Sequence[int],
    pitch: Sequence[int],
    yaw: Sequence[int],
    thrust: Sequence[int],
    scale: int,
) -> Readback:
    """Implied geometry and best-fitting conventions of an integer table.

    A table of rank < 3 does not raise: it returns its rank, NaN positions, the signs of its
    yaw column as spins, ``hover_feasible=False`` and no fits.
    """
    r, p, w, t = (tuple(int(v) for v in c) for c in (roll, pitch, yaw, thrust))
    table = Table(r, p, w, t, int(scale))
    arr = table.as_array()
    rpy = arr[:, :3]
    n = rpy.shape[0]
    rank, cond = rank_and_condition(rpy)
    uniform = bool(n) and len(set(table.thrust)) == 1
    sums = (sum(table.roll), sum(table.pitch), sum(table.yaw))
    if rank < 3:
        spins = tuple((v > 0) - (v < 0) for v in table.yaw)
        return Readback(
            Matrix.of([(math.nan, math.nan)] * n, 2),
            spins,
            float("nan"),
            sum(spins),
            sums,
            False,
            rank,
            cond,
            uniform,
        )
    cols = arr if not uniform and rank_and_condition(arr)[0] == 4 else rpy
    implied = linalg.pinv(cols)
    d = implied.rows[2]
    spins = tuple(1 if v > 0 else -1 for v in d)
    known = [tuple(map(float, spins))] + ([(1.0,) * n] if cols is arr else [])
    rows = _snap_rows(cols, implied[:2], Matrix.from_columns(known))
    shape = Matrix.of(_unit_reach([[y, -x] for x, y in zip(*rows.rows)]), 2)
    positions = shape * _arm_scale(cols, shape, spins, "4dof" if cols is arr else "3dof")
    uniformity = _uniformity(d)
    xs, ys = positions.column(0), positions.column(1)
    return Readback(
        positions=positions,
        spins=spins,
        yaw_uniformity=uniformity,
        spin_sum=sum(spins),
        column_sums=sums,
        hover_feasible=hover_feasible(xs, ys, spins),
        rank=rank,
        condition=cond,
        uniform_thrust=uniform,
        fits=fits_for(table, xs, ys, spins),
    )


FACTOR_TOLERANCE = 0.03
"""Implied factors within this of 1 count as a nominal rotor: rounding a table to integers moves
them by about 1/SCALE of the largest entry relative to the smallest."""
MIN_IMPLIED_THRUST = 0.5
"""The weakest thrust factor :meth:`ImpliedRotors.coaxial_explained` believes: a lower coaxial
rotor typically gives 70-85% of the upper one's thrust."""
PAIR_TOLERANCE = 0.03
"""Implied positions closer than this share of the layout's reach are one (coaxial) position."""


@dataclass(frozen=True)
class ImpliedRotors:
    """The rotors a table implies when each may have its own thrust and torque factor.

    Rotor i's column of the weighted effectiveness matrix is ``ct_i * (-y_i, x_i, k*km_i*d_i,
    1)``, and ``pinv`` of a table gives those rows back up to one scale per row (docs/design/mixing-math.md
    §4). From four columns (a non-uniform THRUST_COEF) the thrust row gives ``ct`` and so
    separates thrust from arm length and torque (``separable``). From three columns (a uniform
    THRUST_COEF) only ``ct*position`` and ``ct*km`` are known per rotor. Two rotors of opposite
    spin whose arms point the same way are then read as a coaxial pair, so that their thrust
    ratio is their arm-length ratio, with the torque per thrust nominal on average over the
    pair; a rotor outside a pair is read with a nominal torque per thrust. Other splits of
    ``ct*km`` explain such a table equally well.

    ``thrust`` is relative to the strongest rotor (1.0); ``torque`` relative to the median
    rotor. ``positions`` are arms divided by the thrust factors, scaled as in
    :class:`Readback`, with each coaxial pair (opposite spins, within ``PAIR_TOLERANCE`` of the
    reach of each other) at its mean position. ``fits`` compare the table with that layout and
    those factors, best first.

    With a free factor per rotor many tables fit (the seed's hexa with its sign typo fits
    exactly): a fit alone is no evidence of real factors, a typo reads back as odd factors. :meth:`coaxial_explained` is the structural test: the weaker
    rotors are one rotor of each of their coaxial pairs, and every torque is nominal.
    """

    separable: bool
    positions: Matrix
    spins: tuple[int, ...]
    thrust: tuple[float, ...]
    torque: tuple[float, ...]
    pairs: tuple[tuple[int, int], ...]
    fits: list[Fit]

    def differing(self, tolerance: float = FACTOR_TOLERANCE) -> tuple[int, ...]:
        """Rotors (0-based) whose thrust factor is more than ``tolerance`` below 1 or whose torque
        factor is more than ``tolerance`` away from the median rotor's."""
        return tuple(
            i
            for i, (t, q) in enumerate(zip(self.thrust, self.torque))
            if t < 1 - tolerance or abs(q - 1) > tolerance
        )

    @property
    def identical(self) -> bool:
        """Whether every rotor is nominal (all factors within ``FACTOR_TOLERANCE`` of 1)."""
        return not self.differing()

    def coaxial_explained(
        self, tolerance: float = FACTOR_TOLERANCE, min_thrust: float = MIN_IMPLIED_THRUST
    ) -> bool:
        """Whether the factors look like coaxial rotors in a wake rather than a damaged table:
        some rotor is weaker, every weaker rotor has a nominal coaxial partner and at least
        ``min_thrust`` of its thrust, and no torque factor is off nominal."""
        weak = [i for i, t in enumerate(self.thrust) if t < 1 - tolerance]
        if not weak or any(abs(q - 1) > tolerance for q in self.torque):
            return False
        partner = {i: j for pair in self.pairs for i, j in (pair, pair[::-1])}
        return all(
            i in partner
            and self.thrust[partner[i]] >= 1 - tolerance
            and self.thrust[i] >= min_thrust
            for i in weak
        )


def implied_rotors(
    roll: Sequence[int],
    pitch: Sequence[int],
    yaw: Sequence[int],
    thrust: Sequence[int],
    scale: int,
) -> ImpliedRotors | None:
    """Positions, spins and per-rotor thrust and torque factors an integer table implies.

    ``None`` when the table has rank < 3 or implies a rotor with no thrust or no torque (a zero
    factor is no rotor: :func:`read_back` says more about such tables).
    """
    r, p, w, t = (tuple(int(v) for v in c) for c in (roll, pitch, yaw, thrust))
    table = Table(r, p, w, t, int(scale))
    arr = table.as_array()
    rpy = arr[:, :3]
    if rank_and_condition(rpy)[0] < 3:
        return None
    separable = len(set(table.thrust)) > 1 and rank_and_condition(arr)[0] == 4
    implied = linalg.pinv(arr if separable else rpy).rows
    if separable and not all(v > 0 for v in implied[3]):
        separable = False
        implied = linalg.pinv(rpy).rows
    spins = tuple(1 if v > 0 else -1 for v in implied[2])
    arms = [(y, -x) for x, y in zip(implied[0], implied[1])]
    torque_thrust = [abs(v) for v in implied[2]]  # ct * km, up to one scale
    lengths = [math.hypot(ax, ay) for ax, ay in arms]
    if min(torque_thrust) <= max(torque_thrust) * 1e-6:
        return None
    if separable:
        ct = list(implied[3])
        pairs = coaxial_pairs([(ax / c, ay / c) for (ax, ay), c in zip(arms, ct)], spins)
    else:
        ct = list(torque_thrust)
        pairs = coaxial_pairs(
            [(ax / ln, ay / ln) if ln > 0 else (0.0, 0.0) for (ax, ay), ln in zip(arms, lengths)],
            spins,
        )
        for i, j in pairs:  # one position: thrusts in the ratio of the arms
            share = (torque_thrust[i] + torque_thrust[j]) / (lengths[i] + lengths[j])
            ct[i], ct[j] = lengths[i] * share, lengths[j] * share
    if min(ct) <= max(ct) * 1e-6:
        return None
    top = max(ct)
    ct = [v / top for v in ct]
    km = [q / c for q, c in zip(torque_thrust, ct)]
    middle = _median(km)
    km = [v / middle for v in km]
    shape = _unit_reach([[ax / c, ay / c] for (ax, ay), c in zip(arms, ct)])
    for i, j in pairs:
        shape[i] = shape[j] = [(a + b) / 2 for a, b in zip(shape[i], shape[j])]
    model = "4dof" if separable else "3dof"
    cols = arr if separable else rpy
    unit = Matrix.of(shape, 2)
    positions = unit * _arm_scale(cols, unit, spins, model, ct=ct, km=km)
    try:
        fits = fits_for(table, positions.column(0), positions.column(1), spins, ct=ct, km=km)
    except ValueError:
        fits = []
    return ImpliedRotors(
        separable=separable,
        positions=positions,
        spins=spins,
        thrust=tuple(ct),
        torque=tuple(km),
        pairs=pairs,
        fits=fits,
    )


def _median(values: Sequence[float]) -> float:
    ordered = sorted(values)
    half = len(ordered) // 2
    return ordered[half] if len(ordered) % 2 else (ordered[half - 1] + ordered[half]) / 2


def coaxial_pairs(
    points: Sequence[tuple[float, float]], spins: tuple[int, ...]
) -> tuple[tuple[int, int], ...]:
    """Pairs ``(i, j)``, ``i < j``, of rotors of opposite spin within :data:`PAIR_TOLERANCE` of
    the reach of each other: the coaxial pairs of a layout read back from a table. Each rotor is
    in one pair at most, the closest pairs chosen first."""
    n = len(points)
    reach = max(math.hypot(x, y) for x, y in points) if n else 0.0
    candidates = sorted(
        (math.hypot(points[i][0] - points[j][0], points[i][1] - points[j][1]), i, j)
        for i in range(n)
        for j in range(i + 1, n)
        if spins[i] != spins[j]
    )
    used: set[int] = set()
    pairs = []
    for distance, i, j in candidates:
        if distance > PAIR_TOLERANCE * reach:
            break
        if i in used or j in used:
            continue
        used.update((i, j))
        pairs.append((i, j))
    return tuple(sorted(pairs))


def _uniformity(row: Sequence[float]) -> float:
    """max|v|/min|v| over a row whose entries should be equal in magnitude; inf if one is 0."""
    magnitudes = [abs(v) for v in row]
    low = min(magnitudes)
    return max(magnitudes) / low if low > 0 else float("inf")


def gain_factors(old: Table, new: Table) -> tuple[float, float, float]:
    """Per-axis factors (roll, pitch, yaw) to multiply the stabilization gains by when ``old``
    is replaced by ``new``, so that each axis keeps its loop gain (docs/design/mixing-math.md §5).

    Each factor is the least-squares ratio of the old to the new moment per command,
    ``coef / SCALE``; NaN when the new column is zero.
    """
    if old.nb_motor != new.nb_motor:
        raise ValueError("tables have different motor counts")
    factors = []
    for o_col, n_col in zip(old.columns[:3], new.columns[:3]):
        o = [v / old.scale for v in o_col]
        nw = [v / new.scale for v in n_col]
        denom = linalg.dot(nw, nw)
        factors.append(linalg.dot(o, nw) / denom if denom > 0 else float("nan"))
    return factors[0], factors[1], factors[2]
