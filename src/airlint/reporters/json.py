"""``--format json``: one object with counts and every finding (the stable contract)."""

from __future__ import annotations

import json
from typing import Any, TextIO

from airlint.findings import Finding
from airlint.reporters.result import RunResult


def finding_dict(finding: Finding) -> dict[str, Any]:
    fix = finding.fix
    return {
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


def report(result: RunResult, stream: TextIO, color: bool) -> None:
    document = {
        "files_checked": len(result.checked),
        "files_skipped": result.files_skipped,
        "findings": [finding_dict(finding) for finding in result.findings()],
    }
    json.dump(document, stream, indent=2)
    stream.write("\n")
