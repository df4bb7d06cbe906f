"""``airlint fix``: apply fixes in place, byte-exactly, or print them as a diff."""

from __future__ import annotations

import argparse
import io
import os
import re
import secrets
import sys
import textwrap
from typing import Any

from airlint import reporters
from airlint.commands.check import add_lint_arguments, add_report_arguments, settings_from
from airlint.reporters.base import Reporter, escape_path
from airlint.run.fixing import FileFixed, FixRun, fix_files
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
    printer = _Printer(settings)
    write = _write_diff if settings.diff else _write_stdout
    totals = fix_files(settings, sys.stdin.buffer, write, printer.add)
    printer.finish(totals)
    if totals.errors:
        return 2
    if settings.diff or settings.exit_non_zero_on_fix:
        return 1 if totals.changed else 0
    return 1 if totals.failing else 0


def _write_stdout(data: bytes) -> None:
    sys.stdout.flush()
    sys.stdout.buffer.write(data)
    sys.stdout.buffer.flush()


def _write_diff(diff: bytes) -> None:
    _write_stdout(_commands_stopped(diff))


_COMMAND_LINE_RE = re.compile(rb"^[ \t]*::", re.MULTILINE)


def _commands_stopped(diff: bytes) -> bytes:
    """In a GitHub Actions log a line that starts with ``::`` (after blanks) is a workflow
    command, and a diff's context line may: there, such a diff is written between
    ``::stop-commands::TOKEN`` and ``::TOKEN::``, which GitHub reads as "no commands in
    between" and ``git apply`` and ``patch`` skip as lines outside a patch. The token is
    drawn anew, so the diff cannot end the stop itself."""
    if os.environ.get("GITHUB_ACTIONS") != "true" or not _COMMAND_LINE_RE.search(diff):
        return diff
    token = secrets.token_hex(16).encode()
    return b"::stop-commands::" + token + b"\n" + diff + b"::" + token + b"::\n"


MIGRATION_CODE = "AL109"
_PARTS_RE = re.compile(r"; (?=(?:did|refused|left undone): )")


def _explained(path: str, line: int, message: str) -> list[str]:
    """A migration for stderr: its target, then what it did, refused and left for the user to
    check before flying (gain factors, disarmed values), one part a paragraph."""
    head, *parts = _PARTS_RE.split(escape_path(message, percent=False))
    lines = [f"airlint: migration: {path}:{line}: {MIGRATION_CODE} {head}"]
    for part in parts:
        lines.append(
            textwrap.fill(
                part,
                100,
                initial_indent="  ",
                subsequent_indent="    ",
                break_long_words=False,  # paths and calls stay whole
                break_on_hyphens=False,
            )
        )
    return lines


class _Printer:
    """What ``fix`` prints, file by file as each is done: the fixes applied (--show-fixes),
    the fixes refused, the findings that remain, then the errors and a summary line.

    Each stream gets them in that order over the whole run. The remaining findings go to
    standard output as they come, unless the list of fixes applied goes there too (it comes
    first), or they go to standard error (after the refused fixes): then their text is held
    until the end. A line per fix is kept until the end, never a file's bytes.
    """

    def __init__(self, settings: Settings) -> None:
        self.settings = settings
        self.format = settings.output_format()
        to_stdout = not settings.diff and "-" not in settings.paths
        self.stream = sys.stdout if to_stdout else sys.stderr
        self.listing = self.stream if self.format in ("text", "concise") else sys.stderr
        self.fixes: list[str] = []
        self.migrations: list[str] = []
        self.refusals: list[str] = []
        self.held: io.StringIO | None = None
        self.reporter: Reporter | None = None
        if not settings.diff:
            if not to_stdout or (settings.show_fixes and self.listing is self.stream):
                self.held = io.StringIO()
            color = self.stream.isatty() and "NO_COLOR" not in os.environ
            self.reporter = reporters.start(self.format, self.held or self.stream, color)
            self.reporter.fix_hints = False  # the summary says what was fixed and left out

    def add(self, fix: FileFixed) -> None:
        path = escape_path(fix.path)
        if self.settings.show_fixes:
            self.fixes += (
                f"{path}:{applied.line}: {applied.codes} "
                f"{escape_path(applied.fix.message, percent=False)}"
                for applied in fix.applied
            )
        else:  # a migration is always explained where the user looks, with --diff too
            for applied in fix.applied:
                if MIGRATION_CODE in applied.codes.split(","):
                    self.migrations += _explained(path, applied.line, applied.fix.message)
        for refused in fix.refused:  # a refused fix is always said, with what it would bring
            codes = ",".join(sorted({finding.code for finding in refused.findings}))
            self.refusals.append(
                f"airlint: note: {path}:{refused.line}: {codes} fix not applied: "
                f"{escape_path(refused.reason, percent=False)}"
            )
        if self.reporter is not None:
            self.reporter.add(fix.report)

    def finish(self, totals: FixRun) -> None:
        for line in self.fixes:
            print(line, file=self.listing)
        for line in self.migrations:
            print(line, file=sys.stderr)
        for line in self.refusals:
            print(line, file=sys.stderr)
        reporter = self.reporter
        if reporter is not None and (reporter.checked or self.format not in ("text", "concise")):
            reporter.finish([])
            if self.held is not None:
                self.stream.write(self.held.getvalue())
        for message in totals.errors:
            print(f"airlint: error: {escape_path(message, percent=False)}", file=sys.stderr)
        if not totals.read:
            return  # nothing was read: no summary of zero fixes
        fixed, changed, hidden = totals.fixed, totals.changed, totals.hidden_unsafe
        verb = "Would fix" if self.settings.diff else "Fixed"
        line = (
            f"airlint: {verb} {fixed} finding{'s' if fixed != 1 else ''} in {changed} "
            f"file{'s' if changed != 1 else ''}"
        )
        if hidden:
            line += f"; {hidden} unsafe fix{'es' if hidden != 1 else ''} left out (--unsafe-fixes)"
        print(line, file=sys.stderr)
