"""AL203 inconsistent-yaw."""

from __future__ import annotations

from pathlib import Path
from typing import TYPE_CHECKING

from airlint.analysis.coaxial import weaker_groups, weaker_rotors
from airlint.analysis.judgements import Implied, judge_tables
from airlint.analysis.tables import AXES
from airlint.findings import Severity
from airlint.model.mixing import ARRAY_NAMES
from airlint.rules.base import Context, FixAvailability, Rule

if TYPE_CHECKING:
    from airlint.math.mixmath import ImpliedRotors  # numpy: only for a table


class InconsistentYaw(Rule):
    """The implied yaw row is not of uniform magnitude: no layout of identical rotors gives this table.

    What it does: reads the layout back from the table; each rotor's implied reaction torque
    must have the same magnitude. When it does not, no layout fits the table and no single-entry
    repair explains it (AL202 names those), it names the entries that differ from the best fit,
    and the cross-coupling the table makes on the layout read back. A table with a roll, pitch
    or yaw column that does not sum to zero is AL202's alone (a sign typo in a table that fits
    no layout exactly is one finding there, naming its column). Yaw left on purpose to a
    subset of the rotors (the other yaw entries 0, the used ones of one magnitude, the yaw column
    balanced and making no roll or pitch moment) is not reported.

    A table that no layout of identical rotors gives but one with per-rotor thrust factors does
    (:func:`airlint.math.mixmath.implied_rotors`), where the weaker rotors are each one rotor of a
    coaxial pair and every torque is nominal, is what ``airlint mix`` computes for lower rotors
    declared with ``thrust = 0.8``: it is reported once per table, at info, with the factors
    (``motors 4-7 give 0.80 of their coaxial partners' thrust (motors 0-3)``), and AL202 and
    AL207 stay silent on it. From a uniform THRUST_COEF only thrust times arm and thrust times
    torque are known per rotor: the factors are then read so that each pair shares one position.
    With the factors declared in a geometry file, AL204 checks the table exactly.

    Why it matters: hand-edited yaw entries (a motor given half the yaw authority, a swapped
    pair) make yaw commands leak into roll and pitch.

    In the failing example, a QUAD_X's back rotors were given half the roll authority by hand;
    with uniform yaw, no layout of identical rotors gives that table.

    Failing example::

        <define name="ROLL_COEF" value="{ 181, -181, -90, 90 }"/>

    Passing example::

        <define name="ROLL_COEF" value="{ 181, -181, -181, 181 }"/>

    Fix safety: no automatic fix without a declared layout.
    """

    code = "AL203"
    name = "inconsistent-yaw"
    severity = Severity.WARNING
    fix_availability = FixAvailability.NEVER

    @classmethod
    def check(cls, context: Context) -> None:
        for judgement in context.shared(judge_tables):
            implied = judgement.implied
            if implied is not None and implied.coaxial is not None:
                define = judgement.columns.table.entry_define("YAW_COEF")
                message = coaxial_message(implied.coaxial, context.path)
                context.report(
                    cls, define.element.start, define.element.end, message, severity=Severity.INFO
                )
                continue
            faults = judgement.off_fit
            if implied is None or not faults:
                continue
            fault = entries_at_fault(implied, faults)
            if fault is None:
                continue
            column, detail = fault
            define = judgement.columns.table.entry_define(ARRAY_NAMES[column])
            context.report(cls, define.element.start, define.element.end, detail)


def coaxial_message(rotors: ImpliedRotors, path: str) -> str:
    """The thrust factors of the weaker rotor of each coaxial pair, grouped by factor, and where
    to declare them."""
    message = (
        weaker_rotors(rotors) + ": the table fits coaxial pairs with a weaker rotor (as a lower "
        "rotor in the upper one's wake is), not identical rotors; harmless if intended"
    )
    if not rotors.separable:
        message += " (with a uniform THRUST_COEF, read so that each pair shares one position)"
    groups = weaker_groups(rotors)
    if len(groups) == 1:
        ratio, weak = groups[0]
        factor = f"`thrust = {ratio}` for {'it' if len(weak) == 1 else 'them'}"
    else:
        factor = "their `thrust` factors"
    name = Path(path).name
    where = f"{name[:-4]}.geometry.toml" if name.endswith(".xml") else "a geometry file"
    return f"{message}; declare {factor} in {where} to have the table checked exactly"


def entries_at_fault(implied: Implied, faults: list[tuple[int, int]]) -> tuple[int, str] | None:
    """The column with the largest deviation from the best fit, and a message naming the
    entries ``faults`` off by more than ±1, with the cross-coupling the table makes on the
    layout read back."""
    import numpy as np  # noqa: PLC0415 (the mixing math, only for a table)

    from airlint.math import mixmath  # noqa: PLC0415 (the mixing math, only for a table)

    best = implied.best
    if best is None:
        return None
    errors = best.errors
    parts = []
    for column in range(4):
        wrong = [i for c, i in faults if c == column]
        if wrong:
            listed = ", ".join(f"[{i}] {errors[i][column]:+.0f}" for i in wrong)
            parts.append(f"{ARRAY_NAMES[column]} {listed}")
    if not parts:
        return None
    column = int(np.unravel_index(int(np.abs(errors).argmax()), errors.shape)[1])
    message = (
        f"no layout of identical rotors gives this table: the best fit ({best.normalization} "
        f"normalization, {best.model} model) differs at {'; '.join(parts)}"
    )
    readback = implied.readback
    xs, ys = readback.positions[:, 0], readback.positions[:, 1]
    moments = (
        mixmath.effectiveness(xs, ys, readback.spins)
        @ np.array(implied.values[:3], dtype=np.float64).T
    )
    worst = max(
        ((abs(moments[i][j] / moments[i][i]), i, j) for i in range(3) for j in range(3) if i != j),
        default=(0.0, 0, 0),
    )
    if worst[0] >= 0.05 and all(moments[i][i] > 0 for i in range(3)):
        share, axis, command = worst
        message += (
            f"; on the layout read back, a {AXES[command]} command also makes a {AXES[axis]} "
            f"moment {share:.0%} of a {AXES[axis]} command's"
        )
    return column, message
