"""``airlint fix``: apply fixes in place, byte-exactly, or print them as a diff."""

from __future__ import annotations

import argparse
import os
import sys
from typing import Any

from airlint import reporters
from airlint.commands.check import add_lint_arguments, add_report_arguments, settings_from
from airlint.findings import Severity
from airlint.reporters.base import escape_path
from airlint.reporters.result import RunResult
from airlint.run.checking import exit_status
from airlint.run.fixing import FixRun, fix_files
from airlint.run.runner import Target
from airlint.run.settings import Settings

_NORMALIZATIONS = ("paparazzi", "wiki", "per-axis")  # = mixmath.NORMALIZATIONS (kept light)


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "fix",
        help="apply fixes to airframe files in place",
        description="Apply the safe fixes of the enabled rules in place, changing no other byte "
        "(in the current folder when no PATH is given). Unsafe fixes (which change behaviour; "
        "each message says how) need --unsafe-fixes, except those asked for by name: "
        "--normalization (AL602) and --expand-type (AL603).",
    )
    add_lint_arguments(parser)
    add_report_arguments(parser)
    parser.add_argument(
        "--unsafe-fixes",
        action="store_true",
        help="also apply unsafe fixes (migrations, SCALE, TYPE versus table, ...)",
    )
    parser.add_argument(
        "--diff",
        action="store_true",
        help="write nothing; print a unified diff (for git apply); exit 1 if there is one",
    )
    parser.add_argument(
        "--show-fixes",
        action="store_true",
        help="list the fixes applied, as path:line: CODE message",
    )
    parser.add_argument(
        "--exit-non-zero-on-fix", action="store_true", help="exit 1 when a file was changed"
    )
    parser.add_argument(
        "--normalization",
        choices=_NORMALIZATIONS,
        help="re-normalize explicit tables to this convention (AL602; unsafe, applied as asked)",
    )
    parser.add_argument(
        "--prefer",
        choices=("type", "table"),
        default="type",
        help="for TYPE together with a table (AL103): keep TYPE, what the build "
        "uses (default), or keep the table",
    )
    parser.add_argument(
        "--expand-type",
        action="store_true",
        help="write a preset TYPE out as its explicit table (AL603; unsafe, applied as asked)",
    )
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    return _run(settings_from(args))


def _run(settings: Settings) -> int:
    totals = fix_files(settings, sys.stdin.buffer, _write_stdout)
    _report(settings, totals.targets, totals)
    if totals.errors:
        return 2
    if settings.diff or settings.exit_non_zero_on_fix:
        return 1 if totals.changed else 0
    result = RunResult([outcome.report for outcome in totals.outcomes])
    return exit_status(result, Severity.ERROR, totals.levels)


def _write_stdout(data: bytes) -> None:
    sys.stdout.flush()
    sys.stdout.buffer.write(data)
    sys.stdout.buffer.flush()


def _report(settings: Settings, targets: list[Target], totals: FixRun) -> None:
    """Fixes applied (--show-fixes), remaining findings, errors and a summary line."""

    to_stdout = not settings.diff and not any(target.path == "-" for target in targets)
    stream = sys.stdout if to_stdout else sys.stderr
    format_name = settings.output_format()
    if settings.show_fixes:
        listing = stream if format_name in ("text", "concise") else sys.stderr
        for outcome in totals.outcomes:
            for applied in outcome.applied:
                print(
                    f"{escape_path(outcome.path)}:{applied.line}: {applied.codes} "
                    f"{escape_path(applied.fix.message, percent=False)}",
                    file=listing,
                )
    for outcome in totals.outcomes:  # a refused fix is always said, with what it would bring
        for refused in outcome.refused:
            codes = ",".join(sorted({finding.code for finding in refused.findings}))
            print(
                f"airlint: note: {escape_path(outcome.path)}:{refused.line}: {codes} fix not "
                f"applied: {escape_path(refused.reason, percent=False)}",
                file=sys.stderr,
            )
    result = RunResult([outcome.report for outcome in totals.outcomes])
    if not settings.diff and (result.checked or format_name not in ("text", "concise")):
        color = stream.isatty() and "NO_COLOR" not in os.environ
        reporters.get(format_name)(result, stream, color)
    for message in totals.errors:
        print(f"airlint: error: {escape_path(message, percent=False)}", file=sys.stderr)
    if not totals.outcomes:
        return  # nothing was read: no summary of zero fixes
    fixed = sum(len(applied.findings) for o in totals.outcomes for applied in o.applied)
    verb = "Would fix" if settings.diff else "Fixed"
    line = (
        f"airlint: {verb} {fixed} finding{'s' if fixed != 1 else ''} in {totals.changed} "
        f"file{'s' if totals.changed != 1 else ''}"
    )
    hidden = sum(outcome.hidden_unsafe for outcome in totals.outcomes)
    if hidden:
        line += f"; {hidden} unsafe fix{'es' if hidden != 1 else ''} left out (--unsafe-fixes)"
    print(line, file=sys.stderr)
