"""Preset fixes: a table equal to a preset (AL601) and a TYPE expanded into its table (AL603)."""

from __future__ import annotations

import functools
from typing import TYPE_CHECKING

from airlint.findings import Fix
from airlint.fixers.style import (
    integer_table,
    law_index_edits,
    named_defines,
    preset_macros,
    remove_all,
    replace_element,
    section_xml,
    style_of,
)
from airlint.math.conventions import PRESET_SCALE
from airlint.model.airframe import Airframe
from airlint.model.mixing import PRESET_NAMES, TABLE_NAMES, MixingTable
from airlint.source.scanner import Document

if TYPE_CHECKING:
    from airlint.math.mixmath import Table  # numpy: imported where a table is analysed


@functools.cache
def preset_table(name: str, reverse: bool = False) -> Table:
    """The table a preset compiles to (SCALE 256), yaw flipped by REVERSE."""
    from airlint.math import mixmath  # noqa: PLC0415 (the mixing math, only for a table)
    from airlint.math.geometry import PRESETS  # noqa: PLC0415 (the mixing math, only for a table)

    table = mixmath.table_for(PRESETS[name].geometry, "paparazzi", PRESET_SCALE, "3dof")
    if not reverse:
        return table
    yaw = tuple(-value for value in table.yaw)
    return mixmath.Table(table.roll, table.pitch, yaw, table.thrust, table.scale)


def matching_preset(table: MixingTable) -> tuple[str, bool] | None:
    """The preset (and whether REVERSE) whose table equals this explicit MOTOR_MIXING_ table
    exactly (AL601)."""
    if table.type_define is not None or table.legacy:
        return None
    return equal_preset(table)


def equal_preset(table: MixingTable) -> tuple[str, bool] | None:
    """The preset (and whether REVERSE) whose table equals this table's coefficients exactly,
    whatever its prefix: a SUPERVISION_ table is compared as it will be once migrated."""
    values = integer_table(table)
    if values is None or (table.nb_motor is not None and table.nb_motor != values.nb_motor):
        return None
    for name in PRESET_NAMES:
        for reverse in (False, True):
            if preset_table(name, reverse) == values:
                return name, reverse
    return None


def preset_fix(document: Document, table: MixingTable, preset: str, reverse: bool) -> Fix:
    """Replace an explicit table that equals a preset by ``TYPE`` (and ``REVERSE``)."""
    defines = named_defines(table, (*TABLE_NAMES, "REVERSE"))
    style = style_of(document, defines[0].element)
    lines = [style.element("define", ("name", "TYPE"), ("value", preset))]
    if reverse:
        lines.append(style.element("define", ("name", "REVERSE"), ("value", "TRUE")))
    edits = [
        replace_element(document, defines[0].element, lines),
        *remove_all(document, defines[1:]),
    ]
    return Fix(
        "unsafe",
        f"replace the explicit table by TYPE {preset}{' with REVERSE TRUE' if reverse else ''}: "
        "motor_mixing computes the same commands and the MOTOR_<POS> index macros become "
        "defined; code that reads only airframe.h (NPS) no longer sees the arrays",
        tuple(edits),
    )


def expand_fix(document: Document, airframe: Airframe, table: MixingTable) -> Fix | None:
    """Replace ``TYPE`` (and ``REVERSE``) by the preset's explicit table, in ``airlint mix``'s layout."""

    preset, type_define = table.preset_name, table.type_define
    if preset is None or type_define is None or named_defines(table, TABLE_NAMES):
        return None  # with a table too, AL103 decides
    expanded = preset_table(preset, table.reverse)
    style = style_of(document, type_define.element)
    text = section_xml(expanded.columns, expanded.scale, [])
    lines = [line.strip().replace('"', style.quote) for line in text.splitlines()[1:-1]]
    lines = [line[: -len("/>")] + style.close for line in lines]
    reverse = named_defines(table, ("REVERSE",))
    edits = [
        replace_element(document, type_define.element, lines),
        *remove_all(document, [d for d in named_defines(table, ("TYPE",)) if d != type_define]),
        *remove_all(document, reverse),
        *law_index_edits(document, airframe, preset_macros(preset)),
    ]
    return Fix(
        "unsafe",
        f"expand TYPE {preset}{' with REVERSE' if reverse else ''} into its explicit table: "
        "the same coefficients, now editable; MOTOR_<POS> indices in the command laws become "
        "numbers, since the macros exist only with TYPE",
        tuple(sorted(edits, key=lambda edit: edit.start)),
    )
