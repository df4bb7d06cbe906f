"""A table is read back and judged once per process: files that share it share one judgement,
which is the one computed afresh, and which no reader can change."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from airlint.analysis import judgements
from airlint.analysis.judgements import TableJudgement, judge_implied, judge_tables
from airlint.analysis.readback import read_back
from airlint.math import mixmath
from airlint.math.conventions import NORMALIZATIONS
from airlint.math.geometry import PRESETS
from airlint.model.airframe import build
from airlint.source.scanner import scan
from tests.rules.mixing import airframe

SCALE = 256


class _Subject:
    def __init__(self, data: bytes) -> None:
        self.airframe = build(scan(data))
        self.geometry = None


def _judged(columns: list[list[int]], comment: str = "") -> TableJudgement:
    (judgement,) = judge_tables(_Subject(airframe(columns, SCALE, extra=comment)))
    return judgement


def _typo(preset: str, normalization: str, column: int, index: int) -> list[list[int]]:
    table = mixmath.table_for(PRESETS[preset].geometry, normalization, SCALE)
    columns = [list(c) for c in table.columns]
    columns[column][index] = -columns[column][index]
    return columns


def test_two_files_with_one_table_share_its_judgement() -> None:
    columns = _typo("QUAD_X", "paparazzi", 0, 1)
    first, second = _judged(columns), _judged(columns, "    <!-- another file -->\n")
    assert first.implied is not None and second.implied is not None
    assert first.readback is second.readback
    assert first.implied is second.implied
    assert first.implied.repairs, "the typo is found, so the judgement is a real one"


def test_a_shared_judgement_cannot_be_changed_through_its_arrays() -> None:
    implied = _judged(_typo("HEXA_X", "wiki", 2, 0)).implied
    assert implied is not None and implied.best is not None
    arrays = [implied.readback.positions, implied.best.expected, implied.best.errors]
    arrays += [a for fit in implied.readback.fits for a in (fit.expected, fit.errors)]
    for array in arrays:
        with pytest.raises(ValueError, match="read-only"):
            array[0, 0] = 1.0


@settings(max_examples=40, deadline=None)
@given(
    st.sampled_from(sorted(PRESETS)),
    st.sampled_from(NORMALIZATIONS),
    st.integers(0, 3),
    st.integers(0, 3),
)
def test_the_kept_judgement_is_the_one_computed_afresh(
    preset: str, normalization: str, column: int, index: int
) -> None:
    columns = _typo(preset, normalization, column, index)
    judgements._read_back.cache_clear()
    judgements._implied.cache_clear()
    judged = _judged(columns)
    fresh_readback = read_back(columns, SCALE)
    assert judged.readback is not None
    assert judged.readback.rank == fresh_readback.rank
    np.testing.assert_array_equal(judged.readback.positions, fresh_readback.positions)
    if judged.implied is None:
        assert fresh_readback.rank < 3
        return
    fresh = judge_implied(columns, SCALE, fresh_readback)
    kept = judged.implied
    assert (kept.consistent, kept.searched, kept.sums) == (
        fresh.consistent,
        fresh.searched,
        fresh.sums,
    )
    assert [(r.column, r.index, r.value) for r in kept.repairs] == [
        (r.column, r.index, r.value) for r in fresh.repairs
    ]
    assert (kept.best is None) == (fresh.best is None)
    if kept.best is not None and fresh.best is not None:
        assert (kept.best.normalization, kept.best.model) == (
            fresh.best.normalization,
            fresh.best.model,
        )
        assert kept.best.max_error == fresh.best.max_error
    assert _judged(columns).implied is kept
