"""``airlint check``: lint airframe files and folders and report the findings."""

from __future__ import annotations

import argparse
import os
import sys
from typing import Any

from airlint import reporters
from airlint.errors import UsageError
from airlint.fixers.request import FixRequest
from airlint.reporters.base import escape_path
from airlint.run.checking import check_files
from airlint.run.settings import Settings
from airlint.source.regular_files import DEFAULT_MAX_BYTES

FORMATS_HELP = "text, concise, json, json-lines, sarif, github, gitlab or junit"


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "check",
        help="lint airframe files and folders",
        description="Lint airframe files and folders (the current folder when no PATH is "
        "given). Exit status: 0 when no finding at or above the fail level remains, 1 when one "
        "does, 2 on a usage error, an unreadable path or a folder with no airframe in it.",
    )
    add_lint_arguments(parser)
    add_report_arguments(parser)
    parser.add_argument(
        "--add-suppressions",
        action="store_true",
        help="insert a suppression comment for every current finding",
    )
    parser.set_defaults(func=run)


def add_report_arguments(parser: argparse.ArgumentParser) -> None:
    """How ``check`` and ``fix`` report what remains, and when that fails the run."""
    parser.add_argument(
        "--format",
        metavar="FORMAT",
        help=f"output format: {FORMATS_HELP} (default: text; github in GitHub Actions)",
    )
    parser.add_argument(
        "--fail-on",
        choices=("error", "warning", "info"),
        help="lowest severity that fails the run (default: error)",
    )
    parser.add_argument(
        "--strict", action="store_true", help="warnings fail the run too (= --fail-on warning)"
    )
    parser.add_argument(
        "--no-cache",
        action="store_true",
        help="neither read nor write the result cache (.airlint_cache, or AIRLINT_CACHE_DIR)",
    )


def add_lint_arguments(parser: argparse.ArgumentParser) -> None:
    """Arguments shared by ``check`` and ``fix``."""
    parser.add_argument(
        "paths",
        nargs="*",
        default=["."],
        metavar="PATH",
        help="files or folders, searched for *.xml ('-' for stdin; default: the current folder)",
    )
    parser.add_argument(
        "-j",
        "--jobs",
        type=job_count,
        metavar="N",
        help="work in up to N processes, N at least 1 (default: one per megabyte of input, at "
        "most one per core)",
    )
    parser.add_argument(
        "--no-ignore",
        action="store_true",
        help="in folders, also search hidden folders, node_modules and files .gitignore excludes",
    )
    parser.add_argument(
        "--geometry", metavar="FILE|PRESET", help="declared rotor layout of the airframe(s)"
    )
    parser.add_argument("--stdin-filename", metavar="PATH", help="path to report for '-'")
    parser.add_argument(
        "--select", metavar="CODES", help="only these rules (comma list of codes or prefixes)"
    )
    parser.add_argument(
        "--ignore", metavar="CODES", help="not these rules (comma list of codes or prefixes)"
    )
    parser.add_argument(
        "--config",
        metavar="KEY=VALUE|FILE",
        action="append",
        default=[],
        help="override a configuration key (TOML value), or use this configuration file",
    )
    parser.add_argument("--isolated", action="store_true", help="ignore configuration files")
    parser.add_argument(
        "--paparazzi-home",
        metavar="DIR",
        help="the Paparazzi tree includes resolve against (default: PAPARAZZI_HOME, else the "
        "nearest folder above the airframe that holds conf/airframes)",
    )
    parser.add_argument(
        "--max-file-size",
        metavar="BYTES",
        type=byte_count,
        default=DEFAULT_MAX_BYTES,
        help="refuse a named file (or standard input) larger than this; a number of bytes, "
        f"or with K, M or G (default: {DEFAULT_MAX_BYTES // 2**20}M)",
    )


def job_count(text: str) -> int:
    """``-j/--jobs``: a whole number of processes, at least 1 (``-j 1`` works in this one)."""
    number = text.strip()
    if not number.isascii() or not number.isdigit() or int(number) < 1:
        raise argparse.ArgumentTypeError(f"{text!r} is not a number of processes (1 or more)")
    return int(number)


def byte_count(text: str) -> int:
    """``--max-file-size``: ``1000``, ``64K``, ``64M`` or ``2G`` (powers of 1024)."""
    units = {"": 1, "K": 2**10, "M": 2**20, "G": 2**30}
    number, unit = text.strip(), ""
    if number[-1:].upper() in units and number[-1:].isalpha():
        number, unit = number[:-1], number[-1].upper()
    if not number.isascii() or not number.isdigit() or len(number) > 15 or int(number) < 1:
        raise argparse.ArgumentTypeError(f"{text!r} is not a size (e.g. 1000, 64K, 64M, 2G)")
    return int(number) * units[unit]


def settings_from(args: argparse.Namespace) -> Settings:
    """The invocation's settings, from the arguments of ``check`` or ``fix``."""
    home = args.paparazzi_home
    if home is not None and not os.path.isdir(home):
        raise UsageError(f"--paparazzi-home {home}: no such folder")
    environment = os.environ.get("PAPARAZZI_HOME")
    if home is None and environment and not os.path.isdir(environment):
        raise UsageError(f"PAPARAZZI_HOME {environment}: no such folder")
    return Settings(
        paths=args.paths,
        geometry=args.geometry,
        stdin_filename=args.stdin_filename,
        select=args.select,
        ignore=args.ignore,
        config=args.config,
        isolated=args.isolated,
        paparazzi_home=args.paparazzi_home,
        fail_on=getattr(args, "fail_on", None),
        strict=getattr(args, "strict", False),
        format=getattr(args, "format", None),
        max_file_size=getattr(args, "max_file_size", DEFAULT_MAX_BYTES),
        no_ignore=getattr(args, "no_ignore", False),
        jobs=getattr(args, "jobs", None),
        no_cache=getattr(args, "no_cache", False),
        add_suppressions=getattr(args, "add_suppressions", False),
        unsafe_fixes=getattr(args, "unsafe_fixes", False),
        diff=getattr(args, "diff", False),
        show_fixes=getattr(args, "show_fixes", False),
        exit_non_zero_on_fix=getattr(args, "exit_non_zero_on_fix", False),
        fix_request=FixRequest(
            getattr(args, "normalization", None),
            getattr(args, "prefer", "type"),
            getattr(args, "expand_type", False),
        ),
    )


def run(args: argparse.Namespace) -> int:
    settings = settings_from(args)
    format_name = settings.output_format()
    if settings.add_suppressions and "-" in settings.paths:
        raise UsageError("--add-suppressions cannot rewrite standard input")
    color = sys.stdout.isatty() and "NO_COLOR" not in os.environ
    reporter = reporters.start(format_name, sys.stdout, color)
    checked = check_files(
        settings,
        lambda text: print(f"airlint: note: {text}", file=sys.stderr),
        (lambda report: None) if settings.add_suppressions else reporter.add,
    )
    if checked.added is not None:
        comments, files = checked.added
        print(
            f"airlint: added {comments} suppression comment{'s' if comments != 1 else ''} "
            f"to {files} file{'s' if files != 1 else ''}",
            file=sys.stderr,
        )
    elif checked.checked or format_name not in ("text", "concise"):  # no "no problems in 0"
        reporter.finish(checked.errors)
    for note in checked.notes:
        print(f"airlint: note: {escape_path(note, percent=False)}", file=sys.stderr)
    for message in checked.errors:
        print(f"airlint: error: {escape_path(message, percent=False)}", file=sys.stderr)
    if checked.errors:
        return 2
    return 0 if settings.add_suppressions or not checked.failing else 1
