"""What a run produced and every reporter renders: the file reports and the paths that failed."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass, field

from airlint.findings import Finding
from airlint.rules.linting import FileReport


@dataclass
class RunResult:
    """The reports of a run, in input order, and one error line per path that could not be read."""

    reports: list[FileReport] = field(default_factory=list)
    errors: list[str] = field(default_factory=list)  # one line per path that could not be read
    fix_hints: bool = True
    """Whether text and concise mark what ``airlint fix`` would fix: not after ``fix`` itself,
    whose own summary says what it fixed and what it left out."""

    @property
    def checked(self) -> list[FileReport]:
        return [report for report in self.reports if not report.skipped]

    @property
    def files_skipped(self) -> int:
        return sum(1 for report in self.reports if report.skipped)

    def findings(self) -> Iterator[Finding]:
        for report in self.checked:
            yield from report.findings
