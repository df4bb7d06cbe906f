"""Lint one file: bytes -> scanner -> model -> rule families -> findings."""

from __future__ import annotations

from dataclasses import dataclass

from airlint.findings import Finding
from airlint.model.airframe import Airframe
from airlint.model.includes import IncludeTrace
from airlint.rules.base import (
    FAMILIES,
    Context,
    LintOptions,
    Rule,
    applies,
    family_codes,
    family_rules,
)
from airlint.rules.file import gate as file_rules
from airlint.rules.file.facts import readability
from airlint.source.scanner import Document, scan
from airlint.source.text import Source


@dataclass
class FileReport:
    """One file's findings; ``source`` quotes the file, ``document`` and ``airframe`` are the
    scanned tree and model, kept only in the process that linted it."""

    path: str
    findings: list[Finding]
    skipped: bool = False
    document: Document | None = None
    airframe: Airframe | None = None
    source: Source | None = None
    notes: frozenset[str] = frozenset()
    """What the run says once about the file besides findings (:data:`Context.notes`)."""
    include_trace: IncludeTrace | None = None
    """What the lint saw of the file system (:data:`Context.include_trace`)."""

    def __post_init__(self) -> None:
        if self.source is None:
            self.source = self.document

    def detached(self) -> FileReport:
        """The report without its tree: small to send from a worker process."""
        source = self.document.source() if self.document is not None else self.source
        return FileReport(
            self.path,
            self.findings,
            self.skipped,
            source=source,
            notes=self.notes,
            include_trace=self.include_trace,
        )


class _Family:
    """One family of a run's plan: its enabled codes, and their rules once the family has
    applied to a file (so a run imports only the families its files can use)."""

    def __init__(self, name: str, codes: frozenset[str]) -> None:
        self.name = name
        self.codes = codes
        self._rules: list[type[Rule]] | None = None

    def rules(self) -> list[type[Rule]]:
        if self._rules is None:
            self._rules = [rule for rule in family_rules(self.name) if rule.code in self.codes]
        return self._rules


# One plan, keyed by the selection function: a run lints every file with the same one.
_last_plan: list[tuple[object, list[_Family]]] = []


def rules_to_run(options: LintOptions) -> list[_Family]:
    """The families after ``file`` that have an enabled rule, each with its enabled codes.

    Computed once per selection, not once per file, without importing any rule.
    """
    if _last_plan and _last_plan[0][0] is options.enabled:
        return _last_plan[0][1]
    plan = []
    for family in FAMILIES[1:-1]:
        enabled = frozenset(code for code in family_codes(family) if options.enabled(code))
        if enabled:
            plan.append(_Family(family, enabled))
    _last_plan[:] = [(options.enabled, plan)]
    return plan


def lint_bytes(
    data: bytes, path: str, options: LintOptions | None = None, lossless: bool = False
) -> FileReport:
    """Lint one file's bytes. Never raises for any input. ``lossless`` forces the pure-Python
    scanner (the findings are the same; for tests and measurements)."""
    options = options or LintOptions()
    document = scan(data, lossless)
    context = Context(path, document, options)
    if not file_rules.check(context):
        skip = not options.named or context.shared(readability).other
        return _report(context, skipped=skip and not context.findings)
    for family in rules_to_run(options):
        if applies(family.name, context):
            for rule in family.rules():
                rule.check(context)
    file_rules.settle(context)
    context.findings.sort(key=lambda finding: (finding.start, finding.code))
    return _report(context, skipped=False)


def _report(context: Context, skipped: bool) -> FileReport:
    return FileReport(
        context.path,
        context.findings,
        skipped,
        context.document,
        context.airframe,
        notes=frozenset(context.notes),
        include_trace=context.include_trace,
    )
