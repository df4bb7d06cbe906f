"""A run hands each file's report to the reporter as soon as it is done and keeps none: once a
file is reported, its source is freed, whatever the format and however many workers, so a
run's memory is bounded by its largest file, not by its number of files."""

from __future__ import annotations

import gc
import io
import os
import shutil
import weakref
from pathlib import Path

import pytest

from airlint import reporters
from airlint.reporters import FORMATS
from airlint.rules.linting import FileReport
from airlint.run import runner
from airlint.run.checking import check_files
from airlint.run.fixing import FileFixed, fix_files
from airlint.run.settings import Settings
from airlint.source.text import Source
from tests.conftest import FIXTURES


def _alive(sources: list[weakref.ref[Source]]) -> int:
    gc.collect()
    return sum(1 for source in sources if source() is not None)


@pytest.mark.parametrize(
    ("format_name", "jobs"), [*((name, 1) for name in FORMATS), ("text", 2), ("sarif", 2)]
)
def test_check_keeps_no_source_of_a_reported_file(
    format_name: str, jobs: int, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(runner, "BYTES_PER_WORKER", 1)  # the small fixtures get a pool too
    settings = Settings(paths=[str(FIXTURES)], isolated=True, no_cache=True, jobs=jobs)
    reporter = reporters.start(format_name, io.StringIO(), False)
    sources: list[weakref.ref[Source]] = []
    most = 0

    def each(report: FileReport) -> None:
        nonlocal most
        reporter.add(report)
        if report.source is not None:
            sources.append(weakref.ref(report.source))
        if len(sources) % 20 == 0:
            most = max(most, _alive(sources))

    run = check_files(settings, lambda text: None, each)
    reporter.finish(run.errors)
    assert len(sources) > 100 and run.checked > 100
    assert _alive(sources) == 0
    assert most <= 2  # the one being handed over (and the caller's last reference)


def test_fix_keeps_no_source_of_a_reported_file(tmp_path: Path) -> None:
    tree = tmp_path / "tree"
    shutil.copytree(FIXTURES, tree)
    settings = Settings(paths=[str(tree)], isolated=True, no_cache=True, jobs=1, diff=True)
    reporter = reporters.start("text", io.StringIO(), False)
    sources: list[weakref.ref[Source]] = []
    written: list[int] = []

    def each(fixed: FileFixed) -> None:
        reporter.add(fixed.report)
        assert fixed.report.source is not None
        sources.append(weakref.ref(fixed.report.source))

    run = fix_files(settings, io.BytesIO(), lambda diff: written.append(len(diff)), each)
    reporter.finish(run.errors)
    assert len(sources) > 100 and run.changed == len(written) > 10
    assert _alive(sources) == 0
    assert os.listdir(tree)  # --diff: the files are still there, unchanged
