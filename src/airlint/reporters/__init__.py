"""Reporters: render a run's findings in one output format, file by file as they are done."""

from __future__ import annotations

import importlib
from typing import Callable, TextIO

from airlint.reporters.base import Reporter, render
from airlint.reporters.result import RunResult

_REPORTERS = {
    "text": ("text", "TextReporter"),
    "concise": ("text", "ConciseReporter"),
    "json": ("json", "JsonReporter"),
    "json-lines": ("jsonlines", "JsonLinesReporter"),
    "sarif": ("sarif", "SarifReporter"),
    "github": ("github", "GithubReporter"),
    "gitlab": ("gitlab", "GitlabReporter"),
    "junit": ("junit", "JunitReporter"),
}

FORMATS = tuple(_REPORTERS)


def start(name: str, stream: TextIO, color: bool) -> Reporter:
    """A reporter of format ``name`` writing to ``stream``: hand it each file's report with
    :meth:`~Reporter.add`, then end with :meth:`~Reporter.finish`."""
    module, kind = _REPORTERS[name]
    reporter: Reporter = getattr(importlib.import_module(f"airlint.reporters.{module}"), kind)(
        stream, color
    )
    return reporter


def get(name: str) -> Callable[[RunResult, TextIO, bool], None]:
    """A function rendering a whole run in format ``name``: (result, stream, color)."""

    def report(result: RunResult, stream: TextIO, color: bool) -> None:
        render(start(name, stream, color), result)

    return report
