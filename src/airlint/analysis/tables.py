"""A mixing table as the geometry judgements see it: its four columns, its SCALE, and the layout
declared for it (``--geometry``, a sidecar, or the preset that TYPE names)."""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from airlint.math.conventions import AXES as CONVENTIONAL_AXES
from airlint.math.layout import Geometry
from airlint.model.airframe import Airframe
from airlint.model.coefs import CoefArray
from airlint.model.mixing import ARRAY_NAMES, MixingTable

AXES = CONVENTIONAL_AXES[:3]


@dataclass
class Columns:
    """A table whose four arrays evaluate and have one length, with its SCALE: a positive
    integer, or, when SCALE is defined but unusable (AL110), the table's own largest magnitude
    with ``scale_known`` False, so that its shape (rank, motor count) can still be judged."""

    table: MixingTable
    values: list[list[int]]
    scale: int
    scale_known: bool = True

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
    if values is None:
        return None
    if table.nb_motor is not None and table.nb_motor != len(values[0]):
        return None  # AL101
    scale = table.usable_scale
    if scale is not None:
        return Columns(table, values, scale)
    if table.section.lookup("SCALE") is None:
        return None  # AL102
    magnitude = max(abs(value) for column in values for value in column)
    return Columns(table, values, max(magnitude, 1), scale_known=False)  # AL110


def miscounted_columns(table: MixingTable) -> Columns | None:
    """The columns of a table whose four arrays agree in length but not with NB_MOTOR (AL101),
    with a usable SCALE; None for any other table."""
    values = table.columns()
    nb_motor = table.nb_motor
    if table.overridden or values is None or nb_motor is None or nb_motor == len(values[0]):
        return None
    scale = table.usable_scale
    return None if scale is None else Columns(table, values, scale)


def declared_layout(geometry: Geometry | None, table: MixingTable) -> Geometry | None:
    """The layout the table is compared with: the one given, else that of its TYPE preset."""
    if geometry is not None:
        return geometry
    if table.preset_name is not None:
        from airlint.math.geometry import PRESETS  # noqa: PLC0415 (the mixing math, only for a table)
        from airlint.math.layout import Geometry, Rotor  # noqa: PLC0415 (the mixing math, only for a table)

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


def yaw_subset(values: list[list[int]]) -> bool:
    """Yaw allocated to a subset of the rotors on purpose: the other yaw entries are 0, the
    non-zero ones share one magnitude, and the yaw column sums to zero and makes no roll or
    pitch moment (it is orthogonal to the roll and pitch columns)."""
    roll, pitch, yaw = values[0], values[1], values[2]
    used = [abs(v) for v in yaw if v != 0]
    if len(used) == len(yaw) or len(used) < 3 or max(used) - min(used) > 1:
        return False
    if abs(sum(yaw)) > len(yaw) / 2:
        return False
    norm_yaw = math.sqrt(sum(v * v for v in yaw))
    for other in (roll, pitch):
        norm = math.sqrt(sum(v * v for v in other))
        if norm and abs(sum(a * b for a, b in zip(other, yaw))) > 0.02 * norm * norm_yaw:
            return False
    return True
