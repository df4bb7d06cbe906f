"""What a run says once on standard error besides its findings."""

from __future__ import annotations

import os

from airlint.model.includes import locate_home, shown
from airlint.rules.engine import FileReport
from airlint.rules.file.reading import DTD_UNCHECKED
from airlint.run.settings import Settings


class RunNotes:
    """What a run says once on standard error, gathered from each checked file's report.

    Once per run and root: the includes of the linted files were resolved against a root that
    is not a whole Paparazzi tree, so AL003 did not report the ones missing from it; and how
    many files name a DTD that is not there. This is said on standard error, not as a
    finding: it is about where airlint looked, not about a file, and one line per run says it
    where a finding per include or per file would repeat it hundreds of times over a corpus.
    """

    def __init__(self, settings: Settings) -> None:
        self.settings = settings
        self.roots: dict[str, str] = {}
        self.looked: set[tuple[str, str | None]] = set()
        self.unchecked = 0

    def add(self, report: FileReport) -> None:
        """Take note of one checked file."""
        self.unchecked += DTD_UNCHECKED in report.notes
        source = report.source
        if source is None or b"<include" not in source.data or report.path == "-":
            return
        configured = self.settings.lint_options(report.path).paparazzi_home
        folder = os.path.dirname(os.path.abspath(report.path))
        if (folder, configured) in self.looked:
            return
        self.looked.add((folder, configured))
        home = locate_home(report.path, configured)
        if home is not None and not home.complete:
            self.roots.setdefault(shown(home.path), home.how)

    def notes(self) -> list[str]:
        notes = [
            f"includes were resolved against {root} ({how}); it has no conf/modules or sw/, "
            "so it looks like a partial Paparazzi tree, and includes missing from it were not "
            "reported (AL003); give --paparazzi-home a whole Paparazzi checkout to check them"
            for root, how in self.roots.items()
        ]
        if self.unchecked:
            notes.append(
                f"{self.unchecked} file{'s' if self.unchecked != 1 else ''} name a DTD in their "
                "DOCTYPE that is not there, outside a whole Paparazzi tree, so they were not "
                "proved against it (AL006) and the DOCTYPE was not reported (AL007); lint them "
                "in a Paparazzi checkout to check them"
            )
        return notes
