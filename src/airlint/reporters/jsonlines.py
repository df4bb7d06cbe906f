"""``--format json-lines``: one JSON object per finding and line, as in ``--format json``."""

from __future__ import annotations

import json

from airlint.reporters.base import Reporter, json_text
from airlint.reporters.json import finding_dict
from airlint.rules.linting import FileReport


class JsonLinesReporter(Reporter):
    def file(self, report: FileReport) -> None:
        for finding in report.findings:
            line = json.dumps(finding_dict(finding), ensure_ascii=False)
            self.stream.write(json_text(line) + "\n")
