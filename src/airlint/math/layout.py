"""A rotor layout as data: where each rotor is and which way it spins (body frame FRD, metres)."""

from __future__ import annotations

from dataclasses import dataclass

Spin = int  # +1 CCW, -1 CW (as seen from above)
CCW: Spin = 1
CW: Spin = -1


@dataclass(frozen=True)
class Rotor:
    x: float
    y: float
    spin: Spin
    name: str | None = None


@dataclass(frozen=True)
class Geometry:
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
