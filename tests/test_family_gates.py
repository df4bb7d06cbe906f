"""The rule catalog is read without importing the rules, and a family skipped by its gate could
have reported nothing: linting with the gates gives the findings of linting with none."""

from __future__ import annotations

import importlib
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from airlint.fixers.request import FixRequest
from airlint.rules import linting
from airlint.rules.base import (
    FAMILIES,
    RULES,
    LintOptions,
    family_codes,
    family_package,
    rule_codes,
)
from airlint.rules.linting import lint_bytes
from tests.conftest import FIXTURES, corpus_files

GATED = ("structure", "geometry", "indi", "nps", "presets")
OPTIONS = (
    LintOptions(),
    LintOptions(normalization="wiki", fix_request=FixRequest(expand_type=True, prefer="table")),
)


def test_each_family_lists_the_modules_of_its_folder() -> None:
    for family in FAMILIES:
        package = family_package(family)
        folder = Path(package.__file__ or "").parent
        assert list(package.MODULES) == sorted(p.stem for p in folder.glob("al[0-9]*.py"))


def test_each_listed_module_holds_the_rule_of_its_code() -> None:
    for family in FAMILIES:
        for module_name, code in zip(family_package(family).MODULES, family_codes(family)):
            module = importlib.import_module(f"airlint.rules.{family}.{module_name}")
            mine = [rule for rule in vars(module).values() if getattr(rule, "code", None)]
            assert {rule.code for rule in mine} == {code}
            assert RULES[code].family() == family
    assert list(rule_codes()) == sorted(RULES)


def test_only_the_gated_families_have_a_gate() -> None:
    assert [f for f in FAMILIES if hasattr(family_package(f), "applies")] == list(GATED)


def _findings(data: bytes, path: str, options: LintOptions) -> list[tuple[object, ...]]:
    report = lint_bytes(data, path, options)
    return [(f.code, f.start, f.end, f.severity, f.message, f.fix) for f in report.findings] + [
        (report.skipped, sorted(report.notes))
    ]


def _assert_gates_lose_nothing(data: bytes, path: str) -> None:
    for options in OPTIONS:
        gated = _findings(data, path, options)
        with pytest.MonkeyPatch.context() as patch:
            patch.setattr(linting, "applies", lambda _family, _context: True)
            assert _findings(data, path, options) == gated, path


@pytest.mark.slow
def test_the_gates_lose_no_finding_on_the_fixtures() -> None:
    for path in sorted(FIXTURES.glob("*.xml")):
        _assert_gates_lose_nothing(path.read_bytes(), str(path))


def test_a_gate_that_skips_too_much_is_seen() -> None:
    """The comparison above can fail: a gate that never opens loses the INDI fixture's finding."""
    data = (FIXTURES / "AL402_rotor_signs_fail.xml").read_bytes()
    gated = _findings(data, "a.xml", LintOptions())
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(linting, "applies", lambda family, _context: family != "indi")
        assert _findings(data, "a.xml", LintOptions()) != gated


@pytest.mark.slow
@settings(max_examples=120, deadline=None)
@given(
    name=st.sampled_from(sorted(p.name for p in FIXTURES.glob("AL[1-6]*.xml"))),
    mutations=st.lists(
        st.tuples(st.integers(0, 10_000), st.integers(0, 40), st.binary(max_size=12)),
        max_size=3,
    ),
)
def test_the_gates_lose_no_finding_on_mangled_fixtures(
    name: str, mutations: list[tuple[int, int, bytes]]
) -> None:
    data = (FIXTURES / name).read_bytes()
    for position, length, insert in mutations:
        position %= len(data) + 1
        data = data[:position] + insert + data[position + length :]
    _assert_gates_lose_nothing(data, name)


@pytest.mark.slow
def test_the_gates_lose_no_finding_on_the_corpus() -> None:
    for path in corpus_files():
        if path.suffix == ".xml":
            _assert_gates_lose_nothing(path.read_bytes(), str(path))
