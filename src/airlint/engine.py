"""Lint one file: bytes -> scanner -> model -> rule families -> findings."""

from __future__ import annotations

import importlib
from dataclasses import dataclass, field
from types import ModuleType
from typing import TYPE_CHECKING, Callable, Optional

from airlint.findings import Finding, Fix, Severity
from airlint.model import Airframe, build
from airlint.rules import Rule
from airlint.scanner import Document, Source, scan

if TYPE_CHECKING:
    from airlint.geometry import Geometry


@dataclass
class LintOptions:
    """What a lint run of one file knows besides its bytes."""

    geometry: Optional[Geometry] = None
    named: bool = True  # named on the command line: a non-airframe is reported, not skipped
    severities: dict[str, Severity] = field(default_factory=dict)
    enabled: Callable[[str], bool] = lambda code: True
    normalization: Optional[str] = None  # configured normalization (paparazzi, wiki, per-axis)
    paparazzi_home: Optional[str] = None  # configured Paparazzi tree, as an absolute path


@dataclass
class FileReport:
    """One file's findings; ``source`` quotes the file, ``document`` and ``airframe`` are the
    scanned tree and model, kept only in the process that linted it."""

    path: str
    findings: list[Finding]
    skipped: bool = False
    document: Optional[Document] = None
    airframe: Optional[Airframe] = None
    source: Optional[Source] = None

    def __post_init__(self) -> None:
        if self.source is None:
            self.source = self.document

    def detached(self) -> FileReport:
        """The report without its tree: small to send from a worker process."""
        source = self.document.source() if self.document is not None else self.source
        return FileReport(self.path, self.findings, self.skipped, source=source)


class Context:
    """What a rule family sees: the file, its model, the declared layout, and a way to report."""

    def __init__(self, path: str, document: Document, options: LintOptions) -> None:
        self.path = path
        self.document = document
        self.options = options
        self.airframe = build(document)
        self.included: list[Airframe] = []  # airframes its includes bring, once resolved
        self.findings: list[Finding] = []

    @property
    def geometry(self) -> Optional[Geometry]:
        return self.options.geometry

    def report(
        self,
        rule: type[Rule],
        start: int,
        end: int,
        message: str,
        fix: Optional[Fix] = None,
    ) -> None:
        if not self.options.enabled(rule.code):
            return
        line, column = self.document.position(start)
        end_line, end_column = self.document.position(max(end, start))
        self.findings.append(
            Finding(
                path=self.path,
                code=rule.code,
                name=rule.name,
                severity=self.options.severities.get(rule.code, rule.severity),
                message=message,
                start=start,
                end=end,
                line=line,
                column=column,
                end_line=end_line,
                end_column=end_column,
                fix=fix,
            )
        )


FAMILIES = ("structure", "geometry", "wiring", "indi", "nps", "presets")
"""Rule families that run on every readable airframe, in this order (``file`` runs first)."""


def rule_families() -> list[ModuleType]:
    return [importlib.import_module(f"airlint.rules.{name}") for name in FAMILIES]


def lint_bytes(data: bytes, path: str, options: Optional[LintOptions] = None) -> FileReport:
    """Lint one file's bytes. Never raises for any input."""
    from airlint.rules import file

    options = options or LintOptions()
    document = scan(data)
    context = Context(path, document, options)
    if not file.check(context):
        skipped = not options.named and not context.findings
        return FileReport(path, context.findings, skipped, document, context.airframe)
    for family in rule_families():
        family.check(context)
    context.findings.sort(key=lambda finding: (finding.start, finding.code))
    return FileReport(path, context.findings, False, document, context.airframe)
