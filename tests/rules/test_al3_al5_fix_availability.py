"""Fix availability and applicability of the cross-check rules (AL3xx, AL4xx, AL5xx) are true.

Each rule states whether its findings come with a fix (never, sometimes, always) and how safe
that fix is; this checks the table, and that every fixture finding agrees with it.
"""

from __future__ import annotations

import pytest

from airlint.rules.base import RULES, FixAvailability, load_all
from tests.conftest import FIXTURES
from tests.rules.crosscheck import CROSS_CHECK_PREFIXES, lint

NEVER, SOMETIMES = FixAvailability.NEVER, FixAvailability.SOMETIMES
EXPECTED = {
    "AL301": (SOMETIMES, "unsafe"),
    "AL302": (NEVER, None),
    "AL303": (SOMETIMES, "unsafe"),
    "AL304": (SOMETIMES, "unsafe"),
    "AL305": (SOMETIMES, "unsafe"),  # safe on a free motor index; displayed as the least safe
    "AL306": (NEVER, None),
    "AL307": (NEVER, None),
    "AL308": (NEVER, None),
    "AL309": (NEVER, None),
    "AL401": (SOMETIMES, "unsafe"),
    "AL402": (NEVER, None),
    "AL403": (NEVER, None),
    "AL404": (NEVER, None),
    "AL405": (NEVER, None),
    "AL501": (NEVER, None),
    "AL502": (NEVER, None),
    "AL503": (NEVER, None),
}


def test_every_cross_check_rule_states_its_fix() -> None:
    load_all()
    codes = sorted(code for code in RULES if code.startswith(CROSS_CHECK_PREFIXES))
    assert codes == sorted(EXPECTED)
    for code in codes:
        rule = RULES[code]
        assert (rule.fix_availability, rule.fix_applicability) == EXPECTED[code], code


@pytest.mark.parametrize(
    "name",
    sorted(
        path.name
        for path in FIXTURES.glob("*.xml")
        if path.name.startswith(("AL3", "AL4", "AL5", "wiring_", "nps_", "indi_"))
    ),
)
def test_fixture_findings_agree_with_the_stated_fix(name: str) -> None:
    load_all()
    for finding in lint(name):
        rule = RULES[finding.code]
        if finding.fix is None:
            assert rule.fix_availability is not FixAvailability.ALWAYS, finding.code
            continue
        assert rule.fix_availability is not NEVER, finding.code
        if finding.fix.applicability == "unsafe":
            assert rule.fix_applicability == "unsafe", finding.code
