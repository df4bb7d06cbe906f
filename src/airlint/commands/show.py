"""`airlint show`: explain each mixing table: its motors, the layout it implies, and a picture.

Exit status: 0 when every table was shown and none has an error finding; 1 when a table cannot
be evaluated, a shown table has a finding of severity error, the file has no mixing table, or
there is nothing to draw; 2 for usage errors and unreadable files or geometries.
"""

from __future__ import annotations

import argparse
import math
import sys
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from airlint.errors import UsageError

if TYPE_CHECKING:
    from rich.console import Console

    from airlint.findings import Finding
    from airlint.math.layout import Geometry
    from airlint.math.mixmath import Fit, Readback
    from airlint.model.airframe import Airframe
    from airlint.model.mixing import MixingTable
    from airlint.reporters.picture import Diagram

TOLERANCE = 1.0 + 1e-6
"""An entry agrees with a layout within ±1 (= rules.geometry.TOLERANCE)."""
AXES = ("roll", "pitch", "yaw", "thrust")
ARRAYS = ("ROLL_COEF", "PITCH_COEF", "YAW_COEF", "THRUST_COEF")
PRESET_SCALE = 256
GHOST_DISTANCE = 0.05
"""Draw where the table puts a disagreeing rotor when that is this far (in arms) from its place."""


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

    @property
    def drawable(self) -> bool:
        return any(_finite(m.x, m.y) or m.declared is not None for m in self.motors)


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "show",
        help="explain a mixing table and draw the airframe it implies",
        description="Explain each MOTOR_MIXING_ or SUPERVISION_ table: per motor its servo, "
        "coefficients, implied position and spin, and deviation from the best-fitting layout; "
        "optionally draw a top view as SVG or PNG.",
    )
    parser.add_argument(
        "airframe", nargs="?", metavar="AIRFRAME", help="airframe file ('-' for stdin)"
    )
    parser.add_argument(
        "--preset", metavar="NAME", help="show a preset (QUAD_X, ..., or 1-6) instead of a file"
    )
    parser.add_argument(
        "--geometry",
        metavar="FILE|PRESET",
        help="declared rotor layout (default: a sidecar <stem>.geometry.toml)",
    )
    parser.add_argument(
        "--table", type=int, metavar="N", help="only the N-th mixing table of the file (1-based)"
    )
    parser.add_argument("--svg", metavar="FILE", help="write a top view as SVG")
    parser.add_argument("--png", metavar="FILE", help="write a top view as PNG (needs cairosvg)")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from rich.console import Console

    if (args.airframe is None) == (args.preset is None):
        raise UsageError("show needs an AIRFRAME or --preset NAME (not both)")
    if args.png:
        _renderer()  # fail before any output when the renderer is missing
    if args.preset is not None:
        declared = _cli_geometry(args.geometry)
        name, explanations = _preset_name(args.preset), [explain_preset(args.preset, declared)]
    else:
        name, explanations = explain_file(args.airframe, args.geometry, args.table)
    console = Console(highlight=False)
    for explanation in explanations:
        print_explanation(console, name, explanation)
    status = 0 if explanations and all(_ok(e) for e in explanations) else 1
    if args.svg or args.png:
        chosen = next((e for e in explanations if e.drawable), None)
        if chosen is None:
            print(
                "airlint: error: nothing to draw: no table gives rotor positions", file=sys.stderr
            )
            return 1
        text = svg_for(name, chosen)
        if args.svg:
            _write(args.svg, text.encode("utf-8"))
        if args.png:
            _write(args.png, render_png(text))
    return status


def _ok(explanation: Explanation) -> bool:
    from airlint.findings import Severity

    errors = [f for f in explanation.findings if f.severity >= Severity.ERROR]
    return not explanation.problem and not errors


def _write(path: str, data: bytes) -> None:
    try:
        with open(path, "wb") as handle:
            handle.write(data)
    except OSError as error:
        raise UsageError(f"{path}: cannot write: {error.strerror or error}") from None


def _renderer() -> Any:
    import importlib

    try:
        return importlib.import_module("cairosvg")
    except (ImportError, OSError) as error:  # OSError: the cairo library itself is missing
        raise UsageError(
            f"--png needs cairosvg and libcairo (pip install 'airlint[render]'): {error}"
        ) from None


def render_png(svg_text: str, scale: float = 2.0) -> bytes:
    """Render SVG to PNG with cairosvg (the ``render`` extra), ``scale`` pixels per unit."""
    png: bytes = _renderer().svg2png(bytestring=svg_text.encode("utf-8"), scale=scale)
    return png


# Analysis ------------------------------------------------------------------------------------


def _cli_geometry(spec: str | None) -> Geometry | None:
    if spec is None:
        return None
    from airlint.math.geometry import GeometryError, load_geometry

    try:
        return load_geometry(spec)
    except GeometryError as error:
        raise UsageError(str(error)) from None


def _preset_name(spec: str) -> str:
    from airlint.math.geometry import find_preset

    preset = find_preset(spec)
    if preset is None:
        from airlint.math.geometry import PRESETS

        raise UsageError(f"unknown preset {spec!r} (one of {', '.join(PRESETS)} or 1-6)")
    return preset.name


def explain_preset(spec: str, declared: Geometry | None = None) -> Explanation:
    """A preset's own table, compared with ``declared`` if given."""
    from airlint.math import mixmath
    from airlint.math.geometry import PRESETS

    preset = PRESETS[_preset_name(spec)]
    table = mixmath.table_for(preset.geometry, "paparazzi", PRESET_SCALE)
    servos = {i: [macro] for i, macro in enumerate(preset.motor_macros)}
    explanation = Explanation(f"preset {preset.name} (TYPE {preset.number})")
    _analyse(explanation, [list(c) for c in table.columns], PRESET_SCALE, declared, servos)
    return explanation


def explain_file(
    path: str, geometry_spec: str | None, only: int | None = None
) -> tuple[str, list[Explanation]]:
    """The airframe's name and an explanation of each of its mixing tables (or the ``only``-th)."""
    from airlint.model.mixing import mixing_tables
    from airlint.rules.base import LintOptions
    from airlint.rules.engine import lint_bytes
    from airlint.run.runner import Target, read_target, sidecar_for

    try:
        shown, data = read_target(Target(path, True), None)
    except OSError as error:
        raise UsageError(f"{path}: {error.strerror or error}") from None
    spec = geometry_spec or sidecar_for(path)
    geometry = _cli_geometry(spec)
    report = lint_bytes(data, shown, LintOptions(geometry=geometry))
    airframe = report.airframe
    assert airframe is not None
    name = (airframe.root.get("name") if airframe.root is not None else None) or Path(shown).name
    tables = mixing_tables(airframe) if airframe.is_airframe else []
    if only is not None:
        if not 1 <= only <= len(tables):
            raise UsageError(f"--table {only}: {shown} has {len(tables)} mixing table(s)")
        tables = [tables[only - 1]]
    if not tables:
        why = "not an airframe"
        if airframe.is_airframe:
            why = "no MOTOR_MIXING_ or SUPERVISION_ section"
        return name, [Explanation("", problem=why)]
    return name, [explain_table(t, airframe, geometry, report.findings) for t in tables]


def explain_table(
    table: MixingTable,
    airframe: Airframe,
    geometry: Geometry | None,
    findings: Sequence[Finding] = (),
) -> Explanation:
    """Explain one table; ``findings`` of the whole file are narrowed to its section and laws."""
    from airlint.math import mixmath
    from airlint.math.geometry import PRESETS

    section = table.section
    explanation = Explanation(f"section {section.name or '?'} (prefix {section.prefix})")
    preset = PRESETS[table.preset_name] if table.preset_name else None
    servos, spans = _servo_map(airframe, table.legacy, preset.motor_macros if preset else ())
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


def _servo_map(
    airframe: Airframe, legacy: bool, macros: Sequence[str]
) -> tuple[dict[int, list[str]], list[tuple[int, int]]]:
    """Servo names by motor index, through the ``<set>`` laws, and the spans of those laws."""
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


def _finite(*values: float) -> bool:
    return all(math.isfinite(v) for v in values)


def _unit(points: Sequence[tuple[float, float]]) -> list[tuple[float, float]]:
    """Positions scaled so that the longest arm is 1."""
    reach = max((math.hypot(x, y) for x, y in points if _finite(x, y)), default=0.0)
    return [(x / reach, y / reach) if reach > 0 else (math.nan, math.nan) for x, y in points]


def _repair(columns: list[list[int]], scale: int) -> tuple[int, int, int, Readback] | None:
    """One entry whose change balances its column and makes the table fit a layout exactly:
    ``(column, index, value, readback)``, or None."""
    from airlint.rules.geometry import single_entry_repairs

    count = len(columns[0])
    for axis in range(3):
        total = sum(columns[axis])
        if abs(total) <= count / 2:
            continue
        for index, value, _, readback in single_entry_repairs(columns, scale, axis, total):
            if readback.fits[0].max_error <= TOLERANCE:
                return axis, index, value, readback
    return None


def _four(columns: list[list[int]]) -> tuple[list[int], list[int], list[int], list[int]]:
    return columns[0], columns[1], columns[2], columns[3]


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
    import numpy as np

    from airlint.math import mixmath

    count = len(columns[0])
    explanation.scale = scale
    explanation.motors = [
        Motor(i, servos.get(i, []), (columns[0][i], columns[1][i], columns[2][i], columns[3][i]))
        for i in range(count)
    ]
    facts = explanation.facts
    try:
        readback = mixmath.read_back(*_four(columns), scale)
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
    elif readback.fits and readback.fits[0].max_error > TOLERANCE:
        repair = _repair(columns, scale)
        if repair is not None:
            axis, index, value, readback = repair
            facts.append(
                (
                    "note",
                    f"{ARRAYS[axis]}[{index}] = {columns[axis][index]} looks like "
                    f"a typo for {value}: no layout fits the table as written, "
                    "one fits it exactly with that change; implied positions, "
                    "spins and deviations are those of that layout",
                )
            )
    actual = np.array(columns, dtype=np.float64).T
    positions = _unit([(float(x), float(y)) for x, y in readback.positions])
    for motor, (x, y), spin in zip(explanation.motors, positions, readback.spins):
        motor.x, motor.y, motor.spin = x, y, int(spin)
    if readback.fits:
        best = readback.fits[0]
        for motor, row in zip(explanation.motors, actual - best.expected):
            motor.deviation = tuple(float(e) for e in row)
        explanation.fit = f"{best.normalization} normalization, {best.model} model"
        verdict = "" if best.max_error <= TOLERANCE else "; no layout of identical rotors fits"
        facts.append(("best fit", _fit_text(readback.fits) + verdict))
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


def _compare(explanation: Explanation, actual: Any, scale: int, declared: Geometry) -> None:
    from airlint.math import mixmath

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
    fits = mixmath.fits_for(table, declared.xs, declared.ys, declared.spins)
    points = _unit(list(zip(declared.xs, declared.ys)))
    for i, (motor, rotor, (x, y)) in enumerate(zip(explanation.motors, declared.rotors, points)):
        motor.declared = (x, y, rotor.spin)
        reasons = []
        if motor.spin and motor.spin != rotor.spin:
            reasons.append(f"spin {_spin(motor.spin)} (declared {_spin(rotor.spin)})")
        if fits:
            reasons += [
                f"{AXES[a]} {e:+.0f}" for a, e in enumerate(fits[0].errors[i]) if abs(e) > TOLERANCE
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
        "" if mixmath.hover_feasible(declared.xs, declared.ys, declared.spins) else "; cannot hover"
    )
    explanation.facts.append(("declared", f"{source}: {fit}{verdict}{hover}"))


# Output --------------------------------------------------------------------------------------


def _spin(spin: int) -> str:
    return {1: "CCW", -1: "CW"}.get(spin, "?")


def _position(x: float, y: float, spin: int) -> str:
    """``angle arm spin``, aligned: degrees clockwise from the nose, arm relative to the longest."""
    if not _finite(x, y):
        return f"   ?    ? {_spin(spin)}"
    angle = round(math.degrees(math.atan2(y, x))) % 360
    return f"{angle:>3}° {math.hypot(x, y):.2f} {_spin(spin)}"


def _deviation(deviation: tuple[float, ...] | None) -> str:
    if deviation is None:
        return "?"
    wrong = [f"{AXES[a]} {e:+.0f}" for a, e in enumerate(deviation) if abs(e) > TOLERANCE]
    return ", ".join(wrong) if wrong else f"{max(abs(e) for e in deviation):.2f}"


def print_explanation(console: Console, name: str, explanation: Explanation) -> None:
    """Print one table's rows, facts and findings."""
    from rich import box
    from rich.table import Table
    from rich.text import Text

    heading = f"{name}: {explanation.title}" if explanation.title else name
    console.print(Text(heading, style="bold"))
    if explanation.problem:
        console.print(Text(f"  cannot evaluate: {explanation.problem}"))
    if explanation.motors:
        declared = any(m.declared is not None for m in explanation.motors)
        table = Table(
            box=box.SIMPLE_HEAD, pad_edge=False, collapse_padding=True, caption_justify="left"
        )
        headers = ["#", "servo", "roll", "pitch", "yaw", "thrust", "implied", "deviation"]
        if declared:
            headers.append("declared")
        for header in headers:
            position = header in ("implied", "declared")
            table.add_column(
                header,
                justify="left" if position or header[0] in "sd" else "right",
                no_wrap=position,
            )
        for m in explanation.motors:
            row = [
                str(m.index),
                ", ".join(m.servos) or "-",
                *(str(v) for v in m.coefs),
                _position(m.x, m.y, m.spin),
                _deviation(m.deviation),
            ]
            if declared:
                dx, dy, dspin = m.declared or (math.nan, math.nan, 0)
                row.append(_position(dx, dy, dspin) + (" ✗" if m.mismatch else ""))
            table.add_row(*(Text(cell) for cell in row), style="red" if m.mismatch else None)
        columns = "implied, declared" if declared else "implied"
        table.caption = (
            f"{columns}: angle clockwise from the nose, arm relative to the longest, "
            "spin seen from above; deviation: table minus the best-fitting layout's "
            "exact table (within ±1 is rounding)"
        )
        console.print(table)
        console.print()
    if explanation.facts:
        grid = Table.grid(padding=(0, 2))
        grid.add_column(style="bold")
        grid.add_column()
        for label, text in explanation.facts:
            grid.add_row(Text(f"  {label}"), Text(text))
        console.print(grid)
    if explanation.findings:
        console.print(Text("  findings", style="bold"))
        grid = Table.grid(padding=(0, 1))
        grid.add_column(justify="right")
        grid.add_column()
        for f in explanation.findings:
            grid.add_row(
                Text(f"    {f.line}:{f.column}"), Text(f"{f.code} [{f.severity.label}] {f.message}")
            )
        console.print(grid)
    console.print()


def diagram(name: str, explanation: Explanation) -> Diagram:
    """The picture of one table: at the declared positions when there are some, else implied."""
    from airlint.reporters import picture

    compared = any(m.declared is not None for m in explanation.motors)
    rotors = []
    for m in explanation.motors:
        x, y, ghost = m.x, m.y, None
        if m.declared is not None:
            x, y = m.declared[0], m.declared[1]
            moved = _finite(m.x, m.y) and math.hypot(m.x - x, m.y - y) > GHOST_DISTANCE
            ghost = (m.x, m.y) if m.mismatch and moved else None
        rotors.append(
            picture.Rotor(
                m.index,
                x,
                y,
                m.coefs[0],
                m.coefs[1],
                m.spin,
                ", ".join(m.servos),
                m.mismatch,
                ghost,
            )
        )
    parts = [p for p in (explanation.title, explanation.origin, explanation.fit) if p]
    parts.append(f"SCALE {explanation.scale}")
    placement = "Positions and spins: implied by the table."
    if compared:
        placement = (
            f"Positions: declared ({explanation.declared_source}); spins and colours: the table."
        )
    notes = tuple(f"{label}: {text}" for label, text in explanation.facts if label == "note")
    return picture.Diagram(name, " · ".join(parts), tuple(rotors), placement, notes, compared)


def svg_for(name: str, explanation: Explanation) -> str:
    from airlint.reporters import picture

    return picture.svg(diagram(name, explanation))
