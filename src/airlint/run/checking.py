"""One ``check`` run: find the files, lint them (cached, in parallel when it pays) and,
when asked, add suppression comments. The command prints what this returns."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from airlint.findings import Severity
from airlint.reporters.result import RunResult
from airlint.rules.engine import FileReport
from airlint.rules.suppressions import add_suppressions
from airlint.run.runner import (
    Target,
    default_jobs,
    discover,
    lint_target,
    map_targets,
    with_progress,
)
from airlint.run.settings import Settings


@dataclass
class CheckRun:
    """What a run found: the result to report, each file's fail level, and, after
    ``--add-suppressions``, how many comments went into how many files."""

    result: RunResult = field(default_factory=RunResult)
    levels: dict[str, Severity] = field(default_factory=dict)
    added: tuple[int, int] | None = None


def check_files(settings: Settings, note: Callable[[str], None]) -> CheckRun:
    """Lint every file ``settings`` names; ``note`` is told, as it happens, what the run says
    once besides its findings (here: why the result cache is not used)."""
    run = CheckRun()
    result = run.result
    targets = discover(settings.paths, result.errors, not settings.no_ignore)
    cache = None
    if not (settings.no_cache or settings.add_suppressions):
        from airlint.run.cache import Cache, cache_dir  # noqa: PLC0415 (json, hmac: cached runs only)

        cache = Cache(cache_dir())
        if cache.refused:
            note(f"no result cache in this run: {cache.refused}")

    keep_trees = settings.add_suppressions

    def job(target: Target) -> FileReport:
        options = settings.lint_options(target.path)
        report = lint_target(
            target,
            options,
            settings.geometry,
            settings.stdin_filename,
            cache,
            settings.max_file_size,
        )
        return report if keep_trees else report.detached()  # trees: memory bounded over a run

    outcomes = map_targets(targets, job, settings.jobs or default_jobs(), in_process=keep_trees)
    found: list[tuple[Target, FileReport]] = []
    for target, report, error in with_progress(outcomes, len(targets)):
        if report is None:
            result.errors.append(error or target.path)
            continue
        result.reports.append(report)
        found.append((target, report))
        run.levels[report.path] = settings.fail_level(target.path)
    result.errors += folders_without_airframes(settings.paths, found)
    if settings.add_suppressions:
        run.added = _add_suppressions(result, settings.max_file_size)
    return run


def folders_without_airframes(
    paths: list[str], found: list[tuple[Target, FileReport]]
) -> list[str]:
    """An error for each folder named in ``paths`` whose XML files were all skipped as not
    airframes: a folder that gives nothing to check is a mistake, as an empty one is."""
    skipped: dict[str, int] = {}
    checked: set[str] = set()
    for target, report in found:
        if target.folder is None:
            continue
        if report.skipped:
            skipped[target.folder] = skipped.get(target.folder, 0) + 1
        else:
            checked.add(target.folder)
    return [
        f"{folder}: no airframe in this folder ({count} XML file{'s' if count != 1 else ''} "
        f"skipped: not {'airframes' if count != 1 else 'an airframe'})"
        for folder, count in skipped.items()
        if folder not in checked and folder in paths
    ]


def _add_suppressions(result: RunResult, max_bytes: int) -> tuple[int, int]:
    """Insert the comments through the fixer's one writer, with all of its guarantees: the file
    is locked, must still hold the bytes that were checked, and is refused when read-only, in a
    read-only folder or hard-linked; owner and mode are kept; the write is atomic. Returns
    how many comments went into how many files."""
    from airlint.fixes import engine as fixer  # noqa: PLC0415 (only --add-suppressions writes)

    comments = files = 0
    for report in result.checked:
        if not report.findings or report.document is None:
            continue
        data, added = add_suppressions(report.document, report.findings)
        try:
            with fixer.locked(report.path, max_bytes) as locked:
                if locked.data != report.document.data:
                    raise fixer.WriteError("the file changed on disk after it was checked")
                fixer.write_atomic(locked, data)
        except fixer.WriteError as error:
            result.errors.append(
                f"{report.path}: no suppression added: {error}; the original is unchanged"
            )
            continue
        except OSError as error:
            result.errors.append(f"{report.path}: cannot write: {error.strerror or error}")
            continue
        comments, files = comments + added, files + 1
    return comments, files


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
