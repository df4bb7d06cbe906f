"""What a run says once on standard error besides its findings."""

from __future__ import annotations

import os

from airlint.model.includes import locate_home, shown
from airlint.rules.file.facts import BROKEN_FILE_CHECKED, DTD_UNCHECKED
from airlint.rules.linting import FileReport
from airlint.rules.nps.shared import NPS_UNCHECKED
from airlint.run.settings import Settings


class RunNotes:
    """What a run says once on standard error, gathered from each checked file's report.

    Once per run and root: the includes of the linted files were resolved against a root that
    is not a whole Paparazzi tree, so AL003 did not report the ones missing from it; and how
    many files name a DTD or a JSBSim model that is not there, and how many that xml-light
    rejects had findings in the parts that read (each of those findings is marked). This is
    said on standard error, not as a finding: it is about where airlint looked, not about a
    file, and one line per run says it where a finding per include or per file would repeat it
    hundreds of times over a corpus.
    """

    def __init__(self, settings: Settings) -> None:
        self.settings = settings
        self.roots: dict[str, str] = {}
        self.looked: set[tuple[str, str | None]] = set()
        self.unchecked = 0  # files whose DTD is not there
        self.simulators = 0  # files whose JSBSim model is not there
        self.broken = 0  # files xml-light rejects, with findings in the parts that read

    def add(self, report: FileReport) -> None:
        """Take note of one checked file."""
        self.unchecked += DTD_UNCHECKED in report.notes
        self.simulators += NPS_UNCHECKED in report.notes
        self.broken += BROKEN_FILE_CHECKED in report.notes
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
        unchecked = self.unchecked
        if unchecked and self.settings.config_for(".")[0].dtd_note is not False:
            files = "1 file names" if unchecked == 1 else f"{unchecked} files name"
            its, it, them = (
                ("its", "it was", "it") if unchecked == 1 else ("their", "they were", "them")
            )
            notes.append(
                f"{files} a DTD in {its} DOCTYPE that is not there (outside a whole Paparazzi "
                f"tree), so {it} not validated against it (AL006) and {its} DOCTYPE was not "
                f"reported (AL007); lint in a Paparazzi checkout to check {them}, or set "
                "dtd-note = false to silence this note"
            )
        simulators = self.simulators
        if simulators:
            files = "1 file names" if simulators == 1 else f"{simulators} files name"
            them = "it" if simulators == 1 else "them"
            notes.append(
                f"{files} a JSBSim model (NPS_JSBSIM_MODEL) that is not there, outside a whole "
                "Paparazzi tree, so the simulator was not checked against it (AL502, AL503); "
                f"lint {them} in a Paparazzi checkout to check {them}"
            )
        broken = self.broken
        if broken:
            files = "1 file" if broken == 1 else f"{broken} files"
            notes.append(
                f"{files} that the build cannot read (AL002) had the parts that read without "
                'ambiguity checked all the same; their findings are marked "in a file the build '
                'cannot read yet" and carry no fix: repair the file, then check it again'
            )
        return notes
