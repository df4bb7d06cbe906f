"""Single-entry repair hints are right or absent: over every preset, normalization and entry, a
negated or zeroed entry is either not named, named among alternatives, or named alone when it is
the one true repair; check and show say the same; the staged search finds what trying every
candidate in full finds."""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import assume, example, given, settings
from hypothesis import strategies as st

from airlint.analysis import repairs
from airlint.analysis.explain import explain_table
from airlint.analysis.judgements import judge_implied, judge_tables
from airlint.analysis.readback import read_back
from airlint.analysis.repairs import MAX_NAMED
from airlint.math import mixmath
from airlint.math.conventions import ENTRY_TOLERANCE, NORMALIZATIONS
from airlint.math.geometry import PRESETS
from airlint.math.layout import Geometry
from airlint.model.airframe import Airframe, build
from airlint.model.mixing import ARRAY_NAMES, mixing_tables
from airlint.rules.linting import lint_bytes
from airlint.source.scanner import scan
from tests.rules.mixing import airframe

SCALE = 256


@st.composite
def typos(draw: st.DrawFn) -> tuple[list[list[int]], tuple[int, int, int]]:
    """A preset's table with one entry negated or zeroed, and the true ``(column, index, value)``."""
    preset = PRESETS[draw(st.sampled_from(sorted(PRESETS)))]
    normalization = draw(st.sampled_from(NORMALIZATIONS))
    columns = [list(c) for c in mixmath.table_for(preset.geometry, normalization, SCALE).columns]
    column = draw(st.integers(0, 3))
    index = draw(st.integers(0, len(columns[0]) - 1))
    value = columns[column][index]
    typo = draw(st.sampled_from((-value, 0)))
    assume(typo != value)
    columns[column][index] = typo
    return columns, (column, index, value)


@pytest.mark.slow
@settings(max_examples=80, deadline=None)
@given(typos())
def test_hints_include_the_true_repair_and_a_single_hint_is_it(
    case: tuple[list[list[int]], tuple[int, int, int]],
) -> None:
    columns, truth = case
    readback = read_back(columns, SCALE)
    assume(readback.rank >= 3)
    hints = [
        (r.column, r.index, r.value)
        for r in judge_implied(columns, SCALE, readback).relevant_repairs
    ]
    if hints:
        assert truth in hints
    if len(hints) == 1:
        assert hints == [truth]


@pytest.mark.slow
@settings(max_examples=25, deadline=None)
@given(typos())
@example(  # five single-entry repairs fit: more than are named
    (
        [[26, -26, 0, -26, 26, 51], [44, 44, 0, -44, -44, 0], [-256, 256] * 3, [256] * 6],
        (0, 2, -51),
    )
)
def test_check_and_show_name_the_same_repairs(
    case: tuple[list[list[int]], tuple[int, int, int]],
) -> None:
    columns, _ = case
    data = airframe(columns)
    report = lint_bytes(data, "t.xml")
    airframe_model = build(scan(data))
    judged = [j for j in judge_tables(_Subject(airframe_model)) if j.implied is not None]
    assume(judged)
    repairs = judged[0].implied.relevant_repairs if judged[0].implied else []
    explanation = explain_table(mixing_tables(airframe_model)[0], airframe_model, None)
    notes = " ".join(text for label, text in explanation.facts if label == "note")
    messages = " ".join(f.message for f in report.findings if f.code in ("AL202", "AL207"))
    if len(repairs) > MAX_NAMED:  # too many to name: both say how many, and name none
        phrase = f"{len(repairs)} different single-entry changes"
        assert phrase in messages and phrase in notes
        assert not any(f"{name}[" in messages + notes for name in ARRAY_NAMES)
        return
    for repair in repairs:
        name = f"{ARRAY_NAMES[repair.column]}[{repair.index}]"
        assert name in messages
        assert name in notes
    if not repairs:
        assert "typo" not in notes and "one of" not in notes and "would" not in messages


def _screened_alone(candidate: list[list[int]]) -> bool:
    """The screen of one candidate on its own (the search screens all of them as one stack)."""
    arr = np.array(candidate, dtype=np.float64).T
    rpy = arr[:, :3]
    if np.linalg.matrix_rank(rpy) < 3:
        return False
    uniform = len(set(candidate[3])) == 1
    cols = arr if not uniform and np.linalg.matrix_rank(arr) == 4 else rpy
    d = np.abs(np.linalg.pinv(cols)[2])
    return float(d.min()) > 0 and float(d.max()) / float(d.min()) <= repairs._UNIFORMITY_SCREEN


def _every_candidate_in_full(values: list[list[int]]) -> list[tuple[int, int, int]]:
    """The repairs found by reading every screened candidate back in full, then judging it."""
    found = []
    for column, index, value in repairs._candidates(values, SCALE):
        candidate = [list(c) for c in values]
        candidate[column][index] = value
        if not _screened_alone(candidate):
            continue
        try:
            readback = mixmath.read_back(
                candidate[0], candidate[1], candidate[2], candidate[3], SCALE
            )
        except ValueError:
            continue
        if (
            readback.rank == 3
            and readback.hover_feasible
            and readback.fits
            and readback.fits[0].max_error <= ENTRY_TOLERANCE
            and not repairs._stacked(readback.positions.tolist(), readback.spins)
        ):
            found.append((column, index, value))
    return found


@settings(max_examples=40, deadline=None)
@given(typos())
def test_the_staged_search_finds_what_a_full_search_finds(
    case: tuple[list[list[int]], tuple[int, int, int]],
) -> None:
    columns, _ = case
    staged = repairs.search(columns, SCALE)
    assert [(r.column, r.index, r.value) for r in staged] == _every_candidate_in_full(columns)
    for repair in staged:
        candidate = [list(c) for c in columns]
        candidate[repair.column][repair.index] = repair.value
        full = mixmath.read_back(candidate[0], candidate[1], candidate[2], candidate[3], SCALE)
        np.testing.assert_array_equal(repair.readback.positions, full.positions)
        assert repair.readback.hover_feasible and len(repair.readback.fits) == len(full.fits)
        for got, want in zip(repair.readback.fits, full.fits):
            assert (got.normalization, got.model, got.max_error) == (
                want.normalization,
                want.model,
                want.max_error,
            )
            np.testing.assert_array_equal(got.expected, want.expected)


class _Subject:
    def __init__(self, airframe_model: Airframe) -> None:
        self.airframe = airframe_model
        self.geometry: Geometry | None = None
