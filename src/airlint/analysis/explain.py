"""What ``airlint show`` says about a mixing table: per motor its servos, coefficients, implied
position and spin, and deviation from the best-fitting layout; facts about the whole table; and
how it compares with a declared layout."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from airlint.analysis.judgements import judge_implied
from airlint.analysis.readback import read_back
from airlint.analysis.repairs import alternatives
from airlint.math.conventions import AXES, ENTRY_TOLERANCE, PRESET_SCALE
from airlint.model.mixing import ARRAY_NAMES

if TYPE_CHECKING:
    from airlint.findings import Finding
    from airlint.math.layout import Geometry
    from airlint.math.mixmath import Fit
    from airlint.model.airframe import Airframe
    from airlint.model.mixing import MixingTable

ARRAYS = ARRAY_NAMES


@dataclass
class Motor:
    """One row: positions are in units of the longest arm; spins +1 CCW, -1 CW, 0 unknown."""

    index: int
    servos: list[str]
    coefs: tuple[int, int, int, int]
    x: float = math.nan
    y: float = math.nan
    spin: int = 0
    deviation: tuple[float, ...] | None = None  # table minus the best implied fit
    declared: tuple[float, float, int] | None = None  # x, y, spin of the declared layout
    mismatch: str = ""  # why the row disagrees with the declared layout


@dataclass
class Explanation:
    """What ``show`` says about one table; ``problem`` is why it could not be evaluated."""

    title: str
    scale: int = 0
    motors: list[Motor] = field(default_factory=list)
    facts: list[tuple[str, str]] = field(default_factory=list)
    findings: list[Finding] = field(default_factory=list)
    problem: str = ""
    fit: str = ""  # the best fit's normalization and model, for the picture
    origin: str = ""  # where the table comes from when not from the arrays (a TYPE preset)
    declared_source: str = ""
    servo_heading: str = "servo"  # "macro" for a preset alone: its motor macros, not servos

    @property
    def drawable(self) -> bool:
        return any(finite(m.x, m.y) or m.declared is not None for m in self.motors)


def finite(*values: float) -> bool:
    return all(math.isfinite(v) for v in values)


def explain_preset(name: str, declared: Geometry | None = None) -> Explanation:
    """A preset's own table (``name`` as in :data:`airlint.math.geometry.PRESETS`), compared
    with ``declared`` if given."""
    from airlint.math import mixmath  # noqa: PLC0415 (numpy, through mixmath)
    from airlint.math.geometry import PRESETS  # noqa: PLC0415 (numpy, through mixmath)

    preset = PRESETS[name]
    table = mixmath.table_for(preset.geometry, "paparazzi", PRESET_SCALE)
    servos = {i: [macro] for i, macro in enumerate(preset.motor_macros)}
    explanation = Explanation(f"preset {preset.name} (TYPE {preset.number})", servo_heading="macro")
    _analyse(explanation, [list(c) for c in table.columns], PRESET_SCALE, declared, servos)
    return explanation


def explain_table(
    table: MixingTable,
    airframe: Airframe,
    geometry: Geometry | None,
    findings: Sequence[Finding] = (),
) -> Explanation:
    """Explain one table; ``findings`` of the whole file are narrowed to its section and laws."""
    from airlint.math import mixmath  # noqa: PLC0415 (numpy, through mixmath)
    from airlint.math.geometry import PRESETS  # noqa: PLC0415 (numpy, through mixmath)

    section = table.section
    explanation = Explanation(f"section {section.name or '?'} (prefix {section.prefix})")
    preset = PRESETS[table.preset_name] if table.preset_name else None
    servos, spans = servo_map(airframe, table.legacy, preset.motor_macros if preset else ())
    spans.append((section.element.start, section.element.outer_end))
    explanation.findings = [f for f in findings if any(a <= f.start < b for a, b in spans)]
    if table.type_define is not None and preset is None:
        explanation.problem = f"TYPE {table.type_define.value!r} is not a preset"
        return explanation
    if preset is not None:
        preset_table = mixmath.table_for(preset.geometry, "paparazzi", PRESET_SCALE)
        columns = [list(c) for c in preset_table.columns]
        if table.reverse:
            columns[2] = [-v for v in columns[2]]
        explanation.origin = f"TYPE {preset.name}{' with REVERSE' if table.reverse else ''}"
        note = " (its explicit arrays are ignored)" if table.explicit_arrays() else ""
        explanation.facts.append(("table", f"{explanation.origin}: the preset's{note}"))
        _analyse(explanation, columns, PRESET_SCALE, geometry, servos)
        return explanation
    values, scale = table.columns(), table.scale
    if values is None:
        explanation.problem = _columns_problem(table)
    elif scale is None or scale <= 0 or scale != int(scale):
        explanation.problem = "SCALE is missing or not a positive integer"
    else:
        if table.nb_motor is not None and table.nb_motor != len(values[0]):
            explanation.facts.append(
                ("NB_MOTOR", f"{table.nb_motor:g}, but the arrays have {len(values[0])} entries")
            )
        _analyse(explanation, values, int(scale), geometry, servos)
    return explanation


def _columns_problem(table: MixingTable) -> str:
    for name in ARRAYS:
        array = table.arrays.get(name)
        if array is None:
            missing = table.section.lookup(name) is None
            return f"{name} is {'missing' if missing else 'not an array initialiser'}"
        if not array.entries:
            return f"{name} is empty"
        if array.values() is None:
            return f"{name} has entries that do not evaluate to numbers"
    lengths = ", ".join(str(len(a.entries)) for a in table.arrays.values() if a is not None)
    return f"the arrays have different lengths ({lengths})"


def servo_map(
    airframe: Airframe, legacy: bool, macros: Sequence[str]
) -> tuple[dict[int, list[str]], list[tuple[int, int]]]:
    """Servo names by motor index, through the ``<set>`` laws, and the spans of those laws.

    The same resolution of a law's motor index (a number, or a preset's motor macro) as the
    wiring rules make; kept here in this one function until both share one model of the wiring.
    """
    servos: dict[int, list[str]] = {}
    spans = []
    for law in airframe.laws:
        raw = law.motor_index()
        if law.kind != "set" or not law.servo or raw is None:
            continue
        if ("supervision" in (law.value or "")) != legacy:
            continue
        index = (
            int(raw)
            if raw.isascii() and raw.isdigit()
            else (macros.index(raw) if raw in macros else None)
        )
        if index is not None:
            servos.setdefault(index, []).append(law.servo)
            spans.append((law.element.start, law.element.outer_end))
    return servos, spans


def _unit(points: Sequence[tuple[float, float]]) -> list[tuple[float, float]]:
    """Positions scaled so that the longest arm is 1."""
    reach = max((math.hypot(x, y) for x, y in points if finite(x, y)), default=0.0)
    return [(x / reach, y / reach) if reach > 0 else (math.nan, math.nan) for x, y in points]


def _natural_first(fits: Sequence[Fit], thrust: Sequence[int]) -> list[Fit]:
    """``fits`` with the table's natural model first when the two models tie: 3dof for a
    uniform THRUST_COEF, else 4dof, the same choice as the geometry rules' messages make."""
    natural = "3dof" if len(set(thrust)) == 1 else "4dof"
    ordered = list(fits)
    if ordered and ordered[0].model != natural:
        best = ordered[0]
        for index, fit in enumerate(ordered[1:], start=1):
            if (
                fit.model == natural
                and fit.normalization == best.normalization
                and abs(fit.max_error - best.max_error) < 1e-6
            ):
                ordered[0], ordered[index] = fit, best
                break
    return ordered


def _fit_text(fits: Sequence[Fit]) -> str:
    best = fits[0]
    text = f"{best.normalization} normalization, {best.model} model, max error {best.max_error:.2f}"
    twin = [f for f in fits[1:] if f.normalization == best.normalization and f.model != best.model]
    if twin and abs(twin[0].max_error - best.max_error) < 1e-6:
        text += f" (the {twin[0].model} model gives the same)"
    return text


def _analyse(
    explanation: Explanation,
    columns: list[list[int]],
    scale: int,
    declared: Geometry | None,
    servos: dict[int, list[str]],
) -> None:
    """Fill ``explanation`` from the four columns: rows, implied layout, facts, declared layout."""
    from airlint.math import mixmath  # noqa: PLC0415 (numpy, through mixmath)
    from airlint.math.linalg import Matrix  # noqa: PLC0415 (beside mixmath)

    count = len(columns[0])
    explanation.scale = scale
    explanation.motors = [
        Motor(i, servos.get(i, []), (columns[0][i], columns[1][i], columns[2][i], columns[3][i]))
        for i in range(count)
    ]
    facts = explanation.facts
    try:
        readback = read_back(columns, scale)
    except ValueError as error:  # includes mixmath.LayoutError
        explanation.problem = f"the table cannot be read back: {error}"
        return
    if readback.rank < 3:
        facts.append(
            (
                "implied layout",
                f"none: the roll, pitch and yaw columns have rank {readback.rank} < 3",
            )
        )
    else:
        relevant = judge_implied(columns, scale, readback).relevant_repairs
        if len(relevant) == 1:
            repair = relevant[0]
            readback = repair.readback
            facts.append(
                (
                    "note",
                    f"{ARRAYS[repair.column]}[{repair.index}] = {repair.old} looks like "
                    f"a typo for {repair.value}: no layout fits the table as written, "
                    "one fits it exactly with that change; implied positions, "
                    "spins and deviations are those of that layout",
                )
            )
        elif relevant:
            facts.append(("note", f"no layout fits the table as written; {alternatives(relevant)}"))
    actual = Matrix.from_columns([tuple(map(float, column)) for column in columns])
    positions = _unit([(float(x), float(y)) for x, y in readback.positions])
    for motor, (x, y), spin in zip(explanation.motors, positions, readback.spins):
        motor.x, motor.y, motor.spin = x, y, int(spin)
    fits = _natural_first(readback.fits, columns[3])
    if fits:
        best = fits[0]
        for motor, row in zip(explanation.motors, actual - best.expected):
            motor.deviation = tuple(float(e) for e in row)
        explanation.fit = f"{best.normalization} normalization, {best.model} model"
        verdict = (
            "" if best.max_error <= ENTRY_TOLERANCE else "; no layout of identical rotors fits"
        )
        facts.append(("best fit", _fit_text(fits) + verdict))
    sums = [sum(c) for c in columns[:3]]
    coupled = [f"{ARRAYS[a]} sums to {s}" for a, s in enumerate(sums) if abs(s) > count / 2]
    facts.append(
        (
            "thrust",
            "coupled: " + ", ".join(coupled)
            if coupled
            else "decoupled: the roll, pitch and yaw columns sum to "
            + ", ".join(str(s) for s in sums),
        )
    )
    rank, condition = mixmath.rank_and_condition(actual[:, :3])
    facts.append(("rank", f"{rank}, condition number {condition:.3g}"))
    spins = [m.spin for m in explanation.motors]
    cw, ccw, unknown = spins.count(-1), spins.count(1), spins.count(0)
    facts.append(
        (
            "spins",
            f"{cw} CW, {ccw} CCW, {unknown} unknown (zero YAW_COEF)"
            if unknown
            else f"{cw} CW, {ccw} CCW: {'balanced' if cw == ccw else 'unbalanced'}",
        )
    )
    hover = (
        "feasible"
        if readback.hover_feasible
        else (
            "infeasible: no non-negative thrusts balance the implied layout"
            if readback.rank >= 3
            else "unknown (no implied layout)"
        )
    )
    facts.append(("hover", hover))
    if declared is not None:
        _compare(explanation, actual, scale, declared)


def spin_name(spin: int) -> str:
    return {1: "CCW", -1: "CW"}.get(spin, "?")


def _compare(explanation: Explanation, actual: Any, scale: int, declared: Geometry) -> None:
    from airlint.math import mixmath  # noqa: PLC0415 (numpy, through mixmath)

    source = Path(declared.source).name if declared.source else "the declared layout"
    explanation.declared_source = source
    count = len(explanation.motors)
    if len(declared.rotors) != count:
        explanation.facts.append(
            (
                "declared",
                f"{source} has {len(declared.rotors)} rotors, the table {count}: not compared",
            )
        )
        return
    table = mixmath.Table.from_array(actual, scale)
    ct, km = mixmath.geometry_factors(declared)
    fits = _natural_first(
        mixmath.fits_for(table, declared.xs, declared.ys, declared.spins, ct=ct, km=km),
        table.thrust,
    )
    points = _unit(list(zip(declared.xs, declared.ys)))
    for i, (motor, rotor, (x, y)) in enumerate(zip(explanation.motors, declared.rotors, points)):
        motor.declared = (x, y, rotor.spin)
        reasons = []
        if motor.spin and motor.spin != rotor.spin:
            reasons.append(f"spin {spin_name(motor.spin)} (declared {spin_name(rotor.spin)})")
        if fits:
            reasons += [
                f"{AXES[a]} {e:+.0f}"
                for a, e in enumerate(fits[0].errors[i])
                if abs(e) > ENTRY_TOLERANCE
            ]
        motor.mismatch = ", ".join(reasons)
    wrong = [f"{m.index} ({m.mismatch})" for m in explanation.motors if m.mismatch]
    verdict = (
        f"disagrees at rotor{'s' if len(wrong) > 1 else ''} {', '.join(wrong)}"
        if wrong
        else "agrees"
    )
    fit = _fit_text(fits) + "; " if fits else ""
    hover = (
        ""
        if mixmath.hover_feasible(declared.xs, declared.ys, declared.spins, km=km)
        else "; cannot hover"
    )
    explanation.facts.append(("declared", f"{source}: {fit}{verdict}{hover}"))
