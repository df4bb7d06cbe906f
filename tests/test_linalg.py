"""airlint.math.linalg against numpy as the oracle, on small random matrices: full rank,
rank-deficient and ill-conditioned."""

from __future__ import annotations

import itertools
import math
import subprocess
import sys

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from airlint.math import linalg
from airlint.math.linalg import Matrix
from airlint.math.mixmath import HOVER_MIN_SHARE, _nnls, hover_feasible, rank_and_condition
from tests.conftest import FIXTURES, ROOT

PROPERTY = settings(max_examples=150, deadline=None)
ENTRY = st.integers(-(10**6), 10**6).map(lambda v: v / 1e5)
"""Entries in [-10, 10], none so small that their products underflow."""


@st.composite
def matrices(draw: st.DrawFn, max_rows: int = 6, max_columns: int = 12) -> np.ndarray:
    """A random matrix; sometimes of lower rank (a product of thinner factors), sometimes
    ill-conditioned (one direction shrunk by up to 1e-7), sometimes with a zero row."""
    m = draw(st.integers(1, max_rows))
    n = draw(st.integers(1, max_columns))
    kind = draw(st.sampled_from(("plain", "low rank", "ill", "zero row")))
    if kind == "low rank" and min(m, n) > 1:
        r = draw(st.integers(1, min(m, n) - 1))
        left = np.array(draw(st.lists(ENTRY, min_size=m * r, max_size=m * r))).reshape(m, r)
        right = np.array(draw(st.lists(ENTRY, min_size=r * n, max_size=r * n))).reshape(r, n)
        product: np.ndarray = left @ right
        return product
    a = np.array(draw(st.lists(ENTRY, min_size=m * n, max_size=m * n))).reshape(m, n)
    if kind == "ill" and min(m, n) > 1:
        u, s, vt = np.linalg.svd(a, full_matrices=False)
        s[-1] = s[0] * draw(st.floats(1e-7, 1e-3))
        a = (u * s) @ vt
    elif kind == "zero row":
        a[draw(st.integers(0, m - 1))] = 0.0
    return a


def _clear_of(s: np.ndarray, cutoff: float, margin: float = 1e3) -> bool:
    """Whether no singular value is within a factor ``margin`` of ``cutoff``."""
    return bool(np.all((s > cutoff * margin) | (s < cutoff / margin)))


@PROPERTY
@given(matrices())
def test_singular_values(a: np.ndarray) -> None:
    expected = np.linalg.svd(a, compute_uv=False)
    got = linalg.singular_values(a.tolist())
    assert len(got) == len(expected)
    top = max(float(expected[0]), 1e-300)
    np.testing.assert_allclose(got, expected, rtol=1e-12, atol=1e-13 * top)


@PROPERTY
@given(matrices())
def test_rank(a: np.ndarray) -> None:
    s = np.linalg.svd(a, compute_uv=False)
    assume(s[0] > 0)
    default = s[0] * max(a.shape) * np.finfo(float).eps
    if _clear_of(s, default):
        assert linalg.matrix_rank(a.tolist()) == np.linalg.matrix_rank(a)
    loose = s[0] * 1e-9
    assume(_clear_of(s, loose))
    assert linalg.matrix_rank(a.tolist(), loose) == np.linalg.matrix_rank(a, loose)


@PROPERTY
@given(matrices())
def test_rank_and_condition(a: np.ndarray) -> None:
    s = np.linalg.svd(a, compute_uv=False)
    assume(s[0] > 0 and _clear_of(s, s[0] * 1e-9))
    rank, cond = rank_and_condition(a)
    assert rank == np.linalg.matrix_rank(a, s[0] * 1e-9)
    if rank < min(a.shape):
        assert math.isinf(cond)
    else:
        assert cond == pytest.approx(np.linalg.cond(a), rel=1e-9)


@PROPERTY
@given(matrices())
def test_pinv(a: np.ndarray) -> None:
    s = np.linalg.svd(a, compute_uv=False)
    assume(s[0] > 0)
    rcond = 1e-9  # a cutoff well clear of rounding noise: pinv jumps where it cuts
    assume(_clear_of(s, s[0] * rcond))
    expected = np.linalg.pinv(a, rcond=rcond)
    got = np.asarray(linalg.pinv(a.tolist(), rcond))
    assert got.shape == expected.shape
    kept = s[s > s[0] * rcond]
    cond = float(kept[0] / kept[-1])
    np.testing.assert_allclose(got, expected, atol=1e-13 * cond * np.abs(expected).max())


@PROPERTY
@given(matrices())
def test_pinv_is_the_moore_penrose_inverse(a: np.ndarray) -> None:
    s = np.linalg.svd(a, compute_uv=False)
    assume(s[0] > 0 and _clear_of(s, s[0] * 1e-15, 1e6))
    p = np.asarray(linalg.pinv(a.tolist()))
    kept = s[s > s[0] * 1e-15]
    tol = 1e-12 * float(kept[0] / kept[-1])  # the errors grow with the condition number
    np.testing.assert_allclose(a @ p @ a, a, atol=tol * float(np.abs(a).max()))
    np.testing.assert_allclose(p @ a @ p, p, atol=tol * float(np.abs(p).max()))
    np.testing.assert_allclose((a @ p).T, a @ p, atol=tol)
    np.testing.assert_allclose((p @ a).T, p @ a, atol=tol)


@PROPERTY
@given(matrices(), st.data())
def test_lstsq(a: np.ndarray, data: st.DataObject) -> None:
    b = np.array(data.draw(st.lists(ENTRY, min_size=a.shape[0], max_size=a.shape[0])))
    s = np.linalg.svd(a, compute_uv=False)
    assume(s[0] > 0)
    rcond = 1e-9
    assume(_clear_of(s, s[0] * rcond))
    expected = np.linalg.lstsq(a, b, rcond=rcond)[0]
    got = linalg.lstsq(a.tolist(), b.tolist(), rcond)
    kept = s[s > s[0] * rcond]
    cond = float(kept[0] / kept[-1])
    size = max(float(np.abs(expected).max()), float(np.abs(b).max()) / float(kept[-1]), 1e-300)
    np.testing.assert_allclose(got, expected, atol=1e-12 * cond * size)


def test_lstsq_default_cutoff_is_numpys() -> None:
    a = [[1.0, 2.0], [2.0, 4.0], [0.0, 0.0]]  # rank 1
    b = [1.0, 2.0, 3.0]
    np.testing.assert_allclose(linalg.lstsq(a, b), np.linalg.lstsq(a, b, rcond=None)[0])


@PROPERTY
@given(st.integers(1, 8), st.data())
def test_solve(n: int, data: st.DataObject) -> None:
    a = np.array(data.draw(st.lists(ENTRY, min_size=n * n, max_size=n * n))).reshape(n, n)
    b = np.array(data.draw(st.lists(ENTRY, min_size=n, max_size=n)))
    cond = np.linalg.cond(a)
    assume(cond < 1e8)
    expected = np.linalg.solve(a, b)
    got = linalg.solve(a.tolist(), b.tolist())
    np.testing.assert_allclose(got, expected, atol=1e-13 * cond * max(np.abs(expected).max(), 1))


def test_solve_singular() -> None:
    with pytest.raises(linalg.LinAlgError):
        linalg.solve([[1.0, 2.0], [2.0, 4.0]], [1.0, 1.0])


@PROPERTY
@given(matrices(max_rows=12, max_columns=5))
def test_orth_spans_the_column_space(a: np.ndarray) -> None:
    s = np.linalg.svd(a, compute_uv=False)
    assume(s[0] > 0 and _clear_of(s, s[0] * 1e-9))
    u, s, _ = np.linalg.svd(a, full_matrices=False)
    basis = u[:, s > s[0] * 1e-9]
    got = np.asarray(linalg.orth(a.tolist(), 1e-9))
    assert got.shape == basis.shape
    np.testing.assert_allclose(got.T @ got, np.eye(got.shape[1]), atol=1e-12)
    np.testing.assert_allclose(got @ got.T, basis @ basis.T, atol=1e-9)


def _nnls_oracle(m: np.ndarray, b: np.ndarray) -> float:
    """The least residual over every active set whose least-squares solution is non-negative
    (the NNLS optimum is one of them)."""
    n = m.shape[1]
    best = float(np.linalg.norm(b))
    for size in range(1, n + 1):
        for chosen in itertools.combinations(range(n), size):
            z = np.linalg.lstsq(m[:, chosen], b, rcond=None)[0]
            if np.all(z >= -1e-12):
                best = min(best, float(np.linalg.norm(m[:, chosen] @ z - b)))
    return best


@settings(max_examples=100, deadline=None)
@given(st.integers(1, 4), st.integers(1, 7), st.data())
def test_nnls(rows: int, columns: int, data: st.DataObject) -> None:
    m = np.array(data.draw(st.lists(ENTRY, min_size=rows * columns, max_size=rows * columns)))
    m = m.reshape(rows, columns)
    b = np.array(data.draw(st.lists(ENTRY, min_size=rows, max_size=rows)))
    assume(np.linalg.svd(m, compute_uv=False)[0] > 1e-3)
    t, residual = _nnls(Matrix(m), b.tolist())
    assert all(v >= 0 for v in t)
    assert residual == pytest.approx(float(np.linalg.norm(m @ np.array(t) - b)), abs=1e-9)
    assert residual == pytest.approx(_nnls_oracle(m, b), abs=1e-7 * (1 + np.abs(b).max()))


@settings(max_examples=60, deadline=None)
@given(st.integers(3, 6), st.data())
def test_hover_feasible_against_the_oracle(n: int, data: st.DataObject) -> None:
    coordinates = st.lists(ENTRY, min_size=n, max_size=n)
    x, y = np.array(data.draw(coordinates)), np.array(data.draw(coordinates))
    spin = np.array(data.draw(st.lists(st.sampled_from((-1, 1)), min_size=n, max_size=n)))
    km = np.array(data.draw(st.lists(st.floats(0.2, 5), min_size=n, max_size=n)))
    reach = float(np.hypot(x, y).max())
    assume(reach > 0.1)
    m = np.vstack([-y / reach, x / reach, spin * km, np.ones(n)])
    target = np.array([0.0, 0.0, 0.0, 1.0]) - m @ np.full(n, HOVER_MIN_SHARE / n)
    residual = _nnls_oracle(m, target)
    assume(not 1e-9 < residual < 1e-5)
    assert hover_feasible(x, y, spin, km=km) == (residual < 1e-7)


def test_matrix_indexes_like_numpy() -> None:
    rows = [[1.0, 2.0, 3.0, 4.0], [5.0, 6.0, 7.0, 8.0], [9.0, 10.0, 11.0, 12.0]]
    m, a = Matrix(rows), np.array(rows)
    assert m.shape == a.shape and m.T.shape == a.T.shape
    for key in (1, (1, 2), (slice(None), 2), (1, slice(1, 3)), (slice(0, 2), slice(None, 3))):
        np.testing.assert_array_equal(m[key], a[key])
    np.testing.assert_array_equal(m[[0, 2], 1], a[[0, 2], 1])
    np.testing.assert_array_equal(m[1:], a[1:])
    np.testing.assert_array_equal(m @ m.T, a @ a.T)
    np.testing.assert_array_equal(m - 2 * m, a - 2 * a)
    np.testing.assert_array_equal(abs(-m) / 2, np.abs(-a) / 2)
    np.testing.assert_array_equal(m.sum(axis=0), a.sum(axis=0))
    assert m.max() == a.max() and m.min() == a.min() and m[:, 1].mean() == a[:, 1].mean()
    empty = Matrix([], 4)
    assert empty.shape == (0, 4) and empty[:, :3].shape == (0, 3)
    with pytest.raises(ValueError, match="lengths"):
        Matrix([[1.0], [1.0, 2.0]])


def test_check_reads_a_table_back_without_numpy() -> None:
    airframe = FIXTURES / "AL202_thrust_coupling_fail.xml"
    command = [sys.executable, "-X", "importtime", "-m", "airlint", "check", str(airframe)]
    completed = subprocess.run(command, capture_output=True, text=True, cwd=ROOT, check=False)
    imported = {line.rsplit("|", 1)[-1].strip() for line in completed.stderr.splitlines()}
    assert "AL202" in completed.stdout  # the table was read back
    assert "airlint.math.linalg" in imported
    assert "numpy" not in imported
