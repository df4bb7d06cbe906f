"""Fixes of a table against itself: SCALE beyond its entries (AL106), TYPE together with a table (AL103)."""

from __future__ import annotations

from typing import TYPE_CHECKING

from airlint.findings import Fix
from airlint.fixers.presets import preset_table
from airlint.fixers.request import Prefer
from airlint.fixers.style import (
    factor_text,
    gain_text,
    integer_table,
    law_index_edits,
    named_defines,
    preset_macros,
    remove_all,
    replace_element,
    style_of,
)
from airlint.math.conventions import PRESET_SCALE
from airlint.model.airframe import Airframe
from airlint.model.mixing import TABLE_NAMES, MixingTable
from airlint.source.edits import (
    replace_value,
)
from airlint.source.scanner import Document

if TYPE_CHECKING:
    from airlint.math.mixmath import Table  # numpy: imported where a table is analysed


def scale_fix(document: Document, table: MixingTable) -> Fix | None:
    """Set SCALE to the value the table is normalized to, when the entries show it.

    The evidence: the largest |entry| exceeds SCALE and is either every THRUST_COEF entry or
    Paparazzi's own 256.
    """
    old = integer_table(table)
    define = table.section.lookup("SCALE")
    if old is None or define is None or define.value_attr is None:
        return None
    peak = max(abs(value) for column in old.columns for value in column)
    thrust = set(old.thrust)
    if peak <= old.scale or not (thrust == {peak} or peak == PRESET_SCALE):
        return None
    evidence = (
        "every THRUST_COEF entry and the largest entry"
        if thrust == {peak}
        else ("the largest entry, Paparazzi's usual SCALE")
    )
    factor = peak / old.scale
    return Fix(
        "unsafe",
        f"set SCALE to {peak} ({evidence}): every motor command shrinks by x{factor_text(1 / factor)};"
        f" {gain_text([factor] * 4, ('roll', 'pitch', 'yaw', 'thrust'))}",
        (replace_value(document, define.value_attr, str(peak)),),
    )


# --- AL103: TYPE together with a table --------------------------------------------------------


def prefer_fix(
    document: Document, airframe: Airframe, table: MixingTable, prefer: Prefer
) -> Fix | None:
    """Keep TYPE and drop the table (what the build uses), or keep the table and drop TYPE."""
    preset = table.preset_name
    type_define = table.type_define
    if preset is None or type_define is None:
        return None
    overridden = named_defines(table, TABLE_NAMES)
    if not overridden:
        return None
    if prefer == "type":
        names = ", ".join(dict.fromkeys(define.name for define in overridden))
        return Fix(
            "unsafe",
            f"keep TYPE {preset} and remove {names}: motor_mixing already uses the preset, but "
            "code that reads only airframe.h (NPS) no longer sees them",
            tuple(remove_all(document, overridden)),
        )
    values = integer_table(table)
    if values is None:
        return None  # an incomplete table cannot replace the preset
    style = style_of(document, type_define.element)
    missing = [  # with TYPE the preset set them; the table needs its own
        style.element("define", ("name", name), ("value", str(value)))
        for name, value in (("NB_MOTOR", values.nb_motor), ("SCALE", values.scale))
        if table.section.lookup(name) is None
    ]
    dropped = [d for d in named_defines(table, ("TYPE", "REVERSE")) if d != type_define]
    edits = [
        replace_element(document, type_define.element, missing),
        *remove_all(document, dropped),
        *law_index_edits(document, airframe, preset_macros(preset)),
    ]
    return Fix(
        "unsafe",
        f"keep the explicit table and remove TYPE {preset}"
        + (" and REVERSE" if table.section.lookup("REVERSE") else "")
        + ": motor_mixing then mixes with the table instead of the preset"
        + _table_change(values, preset, table.reverse),
        tuple(sorted(edits, key=lambda edit: edit.start)),
    )


def _table_change(table: Table, preset: str, reverse: bool) -> str:
    from airlint.math import mixmath  # noqa: PLC0415 (the mixing math, only for a table)

    reference = preset_table(preset, reverse)
    if reference.nb_motor != table.nb_motor:
        return f" ({table.nb_motor} motors instead of {reference.nb_motor})"
    if reference.columns == table.columns:
        return " (the same coefficients)"
    factors = mixmath.gain_factors(reference, table)
    return f"; {gain_text(factors)}"
