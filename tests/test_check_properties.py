"""Property tests of ``check`` on tables that ``airlint mix`` generates from random layouts."""

from __future__ import annotations

import io
import math
import re
from contextlib import redirect_stdout
from pathlib import Path

import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from airlint.cli import main
from airlint.findings import Severity
from airlint.math.conventions import NORMALIZATIONS
from airlint.math.mixmath import LayoutError, check_layout, hover_feasible
from airlint.rules.linting import lint_bytes

PROPERTY_SETTINGS = settings(
    max_examples=100, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)


@st.composite
def layouts(
    draw: st.DrawFn, *, centred: bool = False, offset: float = 0.0
) -> list[tuple[float, float, int]]:
    """Rotors roughly on a ring, with balanced spins; optionally centred or shifted off the CG."""
    count = draw(st.sampled_from([4, 6, 8]))
    radius = draw(st.floats(0.15, 0.6))
    rotors = []
    for index in range(count):
        angle = 2 * math.pi * index / count + draw(st.floats(-0.4, 0.4)) / count
        arm = radius * draw(st.floats(0.8, 1.25))
        rotors.append([arm * math.cos(angle), arm * math.sin(angle)])
    if centred:
        mean_x = sum(r[0] for r in rotors) / count
        mean_y = sum(r[1] for r in rotors) / count
        rotors = [[x - mean_x, y - mean_y] for x, y in rotors]
    if offset:
        direction = draw(st.floats(0, 2 * math.pi))
        rotors = [
            [x + offset * radius * math.cos(direction), y + offset * radius * math.sin(direction)]
            for x, y in rotors
        ]
    spins = draw(st.permutations([1, -1] * (count // 2)))
    return [(x, y, spin) for (x, y), spin in zip(rotors, spins)]


def geometry_toml(rotors: list[tuple[float, float, int]]) -> str:
    return "".join(
        f'[[rotor]]\nx = {x!r}\ny = {y!r}\nspin = "{"CCW" if spin > 0 else "CW"}"\n\n'
        for x, y, spin in rotors
    )


def mixed_airframe(tmp_path: Path, rotors: list[tuple[float, float, int]], *options: str) -> bytes:
    """Run ``airlint mix`` on the layout and wrap its XML in an airframe."""
    geometry = tmp_path / "layout.toml"
    geometry.write_text(geometry_toml(rotors))
    out = io.StringIO()
    with redirect_stdout(out):
        assert main(["mix", str(geometry), *options]) == 0
    return ('<airframe name="random">\n' + out.getvalue() + "</airframe>\n").encode()


def loud(data: bytes) -> list[tuple[str, int, str]]:
    report = lint_bytes(data, "random.xml")
    return [(f.code, f.line, f.message) for f in report.findings if f.severity >= Severity.WARNING]


def can_hover(rotors: list[tuple[float, float, int]], model: str = "4dof") -> bool:
    """A layout that has a mixer under ``model`` and can hover."""
    x, y, spin = ([r[i] for r in rotors] for i in range(3))
    try:
        check_layout(x, y, spin, model)
    except LayoutError:
        return False
    return hover_feasible(x, y, spin)


@pytest.mark.slow
@PROPERTY_SETTINGS
@given(layouts(), st.sampled_from(NORMALIZATIONS))
def test_mix_output_checks_clean(
    tmp_path: Path, rotors: list[tuple[float, float, int]], normalization: str
) -> None:
    assume(can_hover(rotors))
    data = mixed_airframe(tmp_path, rotors, "--normalization", normalization)
    assert loud(data) == []


@pytest.mark.slow
@PROPERTY_SETTINGS
@given(st.one_of(layouts(centred=True), layouts(offset=0.3)), st.sampled_from(NORMALIZATIONS))
def test_three_row_tables_couple_thrust_exactly_when_off_centre(
    tmp_path: Path, rotors: list[tuple[float, float, int]], normalization: str
) -> None:
    assume(can_hover(rotors, "3dof"))
    data = mixed_airframe(tmp_path, rotors, "--model", "3dof", "--normalization", normalization)
    centroid = (sum(r[0] for r in rotors) / len(rotors), sum(r[1] for r in rotors) / len(rotors))
    off_centre = math.hypot(*centroid) > 1e-9
    coupled = any(code == "AL202" for code, _, _ in loud(data))
    assert coupled == off_centre


@PROPERTY_SETTINGS
@given(
    layouts(),
    st.sampled_from(NORMALIZATIONS),
    st.sampled_from(["ROLL_COEF", "PITCH_COEF", "YAW_COEF", "THRUST_COEF"]),
    st.integers(0, 7),
    st.sampled_from(["flip", "up", "down"]),
)
@pytest.mark.slow  # whole-corpus or heavy: the full suite and CI run it
def test_one_changed_coefficient_is_flagged_on_its_define(
    tmp_path: Path,
    rotors: list[tuple[float, float, int]],
    normalization: str,
    name: str,
    index: int,
    change: str,
) -> None:
    assume(can_hover(rotors))
    data = mixed_airframe(tmp_path, rotors, "--normalization", normalization).decode()
    line_number, line = next(
        (n, text) for n, text in enumerate(data.splitlines(), 1) if f'name="{name}"' in text
    )
    match = re.search(r'value="\{([^}]*)\}"', line)
    assert match is not None
    entries = match.group(1).split(",")
    index %= len(entries)
    value = int(entries[index])
    assume(
        (abs(value) >= 64 and name != "THRUST_COEF") or (name == "THRUST_COEF" and change != "flip")
    )
    new = {"flip": -value, "up": round(value * 1.3), "down": round(value * 0.7)}[change]
    assume(abs(new - value) > 1)  # a change within rounding is no change
    entries[index] = str(new).rjust(len(entries[index]))
    changed_line = line[: match.start(1)] + ",".join(entries) + line[match.end(1) :]
    lines = data.splitlines()
    lines[line_number - 1] = changed_line
    findings = loud(("\n".join(lines) + "\n").encode())
    assert any(line == line_number for _, line, _ in findings), findings
