"""``--format text`` and ``concise``: ``path:line:col: CODE [severity] message`` lines.

``text`` adds the source line with a caret under the span, and a summary.
"""

from __future__ import annotations

from collections import Counter
from typing import TYPE_CHECKING, TextIO

from airlint.findings import Finding
from airlint.reporters.base import Reporter, escape_path
from airlint.rules.engine import FileReport
from airlint.source.scanner import Source

if TYPE_CHECKING:
    from rich.console import Console

_STYLES = {"error": "bold red", "warning": "yellow", "info": "cyan"}


SNIPPET_CONTEXT = 60
"""Characters of a long source line shown before and after a finding's span."""
_CONTROL = {code: "\ufffd" for code in (*range(0x20), 0x7F, *range(0x80, 0xA0)) if code != 0x09}


def printable(text: str) -> str:
    """``text`` with control characters (escape sequences, BEL, CR, C1) shown as U+FFFD, so a
    file cannot drive the terminal it is reported on; one character each, columns stay."""
    return text.translate(_CONTROL)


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


def _summary(counts: Counter[str], checked: int, skipped: int) -> str:
    parts = [
        f"{counts[label]} {label}{'s' if counts[label] != 1 else ''}"
        for label in ("error", "warning", "info")
        if counts[label]
    ]
    line = f"{', '.join(parts) if parts else 'no problems'} in {checked} file{'s' if checked != 1 else ''}"
    if skipped:
        line += f" ({skipped} non-airframe XML file{'s' if skipped != 1 else ''} skipped)"
    return line


def _lines(file_report: FileReport, full: bool) -> list[tuple[str, str]]:
    lines: list[tuple[str, str]] = []  # (text, style)
    last, line = 0, ""  # each source line is prepared once, however many findings it holds
    for finding in file_report.findings:
        label = finding.severity.label
        lines.append(
            (
                printable(
                    f"{escape_path(finding.path)}:{finding.line}:{finding.column}: "
                    f"{finding.code} [{label}] {finding.message}"
                ),
                _STYLES[label],
            )
        )
        if full and file_report.source is not None and file_report.source.data:
            if finding.line != last:
                last, line = finding.line, shown_line(file_report.source, finding.line)
            source, caret = snippet(file_report.source, finding, line)
            lines.append((f"  {source}", ""))
            lines.append((f"  {caret}", _STYLES[label]))
    return lines


class TextReporter(Reporter):
    """Each finding with its source line and a caret under its span, then a summary."""

    full = True

    def __init__(self, stream: TextIO, color: bool) -> None:
        super().__init__(stream, color)
        self.counts: Counter[str] = Counter()
        self._console: Console | None = None

    def file(self, report: FileReport) -> None:
        self.counts.update(finding.severity.label for finding in report.findings)
        self._write(_lines(report, self.full))

    def finish(self, errors: list[str]) -> None:
        if self.full:
            self._write([(_summary(self.counts, self.checked, self.skipped), "bold")])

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
