"""``--format gitlab``: a GitLab Code Quality report (a JSON array of issues)."""

from __future__ import annotations

import json
from typing import Any, TextIO

from airlint.reporters.base import (
    display_path,
    fingerprints,
    json_text,
    level,
    repository_root,
)
from airlint.reporters.result import RunResult


def report(result: RunResult, stream: TextIO, color: bool) -> None:
    root = repository_root()
    issues: list[dict[str, Any]] = [
        {
            "description": f"{finding.code} {finding.message}",
            "check_name": f"{finding.code} {finding.name}",
            "fingerprint": fingerprint.replace(":", "-"),
            "severity": level("gitlab", finding.severity),
            "location": {
                "path": display_path(finding.path, root),
                "lines": {"begin": finding.line, "end": finding.end_line},
            },
        }
        for finding, fingerprint in fingerprints(result, root)
    ]
    stream.write(json_text(json.dumps(issues, indent=2, ensure_ascii=False)) + "\n")
