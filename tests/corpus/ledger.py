"""The verdict ledger: a verdict on every warning and error airlint reports on the corpus.

``verdicts/<family>.toml`` holds ``[[verdict]]`` entries keyed by ``path`` (relative to
``conf/airframes``), ``code``, ``line`` and ``column``, with ``verdict`` TRUE, FALSE or UNCLEAR
and a one-line ``reason`` (other keys are allowed and ignored). :func:`compare` sets the current
findings against it; :func:`precision_tables` gives the figures that ``test_verdicts.py`` prints
and ``update_triage_docs.py`` writes into ``docs/corpus-triage.md``.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from collections import Counter
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

if sys.version_info >= (3, 11):
    import tomllib
else:  # pragma: no cover - exercised on Python < 3.11 only
    import tomli as tomllib

LEDGER = Path(__file__).resolve().parent / "verdicts"
VERDICTS = ("TRUE", "FALSE", "UNCLEAR")
JUDGED = ("warning", "error")
"""Findings at these severities must have a verdict; info findings need none."""

Key = tuple[str, str, int, int]  # path, code, line, column


@dataclass(frozen=True)
class Verdict:
    path: str
    code: str
    line: int
    column: int
    verdict: str
    reason: str
    where: str  # the ledger file, for error messages

    @property
    def key(self) -> Key:
        return (self.path, self.code, self.line, self.column)


@dataclass(frozen=True)
class Current:
    """A finding of the current run, at its key, with its severity."""

    path: str
    code: str
    line: int
    column: int
    severity: str
    message: str

    @property
    def key(self) -> Key:
        return (self.path, self.code, self.line, self.column)


def load_ledger(folder: Path = LEDGER) -> dict[Key, Verdict]:
    """Every verdict of every ledger file; a malformed or duplicated entry raises ValueError."""
    verdicts: dict[Key, Verdict] = {}
    for ledger in sorted(folder.glob("*.toml")):
        with ledger.open("rb") as handle:
            entries: list[dict[str, Any]] = tomllib.load(handle).get("verdict", [])
        for number, entry in enumerate(entries, 1):
            where = f"{ledger.name} entry {number}"
            try:
                verdict = Verdict(
                    path=str(entry["path"]),
                    code=str(entry["code"]),
                    line=int(entry["line"]),
                    column=int(entry["column"]),
                    verdict=str(entry["verdict"]),
                    reason=str(entry.get("reason", "")),
                    where=where,
                )
            except KeyError as missing:
                raise ValueError(f"{where}: missing {missing}") from None
            if verdict.verdict not in VERDICTS:
                raise ValueError(f"{where}: verdict {verdict.verdict!r} is not one of {VERDICTS}")
            if verdict.key in verdicts:
                raise ValueError(f"{where}: same key as {verdicts[verdict.key].where}")
            verdicts[verdict.key] = verdict
    return verdicts


def current_findings(corpus: Path) -> list[Current]:
    """``airlint check`` over the whole corpus, without the cache, paths relative to it."""
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "airlint",
            "check",
            "--no-cache",
            "--format",
            "json-lines",
            str(corpus),
        ],
        capture_output=True,
        text=True,
        check=False,
    )
    if done.returncode not in (0, 1):
        raise RuntimeError(f"airlint check failed ({done.returncode}): {done.stderr}")
    findings = []
    for text in done.stdout.splitlines():
        entry = json.loads(text)
        findings.append(
            Current(
                path=Path(os.path.relpath(entry["path"], corpus)).as_posix(),
                code=entry["code"],
                line=entry["line"],
                column=entry["column"],
                severity=entry["severity"],
                message=entry["message"],
            )
        )
    return findings


@dataclass
class Comparison:
    unjudged: list[Current] = field(default_factory=list)
    false_reported: list[tuple[Current, Verdict]] = field(default_factory=list)
    true_lost: list[Verdict] = field(default_factory=list)

    def problems(self) -> list[str]:
        lines = [
            f"no verdict: {f.path}:{f.line}:{f.column}: {f.code} [{f.severity}] {f.message}"
            for f in self.unjudged
        ]
        lines += [
            f"FALSE but still reported: {f.path}:{f.line}:{f.column}: {f.code} [{f.severity}]"
            f" ({v.where}: {v.reason})"
            for f, v in self.false_reported
        ]
        lines += [
            f"TRUE but no longer reported: {v.path}:{v.line}:{v.column}: {v.code}"
            f" ({v.where}: {v.reason})"
            for v in self.true_lost
        ]
        return lines


def compare(findings: list[Current], ledger: dict[Key, Verdict]) -> Comparison:
    """Warnings and errors without a verdict, FALSE ones still reported at warning or error, and
    TRUE ones no longer reported at warning or error. UNCLEAR ones may come and go."""
    result = Comparison()
    judged = {f.key: f for f in findings if f.severity in JUDGED}
    for finding in judged.values():
        verdict = ledger.get(finding.key)
        if verdict is None:
            result.unjudged.append(finding)
        elif verdict.verdict == "FALSE":
            result.false_reported.append((finding, verdict))
    result.true_lost = [v for v in ledger.values() if v.verdict == "TRUE" and v.key not in judged]
    return result


def _precision(counts: Counter[str]) -> str:
    decided = counts["TRUE"] + counts["FALSE"]
    return f"{counts['TRUE'] / decided:.0%}" if decided else "–"


def precision_tables(findings: list[Current], ledger: dict[Key, Verdict]) -> str:
    """Markdown tables: per code and per severity, the verdicts of the current warnings and
    errors and their precision TRUE / (TRUE + FALSE); then the baseline precision over every
    judged entry of the ledger (current findings and the FALSE ones since removed)."""
    by_code: dict[str, Counter[str]] = {}
    by_severity: dict[str, Counter[str]] = {}
    for finding in findings:
        if finding.severity not in JUDGED:
            continue
        verdict = ledger.get(finding.key)
        label = verdict.verdict if verdict else "none"
        by_code.setdefault(finding.code, Counter())[label] += 1
        by_severity.setdefault(finding.severity, Counter())[label] += 1
    header = "| {} | findings | TRUE | FALSE | UNCLEAR | no verdict | precision |\n|---|---:|---:|---:|---:|---:|---:|"

    def rows(table: dict[str, Counter[str]]) -> list[str]:
        return [
            f"| {name} | {sum(c.values())} | {c['TRUE']} | {c['FALSE']} | {c['UNCLEAR']}"
            f" | {c['none']} | {_precision(c)} |"
            for name, c in sorted(table.items())
        ]

    total: Counter[str] = Counter()
    for counts in by_code.values():
        total.update(counts)
    every: Counter[str] = Counter(v.verdict for v in ledger.values())
    lines = [header.format("code"), *rows(by_code)]
    lines.append(
        f"| all | {sum(total.values())} | {total['TRUE']} | {total['FALSE']} | {total['UNCLEAR']}"
        f" | {total['none']} | {_precision(total)} |"
    )
    lines += ["", header.format("severity"), *rows(by_severity), ""]
    lines.append(
        f"Baseline, over all {len(ledger)} judged entries of the ledger (current findings and"
        f" false positives since removed): {every['TRUE']} TRUE, {every['FALSE']} FALSE,"
        f" {every['UNCLEAR']} UNCLEAR, precision {_precision(every)}."
    )
    return "\n".join(lines) + "\n"
