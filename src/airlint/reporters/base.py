"""What several reporters share: level names, repository-relative paths, fingerprints, rule docs."""

from __future__ import annotations

import hashlib
import os
from collections import Counter
from collections.abc import Iterator
from importlib import metadata
from pathlib import Path

from airlint.findings import Finding, Severity
from airlint.reporters.result import RunResult

LEVELS: dict[str, dict[Severity, str]] = {
    "sarif": {Severity.ERROR: "error", Severity.WARNING: "warning", Severity.INFO: "note"},
    "github": {Severity.ERROR: "error", Severity.WARNING: "warning", Severity.INFO: "notice"},
    "gitlab": {Severity.ERROR: "major", Severity.WARNING: "minor", Severity.INFO: "info"},
}
"""Each format's name for a severity."""


def level(format_name: str, severity: Severity) -> str:
    return LEVELS[format_name][severity]


def repository_root(start: Path | None = None) -> Path:
    """The enclosing git work tree of ``start`` (default: the current folder), else that folder."""
    here = (start or Path.cwd()).resolve()
    for folder in (here, *here.parents):
        if (folder / ".git").exists():
            return folder
    return here


def relative_path(path: str, root: Path) -> str | None:
    """``path`` relative to ``root`` in POSIX form, or None when it lies outside ``root``."""
    if path == "-":
        return None
    try:
        return Path(os.path.realpath(path)).relative_to(root).as_posix()
    except ValueError:
        return None


def display_path(path: str, root: Path) -> str:
    """The repository-relative path when there is one, else the path as given."""
    return relative_path(path, root) or path


def located(result: RunResult) -> Iterator[tuple[Finding, str]]:
    """Every finding with the text of its first source line (empty when unknown)."""
    for report in result.checked:
        source = report.source
        for finding in report.findings:
            text = source.line_text(finding.line) if source is not None and source.data else ""
            yield finding, text


def fingerprints(result: RunResult, root: Path) -> Iterator[tuple[Finding, str]]:
    """Every finding with a fingerprint that survives edits elsewhere in the file.

    It hashes the code, the repository-relative path and the finding's source line without
    surrounding blanks (not the line number), and ends in ``:N`` to number repeats.
    """
    seen: Counter[str] = Counter()
    for finding, text in located(result):
        key = "\0".join((finding.code, display_path(finding.path, root), text.strip()))
        digest = hashlib.sha256(key.encode("utf-8", "replace")).hexdigest()[:32]
        seen[digest] += 1
        yield finding, f"{digest}:{seen[digest]}"


def by_importance(findings: list[Finding]) -> list[Finding]:
    """Most severe first, then by file and position."""
    return sorted(findings, key=lambda f: (-f.severity, f.path, f.line, f.column, f.code))


def information_uri() -> str:
    """The project's home page from the installed metadata, else its package page."""

    try:
        meta = metadata.metadata("airlint")
    except metadata.PackageNotFoundError:
        meta = None
    if meta is not None:
        for entry in meta.get_all("Project-URL") or []:
            label, _, url = str(entry).partition(",")
            if label.strip().lower() in ("homepage", "home", "repository", "source"):
                return url.strip()
        if "Home-page" in meta:
            return str(meta["Home-page"])
    return "https://pypi.org/project/airlint/"
