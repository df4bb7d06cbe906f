"""`airlint mix GEOMETRY`: print the mixing section for a preset or a TOML rotor layout."""

from __future__ import annotations

import argparse
import json
import sys
from typing import Any

from airlint.errors import UsageError
from airlint.fixers.style import section_xml
from airlint.math.layout import Geometry

_NORMALIZATIONS = ("paparazzi", "wiki", "per-axis")  # = mixmath.NORMALIZATIONS (kept light)
_MODELS = ("4dof", "3dof")
_MAX_SCALE = 55924  # = geometry.MAX_SCALE


def _scale(text: str) -> int:
    try:
        value = int(text)
    except ValueError:
        value = 0
    if not 1 <= value <= _MAX_SCALE:
        raise argparse.ArgumentTypeError(f"scale must be an integer from 1 to {_MAX_SCALE}")
    return value


def _num(value: float) -> str:
    return f"{round(value, 6) + 0.0:g}"


def _asymmetry(geometry: Geometry) -> str:
    """Why the 3dof and 4dof tables differ: ``": reason and reason"`` or ``""``."""
    xs, ys, spins = geometry.xs, geometry.ys, geometry.spins
    tol = 1e-9 * max(abs(v) for v in xs + ys) * len(xs)
    reasons = []
    if abs(sum(xs)) > tol or abs(sum(ys)) > tol:
        reasons.append("the rotor centroid is off the CG")
    if sum(spins) != 0:
        reasons.append(f"the spins are unbalanced ({spins.count(-1)} CW, {spins.count(1)} CCW)")
    if geometry.weighted:
        reasons.append("the rotors' thrust or torque factors differ")
    return f": {' and '.join(reasons)}" if reasons else ""


def _rotor_comment(geometry: Geometry, index: int) -> str:
    """``motor i: NAME (x, y, spin[, level, coaxial with motor j][, factors])``."""
    from airlint.math.geometry import spin_name  # noqa: PLC0415 (the mixing math, only for a table)

    rotor = geometry.rotors[index]
    details = [f"x {_num(rotor.x)}", f"y {_num(rotor.y)}", spin_name(rotor.spin)]
    partner = geometry.partner(index)
    if partner is not None:
        if rotor.level:
            details.append(f"{rotor.level}, coaxial with motor {partner}")
        else:
            details.append(f"coaxial with motor {partner}, level not declared")
    if rotor.thrust != 1.0:
        details.append(f"thrust {_num(rotor.thrust)}")
    if rotor.torque != 1.0:
        details.append(f"torque {_num(rotor.torque)}")
    return f"motor {index}: {rotor.name + ' ' if rotor.name else ''}({', '.join(details)})"


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "mix",
        help="compute a MOTOR_MIXING section from a rotor layout",
        description="Compute the MOTOR_MIXING_ coefficients of a preset (QUAD_X, ..., or 1-6), "
        "a coaxial layout (X8, Y6) or a TOML geometry file ([[rotor]] tables with x, y in "
        "metres and spin CW/CCW; optional level, z, thrust and torque; see "
        "docs/geometry-files.md).",
    )
    parser.add_argument(
        "geometry", metavar="GEOMETRY", help="preset name or number, X8, Y6, or TOML file"
    )
    parser.add_argument(
        "--normalization",
        choices=_NORMALIZATIONS,
        help="coefficient scaling (default: the file's, else paparazzi)",
    )
    parser.add_argument(
        "--scale", type=_scale, metavar="N", help="SCALE (default: the file's, else 256)"
    )
    parser.add_argument(
        "--model",
        choices=_MODELS,
        default="4dof",
        help="4dof decouples thrust from roll/pitch/yaw; 3dof is the seed's (default: 4dof)",
    )
    parser.add_argument(
        "--format", choices=("xml", "json"), default="xml", help="output format (default: xml)"
    )
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:

    from airlint.math import geometry as geo  # noqa: PLC0415 (the mixing math, only for a table)
    from airlint.math import mixmath  # noqa: PLC0415 (the mixing math, only for a table)

    try:
        geometry = geo.load_geometry(args.geometry)
    except geo.GeometryError as error:
        raise UsageError(str(error)) from None
    normalization = args.normalization or geometry.normalization or "paparazzi"
    scale = args.scale or geometry.scale or 256
    other_model = "3dof" if args.model == "4dof" else "4dof"
    try:
        table = mixmath.table_for(geometry, normalization, scale, args.model)
    except mixmath.LayoutError as error:
        hint = f" (try --model {other_model})" if args.model == "4dof" else ""
        raise UsageError(f"{geometry.source}: no {args.model} mixer: {error}{hint}") from None

    try:
        other = mixmath.table_for(geometry, normalization, scale, other_model)
    except mixmath.LayoutError as error:
        print(
            f"airlint: note: used the {args.model} model; the {other_model} model has no "
            f"mixer for this layout: {error}",
            file=sys.stderr,
        )
    else:
        if other.columns != table.columns:
            print(
                f"airlint: note: used the {args.model} model; the {other_model} table differs"
                f"{_asymmetry(geometry)}",
                file=sys.stderr,
            )
    _, km = mixmath.geometry_factors(geometry)
    if not mixmath.hover_feasible(geometry.xs, geometry.ys, geometry.spins, km=km):
        print(
            "airlint: warning: no non-negative thrusts hover this layout "
            "(the CG is outside the rotors' support or the spins cannot balance)",
            file=sys.stderr,
        )

    if args.format == "json":
        keys = ("ROLL_COEF", "PITCH_COEF", "YAW_COEF", "THRUST_COEF")
        out: dict[str, Any] = {"NB_MOTOR": table.nb_motor, "SCALE": table.scale}
        out.update({key: list(col) for key, col in zip(keys, table.columns)})
        print(json.dumps(out))
    else:
        comments = [_rotor_comment(geometry, i) for i in range(len(geometry.rotors))]
        print(section_xml(table.columns, table.scale, comments))
    return 0
