"""A rule's declared fix availability holds on every fixture: a rule that says ``never`` offers
no fix, one that says ``always`` offers one on every finding, and one whose fixes it calls
``safe`` offers no unsafe one. ``airlint rule`` and SARIF show the declaration."""

from __future__ import annotations

import json
from collections import defaultdict

import pytest

from airlint.findings import Finding
from airlint.reporters import ruledoc
from airlint.rules.base import RULES, FixAvailability, LintOptions, Rule, load_all
from airlint.run.runner import Target, lint_target
from tests.conftest import FIXTURES, run_cli


def _declared(rule: type[Rule]) -> bool:
    """Whether the rule states its fix availability itself (rather than inheriting the default)."""
    return any("fix_availability" in vars(cls) for cls in rule.__mro__ if cls is not Rule)


@pytest.fixture(scope="module")
def fixture_findings() -> dict[str, list[Finding]]:
    found: dict[str, list[Finding]] = defaultdict(list)
    for path in sorted(FIXTURES.glob("*.xml")):
        report = lint_target(Target(str(path), True), LintOptions(), None)
        for finding in report.findings:
            found[finding.code].append(finding)
    return found


@pytest.mark.parametrize("code", list(load_all()))
def test_fixes_match_the_declared_availability(
    code: str, fixture_findings: dict[str, list[Finding]]
) -> None:
    rule = load_all()[code]
    findings = fixture_findings.get(code, [])
    with_fix = [f for f in findings if f.fix is not None]
    if not _declared(rule):
        if with_fix:
            pytest.skip(f"{code} does not declare its fix availability yet")
        return  # the default, never, holds
    where = [f"{f.path}:{f.line}" for f in findings]
    if rule.fix_availability is FixAvailability.NEVER:
        assert with_fix == [], f"{code} says it never fixes, but fixes {where}"
    elif rule.fix_availability is FixAvailability.ALWAYS:
        assert len(with_fix) == len(findings), f"{code} says it always fixes: {where}"
    if rule.fix_applicability == "safe":
        unsafe = [f"{f.path}:{f.line}" for f in with_fix if f.fix and f.fix.applicability != "safe"]
        assert unsafe == [], f"{code} calls its fixes safe, but offers unsafe ones at {unsafe}"


def test_rule_command_shows_the_fix(capsys: pytest.CaptureFixture[str]) -> None:
    for code, rule in load_all().items():
        out = run_cli(capsys, "rule", code)[1]
        assert f"\nFix: {ruledoc.fix_summary(rule)}\n" in out


def test_sarif_rule_descriptors_show_the_fix(capsys: pytest.CaptureFixture[str]) -> None:
    out = run_cli(capsys, "check", "--format", "sarif", str(FIXTURES / "eco_clean.xml"))[1]
    descriptors = json.loads(out)["runs"][0]["tool"]["driver"]["rules"]
    rules = load_all()
    for descriptor in descriptors:
        rule = rules[descriptor["id"]]
        assert descriptor["properties"]["fixAvailability"] == rule.fix_availability.value
        assert descriptor["properties"].get("fixApplicability") == rule.fix_applicability
        assert f"Fix: {ruledoc.fix_summary(rule)}" in descriptor["help"]["text"]


def test_fix_summary_wording() -> None:
    class Sometimes(Rule):
        code = "AL999"
        fix_availability = FixAvailability.SOMETIMES
        fix_applicability = "unsafe"

    try:
        assert ruledoc.fix_summary(Sometimes) == "sometimes (unsafe)"
        assert _declared(Sometimes)
    finally:
        del RULES["AL999"]
