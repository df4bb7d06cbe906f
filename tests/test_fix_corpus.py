"""``airlint fix`` over a copy of the shared Paparazzi corpus: no crash, only reported bytes change,
nothing the fixes did not announce is reported on the result, and a second run changes nothing."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from airlint.findings import Severity
from airlint.fixes.loop import MAX_ROUNDS, FixOptions, FixOutcome, fix_bytes
from airlint.fixes.pieces import splice
from airlint.fixes.verification import Lint, announced, unannounced
from airlint.rules.base import LintOptions
from tests.conftest import CORPUS, assert_only_inside_edits, corpus_files, run_cli

pytestmark = pytest.mark.slow  # fixes every corpus file, safe and unsafe, and a copy of it


def _inside_reported_spans(outcome: FixOutcome) -> bool:
    """Every changed byte lies inside the spans of the edits the applied fixes reported."""
    spans = sorted(span for applied in outcome.applied for span in applied.spans)
    merged: list[list[int]] = []
    for start, end in spans:
        if merged and start <= merged[-1][1]:
            merged[-1][1] = max(merged[-1][1], end)
        else:
            merged.append([start, end])
    return all(
        any(start <= change.start and change.end <= end for start, end in merged)
        for change in outcome.changes
    )


def _check_exact(original: bytes, outcome: FixOutcome) -> None:
    assert outcome.error is None, outcome.error
    assert outcome.original == original
    assert splice(original, outcome.changes) == outcome.data  # byte for byte
    assert_only_inside_edits(original, outcome.data, outcome.changes)  # walked independently
    assert _inside_reported_spans(outcome)


def _fix_corpus(unsafe: bool) -> dict[Path, FixOutcome]:
    files = [path for path in corpus_files() if path.suffix == ".xml"]
    options = FixOptions(LintOptions(named=False), unsafe)
    return {path: fix_bytes(path.read_bytes(), str(path), options) for path in files}


@pytest.fixture(scope="module")
def unsafe_outcomes() -> dict[Path, FixOutcome]:
    return _fix_corpus(unsafe=True)


@pytest.mark.parametrize("unsafe", [False, True], ids=["safe", "unsafe"])
def test_fix_bytes_over_the_corpus(unsafe: bool, request: pytest.FixtureRequest) -> None:
    outcomes = request.getfixturevalue("unsafe_outcomes") if unsafe else _fix_corpus(False)
    options = FixOptions(LintOptions(named=False), unsafe)
    changed = 0
    for path, outcome in outcomes.items():
        _check_exact(path.read_bytes(), outcome)
        if outcome.changed:
            changed += 1
            again = fix_bytes(outcome.data, str(path), options)
            assert not again.changed and again.error is None, path
    print(
        f"fix{' --unsafe-fixes' if unsafe else ''}: {changed} of {len(outcomes)} corpus files changed"
    )
    assert changed > (50 if unsafe else 0)


def test_unsafe_fixes_bring_no_unannounced_finding_and_converge(
    unsafe_outcomes: dict[Path, FixOutcome],
) -> None:
    """The result's warnings and errors were in the original or an applied fix's message names
    their code (by code alone, and finding by finding through the composed changes); a refused
    fix says what it would have brought; fixing stops before the round limit."""
    options = LintOptions(named=False)
    refused = 0
    for path, outcome in unsafe_outcomes.items():
        refused += len(outcome.refused)
        for refusal in outcome.refused:
            assert refusal.reason.startswith("it would bring AL"), (path, refusal.reason)
        if not outcome.changed:
            continue
        assert max(applied.round for applied in outcome.applied) < MAX_ROUNDS, path
        before = Lint(path.read_bytes(), str(path), options).visible.findings
        named = {code for a in outcome.applied for code in announced(a.fix.message)}
        serious = {f.code for f in outcome.report.findings if f.severity >= Severity.WARNING}
        assert serious <= {f.code for f in before} | named, (path, serious)
        new = unannounced(before, outcome.report.findings, outcome.changes, named)
        assert not new, (path, [(f.code, f.line, f.message) for f in new])
    print(f"fix --unsafe-fixes: {refused} fixes refused for a finding they did not announce")


def test_fix_command_over_a_corpus_copy(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], unsafe_outcomes: dict[Path, FixOutcome]
) -> None:
    tree = tmp_path / "conf" / "airframes"  # laid out as the corpus is: its includes resolve
    shutil.copytree(CORPUS, tree, copy_function=shutil.copyfile)
    for path in [tree, *tree.rglob("*")]:  # the shared corpus is read-only; its copy is not
        path.chmod(0o755 if path.is_dir() else 0o644)
    status, _, err = run_cli(capsys, "fix", "--unsafe-fixes", str(tree))
    assert status in (0, 1), err
    assert "airlint: error" not in err, err
    changed = 0
    for source, outcome in unsafe_outcomes.items():
        path = tree / source.relative_to(CORPUS)
        assert path.read_bytes() == outcome.data, path  # what fix_bytes computed, written
        changed += outcome.changed
    status, out, err = run_cli(capsys, "fix", "--unsafe-fixes", "--diff", str(tree))
    assert (status, out) == (0, ""), err  # a second run changes nothing
    assert not [p for p in tree.rglob("*") if ".airlint-tmp-" in p.name]
    print(
        f"airlint fix --unsafe-fixes changed {changed} of {len(unsafe_outcomes)} files in the copy"
    )
