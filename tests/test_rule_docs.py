"""docs/rules.md is generated from the rule docstrings; their reStructuredText markup reads as
plain text in a terminal and in SARIF, and as Markdown in the docs."""

from __future__ import annotations

import json

import pytest

from airlint.commands.rule import rules_page
from airlint.reporters import ruledoc
from airlint.rules.base import load_all
from tests.conftest import FIXTURES, ROOT, run_cli

PAGE = ROOT / "docs" / "rules.md"
REGENERATE = "airlint rule --all --format markdown > docs/rules.md"

DOC = """Summary with ``code``.

What it does: reads ``<define name="X">`` and
``wraps`` lines.

Failing example (with ``--flag``)::

    <a x="1"/>

    <b/>

Passing example:

::

    <c/>

Fix safety: none."""


def test_docs_rules_md_is_up_to_date() -> None:
    assert PAGE.read_text(encoding="utf-8") == rules_page(load_all()), (
        f"docs/rules.md is stale; regenerate it with `{REGENERATE}`"
    )


def test_the_page_is_what_the_command_prints(capsys: pytest.CaptureFixture[str]) -> None:
    status, out, _ = run_cli(capsys, "rule", "--all", "--format", "markdown")
    assert status == 0 and out == rules_page(load_all())


def test_plain_text_drops_the_markup() -> None:
    assert ruledoc.plain(DOC) == (
        "Summary with code.\n\n"
        'What it does: reads <define name="X"> and\nwraps lines.\n\n'
        "Failing example (with --flag):\n\n"
        '    <a x="1"/>\n\n    <b/>\n\n'
        "Passing example:\n\n"
        "    <c/>\n\n"
        "Fix safety: none."
    )


def test_markdown_keeps_code_and_fences_blocks() -> None:
    assert ruledoc.markdown(DOC) == (
        "Summary with `code`.\n\n"
        'What it does: reads `<define name="X">` and\n`wraps` lines.\n\n'
        "Failing example (with `--flag`):\n\n"
        '```xml\n<a x="1"/>\n\n<b/>\n```\n\n'
        "Passing example:\n\n"
        "```xml\n<c/>\n```\n\n"
        "Fix safety: none."
    )


def test_no_markup_reaches_the_terminal_or_sarif(capsys: pytest.CaptureFixture[str]) -> None:
    for code in load_all():
        out = run_cli(capsys, "rule", code)[1]
        assert "``" not in out and "::\n" not in out, code
    out = run_cli(capsys, "check", "--format", "sarif", str(FIXTURES / "eco_clean.xml"))[1]
    rules = json.loads(out)["runs"][0]["tool"]["driver"]["rules"]
    for rule in rules:
        for text in (rule["shortDescription"], rule["fullDescription"], rule["help"]):
            assert "``" not in text["text"] and "::\n" not in text["text"], rule["id"]
