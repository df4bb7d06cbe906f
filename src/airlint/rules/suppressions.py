"""Suppression comments: ``<!-- airlint: disable=CODE[,CODE] reason -->`` and ``disable-file``.

A ``disable`` comment covers findings of its codes that start on the comment's line or on the
next line; when a tag starting on those lines spans several lines, its lines are covered too.
A ``disable-file`` comment anywhere covers the whole file. Unused suppressions become AL900
findings. :func:`add_suppressions` inserts comments for current findings, byte-exactly.
"""

from __future__ import annotations

import functools
import re
from bisect import bisect_right
from collections.abc import Iterable
from dataclasses import dataclass, replace

from airlint.findings import Edit, Finding, Fix
from airlint.rules.base import LintOptions, rule_codes
from airlint.rules.linting import FileReport
from airlint.rules.suppression.al900_unused_suppression import UnusedSuppression
from airlint.source.edits import line_ending, line_indent
from airlint.source.scanner import Document
from airlint.source.tokens import Token

FILE_LEVEL_CODES = ("AL001", "AL002")
"""Findings about the file as a whole: ``--add-suppressions`` disables them file-wide."""


@functools.cache
def _head_re() -> re.Pattern[bytes]:
    return re.compile(rb"<!--\s*airlint\s*:")


@functools.cache
def _directive_re() -> re.Pattern[bytes]:
    return re.compile(
        rb"<!--\s*airlint\s*:\s*(?P<kind>disable-file|disable)\s*=\s*"
        rb"(?P<codes>[A-Za-z0-9]+(?:\s*,\s*[A-Za-z0-9]+)*)(?:\s+.*?|\s*)-->\Z",
        re.DOTALL,
    )


@functools.cache
def _code_re() -> re.Pattern[bytes]:
    return re.compile(rb"[A-Za-z0-9]+")


@dataclass(frozen=True)
class Directive:
    """One suppression comment: its token, kind, codes and the lines a ``disable`` covers."""

    token: Token
    file_wide: bool
    codes: tuple[str, ...]
    codes_span: tuple[int, int]
    lines: tuple[int, int]

    def covers(self, finding: Finding) -> bool:
        if finding.code not in self.codes:
            return False
        return self.file_wide or self.lines[0] <= finding.line <= self.lines[1]


def _line_of(document: Document, offset: int) -> int:
    return bisect_right(document.line_starts(), offset)


def parse(document: Document) -> tuple[list[Directive], list[Token]]:
    """The file's suppression directives, and the ``airlint:`` comments that are malformed."""
    directives: list[Directive] = []
    malformed: list[Token] = []
    if b"airlint" not in document.data:  # no directive can be there: spare the token list
        return directives, malformed
    for index, token in enumerate(document.tokens):
        if token.kind != "comment":
            continue
        text = document.data[token.start : token.end]
        if not _head_re().match(text):
            continue
        match = _directive_re().match(text)
        if match is None:
            malformed.append(token)
            continue
        begin, end = match.span("codes")
        codes = tuple(code.decode().upper() for code in _code_re().findall(match.group("codes")))
        directives.append(
            Directive(
                token,
                match.group("kind") == b"disable-file",
                codes,
                (token.start + begin, token.start + end),
                (_line_of(document, token.start), _last_covered_line(document, index)),
            )
        )
    return directives, malformed


def _last_covered_line(document: Document, index: int) -> int:
    """The line after the comment, extended over tags that start there and span more lines."""
    tokens = document.tokens
    last = _line_of(document, tokens[index].end - 1) + 1
    for token in tokens[index + 1 :]:
        if token.kind == "text":
            continue
        if _line_of(document, token.start) > last:
            break
        last = max(last, _line_of(document, token.end - 1))
    return last


def fully_linted(document: Document) -> bool:
    """Whether every family ran on the file (as :func:`airlint.rules.file.gate.check` decides)."""
    root = document.root
    return (
        not document.blank
        and not document.problems
        and root is not None
        and root.name == "airframe"
    )


def apply(report: FileReport, options: LintOptions) -> FileReport:
    """Drop the suppressed findings of a report and add AL900 for unused suppressions."""
    document = report.document
    if report.skipped or document is None or b"airlint" not in document.data:
        return report
    directives, malformed = parse(document)
    if not directives and not malformed:
        return report
    used: set[tuple[int, str]] = set()

    def suppressed(finding: Finding) -> bool:
        hits = [i for i, directive in enumerate(directives) if directive.covers(finding)]
        used.update((i, finding.code) for i in hits)
        return bool(hits)

    kept = [finding for finding in report.findings if not suppressed(finding)]
    if fully_linted(document) and options.enabled(UnusedSuppression.code):
        unused = list(_unused_findings(report.path, document, directives, used, malformed, options))
        kept += [finding for finding in unused if not suppressed(finding)]
        kept.sort(key=lambda finding: (finding.start, finding.code))
    return replace(report, findings=kept)


def _unused_findings(
    path: str,
    document: Document,
    directives: list[Directive],
    used: set[tuple[int, str]],
    malformed: list[Token],
    options: LintOptions,
) -> Iterable[Finding]:

    known = rule_codes()
    for token in malformed:
        yield _finding(
            path,
            document,
            options,
            token,
            "malformed suppression; write <!-- airlint: disable=CODE[,CODE] reason --> or "
            "disable-file=CODE",
            None,
        )
    for index, directive in enumerate(directives):
        unknown = [code for code in directive.codes if code not in known]
        unused = [
            code
            for code in directive.codes
            if code in known and (index, code) not in used and options.enabled(code)
        ]
        if not unknown and not unused:
            continue
        problems = []
        if unused:
            where = "in this file" if directive.file_wide else "on this line or the next"
            problems.append(f"no {', '.join(unused)} finding {where}")
        if unknown:
            problems.append(f"unknown code{'s' if len(unknown) > 1 else ''} {', '.join(unknown)}")
        keep = [code for code in directive.codes if code not in unused and code not in unknown]
        yield _finding(
            path,
            document,
            options,
            directive.token,
            f"unused suppression: {'; '.join(problems)}",
            _removal_fix(document, directive, keep),
        )


def _finding(
    path: str,
    document: Document,
    options: LintOptions,
    token: Token,
    message: str,
    fix: Fix | None,
) -> Finding:
    rule = UnusedSuppression
    line, column = document.position(token.start)
    end_line, end_column = document.position(token.end)
    return Finding(
        path,
        rule.code,
        rule.name,
        options.severities.get(rule.code, rule.severity),
        message,
        token.start,
        token.end,
        line,
        column,
        end_line,
        end_column,
        fix,
    )


def _removal_fix(document: Document, directive: Directive, keep: list[str]) -> Fix:
    if keep:
        start, end = directive.codes_span
        dropped = ", ".join(code for code in directive.codes if code not in keep)
        return Fix(
            "safe",
            f"remove {dropped} from the suppression",
            (Edit(start, end, ",".join(keep).encode()),),
        )
    return Fix("safe", "remove the suppression", (_remove_span(document.data, directive.token),))


def _remove_span(data: bytes, token: Token) -> Edit:
    """Remove a comment; with its line when it stands alone, else with the blanks before it."""
    start, end = token.start, token.end
    line_start = data.rfind(b"\n", 0, start) + 1
    line_end = data.find(b"\n", end)
    line_end = len(data) if line_end < 0 else line_end + 1
    if data[end:line_end].strip():
        return Edit(start, end, b"")
    if not data[line_start:start].strip():
        return Edit(line_start, line_end, b"")
    return Edit(len(data[:start].rstrip(b" \t")), end, b"")


def comment(codes: Iterable[str], file_wide: bool = False) -> bytes:
    kind = "disable-file" if file_wide else "disable"
    return f"<!-- airlint: {kind}={','.join(sorted(set(codes)))} -->".encode("ascii")


def add_suppressions(document: Document, findings: Iterable[Finding]) -> tuple[bytes, int]:
    """The file's bytes with a suppression comment for every finding; and how many were added.

    A comment goes on its own line above the line where a finding starts (above the start of a
    multi-line tag that holds that line), indented like it, with the file's line ending; codes
    on one line are merged. File-level findings get one ``disable-file`` comment at the top.
    """
    eol = line_ending(document)
    token_starts = [token.start for token in document.tokens]
    line_codes: dict[int, set[str]] = {}
    file_codes: set[str] = set()
    for finding in findings:
        if finding.code in FILE_LEVEL_CODES:
            file_codes.add(finding.code)
        else:
            line_codes.setdefault(_anchor(document, token_starts, finding.start), set()).add(
                finding.code
            )
    inserts: list[tuple[int, int, bytes]] = []  # (offset, order, bytes)
    content = _content_start(document)
    declaration = content if document.data[:content].endswith(b"?>") else None
    if file_codes:
        inserts.append(_file_insertion(document, declaration, content, file_codes, eol))
    for anchor, codes in line_codes.items():
        if anchor >= content:
            inserts.append((anchor, 1, line_indent(document, anchor) + comment(codes) + eol))
        elif declaration is not None:  # on line 1 with the XML declaration: same line, after it
            inserts.append((declaration, 1, comment(codes)))
        else:  # just after a byte-order mark
            inserts.append((content, 1, comment(codes) + eol))
    inserts.sort(key=lambda insert: insert[:2])
    out, position = [], 0
    for offset, _, text in inserts:
        out += [document.data[position:offset], text]
        position = offset
    out.append(document.data[position:])
    return b"".join(out), len(inserts)


def _file_insertion(
    document: Document, declaration: int | None, content: int, codes: set[str], eol: bytes
) -> tuple[int, int, bytes]:
    """A ``disable-file`` comment on the line after the XML declaration, else at the top."""
    text = comment(codes, file_wide=True) + eol
    if declaration is None:
        return content, 0, text
    for newline in (b"\r\n", b"\n"):
        if document.data.startswith(newline, declaration):
            return declaration + len(newline), 0, text
    return declaration, 0, eol + text


def _anchor(document: Document, token_starts: list[int], offset: int) -> int:
    """The start of the line holding ``offset``, moved up while it falls inside a tag or comment."""
    starts, tokens = document.line_starts(), document.tokens
    while True:
        line_start = starts[bisect_right(starts, offset) - 1]
        token = tokens[bisect_right(token_starts, line_start) - 1] if tokens else None
        if (
            token is None
            or token.kind == "text"
            or token.start == line_start
            or token.end <= line_start
        ):
            return line_start
        offset = token.start


def _content_start(document: Document) -> int:
    """Just past the byte-order mark and the XML declaration: nothing may be inserted before."""
    start = 3 if document.bom else 0
    for token in document.tokens[:2]:
        if (
            token.kind == "pi"
            and token.start == start
            and document.data.startswith(b"<?xml", start)
        ):
            return token.end
    return start
