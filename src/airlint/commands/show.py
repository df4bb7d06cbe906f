"""`airlint show`: explain each mixing table: its motors, the layout it implies, and a picture.

Exit status: 0 when every table was shown and none has an error finding; 1 when a table cannot
be evaluated, a shown table has a finding of severity error, the file has no mixing table, or
there is nothing to draw; 2 for usage errors and unreadable files or geometries.
"""

from __future__ import annotations

import argparse
import importlib
import math
import os
import re
import sys
from typing import Any

from rich.console import Console

from airlint.analysis.explain import Explanation, finite, spin_name
from airlint.errors import UsageError
from airlint.findings import Severity
from airlint.math.conventions import AXES, ENTRY_TOLERANCE
from airlint.reporters import picture
from airlint.run.explaining import explain_file, explain_preset, geometry_of, preset_name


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
        "--preset",
        metavar="NAME",
        help="show a preset (QUAD_X, ..., or 1-6) or a coaxial layout (X8, Y6) instead of a file",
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
    if (args.airframe is None) == (args.preset is None):
        raise UsageError("show needs an AIRFRAME or --preset NAME (not both)")
    if args.png and not args.svg:
        _renderer()  # fail before any output when the renderer is missing
    if args.preset is not None:
        declared = geometry_of(args.geometry)
        name, explanations = preset_name(args.preset), [explain_preset(args.preset, declared)]
    else:
        name, explanations = explain_file(args.airframe, args.geometry, args.table)
    status = 0 if explanations and all(_ok(e) for e in explanations) else 1
    drawn = True
    if args.svg or args.png:  # the picture first: a reader that stops early still gets it
        chosen = next((e for e in explanations if e.drawable), None)
        if chosen is None:
            drawn = False
        else:
            text = svg_for(name, chosen)
            if args.svg:  # first: without cairosvg, --svg still writes what it can
                _write(args.svg, text.encode("utf-8"))
            if args.png:
                _write(args.png, render_png(text))
    try:
        sys.stdout.write(render_text(name, explanations))
        sys.stdout.flush()
    except BrokenPipeError:  # `| head`: the reader has what it wanted; the picture is written
        quiet_stdout()
        return status
    if not drawn:
        print("airlint: error: nothing to draw: no table gives rotor positions", file=sys.stderr)
        return 1
    return status


def quiet_stdout() -> None:
    """Point standard output at the null device, so that the interpreter's final flush to a
    closed pipe does not print a traceback."""
    devnull = os.open(os.devnull, os.O_WRONLY)
    os.dup2(devnull, sys.stdout.fileno())
    os.close(devnull)


def render_text(name: str, explanations: list[Explanation]) -> str:
    """The explanations as ``show`` prints them: wrapped at the terminal's width (``COLUMNS``,
    else 80), coloured only on a terminal, with no trailing spaces and no trailing blank line."""
    from rich.console import Console  # noqa: PLC0415 (rich: slow to import)

    color = sys.stdout.isatty() and "NO_COLOR" not in os.environ
    console = Console(highlight=False, force_terminal=color, no_color=not color)
    with console.capture() as capture:
        for number, explanation in enumerate(explanations):
            if number:
                console.print()  # a blank line between tables, none after the last
            print_explanation(console, name, explanation)
    text = re.sub(r"[ \t]+((?:\x1b\[[0-9;]*m)*)$", r"\1", capture.get(), flags=re.MULTILINE)
    return re.sub(r"\n\n+\Z", "\n", text)  # no blank line at the end


def _ok(explanation: Explanation) -> bool:

    errors = [f for f in explanation.findings if f.severity >= Severity.ERROR]
    return not explanation.problem and not errors


def _write(path: str, data: bytes) -> None:
    try:
        with open(path, "wb") as handle:
            handle.write(data)
    except OSError as error:
        raise UsageError(f"{path}: cannot write: {error.strerror or error}") from None


def _renderer() -> Any:

    try:
        return importlib.import_module("cairosvg")
    except (ImportError, OSError) as error:  # OSError: the cairo library itself is missing
        raise UsageError(
            f"--png needs cairosvg and libcairo (pip install cairosvg, or pip install '.[render]' in a checkout of airlint): {error}"
        ) from None


def render_png(svg_text: str, scale: float = 2.0) -> bytes:
    """Render SVG to PNG with cairosvg (the ``render`` extra), ``scale`` pixels per unit."""
    png: bytes = _renderer().svg2png(bytestring=svg_text.encode("utf-8"), scale=scale)
    return png


# Arguments -----------------------------------------------------------------------------------


# Output --------------------------------------------------------------------------------------


def _position(x: float, y: float, spin: int) -> str:
    """``angle arm spin``, aligned: degrees clockwise from the nose, arm relative to the longest."""
    if not finite(x, y):
        return f"   ?    ? {spin_name(spin)}"
    angle = round(math.degrees(math.atan2(y, x))) % 360
    return f"{angle:>3}° {math.hypot(x, y):.2f} {spin_name(spin)}"


def _deviation(deviation: tuple[float, ...] | None) -> str:
    if deviation is None:
        return "?"
    wrong = [f"{AXES[a]} {e:+.0f}" for a, e in enumerate(deviation) if abs(e) > ENTRY_TOLERANCE]
    return ", ".join(wrong) if wrong else f"{max(abs(e) for e in deviation):.2f}"


def print_explanation(console: Console, name: str, explanation: Explanation) -> None:
    """Print one table's rows, facts and findings."""
    from rich import box  # noqa: PLC0415 (rich: slow to import)
    from rich.table import Table  # noqa: PLC0415 (rich: slow to import)
    from rich.text import Text  # noqa: PLC0415 (rich: slow to import)

    heading = f"{name}: {explanation.title}" if explanation.title else name
    console.print(Text(heading, style="bold"))
    if explanation.problem:
        console.print(Text(f"  cannot evaluate: {explanation.problem}"))
    if explanation.motors:
        declared = any(m.declared is not None for m in explanation.motors)
        levels, factors = bool(explanation.pairs), explanation.factors
        table = Table(
            box=box.SIMPLE_HEAD, pad_edge=False, collapse_padding=True, caption_justify="left"
        )
        headers = ["#", explanation.servo_heading, *(["level"] if levels else [])]
        headers += ["roll", "pitch", "yaw", "thrust", "implied"]
        headers += [*(["factor"] if factors else []), "deviation"]
        if declared:
            headers.append("declared")
        for header in headers:
            position = header in ("implied", "declared")
            left = position or header in (explanation.servo_heading, "level", "deviation")
            table.add_column(header, justify="left" if left else "right", no_wrap=position)
        for m in explanation.motors:
            row = [str(m.index), ", ".join(m.servos) or "-", *([m.level or "-"] if levels else [])]
            row += [*(str(v) for v in m.coefs), _position(m.x, m.y, m.spin)]
            if factors:
                row.append("?" if m.thrust is None else f"{m.thrust:.2f}")
            row.append(_deviation(m.deviation))
            if declared:
                dx, dy, dspin = m.declared or (math.nan, math.nan, 0)
                row.append(_position(dx, dy, dspin) + (" ✗" if m.mismatch else ""))
            table.add_row(*(Text(cell) for cell in row), style="red" if m.mismatch else None)
        columns = "implied, declared" if declared else "implied"
        console.print(table)
        legend = (
            f"{columns}: angle clockwise from the nose, arm relative to the longest, "
            "spin seen from above; deviation: table minus the best-fitting layout's "
            "exact table (within ±1 is rounding)"
        )
        if explanation.servo_heading == "macro":
            legend += "; macro: the preset's motor macro (MOTOR_<POS>) for the motor's index"
        if explanation.servo_heading == "rotor":
            legend += "; rotor: the layout's name for the rotor"
        if levels:
            legend += "; level: the upper or lower rotor of a coaxial pair (see coaxial below)"
        if factors:
            legend += "; factor: the rotor's implied thrust relative to the strongest rotor's"
        console.print(Text(legend))  # at the console's width, as the notes below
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


def svg_for(name: str, explanation: Explanation) -> str:

    return picture.svg(picture.diagram_of(name, explanation))
