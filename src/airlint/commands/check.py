"""``airlint check``: lint airframe files and folders and report the findings."""

from __future__ import annotations

import argparse
import os
import sys
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

from airlint.errors import UsageError
from airlint.findings import Severity
from airlint.rules.base import LintOptions

if TYPE_CHECKING:
    from airlint.math.layout import Geometry
    from airlint.reporters.result import RunResult
    from airlint.rules.engine import FileReport
    from airlint.run.config import Config, Resolver
    from airlint.run.runner import Target

FORMATS_HELP = "text, concise, json, json-lines, sarif, github, gitlab or junit"


def register(subparsers: Any) -> None:
    parser = subparsers.add_parser(
        "check",
        help="lint airframe files and folders",
        description="Lint airframe files and folders. Exit status: 0 when no finding at or above "
        "the fail level remains, 1 when one does, 2 on a usage error or an unreadable path.",
    )
    add_lint_arguments(parser)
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
        "-j",
        "--jobs",
        type=int,
        metavar="N",
        help="lint in N processes (default: one per core, for runs of 16 files or more)",
    )
    parser.add_argument(
        "--no-cache",
        action="store_true",
        help="neither read nor write the result cache (.airlint_cache, or AIRLINT_CACHE_DIR)",
    )
    parser.add_argument(
        "--add-suppressions",
        action="store_true",
        help="insert a suppression comment for every current finding",
    )
    parser.set_defaults(func=run)


def add_lint_arguments(parser: argparse.ArgumentParser) -> None:
    """Arguments shared by ``check`` and ``fix``."""
    parser.add_argument(
        "paths", nargs="*", default=["."], metavar="PATH", help="files or folders ('-' for stdin)"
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


@dataclass
class _State:
    """What one invocation resolves once: configurations, selections and loaded geometries."""

    resolver: Resolver
    select: tuple[str, ...] | None
    ignore: tuple[str, ...]
    geometries: dict[str, Geometry] = field(default_factory=dict)


def _state(args: argparse.Namespace) -> _State:
    state: _State | None = getattr(args, "_airlint_state", None)
    if state is None:
        from airlint.run.config import Resolver, parse_codes

        state = _State(
            Resolver.from_arguments(args.config, args.isolated),
            parse_codes(args.select, "--select") if args.select is not None else None,
            parse_codes(args.ignore, "--ignore") if args.ignore else (),
        )
        args._airlint_state = state
    return state


def _config_for(args: argparse.Namespace, path: str) -> tuple[Config, str]:
    """The configuration governing ``path`` and the path it is judged by (``-`` → stdin name)."""
    where = (args.stdin_filename or ".") if path == "-" else path
    return _state(args).resolver.for_path(where), where


def lint_options(args: argparse.Namespace, path: str) -> LintOptions:
    """The lint options for one file: configuration and command line merged."""
    from airlint.run.config import Selection, expand_severities, rule_codes

    state = _state(args)
    config, where = _config_for(args, path)
    file = Path(os.path.realpath(where))
    ignored = tuple(
        code
        for glob, codes in config.per_file_ignores or ()
        if glob.matches(file)
        for code in codes
    )
    selection = Selection([(config.select, config.ignore or ()), (state.select, state.ignore)])
    options = LintOptions(
        severities=expand_severities(config.severity, rule_codes()) if config.severity else {},
        enabled=lambda code: selection.enabled(code, ignored),
        normalization=config.normalization,
        paparazzi_home=os.path.abspath(args.paparazzi_home)
        if args.paparazzi_home
        else config.paparazzi_home,
    )
    spec = next((spec for glob, spec in config.geometry or () if glob.matches(file)), None)
    if spec is not None:
        from airlint.run.runner import load_geometry_spec

        if spec not in state.geometries:
            state.geometries[spec] = load_geometry_spec(spec)
        options.geometry = state.geometries[spec]
    return options


def fail_level(args: argparse.Namespace, path: str) -> Severity:
    """``--fail-on``, else ``--strict``, else the file's ``fail-on``, else error."""
    if args.fail_on:
        return Severity.parse(args.fail_on)
    if args.strict:
        return Severity.WARNING
    level = _config_for(args, path)[0].fail_on
    return Severity.ERROR if level is None else level


def output_format(args: argparse.Namespace) -> str:
    """``--format``, else the current folder's configuration, else github in GitHub Actions."""
    from airlint.reporters import FORMATS

    chosen = args.format or _config_for(args, ".")[0].format
    if chosen is None:
        chosen = "github" if os.environ.get("GITHUB_ACTIONS") == "true" else "text"
    if chosen not in FORMATS:
        raise UsageError(f"unknown format {chosen!r} (choose from {', '.join(FORMATS)})")
    return chosen


def run(args: argparse.Namespace) -> int:
    from airlint import reporters
    from airlint.reporters.result import RunResult
    from airlint.run.runner import (
        default_jobs,
        discover,
        lint_all,
        lint_target,
        with_progress,
    )

    format_name = output_format(args)
    if args.add_suppressions and "-" in args.paths:
        raise UsageError("--add-suppressions cannot rewrite standard input")
    result = RunResult()
    levels: dict[str, Severity] = {}
    targets = discover(args.paths, result.errors)

    cache = None
    if not (args.no_cache or args.add_suppressions):
        from airlint.run.cache import Cache, cache_dir

        cache = Cache(cache_dir())

    def job(target: Target) -> FileReport:
        options = lint_options(args, target.path)
        return lint_target(target, options, args.geometry, args.stdin_filename, cache)

    outcomes = lint_all(targets, job, args.jobs or default_jobs(), keep_trees=args.add_suppressions)
    for target, report, error in with_progress(outcomes, len(targets)):
        if report is None:
            result.errors.append(error or target.path)
            continue
        result.reports.append(report)
        levels[report.path] = fail_level(args, target.path)
    if args.add_suppressions:
        _add_suppressions(result)
    else:
        color = sys.stdout.isatty() and "NO_COLOR" not in os.environ
        reporters.get(format_name)(result, sys.stdout, color)
    for note in partial_root_notes(args, result):
        print(f"airlint: note: {note}", file=sys.stderr)
    for message in result.errors:
        print(f"airlint: error: {message}", file=sys.stderr)
    if args.add_suppressions:
        return 2 if result.errors else 0
    return exit_status(result, Severity.ERROR, levels)


def partial_root_notes(args: argparse.Namespace, result: RunResult) -> list[str]:
    """Once per run and root: the includes of the linted files were resolved against a root
    that is not a whole Paparazzi tree, so AL003 did not report the ones missing from it.

    This is said on standard error, not as a finding: it is about where airlint looked, not
    about a file, and one line per run says it where a finding per include or per file would
    repeat it hundreds of times over a corpus.
    """
    from airlint.model.includes import locate_home, shown

    roots: dict[str, str] = {}
    looked: set[tuple[str, str | None]] = set()
    for report in result.checked:
        source = report.source
        if source is None or b"<include" not in source.data or report.path == "-":
            continue
        configured = lint_options(args, report.path).paparazzi_home
        folder = os.path.dirname(os.path.abspath(report.path))
        if (folder, configured) in looked:
            continue
        looked.add((folder, configured))
        home = locate_home(report.path, configured)
        if home is not None and not home.complete:
            roots.setdefault(shown(home.path), home.how)
    notes = [
        f"includes were resolved against {root} ({how}); it has no conf/modules or sw/, "
        "so it looks like a partial Paparazzi tree, and includes missing from it were not "
        "reported (AL003); give --paparazzi-home a whole Paparazzi checkout to check them"
        for root, how in roots.items()
    ]
    from airlint.rules.file.reading import dtd_unchecked

    unchecked = sum(
        1
        for report in result.checked
        if report.source is not None
        and dtd_unchecked(
            report.path, report.source.data, lint_options(args, report.path).paparazzi_home
        )
    )
    if unchecked:
        notes.append(
            f"{unchecked} file{'s' if unchecked != 1 else ''} name a DTD in their DOCTYPE that "
            "is not there, outside a whole Paparazzi tree, so they were not proved against it "
            "(AL006) and the DOCTYPE was not reported (AL007); lint them in a Paparazzi checkout "
            "to check them"
        )
    return notes


def _add_suppressions(result: RunResult) -> None:
    from airlint.rules.suppressions import add_suppressions, write_atomically

    comments = files = 0
    for report in result.checked:
        if not report.findings or report.document is None:
            continue
        data, added = add_suppressions(report.document, report.findings)
        try:
            write_atomically(report.path, data)
        except OSError as error:
            result.errors.append(f"{report.path}: cannot write: {error.strerror or error}")
            continue
        comments, files = comments + added, files + 1
    print(
        f"airlint: added {comments} suppression comment{'s' if comments != 1 else ''} "
        f"to {files} file{'s' if files != 1 else ''}",
        file=sys.stderr,
    )


def exit_status(
    result: RunResult, fail_level: Severity, levels: dict[str, Severity] | None = None
) -> int:
    """2 when a path could not be read; else 1 when a finding is at or above its file's level."""
    if result.errors:
        return 2
    levels = levels or {}
    failing = any(
        finding.severity >= levels.get(report.path, fail_level)
        for report in result.checked
        for finding in report.findings
    )
    return 1 if failing else 0
