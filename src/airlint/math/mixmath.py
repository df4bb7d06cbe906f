"""Motor-mixing math: effectiveness, pseudo-inverse, normalizations and read-back.

Conventions (body frame FRD, spins seen from above): a rotor at ``(x, y)`` with spin ``d``
(+1 CCW, -1 CW) makes roll ``-y``, pitch ``+x`` and yaw ``k*d`` per unit thrust. Pure numpy, no I/O.

Per-rotor factors (keyword arguments ``ct`` and ``km``, default 1 for every rotor; PX4's
``CA_ROTORn_CT`` and ``KM`` relative to a nominal rotor) weight the effectiveness matrix: rotor i's
column is ``ct_i * (-y_i, x_i, k*km_i*d_i[, 1])``. ``ct`` is the thrust per unit command, ``km``
the reaction torque per unit thrust. A lower coaxial rotor in the upper one's wake has ``ct`` of
about 0.7-0.85.
"""

from __future__ import annotations

import importlib.util
import sys
from collections.abc import Sequence
from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from airlint.math.conventions import NORMALIZATIONS


def _lazy_module(name: str) -> object:
    """``name``, imported on its first attribute access: numpy costs about 100 ms to import,
    and a file without a mixing table (three in four) never needs it."""
    if name in sys.modules:
        return sys.modules[name]
    spec = importlib.util.find_spec(name)
    assert spec is not None and spec.loader is not None
    loader = importlib.util.LazyLoader(spec.loader)
    spec.loader = loader
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    loader.exec_module(module)
    return module


if TYPE_CHECKING:
    import numpy as np
    import numpy.typing as npt

    from airlint.math.layout import Geometry

    FloatArray = npt.NDArray[np.float64]
else:
    np = _lazy_module("numpy")


def preload() -> None:
    """Import numpy now rather than on first use: a parent does it once before forking workers."""
    np.ndarray  # noqa: B018 (an attribute access is what imports a lazy module)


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


def _arrays(x: npt.ArrayLike, y: npt.ArrayLike, spin: npt.ArrayLike) -> tuple[FloatArray, ...]:
    xa, ya, da = (np.asarray(v, dtype=np.float64).reshape(-1) for v in (x, y, spin))
    if not xa.size == ya.size == da.size:
        raise ValueError("x, y and spin must have the same length")
    if not (np.all(np.isfinite(xa)) and np.all(np.isfinite(ya)) and np.all(np.abs(da) > 0)):
        raise ValueError("positions must be finite and spins non-zero")
    return xa, ya, np.sign(da)


MAX_FACTOR = 10.0
"""Largest accepted thrust or torque factor (and 1/MAX_FACTOR the smallest)."""


def factors(n: int, values: npt.ArrayLike | None, what: str = "factor") -> FloatArray:
    """Per-rotor factors as an array of ``n`` positive finite floats (ones for ``None``)."""
    if values is None:
        return np.ones(n)
    f = np.asarray(values, dtype=np.float64).reshape(-1)
    if f.size != n:
        raise ValueError(f"{what}s: {f.size} values for {n} rotors")
    if not (np.all(np.isfinite(f)) and np.all(f > 0)):
        raise ValueError(f"{what}s must be finite and positive")
    return f


def _check_model(model: str) -> None:
    if model not in MODELS:
        raise ValueError(f"unknown model {model!r} (one of {', '.join(MODELS)})")


def effectiveness(
    x: npt.ArrayLike,
    y: npt.ArrayLike,
    spin: npt.ArrayLike,
    model: str = "3dof",
    k: float = YAW_RATIO,
    *,
    ct: npt.ArrayLike | None = None,
    km: npt.ArrayLike | None = None,
) -> FloatArray:
    """The effectiveness matrix ``[-y; x; k*d]`` (3×n), with a row of ones for ``4dof``;
    each rotor's column times its thrust factor, its yaw entry also times its torque factor."""
    _check_model(model)
    xa, ya, da = _arrays(x, y, spin)
    rows = [-ya, xa, k * da] + ([np.ones_like(xa)] if model == "4dof" else [])
    a = np.vstack(rows)
    if ct is None and km is None:
        return a
    a[2] *= factors(xa.size, km, "torque factor")
    weighted: FloatArray = a * factors(xa.size, ct, "thrust factor")
    return weighted


def rank_and_condition(matrix: npt.ArrayLike) -> tuple[int, float]:
    """Numerical rank and 2-norm condition number (``inf`` when rank-deficient)."""
    m = np.asarray(matrix, dtype=np.float64)
    if m.size == 0:
        return 0, float("inf")
    s = np.linalg.svd(m, compute_uv=False)
    rank = int(np.sum(s > s[0] * _RANK_TOL)) if s[0] > 0 else 0
    if rank < min(m.shape):
        return rank, float("inf")
    return rank, float(s[0] / s[-1])


def check_layout(
    x: npt.ArrayLike,
    y: npt.ArrayLike,
    spin: npt.ArrayLike,
    model: str = "4dof",
    *,
    ct: npt.ArrayLike | None = None,
    km: npt.ArrayLike | None = None,
) -> None:
    """Raise :class:`LayoutError` unless the layout has a well-conditioned mixer under ``model``.

    Coaxial rotors (one position, opposite spins) are fine: duplicate positions add nothing to
    the position matrix, and the opposite spins keep yaw apart from thrust.
    """
    _check_model(model)
    xa, ya, da = _arrays(x, y, spin)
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
    a = effectiveness(xa, ya, da, model, ct=ct, km=km)
    a = a / np.linalg.norm(a, axis=1, keepdims=True)  # row equilibration: scale-free condition
    rank, cond = rank_and_condition(a)
    if rank < need:
        if model == "4dof" and np.all(da == da[0]):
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
    x: npt.ArrayLike,
    y: npt.ArrayLike,
    spin: npt.ArrayLike,
    model: str,
    k: float = YAW_RATIO,
    *,
    ct: npt.ArrayLike | None = None,
    km: npt.ArrayLike | None = None,
) -> FloatArray:
    """``pinv`` of the (weighted) effectiveness matrix: n×3 (``3dof``) or n×4 (``4dof``)."""
    check_layout(x, y, spin, model, ct=ct, km=km)
    a = effectiveness(x, y, spin, model, k, ct=ct, km=km)
    return np.asarray(np.linalg.pinv(a), dtype=np.float64)


def round_half_away(values: npt.ArrayLike) -> FloatArray:
    """Round halves away from zero (octave's ``round``)."""
    v = np.asarray(values, dtype=np.float64)
    return np.asarray(np.sign(v) * np.floor(np.abs(v) + 0.5), dtype=np.float64)


def _round(values: FloatArray, normalization: str) -> FloatArray:
    if normalization == "paparazzi":
        return np.asarray(np.round(values), dtype=np.float64)
    return round_half_away(values)


def exact_table(
    x: npt.ArrayLike,
    y: npt.ArrayLike,
    spin: npt.ArrayLike,
    normalization: str,
    scale: float,
    model: str,
    k: float = YAW_RATIO,
    *,
    ct: npt.ArrayLike | None = None,
    km: npt.ArrayLike | None = None,
) -> FloatArray:
    """The n×4 (roll, pitch, yaw, thrust) table before rounding (docs/design/mixing-math.md §3).

    Values are cleaned to 9 decimals so that floating noise does not decide rounding ties. With
    factors, the table is the pseudo-inverse of the weighted effectiveness matrix, normalized as
    without them (the paparazzi lever arms use unit directions, which factors do not change).
    """
    if normalization not in NORMALIZATIONS:
        raise ValueError(f"unknown normalization {normalization!r} ({', '.join(NORMALIZATIONS)})")
    b4 = mixing_matrix(x, y, spin, model, k, ct=ct, km=km)
    b = b4[:, :3]
    if normalization == "wiki":
        top = float(b.max())
        if top <= 0:
            raise LayoutError("no positive coefficient: the wiki normalization is undefined")
        rpy = b * scale / top
    elif normalization == "per-axis":
        rpy = b * scale / np.abs(b).max(axis=0)
    else:
        xy = effectiveness(x, y, spin)[:2]
        norms = np.linalg.norm(xy, axis=0)
        xy_n = xy / np.where(norms > norms.max() * _RANK_TOL, norms, np.inf)
        max_lever = float(xy_n.max())
        if max_lever <= 0:
            raise LayoutError("no rotor ahead of or left of the CG: paparazzi lever arm undefined")
        rp = float(np.abs(b[:, :2]).max()) / max_lever
        yw = 2 * float(np.abs(b[:, 2]).max())
        rpy = scale * b / np.array([rp, rp, yw])
    if model == "4dof":
        thrust = b4[:, 3] * scale / b4[:, 3].mean()
    else:
        thrust = np.full(b.shape[0], float(scale))
    table = np.column_stack([rpy, thrust])
    cleaned: FloatArray = np.round(table, _CLEAN_DECIMALS) + 0.0  # -0.0 becomes 0.0
    return cleaned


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

    @classmethod
    def from_array(cls, table: npt.ArrayLike, scale: int) -> Table:
        """Build from an n×4 array of (already rounded) values."""
        t = np.asarray(table, dtype=np.float64)
        cols = [tuple(int(v) for v in t[:, j]) for j in range(4)]
        return cls(cols[0], cols[1], cols[2], cols[3], int(scale))


def compute_table(
    x: npt.ArrayLike,
    y: npt.ArrayLike,
    spin: npt.ArrayLike,
    normalization: str = "paparazzi",
    scale: int = 256,
    model: str = "4dof",
    k: float = YAW_RATIO,
    *,
    ct: npt.ArrayLike | None = None,
    km: npt.ArrayLike | None = None,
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
    x: npt.ArrayLike,
    y: npt.ArrayLike,
    spin: npt.ArrayLike,
    *,
    km: npt.ArrayLike | None = None,
) -> bool:
    """Whether thrusts ``t > 0``, ``sum(t) = 1`` exist with zero roll, pitch and yaw moment.

    Solved as NNLS on ``t = floor + s, s >= 0``, with ``floor`` a small share of ``1/n``. Thrust
    factors do not matter (any positive thrust is reachable); torque factors weight the yaw row.
    """
    xa, ya, da = _arrays(x, y, spin)
    if km is not None:
        da = da * factors(xa.size, km, "torque factor")
    reach = float(np.hypot(xa, ya).max()) if xa.size else 0.0
    if reach == 0:
        return bool(xa.size and np.any(da > 0) and np.any(da < 0))
    m = np.vstack([-ya / reach, xa / reach, da, np.ones_like(xa)])
    floor = HOVER_MIN_SHARE / xa.size
    target = np.array([0.0, 0.0, 0.0, 1.0]) - m @ np.full(xa.size, floor)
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
    x: npt.ArrayLike,
    y: npt.ArrayLike,
    spin: npt.ArrayLike,
    k: float = YAW_RATIO,
    *,
    ct: npt.ArrayLike | None = None,
    km: npt.ArrayLike | None = None,
) -> list[Fit]:
    """Compare a table with a layout (and its rotors' factors) under every normalization × model,
    best fit first.

    Combinations that have no mixer for the layout are left out.
    """
    actual = table.as_array()
    fits = []
    for normalization in NORMALIZATIONS:
        for model in MODELS:
            try:
                expected = exact_table(
                    x, y, spin, normalization, table.scale, model, k, ct=ct, km=km
                )
            except LayoutError:
                continue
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
    ct: npt.ArrayLike | None = None,
    km: npt.ArrayLike | None = None,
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
        spins = tuple(int(s) for s in np.sign(rpy[:, 2])) if n else ()
        return Readback(
            np.full((n, 2), np.nan),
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
    implied = np.asarray(np.linalg.pinv(cols), dtype=np.float64)
    d = implied[2]
    spins = tuple(1 if v > 0 else -1 for v in d)
    known = [np.array(spins, dtype=np.float64)] + ([np.ones(n)] if cols is arr else [])
    rows = _snap_rows(cols, implied[:2], np.column_stack(known))
    shape = np.column_stack([rows[1], -rows[0]])
    shape /= float(np.hypot(shape[:, 0], shape[:, 1]).max())
    positions = shape * _arm_scale(cols, shape, spins, "4dof" if cols is arr else "3dof")
    uniformity = _uniformity(d)
    xs, ys = positions[:, 0], positions[:, 1]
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
    implied = np.asarray(np.linalg.pinv(arr if separable else rpy), dtype=np.float64)
    if separable and not np.all(implied[3] > 0):
        separable = False
        implied = np.asarray(np.linalg.pinv(rpy), dtype=np.float64)
    spins = tuple(1 if v > 0 else -1 for v in implied[2])
    arms = np.column_stack([implied[1], -implied[0]])
    torque_thrust = np.abs(implied[2])  # ct * km, up to one scale
    lengths = np.hypot(arms[:, 0], arms[:, 1])
    if float(torque_thrust.min()) <= float(torque_thrust.max()) * 1e-6:
        return None
    if separable:
        ct = implied[3].copy()
        pairs = coaxial_pairs(arms / ct[:, None], spins)
    else:
        ct = torque_thrust.copy()
        directions = arms / np.where(lengths > 0, lengths, np.inf)[:, None]
        pairs = coaxial_pairs(directions, spins)
        for i, j in pairs:  # one position: thrusts in the ratio of the arms
            share = (torque_thrust[i] + torque_thrust[j]) / (lengths[i] + lengths[j])
            ct[i], ct[j] = lengths[i] * share, lengths[j] * share
    if float(ct.min()) <= float(ct.max()) * 1e-6:
        return None
    ct = ct / float(ct.max())
    km = torque_thrust / ct
    km = km / float(np.median(km))
    shape = arms / ct[:, None]
    shape /= float(np.hypot(shape[:, 0], shape[:, 1]).max())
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
        thrust=tuple(float(v) for v in ct),
        torque=tuple(float(v) for v in km),
        pairs=pairs,
        fits=fits,
    )


def coaxial_pairs(points: FloatArray, spins: tuple[int, ...]) -> tuple[tuple[int, int], ...]:
    """Pairs ``(i, j)``, ``i < j``, of rotors of opposite spin within :data:`PAIR_TOLERANCE` of
    the reach of each other: the coaxial pairs of a layout read back from a table. Each rotor is
    in one pair at most, the closest pairs chosen first."""
    n = points.shape[0]
    reach = float(np.hypot(points[:, 0], points[:, 1]).max()) if n else 0.0
    candidates = sorted(
        (float(np.hypot(*(points[i] - points[j]))), i, j)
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


def _uniformity(row: FloatArray) -> float:
    """max|v|/min|v| over a row whose entries should be equal in magnitude; inf if one is 0."""
    magnitudes = np.abs(row)
    low = float(magnitudes.min())
    return float(magnitudes.max()) / low if low > 0 else float("inf")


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
        o = np.asarray(o_col, dtype=np.float64) / old.scale
        nw = np.asarray(n_col, dtype=np.float64) / new.scale
        denom = float(nw @ nw)
        factors.append(float(o @ nw) / denom if denom > 0 else float("nan"))
    return factors[0], factors[1], factors[2]
