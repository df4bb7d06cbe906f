"""What several reporters share: level names, repository-relative paths, fingerprints, rule docs."""

from __future__ import annotations

import functools
import os
import re
from collections import Counter
from collections.abc import Iterator
from typing import TextIO

from airlint.findings import Finding, Severity
from airlint.paths import ancestors, relative
from airlint.reporters.result import RunResult
from airlint.rules.linting import FileReport

LEVELS: dict[str, dict[Severity, str]] = {
    "sarif": {Severity.ERROR: "error", Severity.WARNING: "warning", Severity.INFO: "note"},
    "github": {Severity.ERROR: "error", Severity.WARNING: "warning", Severity.INFO: "notice"},
    "gitlab": {Severity.ERROR: "major", Severity.WARNING: "minor", Severity.INFO: "info"},
}
"""Each format's name for a severity."""


def level(format_name: str, severity: Severity) -> str:
    return LEVELS[format_name][severity]


def repository_root(start: str | None = None) -> str:
    """The enclosing git work tree of ``start`` (default: the current folder), else that folder."""
    here = os.path.realpath(start or os.getcwd())
    for folder in ancestors(here):
        if os.path.exists(os.path.join(folder, ".git")):
            return folder
    return here


def relative_path(path: str, root: str) -> str | None:
    """``path`` relative to ``root`` in POSIX form, or None when it lies outside ``root``."""
    if path == "-":
        return None
    return relative(os.path.realpath(path), root)


def display_path(path: str, root: str) -> str:
    """The repository-relative path when there is one, else the path as given."""
    return relative_path(path, root) or path


def _escape_char(char: str) -> str:
    if "\udc80" <= char <= "\udcff":  # a byte that was not UTF-8 (surrogateescape)
        return f"%{ord(char) - 0xDC00:02X}"
    return "".join(f"%{byte:02X}" for byte in char.encode("utf-8", "surrogatepass"))


@functools.cache
def _needs_escape(percent: bool) -> re.Pattern[str]:
    """The characters :func:`escape_path` writes as ``%XX`` (compiled on first use: a
    surrogate range is slow to compile, and most paths are printable ASCII)."""
    unsafe = "\x00-\x1f\x7f-\x9f\ud800-\udfff" + BIDI_CONTROLS
    return re.compile(f"^:|[%{unsafe}]" if percent else f"[{unsafe}]")


BIDI_CONTROLS = "\u061c\u200e\u200f\u202a-\u202e\u2066-\u2069"
"""The bidirectional controls (as a regex class body), which reorder what a terminal or a
review page shows ("Trojan Source"): escaped like control characters."""


def escape_path(text: str, percent: bool = True) -> str:
    """``text`` (a path, or a line holding one) safe to print in any format and any CI log.

    As in GitHub's workflow commands, a character is written as ``%XX`` of its UTF-8 bytes:
    control characters (CR and LF, which could start a forged ``::error`` line; ESC, which
    drives terminals), the C1 controls, the bidirectional controls (U+202E and its kin), and
    each byte of a name that is not UTF-8. With ``percent``, ``%`` itself becomes ``%25``, so
    that the escaping can be undone, and a leading ``:`` becomes ``%3A``: a line that starts
    with the path then never starts with ``::``, a workflow command.
    """
    if (
        text.isascii()
        and text.isprintable()
        and not (percent and ("%" in text or text.startswith(":")))
    ):
        return text  # no control character, no byte that is not UTF-8: nothing to escape
    return _needs_escape(percent).sub(lambda match: _escape_char(match.group()), text)


@functools.cache
def _lone_surrogate() -> re.Pattern[str]:
    return re.compile("[\x7f-\x9f\ud800-\udfff]")


def json_text(document: str) -> str:
    """JSON written with ``ensure_ascii=False``, each lone surrogate (a non-UTF-8 byte of a
    path) and DEL and C1 control written as its ``\\uXXXX`` escape, as ``ensure_ascii=True``
    writes it: the output is then UTF-8 for any path bytes, and drives no terminal."""
    if document.isascii() and "\x7f" not in document:
        return document
    return _lone_surrogate().sub(lambda match: f"\\u{ord(match.group()):04x}", document)


class Reporter:
    """One format's rendering of a run, handed each file's report as soon as it is done, in
    input order, then the paths that failed. A file's source is read while it is handed
    over; what a format writes at the end (its counts, or a whole document) keeps only
    findings, so a run's memory does not grow with its files."""

    def __init__(self, stream: TextIO, color: bool) -> None:
        self.stream = stream
        self.color = color
        self.checked = 0
        self.skipped = 0
        self.fix_hints = True
        """Whether text and concise mark what ``airlint fix`` would fix: not after ``fix``
        itself, whose own summary says what it fixed and what it left out."""

    def add(self, report: FileReport) -> None:
        """Render, or take note of, one file's report."""
        if report.skipped:
            self.skipped += 1
        else:
            self.checked += 1
            self.file(report)

    def file(self, report: FileReport) -> None:
        """One checked file's findings."""

    def finish(self, errors: list[str]) -> None:
        """The end of the run; ``errors``: one line per path that could not be read."""


def render(reporter: Reporter, result: RunResult) -> None:
    """A whole run at once: each report, then the errors."""
    reporter.fix_hints = result.fix_hints
    for report in result.reports:
        reporter.add(report)
    reporter.finish(result.errors)


def located(report: FileReport) -> Iterator[tuple[Finding, int, str]]:
    """Every finding of ``report`` with the text of its first source line (empty when unknown)
    and the number of that line. Each line is decoded once however many findings it holds,
    so a one-line file with thousands of findings costs its length, not length times
    findings."""
    source = report.source
    last, text = 0, ""
    for finding in report.findings:
        if finding.line != last:
            last = finding.line
            text = source.line_text(last) if source is not None and source.data else ""
        yield finding, last, text


class Fingerprints:
    """Fingerprints of a run's findings that survive edits elsewhere in the file.

    Each hashes the code, the repository-relative path and the finding's source line without
    surrounding blanks (not the line number), and ends in ``:N`` to number repeats. A line is
    hashed once per code and path, not once per finding on it.
    """

    def __init__(self, root: str) -> None:
        self.root = root
        self.seen: Counter[str] = Counter()

    def of(self, report: FileReport) -> Iterator[tuple[Finding, str]]:
        """Every finding of ``report`` with its fingerprint."""
        import hashlib  # noqa: PLC0415 (only the formats with fingerprints)

        digests: dict[tuple[str, str, int], str] = {}
        current: object = None
        for finding, line, text in located(report):
            if text is not current:
                current, digests = text, {}
            shown = display_path(finding.path, self.root)
            digest = digests.get((finding.code, shown, line))
            if digest is None:
                key = "\0".join((finding.code, shown, text.strip()))
                digest = hashlib.sha256(key.encode("utf-8", "replace")).hexdigest()[:32]
                digests[(finding.code, shown, line)] = digest
            self.seen[digest] += 1
            yield finding, f"{digest}:{self.seen[digest]}"


def fingerprints(result: RunResult, root: str) -> Iterator[tuple[Finding, str]]:
    """:class:`Fingerprints` of every finding of ``result``."""
    numbered = Fingerprints(root)
    for report in result.checked:
        yield from numbered.of(report)


def by_importance(findings: list[Finding]) -> list[Finding]:
    """Most severe first, then by file and position."""
    return sorted(findings, key=lambda f: (-f.severity, f.path, f.line, f.column, f.code))


def information_uri() -> str | None:
    """The project's home page from the installed metadata, else None: airlint has no release
    on a package index whose page could stand for it."""
    from importlib import metadata  # noqa: PLC0415 (30 ms to import; only SARIF needs it)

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
    return None
