"""Rotor layouts: the six Paparazzi presets and TOML geometry files, validated.

A geometry file::

    normalization = "paparazzi"   # optional: paparazzi | wiki | per-axis
    scale = 256                   # optional
    [[rotor]]
    x = 0.35          # metres forward of the CG
    y = -0.33         # metres right of the CG
    spin = "CW"       # as seen from above: CW or CCW
    name = "FRONT_LEFT"   # optional
"""

from __future__ import annotations

import math
import re
import sys
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, NoReturn

from airlint.math import mixmath
from airlint.math.layout import CCW, CW, Geometry, Rotor, Spin

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover
    import tomli as tomllib  # type: ignore[import-not-found, unused-ignore]

MAX_SCALE = 55924
"""Largest SCALE that keeps ``motor_mixing_run``'s int32 sums from overflowing."""
MAX_COORDINATE = 1000.0
_NAME_RE = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_TOP_KEYS = ("normalization", "scale", "rotor")
_ROTOR_KEYS = ("x", "y", "spin", "name")


class GeometryError(ValueError):
    """A bad geometry; ``str(e)`` is one line naming the source, the rotor and the problem."""


@dataclass(frozen=True)
class Preset:
    name: str
    number: int
    motor_macros: tuple[str, ...]
    geometry: Geometry


def spin_name(spin: Spin) -> str:
    return "CCW" if spin > 0 else "CW"


def _preset(name: str, number: int, offset_deg: float, positions: str) -> Preset:
    """Rotors clockwise from above at ``offset + i*360/n`` degrees, first CW, alternating."""
    macros = tuple(f"MOTOR_{p}" for p in positions.split())
    n = len(macros)
    rotors = []
    for i, macro in enumerate(macros):
        angle = math.radians(offset_deg + i * 360.0 / n)
        rotors.append(
            Rotor(
                math.cos(angle), math.sin(angle), CW if i % 2 == 0 else CCW, macro[len("MOTOR_") :]
            )
        )
    return Preset(name, number, macros, Geometry(tuple(rotors), source=name))


PRESETS: dict[str, Preset] = {
    p.name: p
    for p in (
        _preset("QUAD_PLUS", 1, 0.0, "FRONT RIGHT BACK LEFT"),
        _preset("QUAD_X", 2, -45.0, "FRONT_LEFT FRONT_RIGHT BACK_RIGHT BACK_LEFT"),
        _preset("HEXA_X", 3, -30.0, "FRONT_LEFT FRONT_RIGHT RIGHT BACK_RIGHT BACK_LEFT LEFT"),
        _preset("HEXA_PLUS", 4, 0.0, "FRONT FRONT_RIGHT BACK_RIGHT BACK BACK_LEFT FRONT_LEFT"),
        _preset(
            "OCTO_X",
            5,
            -22.5,
            "FRONT_LEFT1 FRONT_RIGHT1 FRONT_RIGHT2 BACK_RIGHT1 "
            "BACK_RIGHT2 BACK_LEFT1 BACK_LEFT2 FRONT_LEFT2",
        ),
        _preset(
            "OCTO_PLUS", 6, 0.0, "FRONT FRONT_RIGHT RIGHT BACK_RIGHT BACK BACK_LEFT LEFT FRONT_LEFT"
        ),
    )
}
PRESET_NUMBERS: dict[int, str] = {p.number: p.name for p in PRESETS.values()}


def find_preset(spec: str) -> Preset | None:
    """The preset named ``spec`` (case-insensitive) or numbered ``spec`` (1–6), else None."""
    text = spec.strip()
    if text.isascii() and text.isdigit():
        name = PRESET_NUMBERS.get(int(text))
        return PRESETS[name] if name else None
    return PRESETS.get(text.upper())


def load_geometry(spec: str) -> Geometry:
    """A preset (name or number) or a TOML geometry file."""
    preset = find_preset(spec)
    if preset is not None:
        return preset.geometry
    try:
        with open(spec, "rb") as handle:
            data = handle.read()
    except FileNotFoundError:
        names = ", ".join(PRESETS)
        raise GeometryError(f"{spec}: no such file or preset (presets: {names})") from None
    except OSError as error:
        raise GeometryError(f"{spec}: cannot read: {error.strerror or error}") from None
    return parse_geometry_toml(data, spec)


def _number(value: Any, what: str, fail: Callable[[str], NoReturn]) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        fail(f"{what} must be a number, not {type(value).__name__} {value!r}")
    number = float(value)
    if not math.isfinite(number):
        fail(f"{what} is {number!r}; it must be finite")
    if abs(number) > MAX_COORDINATE:
        fail(f"{what} = {number:g} is implausible (more than {MAX_COORDINATE:g} m from the CG)")
    return number


def _rotor(entry: Any, index: int, source: str) -> Rotor:
    def fail(problem: str) -> NoReturn:
        raise GeometryError(f"{source}: rotor {index}: {problem}")

    if not isinstance(entry, dict):
        fail("must be a table ([[rotor]])")
    for key in entry:
        if key not in _ROTOR_KEYS:
            fail(f"unknown key {key!r} (expected {', '.join(_ROTOR_KEYS)})")
    for key in ("x", "y", "spin"):
        if key not in entry:
            fail(f"missing field {key!r}")
    x = _number(entry["x"], "x", fail)
    y = _number(entry["y"], "y", fail)
    spin_text = entry["spin"]
    if not isinstance(spin_text, str) or spin_text.strip().upper() not in ("CW", "CCW"):
        fail(f"bad spin {spin_text!r} (CW or CCW, as seen from above)")
    spin = CW if spin_text.strip().upper() == "CW" else CCW
    name = entry.get("name")
    if name is not None and (not isinstance(name, str) or not _NAME_RE.match(name)):
        fail(f"bad name {name!r} (letters, digits and _, not starting with a digit)")
    return Rotor(x, y, spin, name)


def parse_geometry_toml(data: bytes, source: str) -> Geometry:
    """Parse and validate a TOML geometry file; raise :class:`GeometryError` on any problem."""

    def fail(problem: str) -> NoReturn:
        raise GeometryError(f"{source}: {problem}")

    try:
        doc = tomllib.loads(data.decode("utf-8"))
    except UnicodeDecodeError as error:
        raise GeometryError(f"{source}: unreadable TOML: not UTF-8 ({error.reason})") from None
    except tomllib.TOMLDecodeError as error:
        raise GeometryError(f"{source}: unreadable TOML: {error}") from None
    for key in doc:
        if key not in _TOP_KEYS:
            fail(f"unknown key {key!r} (expected {', '.join(_TOP_KEYS)})")
    normalization = doc.get("normalization")
    if normalization is not None and normalization not in mixmath.NORMALIZATIONS:
        fail(f"bad normalization {normalization!r} ({', '.join(mixmath.NORMALIZATIONS)})")
    scale = doc.get("scale")
    if scale is not None and (
        isinstance(scale, bool) or not isinstance(scale, int) or not 1 <= scale <= MAX_SCALE
    ):
        fail(f"bad scale {scale!r} (an integer from 1 to {MAX_SCALE})")
    entries = doc.get("rotor")
    if not isinstance(entries, list):
        fail("no [[rotor]] tables" if entries is None else "'rotor' must be [[rotor]] tables")
    rotors = tuple(_rotor(entry, i, source) for i, entry in enumerate(entries or [], 1))
    geometry = Geometry(rotors, normalization, scale, source)
    validate(geometry)
    return geometry


def validate(geometry: Geometry) -> None:
    """Reject duplicate names and positions and layouts without a 3dof mixer."""
    source = geometry.source
    rotors = geometry.rotors
    reach = max((math.hypot(r.x, r.y) for r in rotors), default=0.0)
    seen_names: dict[str, int] = {}
    seen: list[Rotor] = []
    for i, rotor in enumerate(rotors, 1):
        if rotor.name is not None:
            if rotor.name in seen_names:
                raise GeometryError(
                    f"{source}: rotor {i}: duplicate name {rotor.name!r} "
                    f"(also rotor {seen_names[rotor.name]})"
                )
            seen_names[rotor.name] = i
        for j, other in enumerate(seen, 1):
            if math.hypot(rotor.x - other.x, rotor.y - other.y) <= 1e-9 * reach:
                raise GeometryError(
                    f"{source}: rotor {i}: same position as rotor {j} "
                    "(coaxial rotors are not supported)"
                )
        seen.append(rotor)
    try:
        mixmath.check_layout(geometry.xs, geometry.ys, geometry.spins, "3dof")
    except mixmath.LayoutError as error:
        raise GeometryError(f"{source}: {error}") from None
