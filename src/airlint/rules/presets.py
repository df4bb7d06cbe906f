"""Preset and convention rules (AL6xx): tables that equal a preset, TYPE expansion, normalization.

AL602 reports only when a normalization is configured (``normalization = "paparazzi"``) or
asked for (``airlint fix --normalization``), AL603 only with ``airlint fix --expand-type``; both
carry the unsafe fixes that do it.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from airlint.findings import Severity
from airlint.migrations.presets import expand_fix, matching_preset, preset_fix
from airlint.migrations.renormalize import renormalize
from airlint.model.mixing import mixing_tables
from airlint.rules.base import Rule

if TYPE_CHECKING:
    from airlint.model.mixing import MixingTable
    from airlint.rules.base import Context


class TableEqualsPreset(Rule):
    """An explicit table equals a preset exactly; ``TYPE`` says the same in one line.

    What it does: compares NB_MOTOR, SCALE and the four arrays of a section without TYPE with
    the tables of the six presets (SCALE 256, THRUST_COEF 256), and with their yaw flipped as
    ``REVERSE TRUE`` does.

    Why it matters: a hand-copied preset hides that it is one. With TYPE the ``MOTOR_<POS>``
    index macros exist for the command laws, and a later edit cannot break one entry.

    Failing example::

        <define name="NB_MOTOR" value="4"/>
        <define name="SCALE" value="256"/>
        <define name="ROLL_COEF" value="{ 181, -181, -181, 181 }"/>
        <define name="PITCH_COEF" value="{ 181, 181, -181, -181 }"/>
        <define name="YAW_COEF" value="{ -128, 128, -128, 128 }"/>
        <define name="THRUST_COEF" value="{ 256, 256, 256, 256 }"/>

    Passing example::

        <define name="TYPE" value="QUAD_X"/>

    Fix safety: unsafe. ``airlint fix --unsafe-fixes`` replaces the table by TYPE (and REVERSE);
    motor_mixing computes the same commands, but code that reads only ``airframe.h`` no longer
    sees the arrays. Not reported with ``--expand-type`` or ``--prefer table``.
    """

    code = "AL601"
    name = "table-equals-preset"
    severity = Severity.INFO


class OtherNormalization(Rule):
    """The table follows another normalization than the configured (or requested) one.

    What it does: with ``normalization = "paparazzi|wiki|per-axis"`` in the configuration, or
    ``airlint fix --normalization``, finds the convention the table follows (against the declared
    layout, else the implied one) and recomputes the table under the wanted one at the file's
    SCALE. Without either it reports nothing.

    Why it matters: the normalization is part of the loop gain: converting a table changes the
    roll, pitch and yaw gains by a factor per axis, which the stabilization gains must absorb.

    Failing example (with ``normalization = "paparazzi"``)::

        <define name="ROLL_COEF" value="{ 25, -25, 97, -97, 72, -72 }"/>

    Passing example::

        <define name="ROLL_COEF" value="{ 46, -46, 175, -175, 131, -131 }"/>

    Fix safety: unsafe; the message gives the per-axis factors (``roll x1.41, pitch x1.41,
    yaw x0.5``) to multiply the stabilization gains by. There is no fix when the layout is only
    implied and does not determine the new table (paparazzi and per-axis tables lose the
    layout's scale, per-axis also its aspect): declare it with ``--geometry``. From an implied
    layout the new entries carry the old table's rounding (within 1 of the exact values).
    """

    code = "AL602"
    name = "other-normalization"
    severity = Severity.INFO


class ExpandableType(Rule):
    """TYPE selects a preset that ``airlint fix --expand-type`` writes out as an explicit table.

    What it does: with ``--expand-type``, reports each section whose TYPE names a preset and
    that has no table of its own.

    Why it matters: a preset cannot be edited; its explicit table (as ``airlint mix`` prints it)
    can, e.g. to move a motor or change the normalization.

    Failing example (with ``--expand-type``)::

        <define name="TYPE" value="QUAD_X"/>

    Passing example::

        <define name="NB_MOTOR" value="4"/>
        <define name="SCALE"    value="256"/>
        <define name="ROLL_COEF" value="{  181, -181, -181,  181 }"/>

    Fix safety: unsafe. The coefficients are the same, but the ``MOTOR_<POS>`` index macros
    exist only with TYPE, so the fix rewrites them in the command laws as numbers.
    """

    code = "AL603"
    name = "expandable-type"
    severity = Severity.INFO


def check(context: Context) -> None:
    request = context.options.fix_request
    for table in mixing_tables(context.airframe):
        if table.legacy:
            continue  # AL109 migrates it first
        if request.expand_type:
            _check_expand(context, table)
        elif request.prefer != "table":
            _check_preset(context, table)
        target = request.normalization or context.options.normalization
        if target is not None:
            _check_normalization(context, table, target)


def _check_preset(context: Context, table: MixingTable) -> None:
    match = matching_preset(table)
    if match is None:
        return
    preset, reverse = match
    element = table.section.element
    context.report(
        TableEqualsPreset,
        element.start,
        element.end,
        f"the explicit table equals the {preset} preset"
        + (" with REVERSE TRUE" if reverse else "")
        + f"; TYPE {preset} says the same",
        preset_fix(context.document, table, preset, reverse),
    )


def _check_expand(context: Context, table: MixingTable) -> None:
    fix = expand_fix(context.document, context.airframe, table)
    define = table.type_define
    if fix is None or define is None:
        return
    context.report(
        ExpandableType,
        define.element.start,
        define.element.end,
        f"TYPE {table.preset_name} can be expanded into its explicit table",
        fix,
    )


def _check_normalization(context: Context, table: MixingTable, target: str) -> None:
    result = renormalize(context.document, table, context.geometry, target)
    if result is None:
        return
    element = table.section.element
    context.report(
        OtherNormalization,
        element.start,
        element.end,
        f"the table follows the {result.current} normalization, not {target}"
        + (f" (no automatic fix: {result.why_not})" if result.why_not else ""),
        result.fix,
    )
