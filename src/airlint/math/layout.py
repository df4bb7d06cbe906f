"""A rotor layout as data: where each rotor is and which way it spins (body frame FRD, metres).

Two rotors at the same ``(x, y)`` with opposite spins are a coaxial pair (X8, Y6): ``level``
("upper" or "lower") or ``z`` (metres, down positive) says which is which. ``thrust`` and
``torque`` are per-rotor factors (default 1.0, PX4's ``CA_ROTORn_CT`` and ``KM`` relative to a
nominal rotor): ``thrust`` scales the rotor's whole column of the effectiveness matrix, ``torque``
scales its reaction torque per unit thrust, so the rotor's yaw entry is ``thrust * torque * k * d``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

Spin = int  # +1 CCW, -1 CW (as seen from above)
CCW: Spin = 1
CW: Spin = -1

UPPER = "upper"
LOWER = "lower"
LEVELS = (UPPER, LOWER)


@dataclass(frozen=True)
class Rotor:
    """A rotor: where it is (x forward, y right), its spin, and its name, level and factors."""

    x: float
    y: float
    spin: Spin
    name: str | None = None
    level: str | None = None  # "upper" | "lower" for a coaxial rotor, as declared or from z
    z: float | None = None  # metres below the CG (down positive), if declared
    thrust: float = 1.0  # thrust factor (PX4 CT relative to a nominal rotor)
    torque: float = 1.0  # torque-per-thrust factor (PX4 |KM| relative to nominal)


def same_position(a: Rotor, b: Rotor, reach: float) -> bool:
    """Whether two rotors share one ``(x, y)``, relative to the layout's ``reach`` (largest arm)."""
    return math.hypot(a.x - b.x, a.y - b.y) <= 1e-9 * reach


@dataclass(frozen=True)
class Geometry:
    """A rotor layout, with the normalization and SCALE a table of it is expected in."""

    rotors: tuple[Rotor, ...]
    normalization: str | None = None
    scale: int | None = None
    source: str = ""  # file path or preset name, for messages

    @property
    def xs(self) -> tuple[float, ...]:
        return tuple(r.x for r in self.rotors)

    @property
    def ys(self) -> tuple[float, ...]:
        return tuple(r.y for r in self.rotors)

    @property
    def spins(self) -> tuple[Spin, ...]:
        return tuple(r.spin for r in self.rotors)

    @property
    def thrusts(self) -> tuple[float, ...]:
        """Per-rotor thrust factors (1.0 for a nominal rotor)."""
        return tuple(r.thrust for r in self.rotors)

    @property
    def torques(self) -> tuple[float, ...]:
        """Per-rotor torque-per-thrust factors (1.0 for a nominal rotor)."""
        return tuple(r.torque for r in self.rotors)

    @property
    def weighted(self) -> bool:
        """Whether any rotor has a thrust or torque factor other than 1."""
        return any(r.thrust != 1.0 or r.torque != 1.0 for r in self.rotors)

    def coaxial_pairs(self) -> tuple[tuple[int, int], ...]:
        """Index pairs ``(i, j)``, ``i < j``, of rotors sharing one position (0-based)."""
        reach = max((math.hypot(r.x, r.y) for r in self.rotors), default=0.0)
        pairs = []
        for i, a in enumerate(self.rotors):
            for j in range(i + 1, len(self.rotors)):
                b = self.rotors[j]
                if same_position(a, b, reach):
                    pairs.append((i, j))
        return tuple(pairs)

    def partner(self, index: int) -> int | None:
        """The other rotor of ``index``'s coaxial pair, if any (0-based)."""
        for i, j in self.coaxial_pairs():
            if index in (i, j):
                return j if index == i else i
        return None
