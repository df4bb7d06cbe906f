"""Small dense linear algebra in pure Python, for the mixing math's 3×n and 4×n matrices.

Importing numpy costs more than all the math of one airframe, so the mixing math uses this
instead. :class:`Matrix` holds rows of floats; :class:`Vector` is a tuple of floats. Both index
and reduce like numpy arrays for the few forms the math needs (``m[i, j]``, ``m[:, j]``,
``m[:, :3]``, ``v.max()``), and convert to numpy arrays where numpy is at hand.

The SVD is one-sided Jacobi (Hestenes): rotations orthogonalize the rows (or columns, whichever
are fewer) until every pair is orthogonal to machine precision, which gives the singular values
to high relative accuracy, as LAPACK does. It serves the rank, the condition number, the
pseudo-inverse, least squares and orthonormal bases, with numpy's cutoffs.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Iterator, Sequence
from operator import add, mul, sub, truediv
from typing import TYPE_CHECKING, Any, SupportsFloat, SupportsIndex, Union, overload

Rows = Union["Matrix", Sequence[Sequence[float]]]

EPS = 2.0**-52
"""Machine epsilon of a float (numpy's ``finfo(float).eps``)."""
_MAX_SWEEPS = 60


class LinAlgError(ValueError):
    """A singular system (as numpy's ``LinAlgError``, a ValueError)."""


class Vector(tuple[float, ...]):
    """A tuple of floats with numpy's reductions."""

    __slots__ = ()

    def sum(self) -> float:
        return float(sum(self))

    def mean(self) -> float:
        return float(sum(self)) / len(self)

    def max(self) -> float:
        return max(self)

    def min(self) -> float:
        return min(self)


def _reflected(op: Callable[[float, float], float]) -> Callable[[float, float], float]:
    return lambda a, b: op(b, a)


def _picked(items: Sequence[Any], key: slice | Sequence[int]) -> list[Any]:
    if isinstance(key, slice):
        return list(items[key])
    return [items[i] for i in key]


class Matrix:
    """A dense matrix of floats, stored as a tuple of row tuples; immutable."""

    __slots__ = ("rows", "shape")

    rows: tuple[tuple[float, ...], ...]
    shape: tuple[int, int]

    def __init__(self, rows: Iterable[Iterable[SupportsFloat]], columns: int | None = None) -> None:
        data = tuple(tuple(float(v) for v in row) for row in rows)
        width = len(data[0]) if data else (columns or 0)
        if any(len(row) != width for row in data) or (columns is not None and width != columns):
            raise ValueError("rows of different lengths")
        self.rows, self.shape = data, (len(data), width)

    @classmethod
    def of(cls, rows: Sequence[Sequence[float]], columns: int | None = None) -> Matrix:
        """Wrap rows of floats of one length without checking them."""
        m = cls.__new__(cls)
        m.rows = tuple(tuple(row) for row in rows)
        m.shape = (len(m.rows), len(m.rows[0]) if m.rows else (columns or 0))
        return m

    @classmethod
    def from_columns(cls, columns: Sequence[Sequence[float]], rows: int = 0) -> Matrix:
        """The matrix with these columns (``rows`` rows when there are none)."""
        if not columns:
            return cls.of([()] * rows)
        return cls.of(list(zip(*columns)), len(columns))

    @property
    def T(self) -> Matrix:
        return Matrix.of(list(zip(*self.rows)), self.shape[0])

    @property
    def columns(self) -> list[tuple[float, ...]]:
        """The columns, as tuples."""
        if not self.rows:
            return [()] * self.shape[1]
        return list(zip(*self.rows))

    def column(self, j: int) -> Vector:
        return Vector([row[j] for row in self.rows])

    def __len__(self) -> int:
        return self.shape[0]

    def __iter__(self) -> Iterator[tuple[float, ...]]:
        return iter(self.rows)

    if TYPE_CHECKING:

        @overload
        def __getitem__(self, key: SupportsIndex) -> Vector: ...
        @overload
        def __getitem__(self, key: tuple[SupportsIndex, SupportsIndex]) -> float: ...
        @overload
        def __getitem__(self, key: tuple[SupportsIndex, slice | Sequence[int]]) -> Vector: ...
        @overload
        def __getitem__(self, key: tuple[slice | Sequence[int], SupportsIndex]) -> Vector: ...
        @overload
        def __getitem__(
            self, key: slice | tuple[slice | Sequence[int], slice | Sequence[int]]
        ) -> Matrix: ...

    def __getitem__(self, key: Any) -> Any:
        """numpy's basic indexing: ``m[i]``, ``m[i, j]``, ``m[:, j]``, ``m[i, :]``, ``m[a:b, c:d]``
        (and lists of indices in place of slices)."""
        if not isinstance(key, tuple):
            if isinstance(key, slice):
                return Matrix.of(self.rows[key], self.shape[1])
            return Vector(self.rows[key])
        r, c = key
        if hasattr(r, "__index__"):
            row = self.rows[r]
            return row[c] if hasattr(c, "__index__") else Vector(_picked(row, c))
        rows = _picked(self.rows, r)
        if hasattr(c, "__index__"):
            return Vector([row[c] for row in rows])
        width = len(_picked(range(self.shape[1]), c))
        return Matrix.of([_picked(row, c) for row in rows], width)

    def __array__(self, dtype: Any = None, copy: Any = None) -> Any:
        import numpy as np  # noqa: PLC0415 (only when numpy asks)

        array: Any = np.array(self.rows, dtype=dtype or float).reshape(self.shape)
        return array

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Matrix) and (self.shape, self.rows) == (other.shape, other.rows)

    def __hash__(self) -> int:
        return hash((self.shape, self.rows))

    def __repr__(self) -> str:
        return f"Matrix({[list(row) for row in self.rows]!r})"

    def __matmul__(self, other: object) -> Matrix:
        if not isinstance(other, Matrix):
            return NotImplemented
        return matmul(self, other)

    def _elementwise(self, other: object, op: Callable[[float, float], float]) -> Any:
        """``op`` entry by entry with a matrix of one shape or a number; else NotImplemented."""
        if isinstance(other, Matrix):
            if other.shape != self.shape:
                raise ValueError(f"shapes {self.shape} and {other.shape} differ")
            return Matrix.of(
                [tuple(map(op, a, b)) for a, b in zip(self.rows, other.rows)], self.shape[1]
            )
        if isinstance(other, (int, float)):
            return Matrix.of([tuple(op(v, other) for v in row) for row in self.rows], self.shape[1])
        return NotImplemented

    def __add__(self, other: object) -> Matrix:
        result: Matrix = self._elementwise(other, add)
        return result

    def __sub__(self, other: object) -> Matrix:
        result: Matrix = self._elementwise(other, sub)
        return result

    def __mul__(self, other: object) -> Matrix:
        result: Matrix = self._elementwise(other, mul)
        return result

    def __rmul__(self, other: object) -> Matrix:
        result: Matrix = self._elementwise(other, _reflected(mul))
        return result

    def __radd__(self, other: object) -> Matrix:
        result: Matrix = self._elementwise(other, _reflected(add))
        return result

    def __rsub__(self, other: object) -> Matrix:
        result: Matrix = self._elementwise(other, _reflected(sub))
        return result

    def __truediv__(self, other: object) -> Matrix:
        result: Matrix = self._elementwise(other, truediv)
        return result

    def __neg__(self) -> Matrix:
        return Matrix.of([tuple(-v for v in row) for row in self.rows], self.shape[1])

    def __abs__(self) -> Matrix:
        return Matrix.of([tuple(map(abs, row)) for row in self.rows], self.shape[1])

    def max(self) -> float:
        return max(max(row) for row in self.rows)

    def min(self) -> float:
        return min(min(row) for row in self.rows)

    def sum(self, axis: int | None = None) -> Any:
        """The sum of all entries, or per column (``axis=0``) or row (``axis=1``) as a Vector."""
        if axis is None:
            return float(sum(sum(row) for row in self.rows))
        if axis == 0:
            return Vector(float(sum(col)) for col in self.columns)
        return Vector(float(sum(row)) for row in self.rows)

    def tolist(self) -> list[list[float]]:
        return [list(row) for row in self.rows]


def dot(u: Iterable[float], v: Iterable[float]) -> float:
    """The dot product, summed in order."""
    return float(sum(map(mul, u, v)))


def norm(v: Sequence[float]) -> float:
    """The 2-norm of a vector (as numpy: the root of the sum of squares)."""
    return math.sqrt(dot(v, v))


def _combine(coefs: Sequence[float], vectors: Sequence[Sequence[float]]) -> list[float]:
    """``sum_k coefs[k] * vectors[k]`` entry by entry, summed in order (as :func:`dot`)."""
    total = [coefs[0] * x for x in vectors[0]]
    for c, vector in zip(coefs[1:], vectors[1:]):
        total = [t + c * x for t, x in zip(total, vector)]
    return total


def matmul(a: Rows, b: Rows) -> Matrix:
    """``a @ b``."""
    rows = a.rows if isinstance(a, Matrix) else a
    brows = b.rows if isinstance(b, Matrix) else b
    bt = list(zip(*brows))
    width = b.shape[1] if isinstance(b, Matrix) else len(bt)
    if len(rows) <= 8 or not brows or not bt:
        return Matrix.of([tuple(dot(row, col) for col in bt) for row in rows], width)
    columns = list(zip(*rows))  # a tall a: whole columns at a time
    return Matrix.from_columns([_combine(col, columns) for col in bt], len(rows))


def matvec(a: Rows, v: Sequence[float]) -> Vector:
    """``a @ v``."""
    return Vector(dot(row, v) for row in a)


def _jacobi(vectors: list[list[float]]) -> tuple[list[float], list[list[float]], list[list[float]]]:
    """One-sided Jacobi: plane rotations that make ``vectors`` mutually orthogonal.

    Returns the singular values (the final norms), the rotated vectors ``w`` and the
    orthogonal ``v`` (``v[i][k]``) with ``w[k] = sum_i v[i][k] * vectors[i]``, all ordered by
    decreasing singular value.
    """
    k = len(vectors)
    w = [list(x) for x in vectors]
    v = [[1.0 if i == j else 0.0 for j in range(k)] for i in range(k)]
    for _ in range(_MAX_SWEEPS):
        rotated = False
        squares = [dot(x, x) for x in w]  # kept up to date by the rotations, fresh each sweep
        for i in range(k - 1):
            for j in range(i + 1, k):
                wi, wj = w[i], w[j]
                gamma = dot(wi, wj)
                if gamma == 0.0:
                    continue
                alpha, beta = squares[i], squares[j]
                if abs(gamma) <= EPS * math.sqrt(alpha) * math.sqrt(beta):
                    continue
                rotated = True
                zeta = (beta - alpha) / (2.0 * gamma)
                t = math.copysign(1.0, zeta) / (abs(zeta) + math.hypot(1.0, zeta))
                c = 1.0 / math.sqrt(1.0 + t * t)
                s = c * t
                w[i] = [c * a - s * b for a, b in zip(wi, wj)]
                w[j] = [s * a + c * b for a, b in zip(wi, wj)]
                squares[i], squares[j] = max(alpha - t * gamma, 0.0), max(beta + t * gamma, 0.0)
                for row in v:
                    a, b = row[i], row[j]
                    row[i], row[j] = c * a - s * b, s * a + c * b
        if not rotated:
            break
    sigma = [norm(x) for x in w]
    order = sorted(range(k), key=lambda i: -sigma[i])
    return (
        [sigma[i] for i in order],
        [w[i] for i in order],
        [[row[i] for i in order] for row in v],
    )


def _decompose(a: Rows) -> tuple[bool, list[float], list[list[float]], list[list[float]]]:
    """``(by_rows, s, w, v)``: Jacobi on the rows of ``a`` when they are no more than its
    columns (then ``a = v @ w``), else on its columns (then ``a = w.T @ v.T``)."""
    rows = a.rows if isinstance(a, Matrix) else [tuple(map(float, row)) for row in a]
    width = len(rows[0]) if rows else 0
    by_rows = len(rows) <= width
    s, w, v = _jacobi([list(r) for r in (rows if by_rows else zip(*rows))])
    return by_rows, s, w, v


def singular_values(a: Rows) -> list[float]:
    """The singular values, largest first (``min(m, n)`` of them)."""
    if not len(a) or not len(a[0]):
        return []
    return _decompose(a)[1]


def matrix_rank(a: Rows, tol: float | None = None) -> int:
    """The number of singular values above ``tol`` (numpy's default: ``s_max * max(m, n) * eps``)."""
    s = singular_values(a)
    if not s:
        return 0
    if tol is None:
        tol = s[0] * max(len(a), len(a[0])) * EPS
    return sum(1 for x in s if x > tol)


def pinv(a: Rows, rcond: float = 1e-15) -> Matrix:
    """The Moore-Penrose pseudo-inverse; singular values up to ``rcond * s_max`` count as 0."""
    m = len(a)
    n = len(a[0]) if m else 0
    if not m or not n:
        return Matrix.of([()] * n if m else [], m)
    by_rows, s, w, v = _decompose(a)
    cutoff = rcond * s[0]
    kept = [k for k in range(len(s)) if s[k] > cutoff]
    if not kept:
        return Matrix.of([(0.0,) * m] * n, m)
    inv2 = [1.0 / s[k] / s[k] for k in kept]
    strong = [w[k] for k in kept]
    vs = [[vi[k] * f for k, f in zip(kept, inv2)] for vi in v]
    if by_rows:  # a = v w: pinv = w.T diag(1/s^2) v.T, n×m, column by column
        return Matrix.from_columns([_combine(vsi, strong) for vsi in vs], n)
    # a = w.T v.T (w's rows are a's columns rotated): pinv = v diag(1/s^2) w, n×m
    return Matrix.of([tuple(_combine(vsi, strong)) for vsi in vs], m)


def orth(a: Rows, rtol: float) -> Matrix:
    """An orthonormal basis of the column space of ``a``, as columns, strongest first: the left
    singular vectors whose singular value exceeds ``rtol * s_max``."""
    m = len(a)
    if not m or not len(a[0]):
        return Matrix.of([()] * m)
    by_rows, s, w, v = _decompose(a)
    kept = [k for k in range(len(s)) if s[k] > s[0] * rtol]
    if by_rows:  # a = v w: the left singular vectors are v's columns
        return Matrix.of([tuple(row[k] for k in kept) for row in v], len(kept))
    return Matrix.from_columns([[x / s[k] for x in w[k]] for k in kept], m)


def lstsq(a: Rows, b: Sequence[float], rcond: float | None = None) -> Vector:
    """The minimum-norm least-squares solution of ``a x = b`` (numpy's ``lstsq``; singular values
    up to ``rcond * s_max`` count as 0, by default ``eps * max(m, n)``)."""
    m = len(a)
    n = len(a[0]) if m else 0
    cut = EPS * max(m, n) if rcond is None else rcond
    # numpy keeps singular values above the cutoff; pinv drops those up to it
    return matvec(pinv(a, cut), b)


def solve(a: Rows, b: Sequence[float]) -> Vector:
    """The solution of the square system ``a x = b``: Gaussian elimination with partial pivoting."""
    n = len(a)
    m = [[float(v) for v in row] + [float(bi)] for row, bi in zip(a, b)]
    for col in range(n):
        pivot = max(range(col, n), key=lambda r: abs(m[r][col]))
        if m[pivot][col] == 0.0:
            raise LinAlgError("singular matrix")
        m[col], m[pivot] = m[pivot], m[col]
        top = m[col]
        for r in range(col + 1, n):
            row = m[r]
            f = row[col] / top[col]
            if f:
                for c in range(col, n + 1):
                    row[c] -= f * top[c]
    x = [0.0] * n
    for r in range(n - 1, -1, -1):
        row = m[r]
        x[r] = (row[n] - dot(row[r + 1 : n], x[r + 1 :])) / row[r]
    return Vector(x)
