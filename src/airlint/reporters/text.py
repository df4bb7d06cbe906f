"""``--format text`` and ``concise``: ``path:line:col: CODE [severity] message`` lines.

``text`` adds the source line with a caret under the span, and a summary.
"""

from __future__ import annotations

from collections import Counter
from typing import TextIO

from airlint.findings import Finding
from airlint.reporters.base import escape_path
from airlint.reporters.result import RunResult
from airlint.source.scanner import Source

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


def summary(result: RunResult) -> str:
    counts = Counter(finding.severity.label for finding in result.findings())
    parts = [
        f"{counts[label]} {label}{'s' if counts[label] != 1 else ''}"
        for label in ("error", "warning", "info")
        if counts[label]
    ]
    checked = len(result.checked)
    line = f"{', '.join(parts) if parts else 'no problems'} in {checked} file{'s' if checked != 1 else ''}"
    if result.files_skipped:
        line += f" ({result.files_skipped} non-airframe XML file{'s' if result.files_skipped != 1 else ''} skipped)"
    return line


def _lines(result: RunResult, full: bool) -> list[tuple[str, str]]:
    lines: list[tuple[str, str]] = []  # (text, style)
    for file_report in result.checked:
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
    if full:
        lines.append((summary(result), "bold"))
    return lines


def _write(lines: list[tuple[str, str]], stream: TextIO, color: bool) -> None:
    if not color:
        stream.write("".join(text + "\n" for text, _ in lines))
        return
    from rich.console import Console  # noqa: PLC0415 (rich: slow to import)
    from rich.text import Text  # noqa: PLC0415 (rich: slow to import)

    console = Console(file=stream, force_terminal=True, highlight=False, soft_wrap=True)
    for text, style in lines:
        console.print(Text(text, style=style))


def report(result: RunResult, stream: TextIO, color: bool) -> None:
    """Each finding with its source line and a caret under its span, then a summary."""
    _write(_lines(result, full=True), stream, color)


def report_concise(result: RunResult, stream: TextIO, color: bool) -> None:
    """``--format concise``: one line per finding and nothing else."""
    _write(_lines(result, full=False), stream, color)
