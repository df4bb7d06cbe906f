"""AL405 indi-name-sign: a rotor's G1_ROLL or G1_PITCH sign contradicts its servo's name."""

from __future__ import annotations

from airlint.findings import Severity
from airlint.model.indi import IndiTable
from airlint.model.wiring import Wiring
from airlint.rules.base import Context, FixAvailability, Rule
from airlint.rules.indi.shared import indi_of
from airlint.rules.wiring.shared import wiring_of


class IndiNameSign(Rule):
    """A rotor's G1_ROLL or G1_PITCH sign contradicts the position named by the servo it drives.

    What it does: for ``<set servo="S" value="… actuators_pprz[j] …"/>`` with j not a servo, the
    position of S's name (see :mod:`airlint.positions`) is compared with G1_ROLL[j] (left > 0)
    and G1_PITCH[j] (front > 0). Zeros and names without a position are not judged.

    Names do not mean body-frame positions on tail-sitters and rotated frames. Declare the layout
    instead of silencing the rule: with ``--geometry`` or a sidecar ``<stem>.geometry.toml``, a
    servo's position comes from the rotor of that ``name`` (case-insensitive), and servos the
    geometry does not name are not judged by their names.

    Why it matters: a sign error in G1 is an immediate flip in INDI.

    Failing example::

        <define name="G1_ROLL" value="{-20, 20, 20, -20}"/>
        <set servo="FL" value="actuators_pprz[0]"/>

    Passing example::

        <define name="G1_ROLL" value="{20, -20, -20, 20}"/>
        <set servo="FL" value="actuators_pprz[0]"/>

    Fix safety: no automatic fix.
    """

    code = "AL405"
    name = "indi-name-sign"
    severity = Severity.WARNING
    fix_availability = FixAvailability.NEVER

    @classmethod
    def check(cls, context: Context) -> None:
        table = context.shared(indi_of)
        if table is not None:
            _check_names(context, table, context.shared(wiring_of))


def _check_names(context: Context, table: IndiTable, wiring: Wiring) -> None:
    positions = table.rotor_servo_positions(wiring)
    for reference, actuator in table.rotor_references(wiring):
        where = table.position(actuator)
        if where is None:
            continue
        for servo in reference.servos:
            named = positions.get(servo)
            if named is not None and named.contradicts(where):
                context.report(
                    IndiNameSign,
                    reference.start,
                    reference.end,
                    f"servo {servo} is {named.label} {wiring.namer.source}, but it is INDI "
                    f"actuator {actuator}, which {table.describe(actuator)} place {where.label}",
                )
