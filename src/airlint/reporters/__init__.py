"""Reporters: render a run's findings in one output format."""

from __future__ import annotations

import importlib
from typing import Callable, TextIO

from airlint.reporters.result import RunResult

Reporter = Callable[[RunResult, TextIO, bool], None]

_REPORTERS = {
    "text": ("text", "report"),
    "concise": ("text", "report_concise"),
    "json": ("json", "report"),
    "json-lines": ("jsonlines", "report"),
    "sarif": ("sarif", "report"),
    "github": ("github", "report"),
    "gitlab": ("gitlab", "report"),
    "junit": ("junit", "report"),
}

FORMATS = tuple(_REPORTERS)


def get(name: str) -> Reporter:
    """The reporter for format ``name``; each takes (result, stream, color)."""
    module, function = _REPORTERS[name]
    reporter: Reporter = getattr(importlib.import_module(f"airlint.reporters.{module}"), function)
    return reporter
