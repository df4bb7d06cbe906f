"""Tests of airlint.mixmath: the seed example, normalizations, layout errors, read-back."""

from __future__ import annotations

import math

import numpy as np
import pytest
from hypothesis import assume, given, settings
from hypothesis import strategies as st

from airlint.math import mixmath as mm
from airlint.math.conventions import NORMALIZATIONS

# The seed's H hexarotor in airlint's signs (docs/design/mixing-math.md §1) and its published
# results.
SEED_X = (-0.35, -0.35, 0.0, 0.0, 0.35, 0.35)
SEED_Y = (-0.17, 0.17, -0.25, 0.25, -0.33, 0.33)
SEED_SPIN = (-1, 1, 1, -1, -1, 1)
SEED_A = (
    (0.17, -0.17, 0.25, -0.25, 0.33, -0.33),
    (-0.35, -0.35, 0.0, 0.0, 0.35, 0.35),
    (-0.1, 0.1, 0.1, -0.1, -0.1, 0.1),
)
SEED_ROLL = (25, -25, 97, -97, 72, -72)
SEED_PITCH = (-75, -75, 0, 0, 75, 75)
SEED_YAW = (-154, 154, 256, -256, -115, 115)
SEED_THRUST = (256,) * 6
SEED_TYPO_ROLL = (25, -25, 97, -97, 72, 72)  # the seed's own XML, with its typo

# Unit-arm QUAD_X and HEXA_PLUS from presets.json.
S = math.sqrt(0.5)
QUAD_X = ((S, S, -S, -S), (-S, S, S, -S), (-1, 1, -1, 1))
HEXA_PLUS_X = (1.0, 0.5, -0.5, -1.0, -0.5, 0.5)
HEXA_PLUS_Y = (0.0, 0.866025, 0.866025, 0.0, -0.866025, -0.866025)
HEXA_PLUS_SPIN = (-1, 1, -1, 1, -1, 1)

# An asymmetric pentarotor: centroid behind the CG, 3 CW and 2 CCW.
PENTA = ((0.4, 0.4, -0.3, -0.3, -0.5), (-0.3, 0.3, 0.3, -0.3, 0.0), (-1, 1, -1, 1, -1))


def test_effectiveness_is_the_seed_matrix() -> None:
    a = mm.effectiveness(SEED_X, SEED_Y, SEED_SPIN)
    np.testing.assert_allclose(a, SEED_A, atol=1e-15)
    a4 = mm.effectiveness(SEED_X, SEED_Y, SEED_SPIN, "4dof")
    assert a4.shape == (4, 6)
    np.testing.assert_array_equal(a4[3], np.ones(6))


@pytest.mark.parametrize("model", mm.MODELS)
def test_seed_hexa_wiki(model: str) -> None:
    table = mm.compute_table(SEED_X, SEED_Y, SEED_SPIN, "wiki", 256, model)
    assert table.columns == (SEED_ROLL, SEED_PITCH, SEED_YAW, SEED_THRUST)
    assert table.scale == 256


def test_quad_x_front_left_signs() -> None:
    table = mm.compute_table(*QUAD_X)
    assert (table.roll[0], table.pitch[0], table.yaw[0]) == (181, 181, -128)


def test_rounding_rules_on_exact_ties() -> None:
    exact = mm.exact_table(*QUAD_X, "paparazzi", 257, "4dof")
    np.testing.assert_array_equal(exact[:, 2], [-128.5, 128.5, -128.5, 128.5])
    assert mm.compute_table(*QUAD_X, "paparazzi", 257).yaw == (-128, 128, -128, 128)
    hexa = (HEXA_PLUS_X, HEXA_PLUS_Y, HEXA_PLUS_SPIN)
    for model in mm.MODELS:
        # paparazzi rounds half to even, per-axis half away from zero
        assert mm.compute_table(*hexa, "paparazzi", 257, model).pitch == (
            257,
            128,
            -128,
            -257,
            -128,
            128,
        )
        assert mm.compute_table(*hexa, "per-axis", 257, model).pitch == (
            257,
            129,
            -129,
            -257,
            -129,
            129,
        )
    np.testing.assert_array_equal(
        mm.round_half_away([0.5, -0.5, 1.5, -2.5, 2.4]), [1, -1, 2, -3, 2]
    )


def test_negative_zero_is_zero() -> None:
    table = mm.compute_table(HEXA_PLUS_X, HEXA_PLUS_Y, HEXA_PLUS_SPIN)
    assert table.roll[0] == 0 and str(table.roll[3]) == "0"
    exact = mm.exact_table(HEXA_PLUS_X, HEXA_PLUS_Y, HEXA_PLUS_SPIN, "paparazzi", 256, "4dof")
    assert exact[0, 0] == 0 and not np.signbit(exact[[0, 3], 0]).any()


def test_asymmetric_layout_models_differ() -> None:
    exact3 = mm.exact_table(*PENTA, "paparazzi", 256, "3dof")
    exact4 = mm.exact_table(*PENTA, "paparazzi", 256, "4dof")
    assert abs(exact3[:, 1].sum()) > 10  # 3dof: pitch changes total thrust
    np.testing.assert_allclose(exact4[:, :3].sum(axis=0), 0, atol=1e-9)
    assert exact4[:, 3].mean() == pytest.approx(256)
    assert len(set(mm.compute_table(*PENTA, model="4dof").thrust)) > 1
    assert mm.compute_table(*PENTA, model="3dof").thrust == (256,) * 5


def test_wiki_depends_on_arm_length_relative_to_k() -> None:
    seed = mm.compute_table(SEED_X, SEED_Y, SEED_SPIN, "wiki")
    x2, y2 = np.multiply(SEED_X, 2), np.multiply(SEED_Y, 2)
    assert mm.compute_table(x2, y2, SEED_SPIN, "wiki") != seed
    assert mm.compute_table(x2, y2, SEED_SPIN, "wiki", k=2 * mm.YAW_RATIO) == seed
    for normalization in ("paparazzi", "per-axis"):
        assert mm.compute_table(x2, y2, SEED_SPIN, normalization) == mm.compute_table(
            SEED_X, SEED_Y, SEED_SPIN, normalization
        )


@pytest.mark.parametrize(
    ("x", "y", "spin", "model", "reason"),
    [
        ((1, -1), (0, 0), (-1, 1), "3dof", "fewer than 3 rotors"),
        ((1, 0, -1), (0, 1, 0), (-1, 1, -1), "4dof", "fewer than 4 rotors"),
        ((0.5, 0.2, -0.2, -0.5), (0.5, 0.2, -0.2, -0.5), (-1, 1, -1, 1), "3dof", "collinear"),
        ((1, 1, 1, 1), (-1, -0.3, 0.3, 1), (-1, 1, -1, 1), "3dof", "collinear"),
        ((0.3, 0, -0.3), (0, 0, 0), (-1, 1, -1), "3dof", "rotor 2 is on the CG"),
        ((1, 0, -1, 0), (0, 1, 0, -1), (1, 1, 1, 1), "4dof", "all rotors spin the same way"),
        ((1, 1, -1, -1), (-1, 1, 1, -1), (-1, -1, 1, 1), "3dof", "linear function of position"),
        ((1, 0, -1, 0.5), (0, 1e-6, 0, -1e-6), (-1, 1, -1, 1), "3dof", "ill-conditioned"),
    ],
)
def test_layout_errors(
    x: tuple[float, ...], y: tuple[float, ...], spin: tuple[int, ...], model: str, reason: str
) -> None:
    with pytest.raises(mm.LayoutError, match=reason):
        mm.mixing_matrix(x, y, spin, model)
    with pytest.raises(mm.LayoutError):
        mm.compute_table(x, y, spin, model=model)


def test_rank_and_condition() -> None:
    assert mm.rank_and_condition(np.eye(3)) == (3, 1.0)
    rank, cond = mm.rank_and_condition([[1, 2, 3], [2, 4, 6], [0, 0, 1]])
    assert rank == 2 and math.isinf(cond)
    rank, cond = mm.rank_and_condition(np.diag([1.0, 10.0]))
    assert rank == 2 and cond == pytest.approx(10.0)


def test_hover_feasible_examples() -> None:
    assert mm.hover_feasible(SEED_X, SEED_Y, SEED_SPIN)
    assert mm.hover_feasible(*QUAD_X)
    assert mm.hover_feasible(*PENTA)
    assert not mm.hover_feasible(QUAD_X[0], QUAD_X[1], (-1, -1, -1, -1))  # no yaw balance
    assert not mm.hover_feasible(np.add(QUAD_X[0], 1.0), QUAD_X[1], QUAD_X[2])  # CG behind
    assert not mm.hover_feasible((1, 0, -1), (0, 1, 0), (-1, 1, -1))  # three fixed rotors


def test_read_back_seed_table() -> None:
    rb = mm.read_back(SEED_ROLL, SEED_PITCH, SEED_YAW, SEED_THRUST, 256)
    assert rb.rank == 3 and rb.condition < 10
    assert rb.spins == SEED_SPIN and rb.spin_sum == 0
    assert rb.uniform_thrust and rb.column_sums == (0, 0, 0)
    assert rb.hover_feasible
    assert rb.yaw_uniformity == pytest.approx(1.0, abs=0.02)
    # a wiki table gives the arm lengths in metres (relative to k = 0.1)
    np.testing.assert_allclose(rb.positions, np.column_stack([SEED_X, SEED_Y]), atol=0.01)
    best = rb.fits[0]
    assert best.normalization == "wiki" and best.max_error <= 1
    assert best.expected.shape == (6, 4)
    np.testing.assert_allclose(
        best.errors, np.array([SEED_ROLL, SEED_PITCH, SEED_YAW, SEED_THRUST]).T - best.expected
    )


def test_seed_typo_is_one_entry_against_the_declared_layout() -> None:
    rb = mm.read_back(SEED_TYPO_ROLL, SEED_PITCH, SEED_YAW, SEED_THRUST, 256)
    assert rb.column_sums == (144, 0, 0)
    table = mm.Table(SEED_TYPO_ROLL, SEED_PITCH, SEED_YAW, SEED_THRUST, 256)
    best = mm.fits_for(table, SEED_X, SEED_Y, SEED_SPIN)[0]
    assert best.normalization == "wiki"
    bad = np.argwhere(np.abs(best.errors) > 1)
    assert bad.tolist() == [[5, 0]]
    assert round(best.expected[5, 0]) == -72


def test_read_back_rank_deficient_table_does_not_crash() -> None:
    rb = mm.read_back((0, 0, 0, 0), (256, 0, -256, 0), (-128, 128, -128, 128), (256,) * 4, 256)
    assert rb.rank == 2 and rb.fits == [] and not rb.hover_feasible
    assert rb.spins == (-1, 1, -1, 1)
    assert mm.read_back((), (), (), (), 256).rank == 0


def test_read_back_seven_rotors_uses_four_columns() -> None:
    angles = np.radians(np.arange(7) * 360 / 7)
    x, y, spin = np.cos(angles), np.sin(angles), (-1, 1, -1, 1, -1, 1, -1)
    table = mm.compute_table(x, y, spin, "paparazzi", 256, "4dof")
    rb = mm.read_back(*table.columns, table.scale)
    assert not rb.uniform_thrust
    assert rb.yaw_uniformity < 1.05  # docs/design/mixing-math.md §4: about 1.01 with four columns
    assert rb.spins == spin
    by_kind = {(f.normalization, f.model): f.max_error for f in rb.fits}
    assert by_kind["paparazzi", "4dof"] <= 1 and rb.fits[0].max_error <= 1
    assert by_kind["paparazzi", "3dof"] > 10
    # three columns only give a false non-uniform yaw row (about 1.34, docs/design/mixing-math.md §4)
    yaw3 = np.abs(np.linalg.pinv(table.as_array()[:, :3])[2])
    assert yaw3.max() / yaw3.min() == pytest.approx(1.34, abs=0.02)


def test_gain_factors() -> None:
    seed = mm.Table(SEED_ROLL, SEED_PITCH, SEED_YAW, SEED_THRUST, 256)
    assert mm.gain_factors(seed, seed) == pytest.approx((1, 1, 1))
    twice = [tuple(2 * v for v in column) for column in seed.columns]
    doubled = mm.Table(twice[0], twice[1], twice[2], twice[3], 512)
    assert mm.gain_factors(seed, doubled) == pytest.approx((1, 1, 1))
    half_roll, half_pitch = (tuple(v // 2 for v in c) for c in (seed.roll, seed.pitch))
    halved = mm.Table(half_roll, half_pitch, seed.yaw, seed.thrust, 256)
    roll, pitch, yaw = mm.gain_factors(seed, halved)
    assert roll == pytest.approx(2, rel=0.02) and pitch == pytest.approx(2, rel=0.02)
    assert yaw == pytest.approx(1)
    papa = mm.compute_table(SEED_X, SEED_Y, SEED_SPIN, "paparazzi")
    f_roll, _, f_yaw = mm.gain_factors(seed, papa)
    assert f_roll < 0.5 and f_yaw > 1.5  # paparazzi: bigger roll, smaller yaw coefficients


# ---------------------------------------------------------------- properties


Layout = tuple[np.ndarray, np.ndarray, np.ndarray]
"""x, y and spin of each rotor."""


@st.composite
def ring_layouts(draw: st.DrawFn, balanced: bool = False) -> Layout:
    """Rotors on a jittered ring around the CG; spins random with both present."""
    n = draw(st.integers(4, 8))
    if balanced:
        n += n % 2
    jitter = st.floats(-0.3, 0.3)
    offset = draw(st.floats(0, 2 * math.pi))
    angles = (
        offset + 2 * math.pi * (np.arange(n) + draw(st.lists(jitter, min_size=n, max_size=n))) / n
    )
    radius = draw(st.floats(0.1, 2.0)) * (
        1 + np.array(draw(st.lists(jitter, min_size=n, max_size=n))) / 2
    )
    if balanced:
        spin = np.array([(-1) ** i for i in range(n)])
    else:
        spin = np.array(draw(st.lists(st.sampled_from((-1, 1)), min_size=n, max_size=n)))
        assume(abs(int(spin.sum())) < n)
    x, y = radius * np.cos(angles), radius * np.sin(angles)
    for model in mm.MODELS:
        a = mm.effectiveness(x, y, spin, model)
        a = a / np.linalg.norm(a, axis=1, keepdims=True)
        assume(mm.rank_and_condition(a)[1] < 10)
    return x, y, spin


PROPERTY = settings(max_examples=60, deadline=None)


@PROPERTY
@given(ring_layouts())
def test_mixing_matrix_is_a_right_inverse(layout: Layout) -> None:
    for model in mm.MODELS:
        b = mm.mixing_matrix(*layout, model)
        a = mm.effectiveness(*layout, model)
        np.testing.assert_allclose(a @ b, np.eye(a.shape[0]), atol=1e-9)


@PROPERTY
@given(ring_layouts())
def test_4dof_columns_sum_to_zero(layout: Layout) -> None:
    for normalization in NORMALIZATIONS:
        try:
            exact = mm.exact_table(*layout, normalization, 256, "4dof")
        except mm.LayoutError:
            continue  # e.g. wiki with no positive coefficient
        np.testing.assert_allclose(exact[:, :3].sum(axis=0), 0, atol=1e-6)
        assert exact[:, 3].mean() == pytest.approx(256)


def _no_ties(*tables: np.typing.ArrayLike) -> bool:
    return all(np.all(np.abs(np.abs(t) % 1 - 0.5) > 1e-6) for t in tables)


@pytest.mark.slow
@PROPERTY
@given(ring_layouts(), st.floats(0.05, 20))
def test_tables_invariant_to_uniform_scaling(layout: Layout, s: float) -> None:
    x, y, spin = layout
    for normalization in NORMALIZATIONS:
        k = mm.YAW_RATIO * s if normalization == "wiki" else mm.YAW_RATIO  # wiki: arm vs k
        for model in mm.MODELS:
            try:
                base = mm.exact_table(x, y, spin, normalization, 256, model)
            except mm.LayoutError:
                continue
            scaled = mm.exact_table(s * x, s * y, spin, normalization, 256, model, k)
            assume(_no_ties(base, scaled))
            assert mm.compute_table(
                s * x, s * y, spin, normalization, 256, model, k
            ) == mm.compute_table(x, y, spin, normalization, 256, model)


@pytest.mark.slow
@PROPERTY
@given(ring_layouts())
def test_read_back_recovers_spins_and_positions(layout: Layout) -> None:
    x, y, spin = layout
    truth = np.column_stack([x, y])
    truth /= np.linalg.norm(truth)
    for normalization in NORMALIZATIONS:
        for model in mm.MODELS:
            try:
                table = mm.compute_table(x, y, spin, normalization, 256, model)
            except mm.LayoutError:
                continue
            rb = mm.read_back(*table.columns, table.scale)
            assert rb.spins == tuple(spin)
            assert rb.rank == 3 and rb.fits
            coarse = np.abs(table.as_array()[:, :2]).max() < 64  # wiki with long arms
            if normalization != "per-axis" and not coarse:  # per-axis loses the aspect ratio
                implied = rb.positions / np.linalg.norm(rb.positions)
                np.testing.assert_allclose(implied, truth, atol=0.05)


@PROPERTY
@given(ring_layouts(balanced=True), st.floats(-0.1, 0.1), st.floats(-0.1, 0.1))
def test_hover_feasible_on_rings(layout: Layout, dx: float, dy: float) -> None:
    x, y, spin = layout
    reach = float(np.hypot(x, y).min())
    assert mm.hover_feasible(x + dx * reach, y + dy * reach, spin)


@PROPERTY
@given(ring_layouts(), st.floats(1.01, 5))
def test_hover_infeasible_when_all_rotors_on_one_side(layout: Layout, shift: float) -> None:
    x, y, spin = layout
    reach = float(np.hypot(x, y).max())
    assert not mm.hover_feasible(x + shift * reach, y, spin)  # all ahead of the CG
    assert not mm.hover_feasible(x, y - shift * reach, spin)  # all left of the CG


@PROPERTY
@given(
    st.integers(3, 10),
    st.sampled_from(NORMALIZATIONS),
    st.sampled_from(mm.MODELS),
    st.floats(1e-9, 0.5),
    st.integers(0, 2**32 - 1),
)
def test_a_stack_of_layouts_gives_each_layouts_exact_table(
    n: int, normalization: str, model: str, spread: float, seed: int
) -> None:
    """The refinement's stacked tables are the tables one at a time, to the bit, and the stack is
    refused exactly when one of its layouts has no mixer (nearly collinear with a small
    spread, or a one-spin quad in 4dof)."""
    rng = np.random.default_rng(seed)
    base = rng.uniform(-1, 1, (2, n))
    spins = rng.choice((-1, 1), n)
    xs = base[0] + rng.normal(0, spread, (5, n))
    ys = base[1] + rng.normal(0, spread, (5, n))
    try:
        singles = np.array(
            [mm.exact_table(x, y, spins, normalization, 256, model) for x, y in zip(xs, ys)]
        )
    except mm.LayoutError:
        with pytest.raises(mm.LayoutError):
            mm.exact_tables(xs, ys, spins, normalization, 256, model)
        return
    np.testing.assert_array_equal(
        mm.exact_tables(xs, ys, spins, normalization, 256, model), singles
    )


@PROPERTY
@given(st.integers(3, 8), st.integers(0, 2**32 - 1))
def test_best_errors_of_a_stack_are_each_tables_best_fit(n: int, seed: int) -> None:
    """The repair search's stacked best fits are fits_for's, table by table, including layouts
    without a mixer (None when no normalization and model has one)."""
    rng = np.random.default_rng(seed)
    xs, ys = rng.uniform(-1, 1, (6, n)), rng.uniform(-1, 1, (6, n))
    xs[0, 1:] = xs[0, 0]  # collinear: no mixer
    spins = rng.choice((-1, 1), (6, n))
    tables = rng.integers(-256, 257, (6, n, 4)).astype(float)
    expected = []
    for table, x, y, spin in zip(tables, xs, ys, spins):
        fits = mm.fits_for(mm.Table.from_array(table, 256), x, y, spin)
        expected.append(fits[0].max_error if fits else None)
    assert expected[0] is None
    assert mm.best_errors(tables, xs, ys, spins, 256) == expected


@st.composite
def _changed_tables(draw: st.DrawFn) -> list[mm.Table]:
    """Tables of one motor count: a preset's under some normalization, each with up to two
    entries changed (negated, zeroed, or any value up to SCALE), as the repair search tries."""
    from airlint.math.geometry import PRESETS  # noqa: PLC0415

    preset = PRESETS[draw(st.sampled_from(sorted(PRESETS)))]
    normalization = draw(st.sampled_from(NORMALIZATIONS))
    base = mm.table_for(preset.geometry, normalization, 256)
    tables = []
    for _ in range(draw(st.integers(1, 6))):
        columns = [list(c) for c in base.columns]
        for _ in range(draw(st.integers(0, 2))):
            column = draw(st.integers(0, 3))
            index = draw(st.integers(0, base.nb_motor - 1))
            old = columns[column][index]
            columns[column][index] = draw(st.sampled_from((-old, 0, draw(st.integers(-256, 256)))))
        roll, pitch, yaw, thrust = (tuple(c) for c in columns)
        tables.append(mm.Table(roll, pitch, yaw, thrust, 256))
    return tables


@settings(max_examples=150, deadline=None)
@given(_changed_tables())
def test_the_stacked_read_back_is_each_table_s_own(tables: list[mm.Table]) -> None:
    """implied_layouts gives, table by table, what implied_layout gives: None where that raises
    or finds no full rank, else its rank, spins, uniformity and positions (to rounding)."""
    for table, stacked in zip(tables, mm.implied_layouts(tables), strict=True):
        try:
            alone = mm.implied_layout(*table.columns, table.scale)
        except ValueError:
            assert stacked is None
            continue
        if alone.rank < 3:
            assert stacked is None
            continue
        assert stacked is not None
        assert (stacked.rank, stacked.spins, stacked.uniform_thrust, stacked.column_sums) == (
            alone.rank,
            alone.spins,
            alone.uniform_thrust,
            alone.column_sums,
        )
        assert stacked.condition == pytest.approx(alone.condition, rel=1e-9)
        assert stacked.yaw_uniformity == pytest.approx(alone.yaw_uniformity, rel=1e-9)
        np.testing.assert_allclose(stacked.positions, alone.positions, rtol=1e-9, atol=1e-12)
