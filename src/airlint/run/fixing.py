"""One ``fix`` run: find the files, and fix each under its lock, writing it atomically (or
only computing the diff). The command prints what this returns."""

from __future__ import annotations

from collections.abc import Callable
from typing import TYPE_CHECKING

from airlint.errors import UsageError
from airlint.findings import Severity
from airlint.fixes import engine as fixer
from airlint.records import field, record, replace
from airlint.run.checking import folders_without_airframes
from airlint.run.runner import declared_geometry, discover, load_geometry_spec, with_progress
from airlint.run.settings import Settings
from airlint.source.reading import read_capped

if TYPE_CHECKING:
    from typing import BinaryIO

    from airlint.fixes.engine import FixOptions, FixOutcome
    from airlint.rules.engine import FileReport
    from airlint.run.runner import Target


@record
class FixRun:
    """What a run did: one outcome per file read, each file's fail level, how many files
    changed (or would, with ``--diff``), and the errors to print."""

    targets: list[Target] = field(default_factory=list)
    errors: list[str] = field(default_factory=list)
    outcomes: list[FixOutcome] = field(default_factory=list)
    levels: dict[str, Severity] = field(default_factory=dict)
    changed: int = 0


def fix_files(settings: Settings, stdin: BinaryIO, write_out: Callable[[bytes], None]) -> FixRun:
    """Fix every file ``settings`` names. ``write_out`` receives, as each file is done, its
    unified diff (``--diff``) or, for standard input, the fixed bytes."""
    run = FixRun()
    settings.output_format()  # an unknown --format is a usage error up front
    run.targets = discover(settings.paths, run.errors, not settings.no_ignore)
    if settings.geometry is not None:
        load_geometry_spec(settings.geometry)  # a bad --geometry is a usage error up front
    found: list[tuple[Target, FileReport]] = []
    for target in with_progress(run.targets, len(run.targets), "fixing"):
        before = len(run.outcomes)
        _fix_target(settings, target, run, stdin, write_out)
        if len(run.outcomes) > before:
            found.append((target, run.outcomes[-1].report))
    run.errors += folders_without_airframes(settings.paths, found)
    return run


def _fix_target(
    settings: Settings,
    target: Target,
    totals: FixRun,
    stdin: BinaryIO,
    write_out: Callable[[bytes], None],
) -> None:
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
            outcome = _fix_stdin(settings, path, options, stdin, write_out)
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
            write_out(fixer.unified_diff(outcome.original, outcome.data, path))


def _consented(settings: Settings) -> frozenset[str]:
    """Unsafe fixes asked for by name: asking is consent, --unsafe-fixes is not needed."""
    request = settings.fix_request
    codes = {"AL602"} if request.normalization else set()
    return frozenset(codes | ({"AL603"} if request.expand_type else set()))


def _fix_stdin(
    settings: Settings,
    path: str,
    options: FixOptions,
    stdin: BinaryIO,
    write_out: Callable[[bytes], None],
) -> FixOutcome:
    data = read_capped(stdin, settings.max_file_size)
    outcome = fixer.fix_bytes(data, path, options)
    if not settings.diff:
        write_out(outcome.data)
    return outcome
