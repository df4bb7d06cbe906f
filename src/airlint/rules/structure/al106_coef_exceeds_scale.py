"""AL106: a coefficient whose magnitude is larger than SCALE."""

from __future__ import annotations

from dataclasses import replace

from airlint.analysis.scale import thrust_spreads_around_scale
from airlint.findings import Severity
from airlint.fixers.table_fixes import scale_fix
from airlint.model.coefs import CoefArray, Entry
from airlint.model.mixing import ARRAY_NAMES, MixingTable, explicit_tables
from airlint.rules.base import Context, FixAvailability, Rule


class CoefExceedsScale(Rule):
    """Coefficients of a table are larger than its SCALE.

    What it does: compares every entry of the four arrays with SCALE and gives one finding per
    table, at SCALE, naming every entry beyond it. It is a warning when the entries stick out of
    entries of the same array that stay within SCALE (a typo, or a column normalized to another
    SCALE), or reach twice SCALE; it is info when they exceed SCALE by 1% at most (256 with
    SCALE 255, the stock ARDrone2 and Bebop tables), when every nonzero entry of their axes is
    scaled alike (the axis gain is simply higher), or when only entries beyond NB_MOTOR, which
    nothing reads, exceed it. An entry beyond SCALE that AL202 or AL207 names as the one
    repair that makes the table fit a layout (a typo: 300 for 128) is theirs, with its fix.

    Why it matters: a normalized table never exceeds SCALE. Entries beyond it raise the loop
    gain by their ratio to SCALE and can saturate the motor.

    Failing example (the roll column of a hexa normalized to 300)::

        <define name="SCALE" value="256"/>
        <define name="ROLL_COEF" value="{ 150, -150, -300, -150, 150, 300 }"/>

    Passing example::

        <define name="SCALE" value="256"/>
        <define name="ROLL_COEF" value="{ 128, -128, -256, -128, 128, 256 }"/>

    Fix safety: unsafe; setting SCALE to the value the table was normalized to changes the gains.
    """

    code = "AL106"
    name = "coef-exceeds-scale"
    severity = Severity.WARNING
    fix_availability = FixAvailability.SOMETIMES
    fix_applicability = "unsafe"

    @classmethod
    def check(cls, context: Context) -> None:
        for table in explicit_tables(context.airframe):  # a preset's: AL103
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


def _repaired(
    context: Context, table: MixingTable, scale: float, peak: float | None
) -> set[tuple[int, int]]:
    """The entries ``(column, index)`` of ``table`` that AL202 or AL207 name as typos and
    bring within SCALE (their one named repair, the thrust entries that should be SCALE, or
    the one entry beyond SCALE of a column AL202 reports): those are that finding's."""
    from airlint.analysis.judgements import judge_tables  # noqa: PLC0415 (numpy: a table only)

    for judgement in context.shared(judge_tables):
        if judgement.columns.table is not table:
            continue
        repaired = {(3, index) for index in judgement.thrust_typos}
        repaired.update(judgement.beyond_scale.items())  # AL202 names the one typed entry
        repair = judgement.repaired
        if repair is not None and not _beyond_scale(repair.value, scale, peak):
            repaired.add((repair.column, repair.index))
        return repaired
    return set()


SMALL_EXCESS = 1.01
"""Entries at most 1% beyond SCALE (256 with SCALE 255, the stock ARDrone2 and Bebop tables)
raise the gain by that much only: harmless."""
DOUBLED = 2.0
"""Entries twice SCALE or more: the table was normalized to another SCALE and the gain is
doubled."""


def _check_table(context: Context, table: MixingTable) -> None:
    scale = table.scale
    define = table.section.lookup("SCALE")
    if scale is None or scale <= 0 or define is None or define.value_attr is None:
        return
    peak = _roll_pitch_yaw_peak(table)
    read = int(table.nb_motor) if table.nb_motor is not None and table.nb_motor > 0 else None
    candidates: dict[str, tuple[CoefArray, list[tuple[int, Entry]]]] = {}
    for name, array in table.arrays.items():
        if name == "THRUST_COEF" and thrust_spreads_around_scale(array, scale):
            continue  # a thrust-decoupled column: entries spread around SCALE by design
        if array is None or table.section.lookup(name) is None:
            continue
        beyond = [
            (index, entry)
            for index, entry in enumerate(array.entries)
            if entry.value is not None and _beyond_scale(entry.value, scale, peak)
        ]
        if beyond:
            candidates[name] = (array, beyond)
    repaired = _repaired(context, table, scale, peak) if candidates else set()
    listed: list[str] = []
    read_beyond: list[float] = []
    sticking_out: list[str] = []
    for name, (array, found) in candidates.items():
        column = ARRAY_NAMES.index(name)  # leave out a typo whose repair AL202 or AL207 names
        beyond = [(index, entry) for index, entry in found if (column, index) not in repaired]
        if not beyond:
            continue
        listed.append(f"{name} ({', '.join(entry.text for _, entry in beyond)})")
        used = [entry for index, entry in beyond if read is None or index < read]
        read_beyond.extend(abs(entry.value) for entry in used if entry.value is not None)
        within = [
            entry
            for index, entry in enumerate(array.entries)
            if (read is None or index < read) and entry.value and abs(entry.value) <= scale
        ]
        if used and within:
            sticking_out.append(name)
    if not listed:
        return
    text = f"{', '.join(listed)} beyond SCALE {scale:g}"
    ratio = max(read_beyond) / scale if read_beyond else 0.0
    loud = False
    if not read_beyond:
        text += f"; only in entries beyond NB_MOTOR {read}, which nothing reads"
    elif ratio <= SMALL_EXCESS:
        text += f"; by {100 * (ratio - 1):.1f}%, which raises the gain that much only"
    elif sticking_out:  # before twice SCALE: one entry typed 526 for 256 is no normalization
        loud = True
        text += (
            f"; in {', '.join(sticking_out)} they stick out of entries that stay within SCALE:"
            " a typo, or a table normalized to another SCALE?"
        )
    elif ratio >= DOUBLED:
        loud = True
        text += (
            f"; up to {ratio:.2f}x SCALE: the table was normalized to another SCALE, and the "
            "gain is that much higher"
        )
    else:
        text += (
            f"; every nonzero entry of those axes is {ratio:.2f}x SCALE, so their gain is {ratio:.2f}x"
            " and the motors saturate sooner"
        )
    before = len(context.findings)
    attribute = define.value_attr
    context.report(
        CoefExceedsScale,
        attribute.value_start,
        attribute.value_end,
        text,
        scale_fix(context.document, table),
    )
    configured = CoefExceedsScale.code in context.options.severities
    if not loud and not configured and len(context.findings) > before:
        context.findings[-1] = replace(context.findings[-1], severity=Severity.INFO)
