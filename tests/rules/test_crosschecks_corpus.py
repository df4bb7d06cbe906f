"""The cross-check rules (AL3xx, AL4xx, AL5xx) run without error on every corpus file."""

from __future__ import annotations

import pytest

from airlint.rules.base import Context, LintOptions, family_rules
from airlint.source.scanner import scan
from tests.conftest import corpus_files


@pytest.mark.slow  # whole-corpus: the full suite and CI run it
def test_cross_check_families_run_on_every_corpus_file() -> None:
    files = corpus_files()
    for path in files:
        context = Context(str(path), scan(path.read_bytes()), LintOptions())
        for family in ("wiring", "indi", "nps"):
            for rule in family_rules(family):
                rule.check(context)
    assert len(files) > 900
