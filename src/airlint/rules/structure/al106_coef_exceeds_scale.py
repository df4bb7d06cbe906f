"""AL106: a coefficient whose magnitude is larger than SCALE."""

from __future__ import annotations

from typing import TYPE_CHECKING

from airlint.findings import Severity
from airlint.analysis.scale import thrust_spreads_around_scale
from airlint.migrations.table_fixes import scale_fix
from airlint.model.mixing import ARRAY_NAMES, MixingTable, mixing_tables
from airlint.rules.base import Rule

if TYPE_CHECKING:
    from airlint.rules.base import Context


class CoefExceedsScale(Rule):
    """A coefficient's magnitude is larger than SCALE.

    What it does: compares every entry of the four arrays with SCALE.

    Why it matters: a normalized table never exceeds SCALE. An entry beyond it usually means the
    table was normalized to another SCALE (e.g. entries of 256 with SCALE 255), which changes the
    loop gain and can saturate the motor.

    Failing example::

        <define name="SCALE" value="255"/>
        <define name="ROLL_COEF" value="{ 256, -256, -256, 256 }"/>

    Passing example::

        <define name="SCALE" value="256"/>
        <define name="ROLL_COEF" value="{ 256, -256, -256, 256 }"/>

    Fix safety: unsafe; setting SCALE to the value the table was normalized to changes the gains.
    """

    code = "AL106"
    name = "coef-exceeds-scale"
    severity = Severity.WARNING

    @classmethod
    def check(cls, context: Context) -> None:
        for table in mixing_tables(context.airframe):
            if table.type_define is not None and table.preset_name is not None:
                continue  # the arrays are ignored (AL103)
            _check_table(context, table)


def _beyond_scale(value: float, scale: float, peak: float | None) -> bool:
    """Whether an entry exceeds SCALE. The wiki normalization divides the roll, pitch and yaw
    columns by their signed maximum, so when that maximum is exactly SCALE, negative entries
    may go below -SCALE."""
    return value > scale or (value < -scale and peak != scale)


def _roll_pitch_yaw_peak(table: MixingTable) -> float | None:
    values = [table.arrays[name] for name in ARRAY_NAMES[:3]]
    evaluated = [array.values() if array is not None else None for array in values]
    if any(v is None or not v for v in evaluated):
        return None
    return max(max(v) for v in evaluated if v)


def _check_table(context: Context, table: MixingTable) -> None:
    scale = table.scale
    if scale is None or scale <= 0:
        return
    peak = _roll_pitch_yaw_peak(table)
    for name, array in table.arrays.items():
        if name == "THRUST_COEF" and thrust_spreads_around_scale(array, scale):
            continue  # a thrust-decoupled column: entries spread around SCALE by design
        define = table.section.lookup(name)
        if array is None or define is None or define.value_attr is None:
            continue
        beyond = [
            (index, entry)
            for index, entry in enumerate(array.entries)
            if entry.value is not None and _beyond_scale(entry.value, scale, peak)
        ]
        if beyond:
            listed = ", ".join(f"{name}[{index}] is {entry.text}" for index, entry in beyond)
            context.report(
                CoefExceedsScale,
                beyond[0][1].start,
                beyond[-1][1].end,
                f"{listed}: beyond SCALE {scale:g}",
                scale_fix(context.document, table),
            )
