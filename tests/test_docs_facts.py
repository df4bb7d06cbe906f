"""Figures and lists the docs state that the code knows: each is checked against the code.

The rule codes the README's table covers, the options ``check`` and ``fix`` share and those only
``fix`` has, ``--max-file-size``'s default, the GitLab job's image, the commands the prose
says exit with a status, and the test counts and times bench/suite.py measured: a change to the
code that leaves the docs behind fails here.
"""

from __future__ import annotations

import argparse
import datetime
import importlib.util
import re
import sys
from pathlib import Path
from types import ModuleType

import pytest

from airlint.cli import build_parser
from airlint.commands.check import byte_count
from airlint.rules.base import load_all
from airlint.source.regular_files import DEFAULT_MAX_BYTES
from tests.conftest import ROOT
from tests.test_docs_examples import DOCUMENTS, blocks

README = (ROOT / "README.md").read_text(encoding="utf-8")


def _options(command: str) -> set[str]:
    parser = build_parser()
    for action in parser._actions:
        if isinstance(action, argparse._SubParsersAction):
            chosen: argparse.ArgumentParser = action.choices[command]
            return {
                option
                for item in chosen._actions
                for option in item.option_strings
                if option.startswith("--") and option != "--help"
            }
    raise AssertionError("no subcommands")


def _paragraph(text: str, start: str) -> str:
    """The paragraph of ``text`` that begins with ``start``."""
    at = text.index(start)
    end = text.find("\n\n", at)
    return text[at : end if end != -1 else len(text)]


def _long_options(text: str) -> set[str]:
    return set(re.findall(r"`(--[a-z][\w-]*)", text))


def test_the_readme_names_every_option_check_and_fix_share() -> None:
    shared = _options("check") & _options("fix")
    sentence = _paragraph(README, "`check` and `fix` share")
    sentence = sentence[: sentence.index("Exit status")]
    assert _long_options(sentence) == shared


def test_the_readme_names_every_option_of_fix_alone() -> None:
    row = next(line for line in README.splitlines() if line.startswith("| `airlint fix"))
    assert _long_options(row) == _options("fix") - _options("check")


def test_the_fix_options_table_lists_every_option_of_fix() -> None:
    fixing = (ROOT / "docs" / "fixing.md").read_text(encoding="utf-8")
    rows = [line for line in fixing.splitlines() if re.match(r"\| `--", line)]
    listed = set().union(*(_long_options(row.split(" | ")[0]) for row in rows))
    assert listed == _options("fix")


def test_the_readme_table_covers_every_rule_code() -> None:
    """The "What it checks" table's code ranges hold exactly the catalog's codes."""
    codes = list(load_all())
    covered: set[str] = set()
    for first, last in re.findall(r"^\| (AL\d{3})(?:–(AL\d{3}))? \|", README, re.M):
        last = last or first
        assert first in codes and last in codes, (first, last)
        covered |= {code for code in codes if first <= code <= last}
    assert covered == set(codes), sorted(set(codes) - covered)


def test_no_document_types_a_rule_count() -> None:
    for path in DOCUMENTS:
        counts = re.findall(r"\b(\d+) rules\b", path.read_text(encoding="utf-8"))
        assert all(int(count) == len(load_all()) for count in counts), (path.name, counts)


def test_the_max_file_size_default_is_the_code_s() -> None:
    stated = []
    for path in DOCUMENTS:
        text = path.read_text(encoding="utf-8")
        for mention in re.finditer(r"--max-file-size", text):
            found = re.search(r"default:? (\d+[KMG]?)\b", text[mention.end() : mention.end() + 300])
            if found:
                stated.append((path.name, found.group(1)))
    assert {"README.md", "safety.md"} <= {name for name, _ in stated}, stated
    assert all(byte_count(value) == DEFAULT_MAX_BYTES for _, value in stated), stated


def test_the_gitlab_job_names_its_image() -> None:
    ecosystem = ROOT / "docs" / "ecosystem.md"
    jobs = ["\n".join(b.body) for b in blocks(ecosystem) if "codequality" in "\n".join(b.body)]
    assert jobs
    for job in jobs:
        assert re.search(r"^  image: \S+", job, re.M), job


@pytest.mark.parametrize("path", DOCUMENTS, ids=lambda path: path.name)
def test_a_command_said_to_exit_with_a_status_is_shown_with_it(path: Path) -> None:
    """Prose such as "`airlint show x.xml …` exits with status 1" names a command that an
    example of the same document runs, with that status."""
    text = path.read_text(encoding="utf-8")
    shown: list[tuple[str, int]] = []
    for block in blocks(path):
        if block.language != "console":
            continue
        commands = [(i, line[2:]) for i, line in enumerate(block.body) if line.startswith("$ ")]
        for n, (at, command) in enumerate(commands):
            end = commands[n + 1][0] if n + 1 < len(commands) else len(block.body)
            output = [line for line in block.body[at + 1 : end] if line.strip()]
            last = re.fullmatch(r"\[(\d+)\]", output[-1]) if output else None
            shown.append((command, int(last.group(1)) if last else 0))
    for claim in re.finditer(r"`([^`]+?)\s*…`\s+exits with status (\d+)", text):
        prefix, status = claim.group(1), int(claim.group(2))
        assert any(c.startswith(prefix) and s == status for c, s in shown), claim.group(0)


def _suite_script() -> ModuleType:
    spec = importlib.util.spec_from_file_location("bench_suite", ROOT / "bench" / "suite.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules["bench_suite"] = module
    spec.loader.exec_module(module)
    return module


def test_the_readme_states_the_suite_as_the_script_measured_it() -> None:
    """The test counts and times are bench/suite.py's lines, dated: the fast loop's always,
    the whole suite's once it was measured."""
    suite = _suite_script()
    block = suite.readme_block(README)
    runs = suite.parse(block)
    assert "fast" in runs and set(runs) <= {"full", "fast"}
    assert suite.render(runs) == block
    for measured in runs.values():
        assert datetime.date.fromisoformat(measured.date) <= datetime.date.today()
    if "full" in runs:  # the fast loop leaves the slow tests out
        assert runs["fast"].passed < runs["full"].passed


def test_the_suite_script_reads_back_what_it_writes() -> None:
    suite = _suite_script()
    measured = suite.Measured("fast", 1630, 12, 0, 101.4, "2026-12-23", 2, "3.11.7", 1.25)
    line = measured.sentence()
    assert "1642 tests (1630 passed, 12 skipped) in 1 min 41 s, measured 2026-12-23" in line
    assert suite.parse(line) == {
        "fast": suite.Measured("fast", 1630, 12, 0, 101, "2026-12-23", 2, "3.11.7", 1.2)
    }
    with pytest.raises(ValueError):
        suite.parse(line.replace("1642 tests", "1643 tests"))
