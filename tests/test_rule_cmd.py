"""``airlint rule CODE`` and ``airlint rule --all``."""

from __future__ import annotations

import pytest

from airlint.reporters import ruledoc
from airlint.rules.base import load_all, rule_names
from tests.conftest import run_cli

SECTIONS = ("What it does:", "Why it matters:", "Failing example", "Passing example", "Fix safety:")


def test_rule_prints_its_documentation(capsys: pytest.CaptureFixture[str]) -> None:
    status, out, err = run_cli(capsys, "rule", "AL900")
    assert (status, err) == (0, "")
    lines = out.splitlines()
    rule = load_all()["AL900"]
    assert (rule.fix_availability.value, rule.fix_applicability) == ("sometimes", "safe")
    fix = "Fix: sometimes (safe)"
    assert lines[:4] == ["AL900 unused-suppression", "Default severity: warning", fix, ""]
    assert lines[4] == ruledoc.plain(rule.summary())
    assert all(section in out for section in SECTIONS)
    assert "    <!-- airlint: disable=AL107 kept from an old table -->" in out


def test_rule_by_name_and_lower_case(capsys: pytest.CaptureFixture[str]) -> None:
    expected = run_cli(capsys, "rule", "AL107")[1]
    assert run_cli(capsys, "rule", "al107")[1] == expected
    assert run_cli(capsys, "rule", "duplicate-define")[1] == expected


def test_rule_all_lists_the_catalog(capsys: pytest.CaptureFixture[str]) -> None:
    status, out, _ = run_cli(capsys, "rule", "--all")
    rules = load_all()
    lines = out.splitlines()
    assert status == 0 and len(lines) == len(rules)
    for line, (code, rule) in zip(lines, rules.items()):
        assert line.split()[:3] == [code, rule.name, rule.severity.label]
        assert line.endswith(ruledoc.plain(rule.summary()))
    marked = [rule for rule in rules.values() if "``" in rule.summary()]
    assert marked and "``" not in out  # the reST markup is rendered, as `rule CODE` does


def test_rule_all_with_a_code_says_to_give_either(capsys: pytest.CaptureFixture[str]) -> None:
    status, out, err = run_cli(capsys, "rule", "--all", "AL204")
    assert (status, out) == (2, "")
    assert err == (
        "airlint: error: --all lists every rule, and AL204 names one: give either, not both "
        "(airlint rule AL204 explains that rule)\n"
    )


def test_rule_names_are_the_names_of_the_rule_modules() -> None:
    assert rule_names() == {rule.name: code for code, rule in load_all().items()}


@pytest.mark.parametrize("argv", [["AL999"], ["nonsense"], [], ["AL107", "--all"]])
def test_rule_usage_errors(capsys: pytest.CaptureFixture[str], argv: list[str]) -> None:
    status, out, err = run_cli(capsys, "rule", *argv)
    assert status == 2 and out == "" and err.startswith("airlint: error: ")


def test_every_rule_is_documented() -> None:
    for code, rule in load_all().items():
        documentation = rule.documentation()
        missing = [section for section in SECTIONS if section not in documentation]
        assert not missing, f"{code} lacks {missing}"
        assert rule.name and rule.summary().endswith(".")
