"""``--format sarif``: SARIF 2.1.0 ready for GitHub code scanning (``upload-sarif``)."""

from __future__ import annotations

import json
import os
from pathlib import Path
from typing import Any, TextIO
from urllib.parse import quote

from airlint import __version__
from airlint.findings import Finding
from airlint.reporters.base import (
    Fingerprints,
    Reporter,
    information_uri,
    json_text,
    level,
    relative_path,
    repository_root,
)
from airlint.reporters.ruledoc import fix_summary, markdown, paragraphs, plain
from airlint.rules.base import load_all
from airlint.rules.linting import FileReport

SCHEMA = "https://json.schemastore.org/sarif-2.1.0.json"
SRCROOT = "%SRCROOT%"
_MAX_TEXT = 1024  # GitHub's limit for short and full descriptions


def _clip(text: str) -> str:
    return text if len(text) <= _MAX_TEXT else text[: _MAX_TEXT - 1] + "…"


def rule_descriptors() -> list[dict[str, Any]]:

    descriptors = []
    for code, rule in load_all().items():
        documentation = rule.documentation()
        parts = paragraphs(documentation)
        fix = fix_summary(rule)
        properties: dict[str, Any] = {
            "tags": [rule.family()],
            "fixAvailability": rule.fix_availability.value,
        }
        if rule.fix_applicability is not None:
            properties["fixApplicability"] = rule.fix_applicability
        descriptors.append(
            {
                "id": code,
                "name": rule.name,
                "shortDescription": {"text": _clip(plain(rule.summary()))},
                "fullDescription": {"text": _clip(" ".join(parts[:2]))},
                "help": {
                    "text": f"{code} {rule.name}\n\nFix: {fix}\n\n{plain(documentation)}",
                    "markdown": f"**{code} `{rule.name}`**\n\nFix: {fix}\n\n"
                    f"{markdown(documentation)}",
                },
                "defaultConfiguration": {"level": level("sarif", rule.severity)},
                "properties": properties,
            }
        )
    return descriptors


def _location(finding: Finding, root: str) -> dict[str, Any]:
    relative = relative_path(finding.path, root)
    if relative is not None:
        artifact = {"uri": quote(os.fsencode(relative)), "uriBaseId": SRCROOT}
    else:
        artifact = {
            "uri": Path(finding.path).resolve().as_uri() if finding.path != "-" else "stdin"
        }
    return {
        "physicalLocation": {
            "artifactLocation": artifact,
            "region": {
                "startLine": finding.line,
                "startColumn": finding.column,
                "endLine": finding.end_line,
                "endColumn": finding.end_column,
            },
        }
    }


def sarif_log(found: list[tuple[Finding, str]], errors: list[str], root: str) -> dict[str, Any]:
    """The log of a run: its ``found`` findings with their fingerprints, and its ``errors``."""
    rules = rule_descriptors()
    index = {rule["id"]: number for number, rule in enumerate(rules)}
    results = []
    for finding, fingerprint in found:
        result: dict[str, Any] = {
            "ruleId": finding.code,
            "ruleIndex": index[finding.code],
            "level": level("sarif", finding.severity),
            "message": {"text": finding.message},
            "locations": [_location(finding, root)],
            "partialFingerprints": {"primaryLocationLineHash": fingerprint},
        }
        if finding.in_broken_file:  # the build cannot read the file yet (AL002)
            result["properties"] = {"inBrokenFile": True}
        results.append(result)
    invocation: dict[str, Any] = {"executionSuccessful": not errors}
    if errors:
        invocation["toolExecutionNotifications"] = [
            {"level": "error", "message": {"text": message}} for message in errors
        ]
    driver: dict[str, Any] = {
        "name": "airlint",
        "version": __version__,
        "semanticVersion": __version__,
    }
    home = information_uri()
    if home is not None:  # SARIF allows none; a made-up one would mislead
        driver["informationUri"] = home
    run = {
        "tool": {"driver": {**driver, "rules": rules}},
        "originalUriBaseIds": {SRCROOT: {"uri": Path(root).as_uri() + "/"}},
        "columnKind": "unicodeCodePoints",
        "invocations": [invocation],
        "results": results,
    }
    return {"$schema": SCHEMA, "version": "2.1.0", "runs": [run]}


class SarifReporter(Reporter):
    def __init__(self, stream: TextIO, color: bool) -> None:
        super().__init__(stream, color)
        self.root = repository_root()
        self.fingerprints = Fingerprints(self.root)
        self.found: list[tuple[Finding, str]] = []  # one document, written at the end

    def file(self, report: FileReport) -> None:
        self.found += self.fingerprints.of(report)

    def finish(self, errors: list[str]) -> None:
        log = json.dumps(sarif_log(self.found, errors, self.root), indent=2, ensure_ascii=False)
        self.stream.write(json_text(log) + "\n")
