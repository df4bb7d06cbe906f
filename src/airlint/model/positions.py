"""Where on the frame a servo or actuator name puts its rotor, as far as the name tells.

Airframes name motor servos after their place on the frame in several conventions
(docs/design/airframe-format.md §4): full words (``FRONT``, ``BACK_LEFT``, ``REAR_RIGHT``, also run
together as ``FRONTLEFT``), short forms (``FL``, ``FR``, ``BR``, ``BL``), compass points with north
at the nose (``NE``, ``nw_motor``, and ``neu``/``nwl`` for upper and lower coaxial rotors), and
Parrot's ``TOP_LEFT`` … ``BOTTOM_RIGHT`` (top = front). Words such as ``MOTOR`` and numbers are
ignored (``MOTOR_FRONT_LEFT``, ``FRONT_LEFT1``, ``fl1_motor``). Names without positional
information (``MOTOR_0``, ``A1``, ``B2``, ``FF``) and names of control surfaces (``AIL_LEFT``,
``ELEVON_RIGHT``, ``FLAP_LEFT``, ``TILT_LEFT``) give no position.

Coaxial rotors (two at one place, one above the other) are named with a level: ``A1U``/``A1L``,
``FL_TOP``/``FL_BOTTOM``, ``FRONT_UPPER``/``FRONT_LOWER``, ``neu``/``nwl``. The level word is not
part of the position (both rotors of a pair are at one place); :func:`name_level` gives it.
``TOP``/``BOTTOM`` are a level only when the rest of the name already says front or back
(``FL_TOP``); otherwise they are Parrot's front and back (``TOP_LEFT``).

A position only says what the name says: ``FRONT`` is ahead of the CG and says nothing about
left or right. Two positions contradict when one axis points opposite ways in both. Names are
judged as a group (all the motor servos of an airframe): when some of them give no position
(``UR``, ``BR``, ``BL``, ``UL`` of a tail-sitter, where U is up and B bottom), the group follows
a convention this module does not know, and none of them is given a position.

With a declared geometry (``--geometry`` or a sidecar ``<stem>.geometry.toml``) names are not
guessed at all: a name gets a position only when a rotor of the geometry has that ``name``
(compared case-insensitively), and then the rotor's coordinates give it. This is how tail-sitters
and rotated frames, whose names do not mean body-frame positions, are told apart.
"""

from __future__ import annotations

import functools
import math
import re
from collections.abc import Iterable
from dataclasses import dataclass

from airlint.math.layout import Geometry

# A word's meaning: (x, y) in the body frame, x > 0 forward, y > 0 right; 0 = not told.
_FULL_WORDS: dict[str, tuple[int, int]] = {
    "front": (1, 0),
    "top": (1, 0),
    "fore": (1, 0),
    "back": (-1, 0),
    "rear": (-1, 0),
    "bottom": (-1, 0),
    "aft": (-1, 0),
    "left": (0, -1),
    "right": (0, 1),
    "north": (1, 0),
    "south": (-1, 0),
    "east": (0, 1),
    "west": (0, -1),
    "center": (0, 0),
    "centre": (0, 0),
    "middle": (0, 0),
    "mid": (0, 0),
}
_COMPASS = {"ne": (1, 1), "nw": (1, -1), "se": (-1, 1), "sw": (-1, -1)}
_SHORT: dict[str, tuple[int, int]] = {
    "fl": (1, -1),
    "fr": (1, 1),
    "bl": (-1, -1),
    "br": (-1, 1),
    "rl": (-1, -1),  # rear left
    "rr": (0, 1),
    "ll": (0, -1),  # rear-right or right-right: only the side is sure
    "ml": (0, -1),
    "mr": (0, 1),
    "cl": (0, -1),
    "cr": (0, 1),
    **_COMPASS,
    **{point + level: where for point, where in _COMPASS.items() for level in ("u", "l")},
}
_SHORT.update(
    {short + level: _SHORT[short] for short in ("fl", "fr", "bl", "br") for level in "ul"}
)
"""Upper and lower coaxial rotors: ``neu``/``nel``, ``flu``/``fll``."""
_LEVEL_WORDS = {"upper": "upper", "up": "upper", "lower": "lower", "low": "lower", "down": "lower"}
_TOP_BOTTOM = {"top": "upper", "bottom": "lower"}


@functools.cache
def _level_after_number_re() -> re.Pattern[str]:
    """``A1U``/``A1L``: a level letter right after a rotor's number."""
    return re.compile(r"[0-9]([ul])(?![a-z])")


_LETTERS = {
    "f": (1, 0),
    "b": (-1, 0),
    "l": (0, -1),
    "r": (0, 1),
    "n": (1, 0),
    "s": (-1, 0),
    "e": (0, 1),
    "w": (0, -1),
}
"""Single letters count only next to a motor word (``f_motor``, ``MOTOR_L``): ``B1`` is opaque."""
_MOTOR_WORDS = ("motor", "mot", "esc", "rotor", "prop", "engine", "thruster")
_SURFACE_PARTS = (
    "ail",
    "flap",
    "ele",
    "rud",
    "tilt",
    "tail",
    "servo",
    "push",
    "wing",
    "gear",
    "brake",
    "canard",
    "skew",
)
"""Parts of names of control surfaces and other non-rotors: ``AIL_LEFT``, ``VTAIL_LEFT``."""
_CONTROL_SURFACES = (
    "ail",
    "flap",
    "elev",
    "rud",
    "tilt",
    "canard",
    "spoil",
    "vtail",
    "htail",
    "ruddervator",
)
"""Starts of words that name a control surface or a tilt servo: ``AIL_LEFT``, ``ELEVON_R``,
``FLAPERON``, ``RUDDER``, ``TILT_FRONT``, ``VTAIL_LEFT``; also the bare ``ELE``."""
_CHUNK_RE = re.compile(r"[a-z]+")
_CAMEL_RE = re.compile(r"(?<=[a-z])(?=[A-Z])")


@dataclass(frozen=True)
class Position:
    """Signs of a rotor's place: ``x`` +1 front / -1 back, ``y`` +1 right / -1 left, 0 not told."""

    x: int
    y: int

    def contradicts(self, other: Position) -> bool:
        return self.x * other.x < 0 or self.y * other.y < 0

    @property
    def label(self) -> str:
        words = [{1: "front", -1: "back"}.get(self.x, ""), {1: "right", -1: "left"}.get(self.y, "")]
        return "-".join(word for word in words if word) or "centre"


def sign(value: float | None) -> int:
    """-1, 0 or +1; 0 also for None and NaN."""
    if value is None or value == 0 or math.isnan(value):
        return 0
    return 1 if value > 0 else -1


def from_signs(roll: float | None, pitch: float | None) -> Position | None:
    """The position roll and pitch signs imply: left rotors roll (> 0), front ones pitch (> 0)."""
    position = Position(sign(pitch), -sign(roll))
    return None if position == Position(0, 0) else position


@functools.lru_cache(maxsize=4096)  # a pure function of a name; a run sees few distinct ones
def name_position(name: str) -> Position | None:
    """The position a name states by the conventions above, or None when it states none."""
    chunks = _CHUNK_RE.findall(_CAMEL_RE.sub("_", name).lower())
    if not chunks or any(part in chunk for chunk in chunks for part in _SURFACE_PARTS):
        return None
    has_motor_word = any(chunk in _MOTOR_WORDS or chunk == "m" for chunk in chunks)
    if _top_bottom_is_level(chunks, has_motor_word):
        chunks = [chunk for chunk in chunks if chunk not in _TOP_BOTTOM]
    x = y = 0
    for chunk in chunks:
        for dx, dy in _chunk_meaning(chunk, has_motor_word):
            if dx * x < 0 or dy * y < 0:
                return None  # FRONT_BACK and the like say nothing
            x, y = x or dx, y or dy
    return None if (x, y) == (0, 0) else Position(x, y)


@functools.lru_cache(maxsize=4096)
def name_level(name: str) -> str | None:
    """``"upper"`` or ``"lower"`` for a coaxial rotor's name (``A1U``, ``FL_BOTTOM``,
    ``FRONT_UPPER``, ``nwl``), else None. The level is not part of the position."""
    text = _CAMEL_RE.sub("_", name).lower()
    chunks = _CHUNK_RE.findall(text)
    for chunk in chunks:
        if chunk in _LEVEL_WORDS:
            return _LEVEL_WORDS[chunk]
        if len(chunk) == 3 and chunk in _SHORT and chunk[:2] in _SHORT and chunk[2] in "ul":
            return "upper" if chunk[2] == "u" else "lower"
    if _top_bottom_is_level(chunks, any(c in _MOTOR_WORDS or c == "m" for c in chunks)):
        return next(_TOP_BOTTOM[chunk] for chunk in chunks if chunk in _TOP_BOTTOM)
    match = _level_after_number_re().search(text)
    if match:
        return "upper" if match.group(1) == "u" else "lower"
    return None


def _top_bottom_is_level(chunks: list[str], has_motor_word: bool) -> bool:
    """TOP/BOTTOM name a level when the rest of the name already says front or back."""
    if not any(chunk in _TOP_BOTTOM for chunk in chunks):
        return False
    others = [chunk for chunk in chunks if chunk not in _TOP_BOTTOM]
    return any(dx for chunk in others for dx, _ in _chunk_meaning(chunk, has_motor_word))


@functools.lru_cache(maxsize=4096)
def is_surface(name: str) -> bool:
    """Whether a servo name names a control surface or tilt servo rather than a motor."""
    chunks = _CHUNK_RE.findall(_CAMEL_RE.sub("_", name).lower())
    return any(chunk == "ele" or chunk.startswith(_CONTROL_SURFACES) for chunk in chunks)


def _chunk_meaning(chunk: str, has_motor_word: bool) -> list[tuple[int, int]]:
    if chunk in _SHORT:
        return [_SHORT[chunk]]
    if chunk in _LETTERS:
        return [_LETTERS[chunk]] if has_motor_word else []
    return _split_words(chunk) or []


def _split_words(chunk: str) -> list[tuple[int, int]] | None:
    """``frontleft`` → front, left: the chunk as a sequence of full words, or None."""
    if not chunk:
        return []
    for word, meaning in _FULL_WORDS.items():
        if chunk.startswith(word):
            rest = _split_words(chunk[len(word) :])
            if rest is not None:
                return [meaning, *rest]
    for word in _MOTOR_WORDS:
        if chunk.startswith(word) and chunk != word:
            rest = _split_words(chunk[len(word) :])
            if rest is not None:
                return rest
    return None


class Namer:
    """Positions of names: from a declared geometry's rotor names if there is one, else guessed."""

    def __init__(self, geometry: Geometry | None = None) -> None:
        self.geometry = geometry
        self._declared: dict[str, Position] = {}
        if geometry is not None:
            reach = max((max(abs(r.x), abs(r.y)) for r in geometry.rotors), default=0.0)
            tolerance = 1e-6 * reach
            for rotor in geometry.rotors:
                if rotor.name:
                    self._declared[rotor.name.lower()] = Position(
                        _snap(rotor.x, tolerance), _snap(rotor.y, tolerance)
                    )

    def __call__(self, name: str | None) -> Position | None:
        if not name:
            return None
        if self.geometry is not None:
            return self._declared.get(name.lower())
        return name_position(name)

    def positions(self, names: Iterable[str]) -> dict[str, Position]:
        """Positions of a group of names, such as all the motor servos of an airframe.

        Guessed positions count only when every name of the group has one; declared ones always.
        """
        found = {name: self(name) for name in names}
        if self.geometry is None and any(position is None for position in found.values()):
            return {}
        return {name: position for name, position in found.items() if position is not None}

    @property
    def source(self) -> str:
        """How positions were found, for messages."""
        if self.geometry is None:
            return "by its name"
        return f"in {self.geometry.source or 'the declared geometry'}"


def _snap(value: float, tolerance: float) -> int:
    return 0 if abs(value) <= tolerance else sign(value)
