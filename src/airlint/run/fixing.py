"""One ``fix`` run: find the files, and fix each under its lock, writing it atomically (or
only computing the diff), in up to ``--jobs`` processes as ``check`` lints. Each file goes to
the command as soon as it is done; the command prints it, and what this returns."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field, replace
from typing import BinaryIO

from airlint.errors import UsageError
from airlint.findings import Severity
from airlint.fixes import loop, writer
from airlint.fixes.diff import unified_diff
from airlint.fixes.loop import Applied, Refused
from airlint.rules.linting import FileReport
from airlint.run.checking import AirframeFolders, fails
from airlint.run.runner import (
    Target,
    declared_geometry,
    default_jobs,
    discover,
    load_geometry_spec,
    map_targets,
    with_progress,
)
from airlint.run.settings import Settings
from airlint.source.regular_files import read_capped


@dataclass
class FixRun:
    """What a run leaves once every file has been handed over: how many files were read and
    how many changed (or would, with ``--diff``), how many findings the applied fixes fixed,
    how many unsafe fixes were left out, whether a finding that remains is at or above its
    file's fail level, and the errors to print."""

    errors: list[str] = field(default_factory=list)
    read: int = 0
    changed: int = 0
    fixed: int = 0
    hidden_unsafe: int = 0
    failing: bool = False


@dataclass
class FileFixed:
    """One file's fix, as the command prints it: the fixes applied and those refused, the
    report of what remains (without its tree), the unsafe fixes left out, and whether the
    file changed (or would, with ``--diff``)."""

    path: str
    applied: list[Applied]
    refused: list[Refused]
    report: FileReport
    hidden_unsafe: int
    changed: bool


@dataclass
class _Fixed:
    """One file's share of a run, as a worker sends it: its fix, its fail level, the error to
    print, and the bytes to write out (its diff, or the fixed standard input)."""

    fix: FileFixed | None = None
    level: Severity = Severity.ERROR
    error: str | None = None
    output: bytes | None = None


def fix_files(
    settings: Settings,
    stdin: BinaryIO,
    write_out: Callable[[bytes], None],
    each: Callable[[FileFixed], None],
) -> FixRun:
    """Fix every file ``settings`` names, handing each file read to ``each`` as soon as it is
    done, in input order. ``write_out`` receives, as each file is done, its unified diff
    (``--diff``) or, for standard input, the fixed bytes."""
    run = FixRun()
    settings.output_format()  # an unknown --format is a usage error up front
    targets = discover(settings.paths, run.errors, not settings.no_ignore)
    if settings.geometry is not None:
        load_geometry_spec(settings.geometry)  # a bad --geometry is a usage error up front
    results = map_targets(
        targets,
        lambda target: _fix_target(settings, target, stdin),
        settings.jobs or default_jobs(),
    )
    folders = AirframeFolders()
    try:
        for target, fixed, failure in with_progress(results, len(targets), "fixing"):
            if fixed is None:
                run.errors.append(failure or target.path)
                continue
            if fixed.error is not None:
                run.errors.append(fixed.error)
            fix = fixed.fix
            if fix is not None:
                each(fix)
                folders.add(target, fix.report)
                run.read += 1
                run.changed += fix.changed
                run.fixed += sum(len(applied.findings) for applied in fix.applied)
                run.hidden_unsafe += fix.hidden_unsafe
                run.failing |= not fix.report.skipped and fails(fix.report, fixed.level)
            if fixed.output is not None:
                write_out(fixed.output)
    finally:
        results.close()
    run.errors += folders.errors(settings.paths)
    return run


def _fix_target(settings: Settings, target: Target, stdin: BinaryIO) -> _Fixed:
    path = (settings.stdin_filename or "-") if target.path == "-" else target.path
    try:
        lint = settings.lint_options(target.path)
        geometry = declared_geometry(path, settings.geometry, lint.geometry)
        lint = replace(
            lint, geometry=geometry, named=target.named, fix_request=settings.fix_request
        )
    except UsageError as error:
        return _Fixed(error=f"{path}: {error}; not fixed")
    options = loop.FixOptions(lint, settings.unsafe_fixes, _consented(settings))
    output = None
    try:
        if target.path == "-":
            data = read_capped(stdin, settings.max_file_size)
            outcome = loop.fix_bytes(data, path, options)
            if not settings.diff:
                output = outcome.data
        else:
            with writer.locked(target.path, settings.max_file_size) as locked:
                outcome = loop.fix_bytes(locked.data, path, options)
                if outcome.changed and not settings.diff:
                    writer.write_locked(locked, outcome.data)
    except writer.WriteError as error:
        return _Fixed(error=f"{path}: not fixed: {error}; the original is unchanged")
    except OSError as error:
        return _Fixed(error=f"{path}: {error.strerror or error}")
    if outcome.changed and settings.diff:
        output = unified_diff(outcome.original, outcome.data, path)
    fix = FileFixed(  # not the bytes nor the tree: small to send and keep
        outcome.path,
        outcome.applied,
        outcome.refused,
        outcome.report.detached(),
        outcome.hidden_unsafe,
        outcome.changed,
    )
    return _Fixed(
        fix,
        settings.fail_level(target.path),
        None if outcome.error is None else f"{path}: {outcome.error}; the file is unchanged",
        output,
    )


def _consented(settings: Settings) -> frozenset[str]:
    """Unsafe fixes asked for by name: asking is consent, --unsafe-fixes is not needed."""
    request = settings.fix_request
    codes = {"AL602"} if request.normalization else set()
    return frozenset(codes | ({"AL603"} if request.expand_type else set()))
