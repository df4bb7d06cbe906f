"""Rotor layouts: the six Paparazzi presets, the coaxial layouts X8 and Y6, and TOML geometry
files, validated.

A geometry file (docs/geometry-files.md)::

    normalization = "paparazzi"   # optional: paparazzi | wiki | per-axis
    scale = 256                   # optional
    [[rotor]]
    x = 0.35          # metres forward of the CG
    y = -0.33         # metres right of the CG
    spin = "CW"       # as seen from above: CW or CCW
    name = "FRONT_LEFT"   # optional
    level = "upper"   # optional, coaxial rotors only: upper | lower
    z = -0.05         # optional, metres below the CG (down positive); orders a coaxial pair
    thrust = 1.0      # optional thrust factor (PX4 CA_ROTORn_CT relative to nominal)
    torque = 1.0      # optional torque-per-thrust factor (PX4 |CA_ROTORn_KM| relative)

Two rotors may share one position when they spin opposite ways (a coaxial pair); the same
position with the same spin is a duplicate.
"""

from __future__ import annotations

import math
import re
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Any, NoReturn

from airlint import toml
from airlint.math.conventions import NORMALIZATIONS
from airlint.math.layout import CCW, CW, LEVELS, LOWER, UPPER, Geometry, Rotor, Spin, same_position
from airlint.source.regular_files import read_regular

MAX_SCALE = 55924
"""Largest SCALE that keeps ``motor_mixing_run``'s int32 sums from overflowing."""
MAX_COORDINATE = 1000.0
_NAME_RE = re.compile(r"[A-Za-z_][A-Za-z0-9_]*\Z")
_TOP_KEYS = ("normalization", "scale", "rotor")
_ROTOR_KEYS = ("x", "y", "spin", "name", "level", "z", "thrust", "torque")
MIN_FACTOR = 0.1
MAX_FACTOR = 10.0
"""Accepted range of a rotor's thrust and torque factors (relative to a nominal rotor)."""


class GeometryError(ValueError):
    """A bad geometry; ``str(e)`` is one line naming the source, the rotor and the problem."""


@dataclass(frozen=True)
class Preset:
    """A motor_mixing preset: its TYPE name and number, its motors' macros and its layout."""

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


def _coaxial(name: str, offset_deg: float, arms: str, upper_spins: tuple[Spin, ...]) -> Geometry:
    """Coaxial pairs on the unit circle, arms clockwise from above at ``offset + i*360/n``
    degrees: first the upper rotors (``upper_spins``), then the lower ones in the same arm order
    with the opposite spins. Names are ``<ARM>_UPPER`` and ``<ARM>_LOWER``."""
    names = arms.split()
    rotors = []
    for level, sign in ((UPPER, 1), (LOWER, -1)):
        for i, arm in enumerate(names):
            angle = math.radians(offset_deg + i * 360.0 / len(names))
            rotors.append(
                Rotor(
                    math.cos(angle),
                    math.sin(angle),
                    sign * upper_spins[i],
                    f"{arm}_{level.upper()}",
                    level,
                )
            )
    return Geometry(tuple(rotors), source=name)


COAXIAL_LAYOUTS: dict[str, Geometry] = {
    # X8: QUAD_X's arms; the upper rotors spin as QUAD_X's, the lower ones the other way
    "X8": _coaxial("X8", -45.0, "FRONT_LEFT FRONT_RIGHT BACK_RIGHT BACK_LEFT", (CW, CCW, CW, CCW)),
    # Y6: two front arms and one back arm; all upper rotors CW, all lower CCW
    "Y6": _coaxial("Y6", -60.0, "FRONT_LEFT FRONT_RIGHT BACK", (CW, CW, CW)),
}
"""Layouts that ``mix``, ``--geometry`` and ``show`` accept by name. Unlike :data:`PRESETS`
they are not ``MOTOR_MIXING_TYPE`` values: Paparazzi has no coaxial preset. Their TOML is in
docs/presets/."""


def find_preset(spec: str) -> Preset | None:
    """The preset named ``spec`` (case-insensitive) or numbered ``spec`` (1–6), else None."""
    text = spec.strip()
    if text.isascii() and text.isdigit():
        name = PRESET_NUMBERS.get(int(text))
        return PRESETS[name] if name else None
    return PRESETS.get(text.upper())


def find_layout(spec: str) -> Geometry | None:
    """A preset's geometry or a named coaxial layout (case-insensitive), else None."""
    preset = find_preset(spec)
    if preset is not None:
        return preset.geometry
    return COAXIAL_LAYOUTS.get(spec.strip().upper())


MAX_GEOMETRY_BYTES = 1 << 20
"""The most a geometry file may hold (a 1000-rotor layout is some 60 kB)."""


def load_geometry(spec: str, inside: str | None = None) -> Geometry:
    """A preset (name or number), a coaxial layout (X8, Y6) or a TOML geometry file: a regular
    file of at most :data:`MAX_GEOMETRY_BYTES`, whose real path lies in the real folder
    ``inside`` when that is given."""
    layout = find_layout(spec)
    if layout is not None:
        return layout
    if not spec:
        raise GeometryError("an empty geometry: name a preset or a geometry file")
    try:
        data = read_regular(spec, MAX_GEOMETRY_BYTES, inside)
    except FileNotFoundError:
        names = ", ".join([*PRESETS, *COAXIAL_LAYOUTS])
        raise GeometryError(f"{spec}: no such file or preset (presets: {names})") from None
    except OSError as error:
        raise GeometryError(f"{spec}: cannot read: {error.strerror or error}") from None
    return parse_geometry_toml(data, spec)


SHOWN_LENGTH = 40
"""How much of a rejected value a message quotes."""


def _shown(value: Any) -> str:
    """``repr(value)``, cut to :data:`SHOWN_LENGTH` characters with the full length said: a
    value of thousands of digits stays a one-line message."""
    if isinstance(value, int) and value.bit_length() > 4 * SHOWN_LENGTH:
        digits = int(value.bit_length() * math.log10(2)) + 1
        return f"<{'a negative' if value < 0 else 'an'} integer of about {digits} digits>"
    text = repr(value)
    if len(text) <= SHOWN_LENGTH:
        return text
    return f"{text[:SHOWN_LENGTH]}... ({len(text)} characters)"


def _finite(value: Any, what: str, fail: Callable[[str], NoReturn]) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        fail(f"{what} must be a number, not {type(value).__name__} {_shown(value)}")
    try:
        number = float(value)
    except OverflowError:  # an integer beyond any float
        fail(f"{what} = {_shown(value)} is too large")
    if not math.isfinite(number):
        fail(f"{what} is {number!r}; it must be finite")
    return number


def _number(value: Any, what: str, fail: Callable[[str], NoReturn]) -> float:
    number = _finite(value, what, fail)
    if abs(number) > MAX_COORDINATE:
        fail(f"{what} = {number:g} is implausible (more than {MAX_COORDINATE:g} m from the CG)")
    return number


def _factor(value: Any, what: str, fail: Callable[[str], NoReturn]) -> float:
    number = _finite(value, what, fail)
    if not MIN_FACTOR <= number <= MAX_FACTOR:
        fail(
            f"{what} = {number:g} is out of range (a factor from {MIN_FACTOR:g} to "
            f"{MAX_FACTOR:g} relative to a nominal rotor; remove a rotor that gives no thrust)"
        )
    return number


def _rotor(entry: Any, index: int, source: str) -> Rotor:
    def fail(problem: str) -> NoReturn:
        raise GeometryError(f"{source}: rotor {index}: {problem}")

    if not isinstance(entry, dict):
        fail("must be a table ([[rotor]])")
    for key in entry:
        if key not in _ROTOR_KEYS:
            fail(f"unknown key {_shown(key)} (expected {', '.join(_ROTOR_KEYS)})")
    for key in ("x", "y", "spin"):
        if key not in entry:
            fail(f"missing field {_shown(key)}")
    x = _number(entry["x"], "x", fail)
    y = _number(entry["y"], "y", fail)
    spin_text = entry["spin"]
    if not isinstance(spin_text, str) or spin_text.strip().upper() not in ("CW", "CCW"):
        fail(f"bad spin {_shown(spin_text)} (CW or CCW, as seen from above)")
    spin = CW if spin_text.strip().upper() == "CW" else CCW
    name = entry.get("name")
    if name is not None and (not isinstance(name, str) or not _NAME_RE.match(name)):
        fail(f"bad name {_shown(name)} (letters, digits and _, not starting with a digit)")
    level = entry.get("level")
    if level is not None:
        if not isinstance(level, str) or level.strip().lower() not in LEVELS:
            fail(f"bad level {_shown(level)} ({' or '.join(LEVELS)}, for a coaxial rotor)")
        level = level.strip().lower()
    z = _number(entry["z"], "z", fail) if "z" in entry else None
    thrust = _factor(entry["thrust"], "thrust", fail) if "thrust" in entry else 1.0
    torque = _factor(entry["torque"], "torque", fail) if "torque" in entry else 1.0
    return Rotor(x, y, spin, name, level, z, thrust, torque)


def parse_geometry_toml(data: bytes, source: str) -> Geometry:
    """Parse and validate a TOML geometry file; raise :class:`GeometryError` on any problem."""

    def fail(problem: str) -> NoReturn:
        raise GeometryError(f"{source}: {problem}")

    tomllib = toml.tomllib()
    try:
        doc = tomllib.loads(data.decode("utf-8"))
    except UnicodeDecodeError as error:
        raise GeometryError(f"{source}: unreadable TOML: not UTF-8 ({error.reason})") from None
    except tomllib.TOMLDecodeError as error:
        raise GeometryError(f"{source}: unreadable TOML: {error}") from None
    except ValueError as error:  # tomllib's int() and datetime() raise their own
        problem = "a number of too many digits" if "digits" in str(error) else str(error)
        raise GeometryError(f"{source}: unreadable TOML: {problem}") from None
    except RecursionError:
        raise GeometryError(f"{source}: unreadable TOML: nested too deeply") from None
    for key in doc:
        if key not in _TOP_KEYS:
            fail(f"unknown key {_shown(key)} (expected {', '.join(_TOP_KEYS)})")
    normalization = doc.get("normalization")
    if normalization is not None and normalization not in NORMALIZATIONS:
        fail(f"bad normalization {_shown(normalization)} ({', '.join(NORMALIZATIONS)})")
    scale = doc.get("scale")
    if scale is not None and (
        isinstance(scale, bool) or not isinstance(scale, int) or not 1 <= scale <= MAX_SCALE
    ):
        fail(f"bad scale {_shown(scale)} (an integer from 1 to {MAX_SCALE})")
    entries = doc.get("rotor")
    if not isinstance(entries, list):
        fail("no [[rotor]] tables" if entries is None else "'rotor' must be [[rotor]] tables")
    rotors = tuple(_rotor(entry, i, source) for i, entry in enumerate(entries or [], 1))
    geometry = Geometry(rotors, normalization, scale, source)
    validate(geometry)
    return with_levels(geometry)


def validate(geometry: Geometry) -> None:
    """Reject duplicate names, duplicate rotors (same position and spin), contradictory coaxial
    levels and layouts without a 3dof mixer. Coaxial pairs (same position, opposite spins) pass."""
    source = geometry.source
    rotors = geometry.rotors
    reach = max((math.hypot(r.x, r.y) for r in rotors), default=0.0)
    seen_names: dict[str, int] = {}
    partners: dict[int, int] = {}
    for i, rotor in enumerate(rotors, 1):
        if rotor.name is not None:
            if rotor.name in seen_names:
                raise GeometryError(
                    f"{source}: rotor {i}: duplicate name {rotor.name!r} "
                    f"(also rotor {seen_names[rotor.name]})"
                )
            seen_names[rotor.name] = i
        for j, other in enumerate(rotors[: i - 1], 1):
            if not same_position(rotor, other, reach):
                continue
            if rotor.spin == other.spin:
                raise GeometryError(
                    f"{source}: rotor {i}: same position and same spin ({spin_name(rotor.spin)}) "
                    f"as rotor {j}: a duplicate (coaxial rotors share a position but spin "
                    "opposite ways)"
                )
            partners[i], partners[j] = j, i
    for i, rotor in enumerate(rotors, 1):
        if rotor.level is not None and i not in partners:
            raise GeometryError(
                f"{source}: rotor {i}: level = {rotor.level!r} but no other rotor shares its "
                "position (level is for coaxial pairs)"
            )
        j = partners.get(i, 0)
        if j > i:
            _check_levels(source, i, rotor, j, rotors[j - 1])
    from airlint.math import mixmath  # noqa: PLC0415 (numpy, only to check a layout)

    ct, km = mixmath.geometry_factors(geometry)
    try:
        mixmath.check_layout(geometry.xs, geometry.ys, geometry.spins, "3dof", ct=ct, km=km)
    except mixmath.LayoutError as error:
        raise GeometryError(f"{source}: {error}") from None


def _check_levels(source: str, i: int, a: Rotor, j: int, b: Rotor) -> None:
    """A coaxial pair's levels must differ, its z values too, and agree with each other."""
    if a.level is not None and a.level == b.level:
        raise GeometryError(
            f"{source}: rotor {j}: level = {b.level!r}, the same as coaxial rotor {i}'s "
            "(one is upper, the other lower)"
        )
    if a.z is None or b.z is None:
        return
    if a.z == b.z:
        raise GeometryError(
            f"{source}: rotor {j}: z = {b.z:g}, the same as coaxial rotor {i}'s "
            "(the upper rotor has the smaller z: down is positive)"
        )
    upper_by_z = i if a.z < b.z else j
    for index, rotor in ((i, a), (j, b)):
        if rotor.level is not None and (rotor.level == UPPER) != (index == upper_by_z):
            raise GeometryError(
                f"{source}: rotor {index}: level = {rotor.level!r} contradicts z "
                f"(rotor {upper_by_z} has the smaller z, so it is the upper one: down is positive)"
            )


def with_levels(geometry: Geometry) -> Geometry:
    """The geometry with each coaxial pair's levels filled in from the one given or from z.

    A pair with neither levels nor both z values keeps ``level=None`` (which is which is unknown).
    """
    rotors = list(geometry.rotors)
    for i, j in geometry.coaxial_pairs():
        a, b = rotors[i], rotors[j]
        upper: int | None = None
        if a.level is not None:
            upper = i if a.level == UPPER else j
        elif b.level is not None:
            upper = j if b.level == UPPER else i
        elif a.z is not None and b.z is not None and a.z != b.z:
            upper = i if a.z < b.z else j
        if upper is not None:
            lower = j if upper == i else i
            rotors[upper] = replace(rotors[upper], level=UPPER)
            rotors[lower] = replace(rotors[lower], level=LOWER)
    if rotors == list(geometry.rotors):
        return geometry
    return replace(geometry, rotors=tuple(rotors))
