"""``--format json``: one object with counts and every finding (the stable contract)."""

from __future__ import annotations

import json
from typing import Any, TextIO

from airlint.findings import Finding
from airlint.reporters.base import Reporter
from airlint.rules.linting import FileReport


def finding_dict(finding: Finding) -> dict[str, Any]:
    """The finding as the JSON formats write it; ``in_broken_file`` is there, true, only on a
    finding in a file the build cannot read yet (AL002)."""
    fix = finding.fix
    found: dict[str, Any] = {
        "path": finding.path,
        "line": finding.line,
        "column": finding.column,
        "end_line": finding.end_line,
        "end_column": finding.end_column,
        "start_byte": finding.start,
        "end_byte": finding.end,
        "code": finding.code,
        "name": finding.name,
        "severity": finding.severity.label,
        "message": finding.message,
        "fix": None
        if fix is None
        else {
            "applicability": fix.applicability,
            "message": fix.message,
            "edits": [
                {
                    "start_byte": edit.start,
                    "end_byte": edit.end,
                    "content": edit.content.decode("utf-8", "replace"),
                }
                for edit in fix.edits
            ],
        },
    }
    if finding.in_broken_file:
        found["in_broken_file"] = True
    return found


class JsonReporter(Reporter):
    def __init__(self, stream: TextIO, color: bool) -> None:
        super().__init__(stream, color)
        self.findings: list[Finding] = []  # the document starts with the counts

    def file(self, report: FileReport) -> None:
        self.findings += report.findings

    def finish(self, errors: list[str]) -> None:
        document = {
            "files_checked": self.checked,
            "files_skipped": self.skipped,
            "findings": [finding_dict(finding) for finding in self.findings],
        }
        json.dump(document, self.stream, indent=2)
        self.stream.write("\n")
