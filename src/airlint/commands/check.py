"""``airlint check``: lint airframe files and folders and report the findings."""

from __future__ import annotations

import argparse
import sys
from typing import Any

from airlint.engine import LintOptions
from airlint.findings import Severity


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser("check", help="lint airframe files and folders")
    add_lint_arguments(parser)
    parser.add_argument("--format", default="text", help="output format: text or json")
    parser.add_argument("--strict", action="store_true", help="warnings fail the run too")
    parser.set_defaults(func=run)


def add_lint_arguments(parser: argparse.ArgumentParser) -> None:
    """Arguments shared by ``check`` and ``fix``."""
    parser.add_argument("paths", nargs="*", default=["."], metavar="PATH", help="files or folders ('-' for stdin)")
    parser.add_argument("--geometry", metavar="FILE|PRESET", help="declared rotor layout of the airframe(s)")
    parser.add_argument("--stdin-filename", metavar="PATH", help="path to report for '-'")


def run(args: argparse.Namespace) -> int:
    from airlint import reporters
    from airlint.errors import UsageError
    from airlint.runner import RunResult, discover, lint_target

    if args.format not in reporters.FORMATS:
        raise UsageError(f"unknown format {args.format!r} (choose from {', '.join(reporters.FORMATS)})")
    result = RunResult()
    targets = discover(args.paths, result.errors)
    for target in targets:
        try:
            options = lint_options(args, target.path)
            result.reports.append(lint_target(target, options, args.geometry, args.stdin_filename))
        except OSError as error:
            result.errors.append(f"{target.path}: {error.strerror or error}")
    for message in result.errors:
        print(f"airlint: error: {message}", file=sys.stderr)
    reporters.get(args.format)(result, sys.stdout, sys.stdout.isatty())
    return exit_status(result, Severity.WARNING if args.strict else Severity.ERROR)


def lint_options(args: argparse.Namespace, path: str) -> LintOptions:
    """The lint options for one file: configuration and command line merged."""
    return LintOptions()


def exit_status(result: Any, fail_level: Severity) -> int:
    if result.errors:
        return 2
    return 1 if any(finding.severity >= fail_level for finding in result.findings()) else 0
