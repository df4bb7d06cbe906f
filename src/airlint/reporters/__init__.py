"""Reporters: render a run's findings in one output format."""

from __future__ import annotations

from typing import Callable, TextIO

from airlint.runner import RunResult

Reporter = Callable[[RunResult, TextIO, bool], None]


def get(name: str) -> Reporter:
    """The reporter for format ``name``; each takes (result, stream, color)."""
    if name == "json":
        from airlint.reporters.json import report
    else:
        from airlint.reporters.text import report
    return report


FORMATS = ("text", "json")
