"""``airlint fix``: apply fixes in place, byte-exactly, or print them as a diff."""

from __future__ import annotations

import argparse
import os
import sys
from dataclasses import dataclass, field, replace
from typing import TYPE_CHECKING, Any

from airlint import reporters
from airlint.commands.check import (
    add_lint_arguments,
    add_report_arguments,
    exit_status,
    folders_without_airframes,
    settings_from,
)
from airlint.errors import UsageError
from airlint.findings import Severity
from airlint.fixes import engine as fixer
from airlint.reporters.base import escape_path
from airlint.reporters.result import RunResult
from airlint.run.runner import declared_geometry, discover, load_geometry_spec, with_progress
from airlint.run.settings import Settings
from airlint.source.reading import read_capped

if TYPE_CHECKING:
    from airlint.fixes.engine import FixOptions, FixOutcome
    from airlint.rules.engine import FileReport
    from airlint.run.runner import Target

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


@dataclass
class _Totals:
    errors: list[str] = field(default_factory=list)
    outcomes: list[FixOutcome] = field(default_factory=list)
    levels: dict[str, Severity] = field(default_factory=dict)  # fail level of each file
    changed: int = 0


def run(args: argparse.Namespace) -> int:
    return _run(settings_from(args))


def _run(settings: Settings) -> int:

    totals = _Totals()
    settings.output_format()  # an unknown --format is a usage error up front
    targets = discover(settings.paths, totals.errors, not settings.no_ignore)
    if settings.geometry is not None:
        load_geometry_spec(settings.geometry)  # a bad --geometry is a usage error up front
    found: list[tuple[Target, FileReport]] = []
    for target in with_progress(targets, len(targets), "fixing"):
        before = len(totals.outcomes)
        _fix_target(settings, target, totals)
        if len(totals.outcomes) > before:
            found.append((target, totals.outcomes[-1].report))
    totals.errors += folders_without_airframes(settings.paths, found)
    _report(settings, targets, totals)
    if totals.errors:
        return 2
    if settings.diff or settings.exit_non_zero_on_fix:
        return 1 if totals.changed else 0
    result = RunResult([outcome.report for outcome in totals.outcomes])
    return exit_status(result, Severity.ERROR, totals.levels)


def _fix_target(settings: Settings, target: Target, totals: _Totals) -> None:

    path = (settings.stdin_filename or "-") if target.path == "-" else target.path
    try:
        lint = settings.lint_options(target.path)
        geometry = declared_geometry(path, settings.geometry, lint.geometry)
        lint = replace(
            lint, geometry=geometry, named=target.named, fix_request=settings.fix_request
        )
    except UsageError as error:
        totals.errors.append(f"{path}: {error}; not fixed")
        return
    options = fixer.FixOptions(lint, settings.unsafe_fixes, _consented(settings))
    try:
        if target.path == "-":
            outcome = _fix_stdin(settings, path, options)
        else:
            with fixer.locked(target.path, settings.max_file_size) as locked:
                fixer.remove_stale_temps(target.path)
                outcome = fixer.fix_bytes(locked.data, path, options)
                if outcome.changed and not settings.diff:
                    fixer.write_atomic(locked, outcome.data)
    except fixer.WriteError as error:
        totals.errors.append(f"{path}: not fixed: {error}; the original is unchanged")
        return
    except OSError as error:
        totals.errors.append(f"{path}: {error.strerror or error}")
        return
    totals.outcomes.append(outcome)
    totals.levels[outcome.report.path] = settings.fail_level(target.path)
    if outcome.error is not None:
        totals.errors.append(f"{path}: {outcome.error}; the file is unchanged")
    if outcome.changed:
        totals.changed += 1
        if settings.diff:
            _write_stdout(fixer.unified_diff(outcome.original, outcome.data, path))


def _consented(settings: Settings) -> frozenset[str]:
    """Unsafe fixes asked for by name: asking is consent, --unsafe-fixes is not needed."""
    request = settings.fix_request
    codes = {"AL602"} if request.normalization else set()
    return frozenset(codes | ({"AL603"} if request.expand_type else set()))


def _fix_stdin(settings: Settings, path: str, options: FixOptions) -> FixOutcome:

    data = read_capped(sys.stdin.buffer, settings.max_file_size)
    outcome = fixer.fix_bytes(data, path, options)
    if not settings.diff:
        _write_stdout(outcome.data)
    return outcome


def _write_stdout(data: bytes) -> None:
    sys.stdout.flush()
    sys.stdout.buffer.write(data)
    sys.stdout.buffer.flush()


def _report(settings: Settings, targets: list[Target], totals: _Totals) -> None:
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
