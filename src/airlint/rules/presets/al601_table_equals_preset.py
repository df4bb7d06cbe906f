"""AL601: an explicit table that equals a preset."""

from __future__ import annotations

from airlint.findings import Severity
from airlint.fixers.presets import matching_preset, preset_fix
from airlint.model.mixing import mixing_tables
from airlint.rules.base import Context, FixAvailability, Rule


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
    fix_availability = FixAvailability.SOMETIMES
    fix_applicability = "unsafe"

    @classmethod
    def check(cls, context: Context) -> None:
        request = context.options.fix_request
        if request.expand_type or request.prefer == "table":
            return  # asked for explicit tables
        for table in mixing_tables(context.airframe):
            if table.legacy:
                continue  # AL109 migrates it first
            match = matching_preset(table)
            if match is None:
                continue
            preset, reverse = match
            element = table.section.element
            context.report(
                cls,
                element.start,
                element.end,
                f"the explicit table equals the {preset} preset"
                + (" with REVERSE TRUE" if reverse else "")
                + f"; TYPE {preset} says the same",
                preset_fix(context.document, table, preset, reverse),
            )
