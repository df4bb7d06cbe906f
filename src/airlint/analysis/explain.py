"""What ``airlint show`` says about a mixing table: per motor its servos, coefficients, implied
position and spin, and deviation from the best-fitting layout; facts about the whole table; and
how it compares with a declared layout."""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from airlint.analysis.coaxial import (
    Levels,
    Pair,
    indices_text,
    pair_levels,
    partners,
    weaker_rotors,
)
from airlint.analysis.judgements import judge_implied
from airlint.analysis.readback import read_back, table_rows
from airlint.analysis.repairs import alternatives
from airlint.analysis.tables import yaw_subset
from airlint.findings import Finding
from airlint.math.conventions import AXES, ENTRY_TOLERANCE, PRESET_SCALE
from airlint.math.layout import UPPER, Geometry
from airlint.model.airframe import Airframe
from airlint.model.jsbsim import SimulatedOutput
from airlint.model.mixing import ARRAY_NAMES, MixingTable
from airlint.model.wiring import Wiring

if TYPE_CHECKING:
    from airlint.math.mixmath import Fit  # numpy: only for a table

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
    level: str = ""  # "upper" or "lower" for a rotor of a coaxial pair
    partner: int | None = None  # the other rotor of its coaxial pair
    thrust: float | None = None  # implied thrust factor, when the table implies per-rotor ones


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
    pairs: tuple[tuple[int, int], ...] = ()  # coaxial pairs, as drawn
    misfit: str = ""  # why no layout of identical rotors gives the table, when none does
    simulator: str = ""  # the JSBSim model NPS flies, when it was found and read
    simulated: tuple[tuple[SimulatedOutput, bool], ...] = ()
    """Each output NPS feeds, with its rotor in the model, and whether it is against the table."""

    @property
    def factors(self) -> bool:
        """Whether the rows have implied thrust factors (coaxial rotors in a wake)."""
        return any(m.thrust is not None for m in self.motors)

    @property
    def drawable(self) -> bool:
        return any(finite(m.x, m.y) or m.declared is not None for m in self.motors)


def finite(*values: float) -> bool:
    return all(math.isfinite(v) for v in values)


def explain_preset(name: str, declared: Geometry | None = None) -> Explanation:
    """A preset's own table (``name`` as in :data:`airlint.math.geometry.PRESETS`, or a coaxial
    layout of :data:`~airlint.math.geometry.COAXIAL_LAYOUTS`), compared with ``declared`` if
    given."""
    from airlint.math import mixmath  # noqa: PLC0415 (the mixing math, only for a table)
    from airlint.math.geometry import COAXIAL_LAYOUTS, PRESETS  # noqa: PLC0415 (the mixing math, only for a table)

    if name in PRESETS:
        preset = PRESETS[name]
        layout = preset.geometry
        servos = {i: [macro] for i, macro in enumerate(preset.motor_macros)}
        explanation = Explanation(
            f"preset {preset.name} (TYPE {preset.number})", servo_heading="macro"
        )
    else:
        layout = COAXIAL_LAYOUTS[name]
        servos = {i: [rotor.name] for i, rotor in enumerate(layout.rotors) if rotor.name}
        explanation = Explanation(
            f"layout {name} (coaxial pairs; no MOTOR_MIXING_TYPE)", servo_heading="rotor"
        )
    table = mixmath.table_for(layout, "paparazzi", PRESET_SCALE)
    _analyse(explanation, [list(c) for c in table.columns], PRESET_SCALE, declared, servos, layout)
    return explanation


def explain_table(
    table: MixingTable,
    airframe: Airframe,
    geometry: Geometry | None,
    findings: Sequence[Finding] = (),
) -> Explanation:
    """Explain one table; ``findings`` of the whole file are narrowed to its section and laws."""
    from airlint.math import mixmath  # noqa: PLC0415 (the mixing math, only for a table)
    from airlint.math.geometry import PRESETS  # noqa: PLC0415 (the mixing math, only for a table)

    section = table.section
    explanation = Explanation(f"section {section.name or '?'} (prefix {section.prefix})")
    preset = PRESETS[table.preset_name] if table.preset_name else None
    wiring = Wiring(airframe, geometry)
    servos = wiring.servos_by_motor(table)  # the rules' reading, SERVO_<NAME> included
    resolved = wiring.resolved_motor_references(table)
    laws = [reference.law.element for _, reference in resolved]
    spans = [(element.start, element.outer_end) for element in (*laws, section.element)]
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
    own: Geometry | None = None,
) -> None:
    """Fill ``explanation`` from the four columns: rows, implied layout, facts, declared layout.

    ``own`` is the layout the table was computed from (a preset's): its levels name the
    coaxial pairs."""
    from airlint.math import mixmath  # noqa: PLC0415 (the mixing math, only for a table)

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
    coaxial = None
    named: Fit | None = None  # the best fit AL203 names, for a table that fits no layout
    if readback.rank < 3:
        facts.append(
            (
                "implied layout",
                f"none: the roll, pitch and yaw columns have rank {readback.rank} < 3",
            )
        )
    else:
        implied = judge_implied(columns, scale, readback)
        coaxial = implied.coaxial
        relevant = implied.relevant_repairs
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
        if implied.unexplained:
            readback, named = implied.readback, implied.best  # as AL203 reads it back
    actual = table_rows(columns)
    if coaxial is not None:  # rotors with their own thrust factors explain the table
        points, spins, all_fits = coaxial.positions, coaxial.spins, coaxial.fits
        pairs, thrust = coaxial.pairs, coaxial.thrust
        hover_feasible = mixmath.hover_feasible(
            points[:, 0], points[:, 1], spins, km=coaxial.torque
        )
        for motor, factor in zip(explanation.motors, thrust):
            motor.thrust = factor
    else:
        points, spins, all_fits = readback.positions, readback.spins, readback.fits
        xy = [(float(x), float(y)) for x, y in points]
        finite_points = all(math.isfinite(v) for point in xy for v in point)
        near = mixmath.coaxial_pairs(xy, spins) if finite_points and count else ()
        pairs = tuple(pair for pair in near if _one_place(columns, *pair))
        thrust = ()
        hover_feasible = readback.hover_feasible
    positions = _unit([(float(x), float(y)) for x, y in points])
    for i, j in pairs:  # one position for both rotors of a pair: drawn concentric
        positions[i] = positions[j] = (
            (positions[i][0] + positions[j][0]) / 2,
            (positions[i][1] + positions[j][1]) / 2,
        )
    for motor, (x, y), spin in zip(explanation.motors, positions, spins):
        motor.x, motor.y, motor.spin = x, y, int(spin)
    if yaw_subset(columns):  # yaw left to some rotors: the others' spins are not in the table
        idle = [motor for motor in explanation.motors if motor.coefs[2] == 0]
        for motor in idle:
            motor.spin = 0
        explanation.facts.append(
            (
                "note",
                f"yaw is left to some rotors: YAW_COEF is 0 for motor{'s' if len(idle) > 1 else ''} "
                f"{indices_text([m.index for m in idle])}, so the table implies no spin for "
                f"{'them' if len(idle) > 1 else 'it'}, and the best fit's yaw deviations there "
                "only reflect the spin the fit assumed",
            )
        )
    fits = _natural_first(all_fits, columns[3])
    if named is not None:
        fits = [named, *(fit for fit in fits if fit is not named)]
    if fits:
        best = fits[0]
        for motor, row in zip(explanation.motors, actual - best.expected):
            motor.deviation = tuple(float(e) for e in row)
        explanation.fit = f"{best.normalization} normalization, {best.model} model"
        if coaxial is not None:
            verdict = ", with the implied thrust factors"
        elif best.max_error <= ENTRY_TOLERANCE:
            verdict = ""
        else:
            verdict = "; no layout of identical rotors fits"
            explanation.misfit = (
                "no layout of identical rotors fits this table: it is off the best fit by up "
                f"to {best.max_error:.0f}"
            )
        facts.append(("best fit", _fit_text(fits) + verdict))
    if coaxial is not None:
        uniform = (
            ""
            if coaxial.separable
            else " (with a uniform THRUST_COEF, read so that each pair shares one position)"
        )
        facts.append(
            (
                "rotors",
                f"{weaker_rotors(coaxial)}, as a lower rotor in the upper one's wake does{uniform}; "
                "the implied positions and deviations are those of rotors with these thrust "
                "factors",
            )
        )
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
    spin_list = [m.spin for m in explanation.motors]
    cw, ccw, unknown = spin_list.count(-1), spin_list.count(1), spin_list.count(0)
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
        if hover_feasible
        else (
            "infeasible: no non-negative thrusts balance the implied layout"
            if readback.rank >= 3
            else "unknown (no implied layout)"
        )
    )
    facts.append(("hover", hover))
    own_levels = [r.level for r in own.rotors] if own is not None else []
    levels = pair_levels(pairs, declared=own_levels, servos=servos, thrust=thrust)
    _pair(explanation, pairs, levels, own.source if own is not None else "")
    if declared is not None:
        _compare(explanation, actual, scale, declared)


def _one_place(columns: list[list[int]], i: int, j: int) -> bool:
    """Whether rows ``i`` and ``j`` have one roll and one pitch coefficient, within rounding:
    identical coaxial rotors do; two rotors side by side that read back close to each other
    (a wing's tip and middle props, 256 and 253) do not."""
    return all(abs(columns[axis][i] - columns[axis][j]) <= ENTRY_TOLERANCE for axis in (0, 1))


def _pair(explanation: Explanation, pairs: Sequence[Pair], levels: Levels, by: str = "") -> None:
    """Set the coaxial pairs and their levels, and say them in the ``coaxial`` fact (replaced
    when a declared layout pairs the rotors instead)."""
    explanation.pairs = tuple(pairs)
    explanation.facts = [fact for fact in explanation.facts if fact[0] != "coaxial"]
    for motor in explanation.motors:
        motor.level = levels.level.get(motor.index, "")
        motor.partner = partners(pairs).get(motor.index)
    if not pairs:
        return
    listed = ", ".join(
        "/".join(str(k) for k in sorted(pair, key=lambda k: levels.level[k] != UPPER))
        for pair in pairs
    )
    reason = levels.reason().replace(
        "as declared", f"as {by} declares them" if by else "as declared"
    )
    some = f"{len(pairs)} pair{'s' if len(pairs) > 1 else ''}"
    facts = explanation.facts
    at = next((k + 1 for k, fact in enumerate(facts) if fact[0] == "spins"), len(facts))
    facts.insert(at, ("coaxial", f"{some} (upper/lower) {listed}: {reason}"))


def spin_name(spin: int) -> str:
    return {1: "CCW", -1: "CW"}.get(spin, "?")


def _compare(explanation: Explanation, actual: Any, scale: int, declared: Geometry) -> None:
    from airlint.math import mixmath  # noqa: PLC0415 (the mixing math, only for a table)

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
    pairs = declared.coaxial_pairs()
    levels = pair_levels(
        pairs,
        declared=[r.level for r in declared.rotors],
        servos={m.index: m.servos for m in explanation.motors},
        thrust=declared.thrusts,
    )
    _pair(explanation, pairs, levels, source)  # drawn at the declared positions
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
