"""Properties of ``airlint fix``: a broken entry of a computed table comes back byte for byte,
and no input makes the fixer crash, change bytes it did not report, or bring a warning or error
that no applied fix announces."""

from __future__ import annotations

import tempfile
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from airlint.findings import Severity
from airlint.fixers.style import section_xml
from airlint.fixes.loop import FixOptions, fix_bytes
from airlint.fixes.pieces import splice
from airlint.fixes.verification import Lint, announced
from airlint.math import mixmath
from airlint.math.conventions import NORMALIZATIONS
from airlint.math.geometry import GeometryError, load_geometry
from airlint.math.layout import Geometry
from airlint.rules.base import LintOptions
from tests.conftest import FIXTURES

COORDINATE = st.floats(-1.0, 1.0, allow_nan=False).map(lambda v: round(v, 3))


@st.composite
def layouts(draw: st.DrawFn) -> tuple[list[float], list[float], list[int]]:
    """4, 6 or 8 rotors with the centroid on the CG and balanced spins, so that the 3dof and
    4dof tables agree and the layout alone decides the table."""
    count = draw(st.sampled_from([4, 6, 8]))
    points = draw(st.lists(st.tuples(COORDINATE, COORDINATE), min_size=count, max_size=count))
    spins = draw(st.permutations([-1] * (count // 2) + [1] * (count // 2)))
    mean_x = sum(x for x, _ in points) / count
    mean_y = sum(y for _, y in points) / count
    return [x - mean_x for x, _ in points], [y - mean_y for _, y in points], list(spins)


def geometry_toml(xs: list[float], ys: list[float], spins: list[int]) -> str:
    rotors = (
        f'[[rotor]]\nx = {x!r}\ny = {y!r}\nspin = "{"CCW" if d > 0 else "CW"}"\n'
        for x, y, d in zip(xs, ys, spins)
    )
    return "\n".join(rotors)


def broken_text(text: str, width: int, choice: int) -> str:
    """The entry with its last digit changed, or its sign flipped, at the same width."""
    value = int(text)
    if choice % 2 == 0 or (value >= 0 and len(text) == width) or value == 0:
        last = int(text[-1])
        digit = (last + 2 + choice % 7) % 10
        return text[:-1] + str(digit)
    return str(-value).rjust(width)


@pytest.mark.slow
@settings(
    max_examples=80,
    deadline=None,
    suppress_health_check=[HealthCheck.filter_too_much, HealthCheck.too_slow],
)
@given(
    layout=layouts(),
    normalization=st.sampled_from(NORMALIZATIONS),
    scale=st.sampled_from([256, 255, 100, 1000]),
    column=st.integers(0, 3),
    index=st.integers(0, 7),
    choice=st.integers(0, 100),
)
def test_a_broken_entry_is_fixed_back_to_the_exact_bytes(
    layout: tuple[list[float], list[float], list[int]],
    normalization: str,
    scale: int,
    column: int,
    index: int,
    choice: int,
) -> None:
    xs, ys, spins = layout
    with tempfile.TemporaryDirectory() as folder:
        path = Path(folder) / "layout.toml"
        path.write_text(geometry_toml(xs, ys, spins))
        try:
            geometry = load_geometry(str(path))
            table = mixmath.table_for(geometry, normalization, scale, "4dof")
        except (GeometryError, mixmath.LayoutError):
            assume(False)
            return
    index %= len(xs)
    original = f'<airframe name="prop">\n{section_xml(table.columns, scale, [])}\n</airframe>\n'
    width = max(len(str(v)) for col in table.columns for v in col)
    old = table.columns[column][index]
    new_text = broken_text(str(old), width, choice)
    delta = int(new_text) - old
    assume(abs(delta) >= 2)
    assume(_the_layout_decides(geometry, table, column, index, abs(delta)))

    lines = original.split("\n")
    row = 4 + column  # NB_MOTOR, SCALE, then the four arrays
    head, _, values = lines[row].partition("{ ")
    fields = values[: -len(' }"/>')].split(", ")
    assert fields[index].strip() == str(old)
    fields[index] = new_text.rjust(len(fields[index]))
    lines[row] = head + "{ " + ", ".join(fields) + ' }"/>'
    broken = "\n".join(lines).encode()
    assert len(broken) == len(original)

    outcome = fix_bytes(broken, "prop.xml", FixOptions(LintOptions(geometry=geometry)))
    assert outcome.error is None
    assert outcome.data == original.encode()
    assert [applied.codes for applied in outcome.applied] == ["AL204"]
    assert outcome.changes[0].end - outcome.changes[0].start == len(outcome.changes[0].content)


def _the_layout_decides(
    geometry: object, table: mixmath.Table, column: int, index: int, delta: int
) -> bool:
    """Every other convention either rounds to the same table or misses the other entries by
    more than the broken one misses the true convention, so the best fit is unambiguous."""

    assert isinstance(geometry, Geometry)
    original = table.as_array()
    mask = np.ones_like(original, dtype=bool)
    mask[index, column] = False
    for normalization in NORMALIZATIONS:
        for model in mixmath.MODELS:
            try:
                exact = mixmath.exact_table(
                    geometry.xs, geometry.ys, geometry.spins, normalization, table.scale, model
                )
                rounded = mixmath.compute_table(
                    geometry.xs, geometry.ys, geometry.spins, normalization, table.scale, model
                )
            except mixmath.LayoutError:
                continue
            if rounded == table:
                continue
            if float(np.abs(original - exact)[mask].max()) <= delta + 1.5:
                return False
    return True


MUTATIONS = st.lists(
    st.tuples(st.integers(0, 10_000), st.integers(0, 8), st.binary(max_size=6)), max_size=4
)


@settings(max_examples=150, deadline=None)
@given(
    name=st.sampled_from(sorted(p.name for p in FIXTURES.glob("fix_*.xml"))),
    mutations=MUTATIONS,
    unsafe=st.booleans(),
)
def test_mangled_fixtures_never_crash_the_fixer(
    name: str, mutations: list[tuple[int, int, bytes]], unsafe: bool
) -> None:
    data = (FIXTURES / name).read_bytes()
    for position, length, insert in mutations:
        position %= len(data) + 1
        data = data[:position] + insert + data[position + length :]
    outcome = fix_bytes(data, name, FixOptions(LintOptions(), unsafe))
    assert splice(outcome.original, outcome.changes) == outcome.data
    for refused in outcome.refused:
        assert refused.fix not in {applied.fix for applied in outcome.applied}
        assert refused.reason.startswith(("it would bring AL", "the fix")), refused.reason
    if outcome.changed:
        # what check reports on the result was there before, or a fix announced it
        before = {f.code for f in Lint(data, name, LintOptions()).visible.findings}
        named = {code for a in outcome.applied for code in announced(a.fix.message)}
        new = {f.code for f in outcome.report.findings if f.severity >= Severity.WARNING}
        assert new <= before | named, new - before - named
        assert not any(f.code == "AL002" for f in outcome.report.findings)
        again = fix_bytes(outcome.data, name, FixOptions(LintOptions(), unsafe))
        assert again.error is None
