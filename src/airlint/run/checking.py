"""One ``check`` run: find the files, lint them (cached, in parallel when it pays) and,
when asked, add suppression comments. Each file's report goes to the command as soon as it is
done; the command prints it, and what this returns."""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field

from airlint.findings import Severity
from airlint.rules.linting import FileReport
from airlint.rules.suppressions import add_suppressions
from airlint.run.notes import RunNotes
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
    """What a run leaves once every file's report has been handed over: how many files were
    checked, the errors, whether a finding is at or above its file's fail level, the notes
    for standard error, and, after ``--add-suppressions``, how many comments went into how
    many files."""

    checked: int = 0
    errors: list[str] = field(default_factory=list)
    failing: bool = False
    notes: list[str] = field(default_factory=list)
    added: tuple[int, int] | None = None


def check_files(
    settings: Settings, note: Callable[[str], None], each: Callable[[FileReport], None]
) -> CheckRun:
    """Lint every file ``settings`` names, handing each report to ``each`` as soon as it is
    done, in input order, and keeping only what the end of the run needs. ``note`` is told,
    as it happens, what the run says once besides its findings (here: why the result cache is
    not used)."""
    run = CheckRun()
    targets = discover(settings.paths, run.errors, not settings.no_ignore)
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
        return report if keep_trees else report.detached()  # trees: small to send and keep

    outcomes = map_targets(targets, job, settings.jobs or default_jobs(), in_process=keep_trees)
    folders = AirframeFolders()
    notes = RunNotes(settings)
    to_suppress: list[FileReport] = []
    try:
        for target, report, error in with_progress(outcomes, len(targets)):
            if report is None:
                run.errors.append(error or target.path)
                continue
            each(report)
            folders.add(target, report)
            if not report.skipped:
                run.checked += 1
                run.failing |= fails(report, settings.fail_level(target.path))
                notes.add(report)
                if keep_trees and report.findings and report.document is not None:
                    to_suppress.append(report)  # --add-suppressions: the trees are needed
    finally:
        outcomes.close()  # the workers stop at once when reporting fails (a closed pipe)
    run.errors += folders.errors(settings.paths)
    run.notes = notes.notes()
    if settings.add_suppressions:
        run.added = _add_suppressions(to_suppress, run.errors, settings.max_file_size)
    return run


def fails(report: FileReport, level: Severity) -> bool:
    """Whether ``report`` holds a finding at or above ``level``."""
    return any(finding.severity >= level for finding in report.findings)


class AirframeFolders:
    """The folders named on the command line whose XML files were all skipped as not
    airframes: a folder that gives nothing to check is a mistake, as an empty one is."""

    def __init__(self) -> None:
        self.skipped: dict[str, int] = {}
        self.checked: set[str] = set()

    def add(self, target: Target, report: FileReport) -> None:
        if target.folder is None:
            return
        if report.skipped:
            self.skipped[target.folder] = self.skipped.get(target.folder, 0) + 1
        else:
            self.checked.add(target.folder)

    def errors(self, paths: list[str]) -> list[str]:
        """An error for each such folder named in ``paths``."""
        return [
            f"{folder}: no airframe in this folder ({count} XML file{'s' if count != 1 else ''} "
            f"skipped: not {'airframes' if count != 1 else 'an airframe'})"
            for folder, count in self.skipped.items()
            if folder not in self.checked and folder in paths
        ]


def _add_suppressions(
    reports: list[FileReport], errors: list[str], max_bytes: int
) -> tuple[int, int]:
    """Insert the comments through the fixer's one writer, with all of its guarantees: the file
    is locked, must still hold the bytes that were checked, and is refused when read-only, in a
    read-only folder or hard-linked; owner and mode are kept; the write is atomic. Returns
    how many comments went into how many files; a file that could not be written adds to
    ``errors``."""
    from airlint.fixes import writer  # noqa: PLC0415 (only --add-suppressions writes)

    comments = files = 0
    for report in reports:
        assert report.document is not None
        data, added = add_suppressions(report.document, report.findings)
        try:
            with writer.locked(report.path, max_bytes) as locked:
                if locked.data != report.document.data:
                    raise writer.WriteError("the file changed on disk after it was checked")
                writer.write_locked(locked, data)
        except writer.WriteError as error:
            errors.append(
                f"{report.path}: no suppression added: {error}; the original is unchanged"
            )
            continue
        except OSError as error:
            errors.append(f"{report.path}: cannot write: {error.strerror or error}")
            continue
        comments, files = comments + added, files + 1
    return comments, files
