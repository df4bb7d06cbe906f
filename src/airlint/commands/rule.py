"""``airlint rule CODE``: explain a rule; ``airlint rule --all``: list the catalog."""

from __future__ import annotations

import argparse
from typing import Any

from airlint.errors import UsageError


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
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    from airlint.rules.base import load_all

    rules = load_all()
    if args.all == (args.code is not None):
        raise UsageError("give a rule code or --all")
    if args.all:
        width = max(len(rule.name) for rule in rules.values())
        for code, rule in rules.items():
            print(f"{code}  {rule.name:<{width}}  {rule.severity.label:<7}  {rule.summary()}")
        return 0
    wanted = args.code.strip()
    found = rules.get(wanted.upper()) or next(
        (rule for rule in rules.values() if rule.name == wanted.lower()), None
    )
    if found is None:
        raise UsageError(f"unknown rule {wanted!r} (airlint rule --all lists them)")
    print(f"{found.code} {found.name}")
    print(f"Default severity: {found.severity.label}")
    print()
    print(found.documentation())
    return 0
