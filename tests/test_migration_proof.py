"""The proof the SUPERVISION_ migration runs before it is offered (airlint.analysis.legacy_proof):
the legacy and migrated output paths in C integer arithmetic, on generated sections and on the
corpus."""

from __future__ import annotations

import re
from fractions import Fraction

import numpy as np
from hypothesis import example, given, settings
from hypothesis import strategies as st

from airlint.analysis.legacy_proof import (
    TOLERANCE,
    Legacy,
    Output,
    Target,
    cdiv,
    cdivs,
    legacy_path,
    prove,
    target_path,
    travel_fraction,
)
from airlint.math.mixmath import Table
from airlint.model.airframe import SUPERVISION_PREFIX, build
from airlint.model.mixing import mixing_tables
from airlint.source.scanner import Document
from tests.test_migration import migrate, migration

ASCTEC = ("FRONT", "BACK", "LEFT", "RIGHT")


@given(st.integers(-(10**9), 10**9), st.integers(-5000, 5000).filter(bool))
def test_c_division_truncates_toward_zero(a: int, b: int) -> None:
    quotient = cdiv(a, b)
    rest = a - quotient * b
    assert abs(rest) < abs(b) and (rest == 0 or (rest > 0) == (a > 0))


@given(
    st.lists(st.integers(-(10**9), 10**9), min_size=1, max_size=20),
    st.integers(-5000, 5000).filter(bool),
)
def test_c_division_of_arrays_is_c_division_of_each(values: list[int], b: int) -> None:
    """The paths divide all commands at once; each quotient is the scalar one."""
    assert cdivs(np.array(values, dtype=np.int64), b).tolist() == [cdiv(a, b) for a in values]


def test_travel_fractions_match_what_gen_airframe_wrote() -> None:
    # a generated airframe.h: neutral 1200, min 1000, max 2000 gave TRAVEL_UP 1/12, DOWN 1/48
    assert travel_fraction(800 / 9600) == (1, 12)
    assert travel_fraction(200 / 9600) == (1, 48)
    assert travel_fraction(0.0) == (0, 1)


@given(st.integers(-3000, 3000))
def test_travel_fractions_are_close_and_small(span: int) -> None:
    value = span / 9600
    num, den = travel_fraction(value)
    assert abs(num) <= 1 << 16 and abs(den) <= 1 << 16
    assert abs(Fraction(num, den) - Fraction(value)) < Fraction(1, 9600 * 64)


def _legacy(driver: str) -> Legacy:
    table = Table((0, 0, -256, 256), (256, -256, 0, 0), (-256, -256, 256, 256), (256,) * 4, 256)
    slots = tuple((name, i) for i, name in enumerate(ASCTEC)) if driver == "asctec_v2" else ()
    return Legacy(driver, table, (0, 0, 0), 2, 210, None, slots)


def _target(driver: str, legacy: Legacy) -> Target:
    outputs = tuple(
        Output(f"M{i}", i, (driver, ASCTEC[i] if driver == "asctec_v2" else str(i)), 2, 0, 210)
        for i in range(4)
    )
    return Target(legacy.table, (0, 0, 0), -9600, outputs)


def test_the_proof_holds_for_the_migration_of_an_mkk_quad() -> None:
    legacy = _legacy("mkk")
    assert prove(legacy, _target("mkk", legacy), "2010") is None


def test_the_proof_sees_a_lost_driver_and_swapped_motors() -> None:
    legacy = _legacy("mkk")
    lost = prove(legacy, _target("pwm", legacy), "2010")
    assert lost is not None and lost.old is not None and lost.new is None
    assert lost.text().startswith("MKK address ACTUATORS_MKK_ADDR[")
    good = _target("mkk", legacy)
    swapped = Target(
        good.table,
        good.trims,
        good.stop,
        (good.outputs[1], good.outputs[0], *good.outputs[2:]),
    )
    moved = tuple(
        Output(o.servo, 1 - o.motor if o.motor < 2 else o.motor, o.destination, 2, 0, 210)
        for o in good.outputs
    )
    assert prove(legacy, swapped, "2010") is None  # order of the laws does not matter
    worst = prove(legacy, Target(good.table, good.trims, good.stop, moved), "2010")
    assert worst is not None and worst.size > TOLERANCE


def test_the_disarmed_output_counts() -> None:
    legacy = _legacy("mkk")
    good = _target("mkk", legacy)
    # a STOP_MOTOR of 1000 in the new section: disarmed, 2 + 1000 x 208 / 9600 = 23
    worst = prove(legacy, Target(good.table, good.trims, 1000, good.outputs), "2010")
    assert worst is not None and not worst.armed and worst.old == 0 and worst.new == 23


# --- generated legacy sections --------------------------------------------------------------------


def _legacy_airframe(
    driver: str,
    names: list[str],
    limits: tuple[int, int, int],
    trims: list[int],
    coefs: tuple[list[int], list[int], list[int]],
    *,
    stop_define: bool,
    mkk_section: bool = True,
) -> bytes:
    """A SUPERVISION_ airframe for ``driver``: servos ``names`` (no 0, 1, ...) from the
    ``limits`` (MIN_MOTOR, MAX_MOTOR, the stopped value) and the table ``coefs`` (roll, pitch,
    yaw; every THRUST_COEF 256)."""
    low, high, stop = limits
    count = len(names)
    servos = "".join(
        f'    <servo name="{name}" no="{i}" min="{stop}" neutral="{stop}" max="{high}"/>\n'
        for i, name in enumerate(names)
    )

    def array(values: list[int]) -> str:
        return "{ " + ", ".join(map(str, values)) + " }"

    roll, pitch, yaw = coefs
    stop_text = f'    <define name="STOP_MOTOR" value="{stop}"/>\n' if stop_define else ""
    mkk = f"""  <section name="ACTUATORS_MKK" prefix="ACTUATORS_MKK_">
    <define name="NB" value="{count}"/>
    <define name="ADDR" value="{array([0x52 + 2 * i for i in range(count)])}"/>
  </section>
"""
    text = f"""<airframe name="generated">
  <servos>
{servos}  </servos>
  <section name="SUPERVISION" prefix="SUPERVISION_">
    <define name="MIN_MOTOR" value="{low}"/>
    <define name="MAX_MOTOR" value="{high}"/>
{stop_text}    <define name="TRIM_A" value="{trims[0]}"/>
    <define name="TRIM_E" value="{trims[1]}"/>
    <define name="TRIM_R" value="{trims[2]}"/>
    <define name="NB_MOTOR" value="{count}"/>
    <define name="SCALE" value="256"/>
    <define name="ROLL_COEF" value="{array(roll)}"/>
    <define name="PITCH_COEF" value="{array(pitch)}"/>
    <define name="YAW_COEF" value="{array(yaw)}"/>
    <define name="THRUST_COEF" value="{array([256] * count)}"/>
  </section>
{mkk if mkk_section else ""}  <firmware name="rotorcraft">
    <target name="ap" board="lisa_l_1.1"/>
    <subsystem name="actuators" type="{driver}"/>
  </firmware>
</airframe>
"""
    return text.encode()


@st.composite
def legacy_airframes(draw: st.DrawFn) -> tuple[str, bytes]:
    driver = draw(st.sampled_from(["mkk", "asctec_v2", "pwm_supervision"]))
    count = 4 if driver == "asctec_v2" else draw(st.sampled_from([4, 6, 8]))
    coefs = st.lists(st.integers(-256, 256), min_size=count, max_size=count)
    roll, pitch, yaw = draw(coefs), draw(coefs), draw(coefs)
    if driver == "pwm_supervision":
        low, high, stop = draw(st.integers(1000, 1200)), draw(st.integers(1700, 2000)), 1000
    else:
        low, high, stop = draw(st.integers(0, 20)), draw(st.integers(150, 255)), 0
    trims = [draw(st.integers(-10, 10)) for _ in range(3)]
    names = list(ASCTEC) if driver == "asctec_v2" else [f"M{i}" for i in range(count)]
    stop_define = draw(st.booleans())
    data = _legacy_airframe(
        driver, names, (low, high, stop), trims, (roll, pitch, yaw), stop_define=stop_define
    )
    return driver, data


_OFFSET_CASE = _legacy_airframe(
    "pwm_supervision",
    [f"M{i}" for i in range(8)],
    (1049, 1700, 1000),
    [2, 1, -3],
    (
        [-102, -51, 38, 181, -32, -209, 156, 176],
        [-193, -150, 245, 0, 0, 0, 136, 0],
        [70, 0, 247, 0, 0, 0, 0, 0],
    ),
    stop_define=False,
    mkk_section=False,
)


def _paths(original: bytes, migrated: bytes, driver: str) -> tuple[Legacy, Target]:
    airframe = build(Document(original))
    (table,) = [t for t in mixing_tables(airframe) if t.section.prefix == SUPERVISION_PREFIX]
    legacy = legacy_path(airframe, table, driver)
    target = target_path(build(Document(migrated)))
    assert isinstance(legacy, Legacy) and isinstance(target, Target), (legacy, target)
    return legacy, target


@settings(max_examples=15, deadline=None)
@given(legacy_airframes())
@example(("pwm_supervision", _OFFSET_CASE))  # the shift by the lowest motor truncates too
def test_generated_sections_migrate_proven_and_their_proof_sees_the_driver(
    generated: tuple[str, bytes],
) -> None:
    driver, data = generated
    fix = migration(data)
    # a table whose thrust coefficients all equal SCALE converts exactly: it is always proven
    assert "proven on 2000 seeded commands" in fix.message, fix.message
    new = migrate(data).data
    if driver in ("mkk", "asctec_v2"):
        legacy, target = _paths(data, new, driver)
        era = "2012" if b'"STOP_MOTOR"' in data else "2010"
        assert prove(legacy, target, era) is None
        lost = re.sub(rb' driver="\w+"', b"", new)  # the defect of issue: no ESC driver
        legacy, target = _paths(data, lost, driver)
        worst = prove(legacy, target, era)
        assert worst is not None and worst.new is None
