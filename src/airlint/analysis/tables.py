"""A mixing table as the geometry judgements see it: its four columns, its SCALE, and the layout
declared for it (``--geometry``, a sidecar, or the preset that TYPE names)."""

from __future__ import annotations

import re
from dataclasses import dataclass
from typing import TYPE_CHECKING

from airlint.model.mixing import ARRAY_NAMES, MixingTable

if TYPE_CHECKING:
    from airlint.math.layout import Geometry
    from airlint.model.airframe import Airframe
    from airlint.model.coefs import CoefArray

AXES = ("roll", "pitch", "yaw")


@dataclass
class Columns:
    """A table whose four arrays evaluate, have one length, and whose SCALE is a positive integer."""

    table: MixingTable
    values: list[list[int]]
    scale: int

    def array(self, column: int) -> CoefArray:
        array = self.table.arrays[ARRAY_NAMES[column]]
        assert array is not None
        return array

    @property
    def count(self) -> int:
        return len(self.values[0])


def columns_of(table: MixingTable) -> Columns | None:
    """The table's columns, or None when they cannot be judged (another rule says why)."""
    if table.type_define is not None and table.preset_name is None:
        return None  # AL104
    values = table.columns()
    scale = table.scale
    if values is None or scale is None or scale <= 0 or scale != int(scale):
        return None
    if table.nb_motor is not None and table.nb_motor != len(values[0]):
        return None  # AL101
    return Columns(table, values, int(scale))


def declared_layout(geometry: Geometry | None, table: MixingTable) -> Geometry | None:
    """The layout the table is compared with: the one given, else that of its TYPE preset."""
    if geometry is not None:
        return geometry
    if table.preset_name is not None:
        from airlint.math.geometry import PRESETS  # noqa: PLC0415 (numpy, through mixmath)
        from airlint.math.layout import Geometry, Rotor  # noqa: PLC0415 (numpy, through mixmath)

        preset = PRESETS[table.preset_name].geometry
        if table.reverse:
            rotors = tuple(Rotor(r.x, r.y, -r.spin, r.name) for r in preset.rotors)
            return Geometry(rotors, source=f"{table.preset_name} with REVERSE")
        return preset
    return None


def axes_outside_mixer(airframe: Airframe) -> set[int]:
    """Axes whose command the command laws use directly: ``@YAW``, ``values[COMMAND_YAW]``, or a
    command of the axis's own for control surfaces such as ``@YAW_AERO``."""
    text = " ".join(law.value or "" for law in airframe.laws if law.kind in ("set", "let"))
    return {
        axis
        for axis, name in enumerate(("ROLL", "PITCH", "YAW"))
        if re.search(rf"(@|COMMAND_){name}\w*\b", text)
    }


def zero_axes(values: list[list[int]]) -> set[int]:
    """The roll, pitch and yaw columns that are all zero."""
    return {axis for axis in range(3) if not any(values[axis])}
