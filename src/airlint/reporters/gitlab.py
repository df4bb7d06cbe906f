"""``--format gitlab``: a GitLab Code Quality report (a JSON array of issues)."""

from __future__ import annotations

import json
from typing import Any, TextIO

from airlint.findings import Finding
from airlint.reporters.base import (
    Fingerprints,
    Reporter,
    display_path,
    json_text,
    level,
    repository_root,
)
from airlint.rules.linting import FileReport


class GitlabReporter(Reporter):
    def __init__(self, stream: TextIO, color: bool) -> None:
        super().__init__(stream, color)
        self.root = repository_root()
        self.fingerprints = Fingerprints(self.root)
        self.findings: list[tuple[Finding, str]] = []  # one JSON array, written at the end

    def file(self, report: FileReport) -> None:
        self.findings += self.fingerprints.of(report)

    def finish(self, errors: list[str]) -> None:
        issues: list[dict[str, Any]] = [
            {
                "description": f"{finding.code} {finding.message}",
                "check_name": f"{finding.code} {finding.name}",
                "fingerprint": fingerprint.replace(":", "-"),
                "severity": level("gitlab", finding.severity),
                "location": {
                    "path": display_path(finding.path, self.root),
                    "lines": {"begin": finding.line, "end": finding.end_line},
                },
            }
            for finding, fingerprint in self.findings
        ]
        self.stream.write(json_text(json.dumps(issues, indent=2, ensure_ascii=False)) + "\n")
