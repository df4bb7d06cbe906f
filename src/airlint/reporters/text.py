"""``--format text`` and ``concise``: ``path:line:col: CODE [severity] message`` lines, with
``[*]`` after the severity of a finding that ``airlint fix`` fixes.

``text`` adds the source line with a caret under the span, and a summary that counts the
findings, the files that have them and the files checked, and says how many are fixable.
"""

from __future__ import annotations

from collections import Counter
from typing import TYPE_CHECKING, TextIO

from airlint.findings import Finding
from airlint.reporters.base import Reporter, escape_path
from airlint.rules.linting import FileReport
from airlint.source.text import Source

if TYPE_CHECKING:
    from rich.console import Console

_STYLES = {"error": "bold red", "warning": "yellow", "info": "cyan"}


SNIPPET_CONTEXT = 60
"""Characters of a long source line shown before and after a finding's span."""
_BIDI = (0x061C, 0x200E, 0x200F, *range(0x202A, 0x202F), *range(0x2066, 0x206A))
_CONTROL = {
    code: "\ufffd" for code in (*range(0x20), 0x7F, *range(0x80, 0xA0), *_BIDI) if code != 0x09
}


def printable(text: str) -> str:
    """``text`` with control characters (escape sequences, BEL, CR, C1, bidirectional
    controls) shown as U+FFFD, so a file cannot drive the terminal it is reported on; one
    character each, columns stay."""
    return text.translate(_CONTROL)


def not_a_command(text: str) -> str:
    """``text`` as a line of output that a CI log cannot read as a workflow command: one
    that would start with ``::`` (after blanks, as GitHub reads it) shows its first colon as
    U+2236, which looks the same and keeps the columns."""
    stripped = text.lstrip()
    if not stripped.startswith("::"):
        return text
    at = len(text) - len(stripped)
    return text[:at] + "\u2236" + text[at + 1 :]


def snippet(document: Source, finding: Finding, line: str | None = None) -> tuple[str, str]:
    """The finding's first source line and a caret line under its span on that line.

    A long line is cut to the span and :data:`SNIPPET_CONTEXT` characters around it, so the
    output stays proportional to the findings, not to findings times line length. ``line``
    is :func:`shown_line` of the finding's line, when the caller already has it.
    """
    text = shown_line(document, finding.line) if line is None else line
    start = finding.column - 1
    width = (
        finding.end_column - finding.column
        if finding.end_line == finding.line
        else len(text) - finding.column + 1
    )
    width = max(min(width, len(text) - start, 2 * SNIPPET_CONTEXT), 1)
    begin = max(start - SNIPPET_CONTEXT, 0)
    end = min(start + width + SNIPPET_CONTEXT, len(text))
    head = "…" if begin > 0 else ""
    tail = "…" if end < len(text) else ""
    shown = head + text[begin:end] + tail
    return shown, " " * (start - begin + len(head)) + "^" + "~" * (width - 1)


def shown_line(document: Source, line: int) -> str:
    """Source ``line`` as snippets show it: tabs as one space, control characters replaced."""
    return printable(document.line_text(line).expandtabs(1))


FIXABLE = "[*]"
"""The mark of a finding that ``airlint fix`` fixes (a safe fix), as ruff marks them."""


def _plural(count: int, word: str, plural: str = "s") -> str:
    return f"{count} {word}{plural if count != 1 else ''}"


def _summary(counts: Counter[str], having: int, checked: int, skipped: int) -> str:
    """``6 warnings in 1 file, 6 files checked``: the findings by severity, the files that
    have them, the files checked, and the non-airframe files skipped."""
    parts = [
        _plural(counts[label], label) for label in ("error", "warning", "info") if counts[label]
    ]
    if parts:
        line = (
            f"{', '.join(parts)} in {_plural(having, 'file')}, {_plural(checked, 'file')} checked"
        )
    else:
        line = f"no problems in {_plural(checked, 'file')}"
    if skipped:
        line += f" ({_plural(skipped, 'non-airframe XML file')} skipped)"
    return line


def _fixable_summary(safe: int, unsafe: int) -> str | None:
    """How many findings ``airlint fix`` would fix, and how many more need ``--unsafe-fixes``
    (None when no finding has a fix)."""
    if not safe and not unsafe:
        return None
    parts = []
    if safe:
        parts.append(f"{FIXABLE} {safe} fixable with 'airlint fix'")
    if unsafe:
        kind = "more" if safe else "fixable"
        change = "it changes" if unsafe == 1 else "they change"
        parts.append(f"{unsafe} {kind} with 'airlint fix --unsafe-fixes' ({change} behaviour)")
    return parts[0] if len(parts) == 1 else f"{parts[0]}; {parts[1]}"


def _mark(finding: Finding) -> str:
    fix = finding.fix
    return f" {FIXABLE}" if fix is not None and fix.edits and fix.applicability == "safe" else ""


def _lines(file_report: FileReport, full: bool, hints: bool) -> list[tuple[str, str]]:
    lines: list[tuple[str, str]] = []  # (text, style)
    last, line = 0, ""  # each source line is prepared once, however many findings it holds
    for finding in file_report.findings:
        label = finding.severity.label
        lines.append(
            (
                printable(
                    f"{escape_path(finding.path)}:{finding.line}:{finding.column}: "
                    f"{finding.code} [{label}]{_mark(finding) if hints else ''} "
                    f"{finding.message}"
                ),
                _STYLES[label],
            )
        )
        if full and file_report.source is not None and file_report.source.data:
            if finding.line != last:
                last, line = finding.line, shown_line(file_report.source, finding.line)
            source, caret = snippet(file_report.source, finding, line)
            lines.append((not_a_command(f"  {source}"), ""))
            lines.append((f"  {caret}", _STYLES[label]))
    return lines


class TextReporter(Reporter):
    """Each finding with its source line and a caret under its span, then a summary."""

    full = True

    def __init__(self, stream: TextIO, color: bool) -> None:
        super().__init__(stream, color)
        self.counts: Counter[str] = Counter()
        self.having = 0  # files with findings
        self.fixable = [0, 0]  # findings with an unsafe fix, with a safe fix
        self._console: Console | None = None

    def file(self, report: FileReport) -> None:
        self.counts.update(finding.severity.label for finding in report.findings)
        self.having += bool(report.findings)
        for finding in report.findings:
            if finding.fix is not None and finding.fix.edits:
                self.fixable[finding.fix.applicability == "safe"] += 1
        self._write(_lines(report, self.full, self.fix_hints))

    def finish(self, errors: list[str]) -> None:
        if not self.full:
            return
        lines = [(_summary(self.counts, self.having, self.checked, self.skipped), "bold")]
        fixable = _fixable_summary(self.fixable[True], self.fixable[False])
        if self.fix_hints and fixable is not None:
            lines.append((fixable, ""))
        self._write(lines)

    def _write(self, lines: list[tuple[str, str]]) -> None:
        if not self.color:
            self.stream.write("".join(text + "\n" for text, _ in lines))
            return
        from rich.text import Text  # noqa: PLC0415 (rich: slow to import)

        if self._console is None:
            from rich.console import Console  # noqa: PLC0415 (rich: slow to import)

            self._console = Console(
                file=self.stream, force_terminal=True, highlight=False, soft_wrap=True
            )
        for text, style in lines:
            self._console.print(Text(text, style=style))


class ConciseReporter(TextReporter):
    """``--format concise``: one line per finding and nothing else."""

    full = False
