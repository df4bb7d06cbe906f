"""``--format json-lines``: one JSON object per finding and line, as in ``--format json``."""

from __future__ import annotations

import json
from typing import TextIO

from airlint.reporters.base import json_text
from airlint.reporters.json import finding_dict
from airlint.reporters.result import RunResult


def report(result: RunResult, stream: TextIO, color: bool) -> None:
    for finding in result.findings():
        stream.write(json_text(json.dumps(finding_dict(finding), ensure_ascii=False)) + "\n")
