"""``--format github``: workflow-command annotations, plus a step summary when there are many.

GitHub shows at most 10 annotations of each level per step and 50 per run, so the annotations
are written most severe first and, past those limits, the full list is appended to the file
named by ``$GITHUB_STEP_SUMMARY`` as a Markdown table.
"""

from __future__ import annotations

import html
import os
import re
import sys
from collections import Counter
from typing import TextIO

from airlint.findings import Finding
from airlint.reporters.base import (
    Reporter,
    by_importance,
    display_path,
    escape_path,
    level,
    repository_root,
)
from airlint.rules.linting import FileReport

PER_LEVEL_LIMIT = 10
TOTAL_LIMIT = 50


def escape_data(text: str) -> str:
    return text.replace("%", "%25").replace("\r", "%0D").replace("\n", "%0A")


def escape_property(text: str) -> str:
    return escape_data(text).replace(":", "%3A").replace(",", "%2C")


def annotation(finding: Finding, root: str) -> str:
    properties = {
        "file": escape_path(display_path(finding.path, root), percent=False),
        "line": finding.line,
        "col": finding.column,
        "endLine": finding.end_line,
        "endColumn": finding.end_column,
        "title": f"airlint ({finding.code})",
    }
    joined = ",".join(f"{key}={escape_property(str(value))}" for key, value in properties.items())
    return f"::{level('github', finding.severity)} {joined}::{escape_data(finding.message)}"


def exceeds_limits(findings: list[Finding]) -> bool:
    counts = Counter(finding.severity for finding in findings)
    return len(findings) > TOTAL_LIMIT or any(count > PER_LEVEL_LIMIT for count in counts.values())


_MARKDOWN = re.compile(r"([\\`*_{}\[\]()#+!|~-])")


def _cell(text: str) -> str:
    """``text`` as literal text in a Markdown table cell: HTML (``<module>``, ``&``) shown as
    typed, Markdown punctuation backslash-escaped, line breaks as spaces."""
    flat = text.replace("\r", " ").replace("\n", " ")
    return _MARKDOWN.sub(r"\\\1", html.escape(flat, quote=False))


def summary_table(findings: list[Finding], root: str) -> str:
    lines = [
        f"### airlint: {len(findings)} finding{'s' if len(findings) != 1 else ''}",
        "",
        "GitHub shows only the first annotations of each level; this is the full list.",
        "",
        "| File | Line | Column | Code | Severity | Message |",
        "| --- | ---: | ---: | --- | --- | --- |",
    ]
    lines += [
        f"| {_cell(escape_path(display_path(f.path, root)))} | {f.line} | {f.column} | {f.code} "
        f"| {f.severity.label} | {_cell(f.message)} |"
        for f in findings
    ]
    return "\n".join(lines) + "\n\n"


class GithubReporter(Reporter):
    def __init__(self, stream: TextIO, color: bool) -> None:
        super().__init__(stream, color)
        self.findings: list[Finding] = []  # written most severe first

    def file(self, report: FileReport) -> None:
        self.findings += report.findings

    def finish(self, errors: list[str]) -> None:
        root = repository_root()
        findings = by_importance(self.findings)
        for finding in findings:
            self.stream.write(annotation(finding, root) + "\n")
        summary_file = os.environ.get("GITHUB_STEP_SUMMARY")
        if summary_file and exceeds_limits(findings):
            try:
                with open(summary_file, "a", encoding="utf-8") as handle:
                    handle.write(summary_table(findings, root))
            except OSError as error:
                print(
                    f"airlint: warning: {summary_file}: {error.strerror or error}",
                    file=sys.stderr,
                )
