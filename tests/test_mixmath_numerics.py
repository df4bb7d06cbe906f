"""The mixing math's own numerics, on small random matrices (full rank, rank-deficient and
ill-conditioned): the rank and condition number it reads from the singular values, its NNLS
against a brute-force oracle, the hover check built on it, and numpy loaded only for a table."""

from __future__ import annotations

import itertools
import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from airlint.math.mixmath import HOVER_MIN_SHARE, _nnls, hover_feasible, rank_and_condition
from tests.conftest import FIXTURES, imported_modules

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
def test_rank_and_condition(a: np.ndarray) -> None:
    s = np.linalg.svd(a, compute_uv=False)
    assume(s[0] > 0 and _clear_of(s, s[0] * 1e-9))
    rank, cond = rank_and_condition(a)
    assert rank == np.linalg.matrix_rank(a, s[0] * 1e-9)
    if rank < min(a.shape):
        assert math.isinf(cond)
    else:
        assert cond == pytest.approx(np.linalg.cond(a), rel=1e-9)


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
    t, residual = _nnls(m, b)
    assert all(v >= 0 for v in t)
    assert residual == pytest.approx(float(np.linalg.norm(m @ t - b)), abs=1e-9)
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


def test_numpy_is_loaded_only_to_analyse_a_table() -> None:
    out, imported = imported_modules(FIXTURES / "AL202_thrust_coupling_fail.xml")
    assert "AL202" in out  # the table was read back
    assert {"numpy", "airlint.math.mixmath"} <= imported
    out, imported = imported_modules(FIXTURES / "AL001_xml_not_well_formed_pass.xml")
    assert "airlint.model.mixing" in imported  # checked, and found no table
    assert not {"numpy", "airlint.math.mixmath"} & imported
    _, imported = imported_modules(
        FIXTURES / "AL001_xml_not_well_formed_pass.xml", "--format", "sarif"
    )
    assert not {"numpy", "airlint.math.mixmath"} & imported
