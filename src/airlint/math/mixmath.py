"""Motor-mixing math: effectiveness, pseudo-inverse, normalizations and read-back.

Conventions (body frame FRD, spins seen from above): a rotor at ``(x, y)`` with spin ``d``
(+1 CCW, -1 CW) makes roll ``-y``, pitch ``+x`` and yaw ``k*d`` per unit thrust. numpy, no I/O.

Per-rotor factors (keyword arguments ``ct`` and ``km``, default 1 for every rotor; PX4's
``CA_ROTORn_CT`` and ``KM`` relative to a nominal rotor) weight the effectiveness matrix: rotor i's
column is ``ct_i * (-y_i, x_i, k*km_i*d_i[, 1])``. ``ct`` is the thrust per unit command, ``km``
the reaction torque per unit thrust. A lower coaxial rotor in the upper one's wake has ``ct`` of
about 0.7-0.85.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import Optional

import numpy as np
import numpy.typing as npt

from airlint.math.conventions import NORMALIZATIONS
from airlint.math.layout import Geometry

FloatArray = npt.NDArray[np.float64]
IntArray = npt.NDArray[np.int64]

Values = npt.ArrayLike
"""Per-rotor numbers: any sequence of floats."""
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


def _floats(values: Values) -> FloatArray:
    return np.asarray(values, dtype=np.float64).reshape(-1)


def _arrays(x: Values, y: Values, spin: Values) -> tuple[FloatArray, FloatArray, FloatArray]:
    xa, ya, da = _floats(x), _floats(y), _floats(spin)
    if not xa.size == ya.size == da.size:
        raise ValueError("x, y and spin must have the same length")
    if not (np.isfinite(xa).all() and np.isfinite(ya).all() and (np.abs(da) > 0).all()):
        raise ValueError("positions must be finite and spins non-zero")
    return xa, ya, np.sign(da)


MAX_FACTOR = 10.0
"""Largest accepted thrust or torque factor (and 1/MAX_FACTOR the smallest)."""


def factors(n: int, values: OptionalValues, what: str = "factor") -> FloatArray:
    """Per-rotor factors as ``n`` positive finite floats (ones for ``None``)."""
    if values is None:
        return np.ones(n)
    f = _floats(values)
    if f.size != n:
        raise ValueError(f"{what}s: {f.size} values for {n} rotors")
    if not (np.isfinite(f).all() and (f > 0).all()):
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
) -> FloatArray:
    """The effectiveness matrix ``[-y; x; k*d]`` (3×n), with a row of ones for ``4dof``;
    each rotor's column times its thrust factor, its yaw entry also times its torque factor."""
    _check_model(model)
    return _effectiveness(*_arrays(x, y, spin), model, k, ct, km)


def _effectiveness(
    xa: FloatArray,
    ya: FloatArray,
    da: FloatArray,
    model: str,
    k: float,
    ct: OptionalValues,
    km: OptionalValues,
) -> FloatArray:
    """:func:`effectiveness` of checked arrays; of a stack of layouts when ``xa`` and ``ya`` are
    K×n (one spin and factor per rotor for all)."""
    rows = [-ya, xa, np.broadcast_to(k * da, xa.shape)]
    a = np.stack([*rows, np.ones_like(xa)] if model == "4dof" else rows, axis=-2)
    if ct is None and km is None:
        return a
    a[..., 2, :] *= factors(xa.shape[-1], km, "torque factor")
    weighted: FloatArray = a * factors(xa.shape[-1], ct, "thrust factor")
    return weighted


def rank_and_condition(matrix: npt.ArrayLike) -> tuple[int, float]:
    """Numerical rank and 2-norm condition number (``inf`` when rank-deficient)."""
    m = np.asarray(matrix, dtype=np.float64)
    if m.size == 0:
        return 0, float("inf")
    rank, cond = _ranks_and_conditions(m)
    return int(rank), float(cond)


def _ranks_and_conditions(m: FloatArray) -> tuple[npt.NDArray[np.intp], FloatArray]:
    """:func:`rank_and_condition` of a matrix or of a stack of matrices."""
    s = np.linalg.svd(m, compute_uv=False)
    top = s[..., 0]
    rank = np.where(top > 0, np.sum(s > top[..., None] * _RANK_TOL, axis=-1), 0)
    cond = np.divide(top, s[..., -1], out=np.full_like(top, np.inf), where=rank == s.shape[-1])
    return rank, cond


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
    _check(xa, ya, da, model, _effectiveness(xa, ya, da, model, YAW_RATIO, ct, km))


def _check(xa: FloatArray, ya: FloatArray, da: FloatArray, model: str, a: FloatArray) -> None:
    """:func:`check_layout` of checked arrays, ``a`` their effectiveness matrix."""
    n, need = xa.size, (4 if model == "4dof" else 3)
    if n < 3:
        raise LayoutError(f"fewer than 3 rotors ({n})")
    if n < need:
        raise LayoutError(f"fewer than 4 rotors ({n})")
    radius = np.hypot(xa, ya)
    reach = float(radius.max())
    on_cg = [i + 1 for i in range(n) if radius[i] <= reach * _RANK_TOL]
    cg_note = "".join(f"; rotor {i} is on the CG" for i in on_cg)
    if reach == 0:
        raise LayoutError("all rotors are on the CG")
    prank, pcond = rank_and_condition(np.vstack([xa / reach, ya / reach, np.ones(n)]))
    if prank < 3:
        raise LayoutError(f"rotors are collinear{cg_note}")
    a = a / np.linalg.norm(a, axis=1, keepdims=True)  # row equilibration: scale-free condition
    rank, cond = rank_and_condition(a)
    if rank < need:
        if model == "4dof" and bool(np.all(da == da[0])):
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


def _conditioned(xa: FloatArray, ya: FloatArray, a: FloatArray, need: int) -> npt.NDArray[np.bool_]:
    """Which layouts of a stack (``xa``, ``ya``: K×n, ``a`` their K×rows×n effectiveness
    matrices) :func:`check_layout` accepts."""
    with np.errstate(divide="ignore", invalid="ignore"):
        reach = np.hypot(xa, ya).max(axis=-1, keepdims=True)
        unit = np.stack([xa / reach, ya / reach, np.ones_like(xa)], axis=-2)
        prank, pcond = _ranks_and_conditions(np.nan_to_num(unit))
        rank, cond = _ranks_and_conditions(
            np.nan_to_num(a / np.linalg.norm(a, axis=-1, keepdims=True))
        )
    conditioned: npt.NDArray[np.bool_] = (
        (reach[..., 0] > 0)
        & (prank >= 3)
        & (rank >= need)
        & (pcond <= COND_LIMIT)
        & (cond <= COND_LIMIT)
    )
    return conditioned


def exact_tables(
    xs: FloatArray, ys: FloatArray, spin: Values, normalization: str, scale: float, model: str
) -> FloatArray:
    """:func:`exact_table` of a stack of layouts of identical rotors (``xs``, ``ys``: K×n, one
    spin per rotor for all), K×n×4, in one computation; :class:`LayoutError` if any of them has
    none."""
    _check_model(model)
    xa, ya = np.asarray(xs, dtype=np.float64), np.asarray(ys, dtype=np.float64)
    da = np.sign(_floats(spin))
    a = _effectiveness(xa, ya, da, model, YAW_RATIO, None, None)
    if xa.shape[-1] < a.shape[-2] or not _conditioned(xa, ya, a, a.shape[-2]).all():
        raise LayoutError("a layout of the stack has no well-conditioned mixer")
    b4 = np.asarray(np.linalg.pinv(a), dtype=np.float64)
    return _normalized(b4, xa, ya, normalization, scale, model)


def best_errors(
    tables: FloatArray, xs: FloatArray, ys: FloatArray, spins: FloatArray, scale: float
) -> list[float | None]:
    """For a stack of tables (K×n×4) and layouts of identical rotors (``xs``, ``ys``, ``spins``:
    K×n, finite), the max error of each table's best fit against its layout, as
    ``fits_for(...)[0].max_error`` gives it; ``None`` where no normalization and model has a
    mixer. One computation per model and normalization for the whole stack."""
    xa, ya = np.asarray(xs, dtype=np.float64), np.asarray(ys, dtype=np.float64)
    da = np.sign(np.asarray(spins, dtype=np.float64))
    mixers = {}
    for model in MODELS:
        a = _effectiveness(xa, ya, da, model, YAW_RATIO, None, None)
        usable = _conditioned(xa, ya, a, a.shape[-2]) & (xa.shape[-1] >= a.shape[-2])
        mixers[model] = (np.asarray(np.linalg.pinv(a), dtype=np.float64), usable)
    errors: list[list[float]] = [[] for _ in range(xa.shape[0])]
    for normalization in NORMALIZATIONS:
        for model in MODELS:
            b4, usable = mixers[model]
            expected, defined = _normalized_stack(b4, xa, ya, normalization, scale, model)
            worst = np.abs(tables - expected).max(axis=(-2, -1))
            for k in np.flatnonzero(usable & defined):
                errors[k].append(float(worst[k]))
    return [min(found, key=lambda e: round(e, 6)) if found else None for found in errors]


def mixing_matrix(
    x: Values,
    y: Values,
    spin: Values,
    model: str,
    k: float = YAW_RATIO,
    *,
    ct: OptionalValues = None,
    km: OptionalValues = None,
) -> FloatArray:
    """``pinv`` of the (weighted) effectiveness matrix: n×3 (``3dof``) or n×4 (``4dof``)."""
    _check_model(model)
    xa, ya, da = _arrays(x, y, spin)
    a = _effectiveness(xa, ya, da, model, k, ct, km)
    _check(
        xa,
        ya,
        da,
        model,
        a if k == YAW_RATIO else _effectiveness(xa, ya, da, model, YAW_RATIO, ct, km),
    )
    return np.asarray(np.linalg.pinv(a), dtype=np.float64)


def round_half_away(values: Values) -> FloatArray:
    """Round halves away from zero (octave's ``round``)."""
    v = np.asarray(values, dtype=np.float64)
    rounded: FloatArray = np.sign(v) * np.floor(np.abs(v) + 0.5)
    return rounded


def _round(values: FloatArray, normalization: str) -> FloatArray:
    if normalization == "paparazzi":
        rounded: FloatArray = np.round(values)  # halves to even
        return rounded
    return round_half_away(values)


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
) -> FloatArray:
    """The n×4 (roll, pitch, yaw, thrust) table before rounding (docs/design/mixing-math.md §3).

    Values are cleaned to 9 decimals so that floating noise does not decide rounding ties. With
    factors, the table is the pseudo-inverse of the weighted effectiveness matrix, normalized as
    without them (the paparazzi lever arms use unit directions, which factors do not change).
    """
    if normalization not in NORMALIZATIONS:
        raise ValueError(f"unknown normalization {normalization!r} ({', '.join(NORMALIZATIONS)})")
    b4 = mixing_matrix(x, y, spin, model, k, ct=ct, km=km)
    return _normalized(b4, x, y, normalization, scale, model)


def _normalized(
    b4: FloatArray,
    x: Values,
    y: Values,
    normalization: str,
    scale: float,
    model: str,
) -> FloatArray:
    """:func:`exact_table` from the layout's mixing matrix ``b4`` (n×rows, or a stack of them
    with ``x`` and ``y`` K×n)."""
    table, defined = _normalized_stack(b4, x, y, normalization, scale, model)
    if not defined.all():
        if normalization == "wiki":
            raise LayoutError("no positive coefficient: the wiki normalization is undefined")
        raise LayoutError("no rotor ahead of or left of the CG: paparazzi lever arm undefined")
    return table


def _normalized_stack(
    b4: FloatArray,
    x: Values,
    y: Values,
    normalization: str,
    scale: float,
    model: str,
) -> tuple[FloatArray, npt.NDArray[np.bool_]]:
    """:func:`_normalized`, and whether the normalization is defined, layout by layout."""
    b = b4[..., :3]
    defined = np.ones(b.shape[:-2], dtype=bool)
    with np.errstate(divide="ignore", invalid="ignore"):
        if normalization == "wiki":
            top = b.max(axis=(-2, -1), keepdims=True)
            defined = top[..., 0, 0] > 0
            rpy = b * scale / top
        elif normalization == "per-axis":
            rpy = b * scale / np.abs(b).max(axis=-2, keepdims=True)
        else:
            xa, ya = np.asarray(x, dtype=np.float64), np.asarray(y, dtype=np.float64)
            arms = np.stack([-ya, xa], -2)
            norms = np.hypot(arms[..., :1, :], arms[..., 1:, :])  # checked by mixing_matrix
            floor = norms.max(axis=-1, keepdims=True) * _RANK_TOL
            levers = arms / np.where(norms > floor, norms, np.inf)
            max_lever = levers.max(axis=(-2, -1))[..., None, None]
            defined = max_lever[..., 0, 0] > 0
            rp = np.abs(b[..., :2]).max(axis=(-2, -1), keepdims=True) / max_lever
            yw = 2 * np.abs(b[..., 2:]).max(axis=(-2, -1), keepdims=True)
            rpy = scale * b / np.concatenate([rp, rp, yw], axis=-1)
        if model == "4dof":
            thrust = b4[..., 3:] * scale / b4[..., 3:].mean(axis=-2, keepdims=True)
        else:
            thrust = np.full((*b.shape[:-1], 1), float(scale))
        table = np.concatenate([rpy, thrust], axis=-1)
        cleaned = np.asarray(np.round(table, _CLEAN_DECIMALS) + 0.0, dtype=np.float64)  # no -0.0
    return cleaned, np.asarray(defined, dtype=bool)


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

    def as_array(self) -> FloatArray:
        """The n×4 table as floats."""
        arr: FloatArray = np.array(self.columns, dtype=np.float64).reshape(4, -1).T
        return arr

    def mix(self, commands: IntArray, trims: tuple[int, int, int]) -> IntArray:
        """``coef . command + trim`` per command (rows of thrust, roll, pitch, yaw) and motor,
        in integers, before any division: what supervision.c and motor_mixing.c sum."""
        coefs = np.array([self.thrust, self.roll, self.pitch, self.yaw], dtype=np.int64)
        trimmed = coefs[1:].T @ np.array(trims, dtype=np.int64)
        mixed: IntArray = commands @ coefs + trimmed
        return mixed

    @classmethod
    def from_array(cls, table: npt.ArrayLike, scale: int) -> Table:
        """Build from n×4 rows of (already rounded) values."""
        t = np.asarray(table, dtype=np.float64).reshape(-1, 4)
        cols = [tuple(int(v) for v in t[:, j]) for j in range(4)]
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


def _nnls(m: FloatArray, b: FloatArray, tol: float = 1e-12) -> tuple[FloatArray, float]:
    """Lawson–Hanson non-negative least squares: ``argmin ||m t - b||, t >= 0``."""
    n = m.shape[1]
    t = np.zeros(n)
    passive = np.zeros(n, dtype=bool)
    for _ in range(3 * n + 3):
        w = m.T @ (b - m @ t)
        if passive.all() or w[~passive].max() <= tol:
            break
        passive[int(np.argmax(np.where(passive, -np.inf, w)))] = True
        while True:
            z = np.zeros(n)
            z[passive] = np.linalg.lstsq(m[:, passive], b, rcond=None)[0]
            if np.all(z[passive] > tol):
                t = z
                break
            bad = passive & (z <= tol)
            alpha = float(np.min(t[bad] / (t[bad] - z[bad])))
            t = t + alpha * (z - t)
            passive &= t > tol
            t[~passive] = 0.0
    return t, float(np.linalg.norm(m @ t - b))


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
        da = da * factors(xa.size, km, "torque factor")
    n = xa.size
    reach = float(np.hypot(xa, ya).max()) if n else 0.0
    if reach == 0:
        return bool(n and np.any(da > 0) and np.any(da < 0))
    m = np.vstack([-ya / reach, xa / reach, da, np.ones(n)])
    floor = HOVER_MIN_SHARE / n
    target = np.array([0.0, 0.0, 0.0, 1.0]) - m @ np.full(n, floor)
    _, residual = _nnls(m, target)
    return residual < 1e-7


@dataclass(frozen=True)
class Fit:
    """How well a table matches a layout under one normalization and model."""

    normalization: str
    model: str
    expected: FloatArray  # n×4 exact table at the table's SCALE
    errors: FloatArray  # n×4, table - expected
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
    first: bool = False,
) -> list[Fit]:
    """Compare a table with a layout (and its rotors' factors) under every normalization × model,
    best fit first. With ``first``, a table of fewer rotors than the layout is compared with
    the layout's first rotors (the rows of a table whose other rows are missing).

    Combinations that have no mixer for the layout are left out.
    """
    actual = table.as_array()
    fits = []
    mixers: dict[str, FloatArray | None] = {}  # one per model, not per fit
    for normalization in NORMALIZATIONS:
        for model in MODELS:
            if model not in mixers:
                try:
                    mixers[model] = mixing_matrix(x, y, spin, model, k, ct=ct, km=km)
                except LayoutError:
                    mixers[model] = None
            b4 = mixers[model]
            if b4 is None:
                continue
            try:
                expected = _normalized(b4, x, y, normalization, table.scale, model)
            except LayoutError:
                continue
            if first:
                expected = expected[: actual.shape[0]]
            if expected.shape != actual.shape:
                raise ValueError("table and layout have different rotor counts")
            errors = actual - expected
            fits.append(Fit(normalization, model, expected, errors, float(np.abs(errors).max())))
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

    positions: FloatArray
    spins: tuple[int, ...]
    yaw_uniformity: float
    spin_sum: int
    column_sums: tuple[int, int, int]
    hover_feasible: bool
    rank: int
    condition: float
    uniform_thrust: bool
    fits: list[Fit] = field(default_factory=list)


def _orth(m: FloatArray) -> FloatArray:
    """An orthonormal basis of the column space of ``m``, strongest direction first."""
    u, sv, _ = np.linalg.svd(m, full_matrices=False)
    basis: FloatArray = u[:, sv > sv[0] * _RANK_TOL]
    return basis


def _snap_rows(cols: FloatArray, rows: FloatArray, known: FloatArray) -> FloatArray:
    """Project implied position rows onto a space that contains the snapped known rows.

    A table's columns span the effectiveness rows ``(-y, x, d[, 1])``. After snapping ``d``
    to ±1, replace the directions of ``span(cols)`` closest to the known rows by those rows
    exactly, so that rounding noise in the yaw (and thrust) column does not leak into x, y.
    """
    q = _orth(cols)
    v = _orth(q @ (q.T @ known))
    rest = _orth(q - v @ (v.T @ q))[:, : q.shape[1] - known.shape[1]]
    basis = _orth(np.column_stack([rest, known]))
    snapped: FloatArray = (basis @ (basis.T @ rows.T)).T
    return snapped


def _arm_scale(
    cols: FloatArray,
    shape: FloatArray,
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
        b = mixing_matrix(shape[:, 0], shape[:, 1], spins, model, ct=ct, km=km)[:, :3]
    except LayoutError:
        return 1.0
    a_rp = float(np.sum(cols[:, :2] * b[:, :2]) / np.sum(b[:, :2] ** 2))
    a_y = float(cols[:, 2] @ b[:, 2] / (b[:, 2] @ b[:, 2]))
    return a_y / a_rp if a_rp > 0 and a_y > 0 else 1.0


def _unit_reach(points: FloatArray) -> FloatArray:
    """Points (n×2) divided by the largest distance from the origin."""
    unit: FloatArray = points / float(np.hypot(points[:, 0], points[:, 1]).max())
    return unit


@dataclass(frozen=True)
class ImpliedLayout:
    """The layout a table implies, before it is judged (:func:`implied_layout`)."""

    table: Table
    rank: int
    condition: float
    uniform_thrust: bool
    column_sums: tuple[int, int, int]
    positions: FloatArray
    spins: tuple[int, ...]
    yaw_uniformity: float

    def fits(self) -> list[Fit]:
        """The table against this layout under every normalization and model, best first."""
        if self.rank < 3:
            return []
        return fits_for(self.table, self.positions[:, 0], self.positions[:, 1], self.spins)

    def hover_feasible(self) -> bool:
        return self.rank >= 3 and hover_feasible(
            self.positions[:, 0], self.positions[:, 1], self.spins
        )

    def readback(self, hover_feasible: bool, fits: list[Fit]) -> Readback:
        """The read-back, with the hover and fits judged of this layout."""
        return Readback(
            positions=self.positions,
            spins=self.spins,
            yaw_uniformity=self.yaw_uniformity,
            spin_sum=sum(self.spins),
            column_sums=self.column_sums,
            hover_feasible=hover_feasible,
            rank=self.rank,
            condition=self.condition,
            uniform_thrust=self.uniform_thrust,
            fits=fits,
        )


def implied_layout(
    roll: Sequence[int],
    pitch: Sequence[int],
    yaw: Sequence[int],
    thrust: Sequence[int],
    scale: int,
) -> ImpliedLayout:
    """The positions and spins an integer table implies (see :func:`read_back`)."""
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
        nowhere = np.full((n, 2), np.nan)
        return ImpliedLayout(table, rank, cond, uniform, sums, nowhere, spins, float("nan"))
    cols = arr if not uniform and rank_and_condition(arr)[0] == 4 else rpy
    implied = np.asarray(np.linalg.pinv(cols), dtype=np.float64)
    d = implied[2]
    spins = tuple(1 if v > 0 else -1 for v in d)
    known = [np.array(spins, dtype=np.float64)] + ([np.ones(n)] if cols is arr else [])
    rows = _snap_rows(cols, implied[:2], np.column_stack(known))
    shape = _unit_reach(np.column_stack([rows[1], -rows[0]]))
    positions = shape * _arm_scale(cols, shape, spins, "4dof" if cols is arr else "3dof")
    return ImpliedLayout(table, rank, cond, uniform, sums, positions, spins, _uniformity(d))


def implied_layouts(tables: Sequence[Table]) -> list[ImpliedLayout | None]:
    """:func:`implied_layout` of many tables of one motor count, computed as stacks (the repair
    search reads back dozens of candidates a table): the same layouts up to rounding in the
    last bits. None where :func:`implied_layout` raises ValueError or the rank is below 3 (no
    positions). A table whose bases lack the ranks a full-rank table has is read back alone."""
    found: list[ImpliedLayout | None] = [None] * len(tables)
    if not tables:
        return found
    arr = np.array([table.as_array() for table in tables])  # K×n×4
    rank, cond = _ranks_and_conditions(arr[..., :3])
    uniform = np.array([len(set(table.thrust)) == 1 for table in tables]) & (arr.shape[1] > 0)
    four = ~uniform & (_ranks_and_conditions(arr)[0] == 4)
    for with_thrust in (False, True):
        members = np.flatnonzero((rank >= 3) & (four == with_thrust))
        if not members.size:
            continue
        cols = arr[members] if with_thrust else arr[members][..., :3]
        for k, layout in zip(members.tolist(), _implied_stack(cols, with_thrust)):
            table = tables[k]
            if layout is None:
                try:
                    alone = implied_layout(*table.columns, table.scale)
                except ValueError:  # LayoutError included
                    continue
                found[k] = alone if alone.rank >= 3 else None
                continue
            positions, spins, uniformity = layout
            sums = (sum(table.roll), sum(table.pitch), sum(table.yaw))
            found[k] = ImpliedLayout(
                table, int(rank[k]), float(cond[k]), bool(uniform[k]), sums, positions, spins,
                uniformity,
            )  # fmt: skip
    return found


def _orth_stack(m: FloatArray) -> tuple[FloatArray, npt.NDArray[np.intp]]:
    """:func:`_orth` of a stack of matrices: each one's full basis ``u``, and how many of its
    columns :func:`_orth` keeps."""
    u, sv, _ = np.linalg.svd(m, full_matrices=False)
    return u, np.sum(sv > sv[..., :1] * _RANK_TOL, axis=-1)


def _implied_stack(
    cols: FloatArray, with_thrust: bool
) -> list[tuple[FloatArray, tuple[int, ...], float] | None]:
    """Positions, spins and yaw uniformity of :func:`implied_layout`, for a stack of full-rank
    K×n×m column sets (roll, pitch, yaw and, ``with_thrust``, thrust); None for each one whose
    bases do not have the expected ranks or whose positions are not finite."""
    count, _, m = cols.shape
    implied = np.asarray(np.linalg.pinv(cols), dtype=np.float64)  # K×m×n
    d = implied[:, 2]
    spins = np.where(d > 0, 1.0, -1.0)
    known = np.stack([spins, np.ones_like(spins)] if with_thrust else [spins], axis=-1)
    given = known.shape[-1]
    q, q_rank = _orth_stack(cols)
    q = q[..., :m]
    v, v_rank = _orth_stack(q @ (np.swapaxes(q, -1, -2) @ known))
    v = v[..., :given]
    rest, rest_rank = _orth_stack(q - v @ (np.swapaxes(v, -1, -2) @ q))
    basis, basis_rank = _orth_stack(np.concatenate([rest[..., : m - given], known], axis=-1))
    regular = (q_rank == m) & (v_rank == given) & (rest_rank >= m - given) & (basis_rank == m)
    rows = np.swapaxes(
        basis @ (np.swapaxes(basis, -1, -2) @ np.swapaxes(implied[:, :2], -1, -2)), -1, -2
    )
    with np.errstate(divide="ignore", invalid="ignore"):
        shape = np.stack([rows[:, 1], -rows[:, 0]], axis=-1)  # K×n×2
        shape = shape / np.hypot(shape[..., 0], shape[..., 1]).max(axis=-1)[:, None, None]
    finite = np.isfinite(shape).all(axis=(-2, -1))
    scales = np.ones(count)
    if finite.any():
        scales[finite] = _arm_scales(cols[finite], shape[finite], spins[finite], with_thrust)
    found: list[tuple[FloatArray, tuple[int, ...], float] | None] = []
    for k in range(count):
        if not (regular[k] and finite[k]):
            found.append(None)
            continue
        spin = tuple(1 if value > 0 else -1 for value in d[k])
        found.append((shape[k] * scales[k], spin, _uniformity(d[k].tolist())))
    return found


def _arm_scales(
    cols: FloatArray, shape: FloatArray, spins: FloatArray, with_thrust: bool
) -> FloatArray:
    """:func:`_arm_scale` of a stack of column sets, unit layouts (K×n×2) and spins (K×n)."""
    xa, ya = shape[..., 0], shape[..., 1]
    a = _effectiveness(xa, ya, spins, "4dof" if with_thrust else "3dof", YAW_RATIO, None, None)
    usable = _conditioned(xa, ya, a, a.shape[-2]) & (xa.shape[-1] >= a.shape[-2])
    b = np.asarray(np.linalg.pinv(a), dtype=np.float64)[..., :3]
    with np.errstate(divide="ignore", invalid="ignore"):
        a_rp = np.sum(cols[..., :2] * b[..., :2], axis=(-2, -1)) / np.sum(
            b[..., :2] ** 2, axis=(-2, -1)
        )
        a_y = np.sum(cols[..., 2] * b[..., 2], axis=-1) / np.sum(b[..., 2] ** 2, axis=-1)
        ratio = a_y / a_rp
    scale: FloatArray = np.where(usable & (a_rp > 0) & (a_y > 0), ratio, 1.0)
    return scale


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
    layout = implied_layout(roll, pitch, yaw, thrust, scale)
    return layout.readback(layout.hover_feasible(), layout.fits())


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
    positions: FloatArray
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
    implied = np.linalg.pinv(arr if separable else rpy).tolist()
    if separable and not all(v > 0 for v in implied[3]):
        separable = False
        implied = np.linalg.pinv(rpy).tolist()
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
    shape = _unit_reach(np.array([[ax / c, ay / c] for (ax, ay), c in zip(arms, ct)]))
    for i, j in pairs:
        shape[i] = shape[j] = (shape[i] + shape[j]) / 2
    model = "4dof" if separable else "3dof"
    cols = arr if separable else rpy
    positions = shape * _arm_scale(cols, shape, spins, model, ct=ct, km=km)
    try:
        fits = fits_for(table, positions[:, 0], positions[:, 1], spins, ct=ct, km=km)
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
        denom = sum(v * v for v in nw)
        factors.append(sum(a * b for a, b in zip(o, nw)) / denom if denom > 0 else float("nan"))
    return factors[0], factors[1], factors[2]
