"""``airlint rule CODE``: explain a rule; ``airlint rule --all``: list the catalog.

``airlint rule --all --format markdown`` writes the whole reference, ``docs/rules.md``.
"""

from __future__ import annotations

import argparse
from typing import Any

from airlint.errors import UsageError
from airlint.reporters import ruledoc
from airlint.rules.base import Rule, load_all

RULES_PAGE_HEADER = """# Rules

<!-- Generated from the rule docstrings by `airlint rule --all --format markdown > docs/rules.md`;
edit the docstrings, not this page. -->

Every rule has a stable code and name, a default severity (change it with the `severity`
configuration table) and documentation: `airlint rule CODE` prints it in a terminal."""


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "rule",
        help="explain a rule, or list them all",
        description="Print a rule's documentation: code, name, default severity, what it does, "
        "why it matters, failing and passing examples, and fix safety.",
    )
    parser.add_argument(
        "code", nargs="?", metavar="CODE", help="rule code (AL203) or name (inconsistent-yaw)"
    )
    parser.add_argument(
        "--all", action="store_true", help="list every rule with its severity and summary"
    )
    parser.add_argument(
        "--format",
        choices=("text", "markdown"),
        default="text",
        help="text for a terminal (default), or markdown (with --all: the docs/rules.md page)",
    )
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    rules = load_all()
    if args.all and args.code is not None:
        raise UsageError(
            f"--all lists every rule, and {args.code} names one: give either, not both "
            f"(airlint rule {args.code} explains that rule)"
        )
    if not args.all and args.code is None:
        raise UsageError("give a rule CODE or name to explain, or --all to list every rule")
    if args.all:
        if args.format == "markdown":
            print(rules_page(rules), end="")
            return 0
        width = max(len(rule.name) for rule in rules.values())
        for code, rule in rules.items():
            print(
                f"{code}  {rule.name:<{width}}  {rule.severity.label:<7}  {ruledoc.plain(rule.summary())}"
            )
        return 0
    wanted = args.code.strip()
    found = rules.get(wanted.upper()) or next(
        (rule for rule in rules.values() if rule.name == wanted.lower()), None
    )
    if found is None:
        raise UsageError(f"unknown rule {wanted!r} (airlint rule --all lists them)")
    if args.format == "markdown":
        print(rule_section(found))
        return 0
    print(f"{found.code} {found.name}")
    print(f"Default severity: {found.severity.label}")
    print(f"Fix: {ruledoc.fix_summary(found)}")
    print()
    print(ruledoc.plain(found.documentation()))
    return 0


def rule_section(rule: type[Rule]) -> str:
    """One rule's part of docs/rules.md."""
    return (
        f"## {rule.code} {rule.name}\n\n"
        f"Default severity: {rule.severity.label}. Fix: {ruledoc.fix_summary(rule)}.\n\n"
        f"{ruledoc.markdown(rule.documentation())}\n"
    )


def rules_page(rules: dict[str, type[Rule]]) -> str:
    """docs/rules.md: an index of every rule, then each rule's documentation."""
    lines = [RULES_PAGE_HEADER, "", "| code | name | severity | summary |", "|---|---|---|---|"]
    lines += [
        f"| [{code}](#{code.lower()}-{rule.name}) | `{rule.name}` | {rule.severity.label}"
        f" | {_cell(ruledoc.markdown(rule.summary()))} |"
        for code, rule in rules.items()
    ]
    return "\n".join(lines) + "\n\n" + "\n".join(rule_section(rule) for rule in rules.values())


def _cell(text: str) -> str:
    return text.replace("|", "\\|")
