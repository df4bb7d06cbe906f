"""Run the linter over paths: discovery, sidecar geometry, reading, and per-file results."""

from __future__ import annotations

import errno
import os
import sys
from collections.abc import Generator, Iterable, Iterator, Sequence
from dataclasses import dataclass, replace
from pathlib import Path
from typing import Callable, TypeVar

from airlint.errors import UsageError
from airlint.math.layout import Geometry
from airlint.paths import forget_folders, repository, within, work_tree
from airlint.paths import real as real_path
from airlint.rules.base import LintOptions, load_all
from airlint.rules.linting import FileReport, lint_bytes
from airlint.rules.suppressions import apply as apply_suppressions
from airlint.run.cache import Cache
from airlint.source.regular_files import DEFAULT_MAX_BYTES, read_capped, read_regular

T = TypeVar("T")
R = TypeVar("R")

PROGRESS_THRESHOLD = 20
"""Runs over more files than this show a progress bar (on a terminal, outside CI)."""

SIDECAR_SUFFIX = ".geometry.toml"


@dataclass(frozen=True)
class Target:
    """A file to lint; ``named`` when it was given on the command line rather than found."""

    path: str
    named: bool
    folder: str | None = None  # the folder named on the command line it was found in


SKIPPED_FOLDERS = ("node_modules",)
"""Folders never searched (besides hidden ones), unless ``ignores=False``."""


def discover(paths: list[str], errors: list[str], ignores: bool = True) -> list[Target]:
    """Files named on the command line, and ``*.xml`` files under named folders, sorted.

    In folders, hidden files and folders (``.git``), ``node_modules`` and what git ignores
    (``.gitignore``, in a git work tree) are skipped unless ``ignores`` is False; a file or
    folder named on the command line is always used.
    """
    forget_folders()  # a new run: the tree may have changed since the last one
    targets: list[Target] = []
    for path in paths:
        if path == "-":
            targets.append(Target("-", True))
            continue
        outside = _outside(path) if os.path.exists(path) else None
        if outside is not None:
            errors.append(
                f"{path}: a symlink to {outside[0]}, outside its repository {outside[1]}; "
                "airlint does not follow it (name that file or folder itself to check it)"
            )
        elif os.path.isdir(path):
            before = len(errors)
            found = sorted(file for file in _walk_xml(path, errors, ignores) if _is_file(file))
            if ignores:
                found = _not_git_ignored(path, found)
            if not found and len(errors) == before:  # an unreadable folder says so already
                errors.append(f"{path}: no XML files in this folder")
            targets.extend(Target(file, False, path) for file in found)
        elif os.path.exists(path):
            targets.append(Target(path, True))
        elif os.path.islink(path):
            errors.append(f"{path}: a symlink that leads nowhere (dangling, or a loop)")
        else:
            errors.append(f"{path}: no such file or folder")
    return targets


def _outside(path: str) -> tuple[str, str] | None:
    """Where a named ``path`` really leads and its repository (:func:`repository`), when a
    symlink on its way (the path itself or a folder above it) takes it out of that
    repository; None when it stays in. So ``ln -s /proc/self/environ e.xml``, or a folder
    ``conf/airframes/linkdir -> /home``, named by CI or pre-commit is not read either."""
    real = real_path(path)
    if real == os.path.normpath(os.path.abspath(path)):
        return None
    bound = repository(path)
    return None if within(real, bound) else (real, bound)


def _not_git_ignored(folder: str, files: list[str]) -> list[str]:
    """``files`` less those git ignores, when ``folder`` is in a git work tree; all of them
    when it is not or git is not installed. Tracked files are never ignored, as in git."""
    if not files or not _in_git_work_tree(folder):
        return files
    import subprocess  # noqa: PLC0415 (10 ms to import; only folder walks in git need it)

    try:
        done = subprocess.run(  # no repository setting may run a program: fsmonitor off
            ["git", "-c", "core.fsmonitor=false", "-C", folder, "check-ignore", "--stdin", "-z"],
            input="\0".join(os.path.relpath(file, folder) for file in files) + "\0",
            capture_output=True,
            text=True,
            timeout=60,
            check=False,
        )
    except (OSError, subprocess.SubprocessError):
        return files
    if done.returncode != 0:  # 1: nothing ignored; 128: not a work tree
        return files
    ignored = {os.path.normpath(os.path.join(folder, name)) for name in done.stdout.split("\0")}
    return [file for file in files if os.path.normpath(file) not in ignored]


def _in_git_work_tree(folder: str) -> bool:
    """Whether a ``.git`` is in ``folder`` or above it (git itself is run only then)."""
    return work_tree(os.path.abspath(folder)) is not None


def _walk_xml(root: str, errors: list[str], ignores: bool = False) -> Iterator[str]:
    """``*.xml`` files under ``root``, following symlinks only while they stay inside it: a
    link to a file or folder elsewhere (``x.xml -> /proc/self/environ``) is never read.
    With ``ignores``, hidden files and folders and ``node_modules`` below ``root`` are
    skipped.

    The walk keeps its own stack, so a tree nested thousands of folders deep ends without a
    RecursionError; a folder reached twice (a symlink loop) is listed once. Only the real
    paths of symlinks are looked up: an entry that is none is where its folder is.
    """
    seen: set[tuple[int, int]] = set()
    inside = os.path.realpath(root)
    stack = [str(Path(root))]
    while stack:
        folder = stack.pop()
        try:
            status = os.stat(folder)
        except OSError as error:  # gone since it was listed; or a path the system cannot open
            if error.errno == errno.ENAMETOOLONG:
                errors.append(f"{folder}: {error.strerror}: the files below it are not checked")
            continue
        key = (status.st_dev, status.st_ino)
        if key in seen:
            continue  # a symlink loop
        seen.add(key)
        dirs: list[str] = []
        files: list[str] = []
        linked: set[str] = set()  # the entries that are symlinks: only they may lead out
        try:
            with os.scandir(folder) as entries:
                for entry in entries:
                    try:
                        is_dir = entry.is_dir()
                        if entry.is_symlink():
                            linked.add(entry.name)
                    except OSError:
                        is_dir = False
                    (dirs if is_dir else files).append(entry.name)
        except OSError as error:
            errors.append(f"{error.filename}: {error.strerror or error}")
            continue
        if ignores:
            dirs = [d for d in dirs if not (d.startswith(".") or d in SKIPPED_FOLDERS)]
        for name in files:
            if ignores and name.startswith("."):
                continue
            path = os.path.join(folder, name)
            if name.endswith(".xml") and (name not in linked or _leads_inside(path, inside)):
                yield str(Path(path))
        below = sorted(
            d for d in dirs if d not in linked or _leads_inside(os.path.join(folder, d), inside)
        )
        stack.extend(os.path.join(folder, d) for d in reversed(below))


def _is_file(path: str) -> bool:
    return os.path.isfile(path)  # False, too, for a name too long to stat


def _leads_inside(path: str, root: str) -> bool:
    """Whether ``path``, its symlinks followed, is the real folder ``root`` or below it."""
    return within(os.path.realpath(path), root)


def sidecar_for(path: str) -> str | None:
    """The ``<stem>.geometry.toml`` beside an airframe, if it exists (as a file or a symlink
    to anything: :func:`declared_geometry` then reads it only inside the repository)."""
    if path == "-":
        return None
    candidate = str(Path(path).with_suffix("")) + SIDECAR_SUFFIX
    return candidate if os.path.lexists(candidate) else None


def read_target(
    target: Target, stdin_filename: str | None, max_bytes: int = DEFAULT_MAX_BYTES
) -> tuple[str, bytes]:
    """The reported path and the bytes of ``target``; OSError (one line in ``strerror``) for
    what is not a regular file (a FIFO, ``/dev/zero``) or holds more than ``max_bytes``."""
    if target.path == "-":
        return stdin_filename or "-", read_capped(sys.stdin.buffer, max_bytes)
    return target.path, read_regular(target.path, max_bytes)


def lint_target(
    target: Target,
    base: LintOptions,
    geometry_spec: str | None,
    stdin_filename: str | None = None,
    cache: Cache | None = None,
    max_bytes: int = DEFAULT_MAX_BYTES,
) -> FileReport:
    """Read and lint one target, suppression comments applied.

    The declared layout is ``geometry_spec`` (``--geometry``), else the sidecar file, else
    ``base.geometry`` (from the configuration). Raises OSError if the target cannot be read,
    UsageError on a bad geometry.
    """

    path, data = read_target(target, stdin_filename, max_bytes)
    judged = target.path if target.path != "-" else (stdin_filename or "-")
    geometry = declared_geometry(judged, geometry_spec, base.geometry)
    options = replace(base, geometry=geometry, named=target.named)
    key = cache.key(data, path, options) if cache is not None else None
    if key is not None:
        assert cache is not None
        cached = cache.get(key, data, path, options.paparazzi_home)
        if cached is not None:
            return cached
    report = lint_data(data, path, options)
    if key is not None:
        assert cache is not None
        cache.put(key, report)
    return report


def declared_geometry(path: str, spec: str | None, configured: Geometry | None) -> Geometry | None:
    """The declared layout of ``path``: ``spec`` (``--geometry``), else the sidecar
    ``<stem>.geometry.toml``, else ``configured`` (from the configuration)."""
    if spec is not None:
        return load_geometry_spec(spec)
    sidecar = sidecar_for(path)
    if sidecar is None:
        return configured
    return load_geometry_spec(sidecar, repository(path))


def lint_data(data: bytes, path: str, options: LintOptions) -> FileReport:
    """:func:`~airlint.rules.linting.lint_bytes`, then suppression comments applied (and AL900)."""
    return apply_suppressions(lint_bytes(data, path, options), options)


def load_geometry_spec(spec: str, inside: str | None = None) -> Geometry:
    """A preset or geometry file (one that lies in the real folder ``inside``, when given);
    UsageError (one line) when it is bad."""
    from airlint.math.geometry import GeometryError, load_geometry  # noqa: PLC0415 (the mixing math, only for a table)

    try:
        return load_geometry(spec, inside)
    except GeometryError as error:
        raise UsageError(str(error)) from None


def with_progress(items: Iterable[T], total: int, description: str = "checking") -> Iterator[T]:
    """Iterate, drawing a progress bar on stderr for long runs on an interactive terminal."""
    if total <= PROGRESS_THRESHOLD or not sys.stderr.isatty() or os.environ.get("CI"):
        yield from items
        return
    from rich.console import Console  # noqa: PLC0415 (rich: slow to import)
    from rich.progress import Progress  # noqa: PLC0415 (rich: slow to import)

    with Progress(console=Console(stderr=True), transient=True) as progress:
        task = progress.add_task(description, total=total)
        for item in items:
            yield item
            progress.advance(task)


PARALLEL_THRESHOLD = 16
"""Fewer files than this are linted in the calling process: a pool costs more than it saves."""
BYTES_PER_WORKER = 1_000_000
"""Input bytes that pay for one worker process. Measured on 2 cores (median of 7): the first
files of the corpus, 0.5 MB, take 0.094 s in one process and 0.095 s with two workers; 1 MB
0.194 s and 0.171 s; 2 MB 0.370 s and 0.308 s; 4 MB 0.608 s and 0.433 s. A megabyte a worker
keeps a run at the break-even in one process."""


def default_jobs() -> int:
    return os.cpu_count() or 1


def pool_size(targets: Sequence[Target], jobs: int) -> int:
    """How many processes to lint ``targets`` in: at most ``jobs`` and the usable cores, and one
    per :data:`BYTES_PER_WORKER` of input, so a small run stays in this process (1)."""
    if jobs <= 1 or len(targets) < PARALLEL_THRESHOLD:
        return 1
    try:
        cores = len(os.sched_getaffinity(0))
    except (AttributeError, OSError):
        cores = os.cpu_count() or 1
    total = 0
    limit = min(jobs, cores, len(targets)) * BYTES_PER_WORKER
    for target in targets:
        try:
            total += os.stat(target.path).st_size
        except (OSError, ValueError):
            continue
        if total >= limit:
            break
    return max(1, min(jobs, cores, len(targets), total // BYTES_PER_WORKER))


def map_targets(
    targets: Sequence[Target], job: Callable[[Target], R], jobs: int, in_process: bool = False
) -> Generator[tuple[Target, R | None, str | None], None, None]:
    """Run ``job`` on every target, in up to ``jobs`` processes for big runs (:func:`pool_size`);
    results in input order.

    Yields the target with what ``job`` returned, or with the one-line reason it failed (a file
    that cannot be read, a defect of airlint's). ``in_process`` keeps the run in this process,
    for results that cannot cross processes; standard input is always read here. Workers are
    forked, so they inherit the configuration already loaded.
    """
    workers = 1
    if not in_process and all(target.path != "-" for target in targets):
        workers = pool_size(targets, jobs)
    if workers <= 1 or not _can_fork():
        for target in targets:
            yield (target, *_run(job, target))
        return
    _preload()
    from airlint.run.pool import pool_map  # noqa: PLC0415 (only for a worker pool)

    def lost(index: int, why: str) -> tuple[R | None, str | None]:
        return None, f"{targets[index].path}: {why}; airlint checked the other files"

    for index, (result, failure) in pool_map(
        len(targets), lambda index: _run(job, targets[index]), workers, lost
    ):
        yield targets[index], result, failure


def _preload() -> None:
    """Import the rule families and the math once, before forking, rather than in each worker."""
    from airlint.math import mixmath  # noqa: F401, PLC0415 (the mixing math, only for tables)

    load_all()


def _can_fork() -> bool:
    return hasattr(os, "fork")


def _run(job: Callable[[Target], R], target: Target) -> tuple[R | None, str | None]:
    try:
        result = job(target)
    except OSError as error:
        return None, f"{target.path}: {error.strerror or error}"
    except (UsageError, KeyboardInterrupt):
        raise
    except Exception as error:  # a defect of airlint's: report it, check the other files
        kind = type(error).__name__
        return None, f"{target.path}: internal error ({kind}: {error}); please report it"
    return result, None
