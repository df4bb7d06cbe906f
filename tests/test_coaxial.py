"""Coaxial layouts (X8, Y6) and per-rotor thrust and torque factors.

Every expected table here is computed in the test itself from the formulas of docs/design/mixing-math.md
(pseudo-inverse of the weighted effectiveness matrix, then each normalization written out; the
paparazzi one as a transcription of ``motor_mixing.py``'s ``calc_coeffs``), never copied from
what airlint prints.
"""

from __future__ import annotations

import io
import math
from contextlib import redirect_stdout
from dataclasses import replace
from pathlib import Path

import numpy as np
import pytest
from hypothesis import HealthCheck, assume, given, settings
from hypothesis import strategies as st

from airlint.cli import main
from airlint.findings import Severity
from airlint.fixers.style import section_xml
from airlint.math import geometry as geo
from airlint.math import mixmath as mm
from airlint.math.conventions import NORMALIZATIONS
from airlint.math.layout import CCW, CW, LOWER, UPPER, Geometry
from airlint.rules.linting import lint_bytes
from tests.conftest import ROOT, run_cli

DOCS_PRESETS = ROOT / "docs" / "presets"
CASES = [(n, m) for n in ("paparazzi", "wiki", "per-axis") for m in ("4dof", "3dof")]


# --- the reference: docs/design/mixing-math.md §2-3, written out --------------------------------------------


def motor_mixing_calc_coeffs(input_matrix: np.ndarray, scale: int) -> np.ndarray:
    """``MotorMixing.calc_coeffs`` of Paparazzi's sw/tools/motor_mixing.py (2015, with the lever
    fix), transcribed: 3×n input ``[-y; x; d]`` (d = ±0.1), returns the 3×n integer table."""
    b = np.linalg.pinv(np.asarray(input_matrix))
    xy = input_matrix[0:2, :]
    xy_normalized = xy / np.linalg.norm(xy, axis=0)
    max_lever = xy_normalized.max()
    rp_max = np.fabs(b[:, 0:2]).max() / max_lever
    y_max = 2 * np.fabs(b[:, 2]).max()
    n = np.array([rp_max, rp_max, y_max])
    b_nt = (b / n).T
    rounded: np.ndarray = np.around(scale * b_nt).astype(int)
    return rounded


def half_away(v: np.ndarray) -> np.ndarray:
    rounded: np.ndarray = np.sign(v) * np.floor(np.abs(v) + 0.5)
    return rounded


def reference_table(
    g: Geometry, normalization: str, scale: int, model: str
) -> tuple[tuple[int, ...], ...]:
    """(roll, pitch, yaw, thrust) of ``g`` from the formulas, independently of airlint."""
    x = np.array([r.x for r in g.rotors])
    y = np.array([r.y for r in g.rotors])
    d = np.array([1.0 if r.spin > 0 else -1.0 for r in g.rotors])
    ct = np.array([r.thrust for r in g.rotors])
    km = np.array([r.torque for r in g.rotors])
    rows = [-y * ct, x * ct, 0.1 * km * d * ct]
    if model == "4dof":
        rows.append(ct)
    a = np.vstack(rows)
    b = np.linalg.pinv(a)
    rpy = b[:, :3]
    if normalization == "wiki":  # one signed maximum over the whole table
        table = half_away(np.round(rpy * scale / rpy.max(), 9))
    elif normalization == "per-axis":  # each column's largest magnitude becomes SCALE
        table = half_away(np.round(rpy * scale / np.abs(rpy).max(axis=0), 9))
    else:  # motor_mixing.py; its input matrix is the effectiveness of the 3 moment rows
        if model == "3dof":
            mm_table = motor_mixing_calc_coeffs(a, scale).T.astype(float)
        else:  # the same normalization applied to the 4-row pseudo-inverse's moment columns
            xy = np.vstack([-y, x])
            max_lever = (xy / np.linalg.norm(xy, axis=0)).max()
            n = np.array([np.abs(rpy[:, :2]).max() / max_lever] * 2 + [2 * np.abs(rpy[:, 2]).max()])
            mm_table = np.around(np.round(scale * rpy / n, 9))
        table = mm_table
    if model == "4dof":
        raw = np.round(b[:, 3] * scale / b[:, 3].mean(), 9)
        thrust = np.around(raw) if normalization == "paparazzi" else half_away(raw)
    else:
        thrust = np.full(len(x), float(scale))
    return tuple(tuple(int(v) for v in col) for col in (*table.T, thrust))


def weighted(g: Geometry, lower_thrust: float, torque: dict[int, float] | None = None) -> Geometry:
    rotors = tuple(
        replace(
            r,
            thrust=lower_thrust if r.level == LOWER else 1.0,
            torque=(torque or {}).get(i, 1.0),
        )
        for i, r in enumerate(g.rotors)
    )
    return replace(g, rotors=rotors, source=f"{g.source} weighted")


X8 = geo.COAXIAL_LAYOUTS["X8"]
Y6 = geo.COAXIAL_LAYOUTS["Y6"]
LAYOUTS = {
    "X8": X8,
    "Y6": Y6,
    "X8 lower 0.8": weighted(X8, 0.8),
    "Y6 lower 0.75, rotor 1 torque 1.2": weighted(Y6, 0.75, {1: 1.2}),
}


# --- the layouts ----------------------------------------------------------------------------------


def test_x8_and_y6_layouts() -> None:
    for g, arms in ((X8, 4), (Y6, 3)):
        assert len(g.rotors) == 2 * arms
        assert g.coaxial_pairs() == tuple((i, i + arms) for i in range(arms))
        for i, j in g.coaxial_pairs():
            upper, lower = g.rotors[i], g.rotors[j]
            assert (upper.level, lower.level) == (UPPER, LOWER)
            assert upper.spin == -lower.spin
            assert math.hypot(upper.x, upper.y) == pytest.approx(1)
            assert upper.name is not None and lower.name is not None
            assert upper.name.endswith("_UPPER") and lower.name.endswith("_LOWER")
            assert upper.name.removesuffix("_UPPER") == lower.name.removesuffix("_LOWER")
        geo.validate(g)
    # X8's upper rotors are QUAD_X, rotor by rotor
    quad = geo.PRESETS["QUAD_X"].geometry.rotors
    for upper, q in zip(X8.rotors[:4], quad):
        assert (upper.x, upper.y, upper.spin) == pytest.approx((q.x, q.y, q.spin))
    assert Y6.spins == (CW, CW, CW, CCW, CCW, CCW)
    assert [math.degrees(math.atan2(r.y, r.x)) for r in Y6.rotors[:3]] == pytest.approx(
        [-60, 60, 180]
    )


@pytest.mark.parametrize("name", ["X8", "Y6"])
def test_docs_toml_is_the_named_layout(name: str) -> None:
    path = DOCS_PRESETS / f"{name.lower()}.toml"
    parsed = geo.load_geometry(str(path))
    builtin = geo.load_geometry(name.lower())
    assert builtin is geo.COAXIAL_LAYOUTS[name]
    assert [(r.name, r.spin, r.level) for r in parsed.rotors] == [
        (r.name, r.spin, r.level) for r in builtin.rotors
    ]
    for a, b in zip(parsed.rotors, builtin.rotors):
        assert (a.x, a.y) == pytest.approx((b.x, b.y), abs=1e-11)
    for normalization, model in CASES:
        assert (
            mm.table_for(parsed, normalization, 256, model).columns
            == mm.table_for(builtin, normalization, 256, model).columns
        )


def test_named_layouts_are_not_mixing_types() -> None:
    assert geo.find_preset("X8") is None and geo.find_preset("Y6") is None
    assert geo.find_layout("x8") is X8 and geo.find_layout("QUAD_X") is not None


# --- exact tables --------------------------------------------------------------------------------


@pytest.mark.parametrize(("normalization", "model"), CASES)
@pytest.mark.parametrize("name", list(LAYOUTS))
def test_exact_tables(name: str, normalization: str, model: str) -> None:
    g = LAYOUTS[name]
    expected = reference_table(g, normalization, 256, model)
    assert mm.table_for(g, normalization, 256, model).columns == expected


@pytest.mark.parametrize("name", ["X8", "Y6"])
def test_paparazzi_3dof_is_motor_mixing_py(name: str) -> None:
    """With identical rotors, motor_mixing.py's own input ``add_rotor(x, y, ±0.1)``."""
    g = LAYOUTS[name]
    rotors = np.array([[r.x, r.y, 0.1 if r.spin > 0 else -0.1] for r in g.rotors])
    m = rotors.copy()
    m[:, [0, 1, 2]] = m[:, [1, 0, 2]]  # calc_rotor_matrix
    m[:, 0] *= -1
    expected = motor_mixing_calc_coeffs(m.T, 256)
    table = mm.table_for(g, "paparazzi", 256, "3dof")
    assert table.columns[:3] == tuple(tuple(int(v) for v in row) for row in expected)
    assert table.thrust == (256,) * len(g.rotors)


def test_x8_pairs_mix_as_quad_x() -> None:
    """Each X8 pair has QUAD_X's roll and pitch on its arm and opposite yaw (motor_mixing_types.h
    QUAD_X: 181 and 128)."""
    quad = mm.table_for(geo.PRESETS["QUAD_X"].geometry, "paparazzi", 256)
    for model in mm.MODELS:
        x8 = mm.table_for(X8, "paparazzi", 256, model)
        assert x8.roll == quad.roll * 2 and x8.pitch == quad.pitch * 2
        assert x8.yaw == quad.yaw + tuple(-v for v in quad.yaw)
        assert quad.roll == (181, -181, -181, 181) and quad.yaw == (-128, 128, -128, 128)


def test_factors_weight_the_columns() -> None:
    g = LAYOUTS["X8 lower 0.8"]
    a = mm.effectiveness(g.xs, g.ys, g.spins, "4dof", ct=g.thrusts, km=g.torques)
    plain = mm.effectiveness(g.xs, g.ys, g.spins, "4dof")
    assert np.allclose(a[:, :4], plain[:, :4]) and np.allclose(a[:, 4:], 0.8 * plain[:, 4:])
    b = mm.mixing_matrix(g.xs, g.ys, g.spins, "4dof", ct=g.thrusts)
    assert np.allclose(a @ b, np.eye(4))
    # the minimum-norm inverse asks less of the weaker rotors
    table = mm.table_for(g, "paparazzi", 256, "4dof")
    assert table.thrust[:4] == (284,) * 4 and table.thrust[4:] == (228,) * 4
    assert sum(table.thrust) == 8 * 256
    with pytest.raises(ValueError, match="finite and positive"):
        mm.effectiveness(g.xs, g.ys, g.spins, ct=[0.0] * 8)


# --- geometry files ------------------------------------------------------------------------------


def _rotor(x: float, y: float, spin: str, **extra: object) -> str:
    lines = [f"[[rotor]]\nx = {x}\ny = {y}\nspin = {spin!r}\n".replace("'", '"')]
    lines += [f"{k} = {v!r}\n".replace("'", '"') for k, v in extra.items()]
    return "".join(lines)


TRI = _rotor(1, 0, "CW") + _rotor(-0.5, 0.8, "CCW") + _rotor(-0.5, -0.8, "CW")


def _parse(text: str) -> Geometry:
    return geo.parse_geometry_toml(text.encode(), "g.toml")


def _error(text: str) -> str:
    with pytest.raises(geo.GeometryError) as info:
        _parse(text)
    return str(info.value)


def test_same_spin_duplicate_is_refused() -> None:
    assert _error(TRI + _rotor(-0.5, 0.8, "CCW")) == (
        "g.toml: rotor 4: same position and same spin (CCW) as rotor 2: a duplicate "
        "(coaxial rotors share a position but spin opposite ways)"
    )
    # a third rotor at a coaxial pair's position always duplicates one of the pair
    text = TRI + _rotor(1, 0, "CCW") + _rotor(1, 0, "CW")
    assert "rotor 5: same position and same spin (CW) as rotor 1: a duplicate" in _error(text)


def test_coaxial_pair_is_accepted_and_ordered_by_level_or_z() -> None:
    g = _parse(TRI + _rotor(1, 0, "CCW", level="lower"))
    assert g.coaxial_pairs() == ((0, 3),) and g.partner(3) == 0 and g.partner(1) is None
    assert [r.level for r in g.rotors] == [UPPER, None, None, LOWER]
    g = _parse(
        TRI.replace('spin = "CW"\n', 'spin = "CW"\nz = -0.02\n', 1) + _rotor(1, 0, "CCW", z=0.03)
    )
    assert g.rotors[0].level == UPPER and g.rotors[3].level == LOWER
    g = _parse(TRI + _rotor(1, 0, "CCW"))  # which one is on top is simply unknown
    assert g.coaxial_pairs() == ((0, 3),) and g.rotors[3].level is None
    g = _parse(TRI + _rotor(1, 0, "CCW", level="Upper", thrust=0.8, torque=1.1))
    assert g.rotors[3].level == UPPER and g.rotors[0].level == LOWER
    assert g.thrusts == (1.0, 1.0, 1.0, 0.8) and g.torques == (1.0, 1.0, 1.0, 1.1) and g.weighted


@pytest.mark.parametrize(
    ("text", "expected"),
    [
        (TRI + _rotor(0, 1, "CCW", level="upper"), "rotor 4: level = 'upper' but no other rotor"),
        (
            TRI.replace('spin = "CW"\n', 'spin = "CW"\nlevel = "lower"\n', 1)
            + _rotor(1, 0, "CCW", level="lower"),
            "rotor 4: level = 'lower', the same as coaxial rotor 1's",
        ),
        (
            TRI.replace('spin = "CW"\n', 'spin = "CW"\nz = 0.1\n', 1) + _rotor(1, 0, "CCW", z=0.1),
            "rotor 4: z = 0.1, the same as coaxial rotor 1's",
        ),
        (
            TRI.replace('spin = "CW"\n', 'spin = "CW"\nz = 0.1\n', 1)
            + _rotor(1, 0, "CCW", z=-0.1, level="lower"),
            "rotor 4: level = 'lower' contradicts z (rotor 4 has the smaller z",
        ),
        (TRI + _rotor(1, 0, "CCW", level="top"), "rotor 4: bad level 'top'"),
        (TRI + _rotor(1, 0, "CCW", thrust=0.0), "rotor 4: thrust = 0 is out of range"),
        (TRI + _rotor(1, 0, "CCW", torque=20.0), "rotor 4: torque = 20 is out of range"),
        (TRI + _rotor(1, 0, "CCW", thrust="0.8"), "rotor 4: thrust must be a number"),
        (
            _rotor(1, 0, "CW")
            + _rotor(1, 0, "CCW")
            + _rotor(-1, 0, "CW")
            + _rotor(-1, 0, "CCW")
            + _rotor(0.2, 0, "CW"),
            "rotors are collinear",
        ),
    ],
)
def test_bad_coaxial_geometry(text: str, expected: str) -> None:
    message = _error(text)
    assert expected in message and "\n" not in message and message.startswith("g.toml: ")


# --- the factor read-back -------------------------------------------------------------------------


@pytest.mark.parametrize(("normalization", "model"), CASES)
@pytest.mark.parametrize("name", list(LAYOUTS))
def test_implied_rotors_read_back_factors(name: str, normalization: str, model: str) -> None:
    g = LAYOUTS[name]
    table = mm.table_for(g, normalization, 256, model)
    implied = mm.implied_rotors(*table.columns, 256)
    assert implied is not None
    assert implied.spins == g.spins
    assert implied.pairs == g.coaxial_pairs()
    # rounding to integers perturbs the read-back the more, the smaller a column is next to the
    # largest (wiki: roll and pitch of a few tens against yaw at SCALE)
    peaks = [max(abs(v) for v in column) for column in table.columns[:3]]
    assert implied.fits[0].max_error <= 1 + 0.5 * max(peaks) / min(peaks) + 0.01 * 256
    ct, km = np.array(g.thrusts), np.array(g.torques)
    if implied.separable:  # a non-uniform THRUST_COEF separates thrust from torque
        assert model == "4dof"
        thrust, torque = ct / ct.max(), km / np.median(km)
    else:  # three columns: thrust*torque per rotor; a pair's thrust ratio from its arms
        product = ct * km
        thrust = product.copy()
        for i, j in g.coaxial_pairs():
            thrust[i], thrust[j] = (
                np.array([ct[i], ct[j]]) * (product[i] + product[j]) / (ct[i] + ct[j])
            )
        thrust /= thrust.max()
        torque = product / thrust
        torque /= np.median(torque)
    assert np.allclose(implied.thrust, thrust, atol=0.02)
    assert np.allclose(implied.torque, torque, atol=0.03)
    assert np.allclose(
        np.array(implied.thrust) * implied.torque,
        (ct * km) / (ct * km).max() * (np.array(implied.thrust) * implied.torque).max(),
        atol=0.02,
    )
    assert implied.identical == (not g.weighted)
    assert set(implied.differing()) == {
        i for i in range(len(ct)) if thrust[i] < 0.97 or abs(torque[i] - 1) > 0.03
    }
    # positions: the pairs coincide, and the shape is the declared one (up to scale; per-axis
    # loses the aspect ratio too)
    # (three columns cannot tell a pair's torque from its arm length: with torque factors the
    # pair may sit further in or out)
    if normalization != "per-axis" and (implied.separable or not any(q != 1 for q in km)):
        shape = implied.positions / np.hypot(*implied.positions.T).max()
        assert np.allclose(shape, np.column_stack([g.xs, g.ys]), atol=0.02)


def test_identical_rotor_read_back_cannot_explain_a_weighted_table() -> None:
    """Why AL203/AL207 need :func:`implied_rotors`: the identical-rotor read-back misfits a
    weighted X8 by tens of units, the factor read-back fits it within rounding."""
    table = mm.table_for(LAYOUTS["X8 lower 0.8"], "paparazzi", 256, "4dof")
    assert mm.read_back(*table.columns, 256).fits[0].max_error > 10
    implied = mm.implied_rotors(*table.columns, 256)
    assert implied is not None and implied.fits[0].max_error <= 1
    assert implied.differing() == (4, 5, 6, 7)
    assert [round(v, 2) for v in implied.thrust] == [1.0] * 4 + [0.8] * 4


def test_coaxial_explained_is_structural() -> None:
    """Free factors explain many tables (the seed's typo fits exactly); only weaker rotors of
    coaxial pairs with nominal partners and torques are believed."""
    for name, model in (("X8 lower 0.8", "4dof"), ("X8 lower 0.8", "3dof")):
        table = mm.table_for(LAYOUTS[name], "paparazzi", 256, model)
        implied = mm.implied_rotors(*table.columns, 256)
        assert implied is not None and implied.coaxial_explained()
    plain = mm.table_for(X8, "paparazzi", 256, "4dof")
    implied = mm.implied_rotors(*plain.columns, 256)
    assert implied is not None and not implied.coaxial_explained()  # nothing weaker
    yaw = list(plain.yaw)
    yaw[5] //= 2  # a damaged entry, not a rotor in a wake
    implied = mm.implied_rotors(plain.roll, plain.pitch, yaw, plain.thrust, 256)
    assert implied is not None and not implied.coaxial_explained()
    # the seed's hexa with its ROLL_COEF[5] typo: no pairs, odd factors
    seed = ((25, -25, 97, -97, 72, 72), (-75, -75, 0, 0, 75, 75), (-154, 154, 256, -256, -115, 115))
    implied = mm.implied_rotors(*seed, [256] * 6, 256)
    assert implied is not None and implied.fits[0].max_error <= 1  # it "fits" ...
    assert implied.pairs == () and not implied.coaxial_explained()  # ... but not as pairs


def test_implied_rotors_none_without_a_mixer() -> None:
    assert mm.implied_rotors([1, 1, 1], [2, 2, 2], [0, 0, 0], [256] * 3, 256) is None


# --- mix -----------------------------------------------------------------------------------------


def test_mix_x8_comments_name_upper_and_lower(capsys: pytest.CaptureFixture[str]) -> None:
    status, out, err = run_cli(capsys, "mix", "X8")
    assert status == 0 and err == ""
    assert (
        "<!-- motor 0: FRONT_LEFT_UPPER (x 0.707107, y -0.707107, CW, upper, coaxial with motor 4) -->"
        in out
    )
    assert (
        "<!-- motor 4: FRONT_LEFT_LOWER (x 0.707107, y -0.707107, CCW, lower, coaxial with motor 0) -->"
        in out
    )
    expected = reference_table(X8, "paparazzi", 256, "4dof")
    assert "{ " + ", ".join(f"{v:>4}" for v in expected[2]) + " }" in out


def test_mix_y6_file_with_factors(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    text = (DOCS_PRESETS / "y6.toml").read_text()
    path = tmp_path / "y6w.toml"
    path.write_text(text.replace('level = "lower"', 'level = "lower"\nthrust = 0.75'))
    status, out, err = run_cli(capsys, "mix", str(path), "--format", "json")
    assert status == 0
    expected = reference_table(weighted(Y6, 0.75), "paparazzi", 256, "4dof")
    assert '"THRUST_COEF": [' + ", ".join(map(str, expected[3])) + "]" in out
    assert "thrust or torque factors differ" in err  # the 3dof table differs: THRUST_COEF
    status, out, _ = run_cli(capsys, "mix", str(path))
    assert "(x 0.5, y -0.866025, CCW, lower, coaxial with motor 0, thrust 0.75) -->" in out


def test_mix_pair_without_levels(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    path = tmp_path / "c.toml"
    path.write_text(TRI + _rotor(1, 0, "CCW"))
    status, out, _ = run_cli(capsys, "mix", str(path))
    assert status == 0 and "coaxial with motor 3, level not declared" in out


def test_mix_same_spin_duplicate(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    path = tmp_path / "d.toml"
    path.write_text(TRI + _rotor(-0.5, 0.8, "CCW"))
    status, out, err = run_cli(capsys, "mix", str(path))
    assert status == 2 and out == ""
    assert "rotor 4: same position and same spin (CCW) as rotor 2: a duplicate" in err


# --- property: coaxial layouts mix, read back and lint clean ----------------------------------------


@st.composite
def coaxial_layouts(draw: st.DrawFn) -> list[tuple[float, float, int]]:
    """2-4 coaxial pairs around the CG (gaps under 180 degrees, so it can hover), lower rotor
    after the upper ones or interleaved, plus optionally two single rotors of opposite spin."""
    pairs = draw(st.integers(2, 4))
    singles = draw(st.sampled_from([0, 2])) if pairs < 4 else 0
    count = pairs + singles
    radius = draw(st.floats(0.15, 0.6))
    spots = []
    for index in range(count):
        angle = 2 * math.pi * index / count + draw(st.floats(-0.3, 0.3)) / count
        arm = radius * draw(st.floats(0.8, 1.25))
        spots.append((arm * math.cos(angle), arm * math.sin(angle)))
    order = draw(st.permutations(range(count)))
    uppers = [draw(st.sampled_from([1, -1])) for _ in range(pairs)]
    single_spins = draw(st.permutations([1, -1])) if singles else []
    rotors = [(*spots[order[i]], uppers[i]) for i in range(pairs)]
    rotors += [(*spots[order[pairs + i]], single_spins[i]) for i in range(singles)]
    rotors += [(*spots[order[i]], -uppers[i]) for i in range(pairs)]
    if draw(st.booleans()):
        rotors = draw(st.permutations(rotors))
    return rotors


def _toml(rotors: list[tuple[float, float, int]]) -> str:
    return "".join(
        f'[[rotor]]\nx = {x!r}\ny = {y!r}\nspin = "{"CCW" if s > 0 else "CW"}"\n\n'
        for x, y, s in rotors
    )


@pytest.mark.slow
@settings(
    max_examples=60, deadline=None, suppress_health_check=[HealthCheck.function_scoped_fixture]
)
@given(coaxial_layouts(), st.sampled_from(NORMALIZATIONS), st.sampled_from(mm.MODELS))
def test_coaxial_layouts_mix_read_back_and_lint_clean(
    tmp_path: Path, rotors: list[tuple[float, float, int]], normalization: str, model: str
) -> None:
    x, y, spin = ([r[i] for r in rotors] for i in range(3))
    try:
        mm.check_layout(x, y, spin, model)
    except mm.LayoutError:
        assume(False)
    assume(mm.hover_feasible(x, y, spin))
    if model == "3dof":  # a 3-row table couples thrust unless the centroid is on the CG (AL202)
        assume(math.hypot(sum(x), sum(y)) <= 1e-9)
    path = tmp_path / "coax.toml"
    path.write_text(_toml(rotors))
    g = geo.load_geometry(str(path))
    assert len(g.coaxial_pairs()) == len(rotors) - len({(r[0], r[1]) for r in rotors})
    out = io.StringIO()
    with redirect_stdout(out):
        assert main(["mix", str(path), "--normalization", normalization, "--model", model]) == 0
    table = mm.table_for(g, normalization, 256, model)
    readback = mm.read_back(*table.columns, 256)
    assert readback.spins == g.spins
    if normalization != "per-axis":
        shape = readback.positions / np.hypot(*readback.positions.T).max()
        declared = np.column_stack([x, y]) / np.hypot(x, y).max()
        assert np.allclose(shape, declared, atol=0.03)
    implied = mm.implied_rotors(*table.columns, 256)
    assert implied is not None and implied.pairs == g.coaxial_pairs() and implied.identical
    data = ('<airframe name="coax">\n' + out.getvalue() + "</airframe>\n").encode()
    report = lint_bytes(data, "coax.xml")
    loud = [(f.code, f.message) for f in report.findings if f.severity >= Severity.WARNING]
    assert loud == []


# --- fix from a sidecar ----------------------------------------------------------------------------


def _airframe(spec: str, break_entry: bool = False) -> str:
    """``airlint mix SPEC`` in an airframe; optionally with a sign typo in YAW_COEF[5]."""
    out = io.StringIO()
    with redirect_stdout(out):
        assert main(["mix", spec]) == 0
    lines = out.getvalue().splitlines()
    if break_entry:
        index = next(i for i, t in enumerate(lines) if 'name="YAW_COEF"' in t)
        head, rest = lines[index].split("{")
        values, tail = rest.split("}")
        entries = values.split(",")
        entries[5] = f" {-int(entries[5])}"
        lines[index] = head + "{" + ",".join(entries) + "}" + tail
    return '<airframe name="x8">\n' + "\n".join(lines) + "\n</airframe>\n"


def test_fix_restores_a_broken_coaxial_table_from_its_sidecar(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    sidecar = tmp_path / "x8.geometry.toml"
    sidecar.write_text((DOCS_PRESETS / "x8.toml").read_text())
    clean = _airframe("X8")
    broken = _airframe("X8", break_entry=True)
    assert broken != clean
    airframe = tmp_path / "x8.xml"
    airframe.write_text(broken)
    status, out, _ = run_cli(capsys, "check", "--no-cache", str(airframe))
    assert status == 1 and "AL204" in out and "YAW_COEF[5]" in out
    status, _, _ = run_cli(capsys, "fix", str(airframe))
    assert airframe.read_text() == clean
    status, out, _ = run_cli(capsys, "check", "--no-cache", str(airframe))
    assert status == 0


def test_weighted_sidecar_checks_clean_and_fix_restores(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    text = (
        (DOCS_PRESETS / "x8.toml")
        .read_text()
        .replace('level = "lower"', 'level = "lower"\nthrust = 0.8')
    )
    sidecar = tmp_path / "x8.geometry.toml"
    sidecar.write_text(text)
    clean = _airframe(str(sidecar))
    airframe = tmp_path / "x8.xml"
    airframe.write_text(_airframe(str(sidecar), break_entry=True))
    run_cli(capsys, "fix", str(airframe))
    assert airframe.read_text() == clean
    airframe.write_text(clean)
    status, out, _ = run_cli(capsys, "check", "--no-cache", "--format", "concise", str(airframe))
    assert (status, out) == (0, "")


def test_weighted_table_without_sidecar_is_not_called_inconsistent() -> None:
    table = mm.table_for(LAYOUTS["X8 lower 0.8"], "paparazzi", 256, "4dof")
    section = section_xml(table.columns, 256, [])
    data = ('<airframe name="x8">\n' + section + "\n</airframe>\n").encode()
    report = lint_bytes(data, "x8.xml")
    assert [f.code for f in report.findings if f.severity >= Severity.WARNING] == []
