"""AL207 thrust-inconsistent."""

from __future__ import annotations

from airlint.analysis.judgements import judge_tables
from airlint.analysis.repairs import alternatives, repair_fix
from airlint.findings import Severity
from airlint.rules.base import Context, FixAvailability, Rule


class ThrustInconsistent(Rule):
    """THRUST_COEF entries that no layout of identical rotors explains with the other columns.

    What it does: under the uniform-thrust convention every entry must be SCALE; under the 4-row
    model the thrust column must match the one the implied layout gives. It names the entries
    that do not, and what they should be. A table that coaxial rotors with thrust factors explain
    (a lower rotor in the upper one's wake) is AL203's, at info; one with a roll, pitch or yaw
    column that does not sum to zero, and no THRUST_COEF repair, is AL202's alone. When no
    entry can be named so, but one thrust entry is beyond SCALE and the others within it, that
    entry is named as probably a typo (and AL106 leaves it to this finding).

    Why it matters: a hand-lowered pair (``{256, 256, 230, 230}``) tilts the vehicle at every
    thrust change and fights the attitude loop.

    Failing example::

        <define name="THRUST_COEF" value="{ 256, 256, 230, 230 }"/>

    Passing example::

        <define name="THRUST_COEF" value="{ 256, 256, 256, 256 }"/>

    Fix safety: unsafe, and only when exactly one single-entry change makes the table fit a
    layout (see AL202); with a declared layout AL204 fixes the entries (safe).
    """

    code = "AL207"
    name = "thrust-inconsistent"
    severity = Severity.WARNING
    fix_availability = FixAvailability.SOMETIMES
    fix_applicability = "unsafe"

    @classmethod
    def check(cls, context: Context) -> None:
        for judgement in context.shared(judge_tables):
            implied = judgement.implied
            if implied is None:
                continue
            columns = judgement.columns
            thrust, scale = columns.values[3], columns.scale
            if len(set(thrust)) == 1:
                continue
            relevant = implied.relevant_repairs
            mine = [r for r in relevant if r.column == 3]
            if not implied.unexplained and not mine:
                continue
            if implied.sums and not mine:
                continue  # a roll, pitch or yaw column that does not sum to zero: AL202's
            define = columns.table.entry_define("THRUST_COEF")
            fix = None
            if mine and len(relevant) == 1:
                repair = mine[0]
                message = (
                    f"THRUST_COEF[{repair.index}] is {repair.old}; {repair.text} would make the "
                    "table fit a layout of identical rotors exactly"
                )
                fix = repair_fix(context.document, columns, repair)
            elif mine:
                message = "THRUST_COEF fits no layout of identical rotors; " + alternatives(
                    relevant
                )
            elif typos := judgement.thrust_typos:
                wrong = ", ".join(f"THRUST_COEF[{i}] is {thrust[i]}" for i in typos)
                message = (
                    f"{wrong}; roll, pitch and yaw fit a layout of identical rotors with "
                    f"uniform thrust, so {'it' if len(typos) == 1 else 'they'} should be "
                    f"{scale} (SCALE)"
                )
            else:
                message = (
                    "no layout of identical rotors explains THRUST_COEF together with the other "
                    "columns"
                )
                if 3 in judgement.beyond_scale:
                    index = judgement.beyond_scale[3]
                    message += (
                        f"; THRUST_COEF[{index}] = {thrust[index]} is beyond SCALE {scale}, the "
                        "column's other entries within it: probably a typo"
                    )
            context.report(cls, define.element.start, define.element.end, message, fix)
