"""Shared test helpers: project paths, the optional shared corpus, and a CLI runner."""

from __future__ import annotations

import os
import subprocess
import sys
from collections.abc import Sequence
from pathlib import Path

import pytest
from hypothesis import settings

from airlint.cli import main
from airlint.findings import Edit

settings.register_profile("deterministic", derandomize=True, database=None)
settings.register_profile("random")
settings.load_profile(os.environ.get("AIRLINT_HYPOTHESIS_PROFILE", "deterministic"))
"""Property tests draw the same examples on every run, so CI cannot fail by chance; set
``AIRLINT_HYPOTHESIS_PROFILE=random`` to explore new ones (a failure prints how to replay it)."""

ROOT = Path(__file__).resolve().parents[1]
FIXTURES = ROOT / "fixtures" / "airframes"
GEOMETRIES = ROOT / "fixtures" / "geometry"
SHARED = ROOT.parent / "shared"
CORPUS = SHARED / "corpus" / "paparazzi" / "conf" / "airframes"


@pytest.fixture(autouse=True)
def private_cache(
    tmp_path_factory: pytest.TempPathFactory, monkeypatch: pytest.MonkeyPatch
) -> Path:
    """Each test gets a result cache of its own, so no test sees another's results."""
    folder = tmp_path_factory.mktemp("airlint_cache")
    monkeypatch.setenv("AIRLINT_CACHE_DIR", str(folder))
    return folder


def corpus_files() -> list[Path]:
    """Every file of the shared Paparazzi corpus; skips the test when it is absent."""
    if not CORPUS.is_dir():
        pytest.skip("the shared Paparazzi corpus is not present")
    return sorted(path for path in CORPUS.rglob("*") if path.is_file())


def assert_only_inside_edits(original: bytes, new: bytes, changes: Sequence[Edit]) -> None:
    """Independent of the fixer's own check: walk both byte strings run by run."""
    ordered = sorted(changes, key=lambda edit: edit.start)
    assert all(a.end <= b.start for a, b in zip(ordered, ordered[1:]))
    position = cursor = 0
    for edit in ordered:
        kept = original[cursor : edit.start]
        assert new[position : position + len(kept)] == kept
        position += len(kept)
        assert new[position : position + len(edit.content)] == edit.content
        position += len(edit.content)
        cursor = edit.end
    assert new[position:] == original[cursor:]


def run_cli(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, str, str]:
    """Run ``airlint argv`` in-process; returns (status, stdout, stderr)."""
    status = main(list(argv))
    captured = capsys.readouterr()
    return status, captured.out, captured.err


def pytest_addoption(parser: pytest.Parser) -> None:
    parser.addoption(
        "--update-snapshots",
        action="store_true",
        help="rewrite tests/snapshots from the current output instead of comparing with it",
    )


def imported_modules(airframe: Path, *options: str) -> tuple[str, set[str]]:
    """The standard output of ``airlint check OPTIONS AIRFRAME`` in a fresh interpreter, and the
    modules it imported (``-X importtime``)."""
    command = [
        sys.executable,
        "-X",
        "importtime",
        "-m",
        "airlint",
        "check",
        *options,
        str(airframe),
    ]
    completed = subprocess.run(command, capture_output=True, text=True, cwd=ROOT, check=False)
    return completed.stdout, {
        line.rsplit("|", 1)[-1].strip() for line in completed.stderr.splitlines()
    }
