"""Golden snapshots: every fixture's findings and ``fix --diff --unsafe-fixes`` output, and the
findings over the whole shared corpus, kept in ``tests/snapshots`` and compared byte for byte.

A change of behaviour shows as a diff of these files in the commit that makes it. After an
intended change, ``python -m pytest tests/test_snapshots.py --update-snapshots`` rewrites them;
review the diff before committing. A snapshot that no fixture produces any more is an error.
The fixtures folder is checked and fixed in one run each; each fixture's snapshot is its part
of that output (its JSON lines, then its diff), and ``fixtures-run.txt`` holds the exit
statuses and what went to stderr.
"""

from __future__ import annotations

import contextlib
import io
import json
import os
import re
from collections.abc import Iterator
from pathlib import Path

import pytest

from airlint.cli import main
from tests.conftest import CORPUS, FIXTURES, ROOT

SNAPSHOTS = Path(__file__).parent / "snapshots"
FIXTURE_SNAPSHOTS = SNAPSHOTS / "fixtures"
RUN_SNAPSHOT = SNAPSHOTS / "fixtures-run.txt"
CORPUS_SNAPSHOT = SNAPSHOTS / "corpus-findings.jsonl"
AIRFRAMES = sorted(FIXTURES.glob("*.xml"))
WRAPPED = re.compile(rb"\n {4}(?=\S)")
"""A line break that continues a paragraph of stderr (a migration's summary)."""
FOLDER = FIXTURES.relative_to(ROOT).as_posix()


@contextlib.contextmanager
def _cwd(folder: Path) -> Iterator[None]:
    before = Path.cwd()
    os.chdir(folder)
    try:
        yield
    finally:
        os.chdir(before)


def _token(path: Path) -> str:
    """How a snapshot writes ``path``: ``PROJECT`` for the checkout, whatever its folder is
    called, else the folder's name in capitals."""
    return "PROJECT" if path == ROOT else path.name.upper()


def _run(argv: list[str], *paths: Path) -> tuple[bytes, bytes, bytes]:
    """``airlint argv`` in-process: a header with its exit status, its stdout and its stderr,
    as bytes (a fixture may be Latin-1), each of ``paths`` written as its :func:`_token`."""
    out = io.TextIOWrapper(io.BytesIO(), "utf-8", newline="")
    err = io.TextIOWrapper(io.BytesIO(), "utf-8", newline="")
    with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
        status = main(argv)
    texts = [f"$ airlint {' '.join(argv)}\n[exit {status}]\n".encode()]
    for stream in (out, err):
        stream.flush()
        data = stream.buffer.getvalue()
        if stream is err:  # paragraphs wrapped at the terminal's width hold absolute paths:
            data = WRAPPED.sub(b" ", data)  # unwrapped, they read alike in every checkout
        for path in paths:
            data = data.replace(os.fsencode(path), _token(path).encode())
        texts.append(data)
    return texts[0], texts[1], texts[2]


def _compare(snapshot: Path, actual: bytes, update: bool) -> None:
    if update:
        snapshot.parent.mkdir(parents=True, exist_ok=True)
        snapshot.write_bytes(actual)
        return
    assert snapshot.exists(), f"no snapshot {snapshot.name}: run with --update-snapshots"
    assert actual == snapshot.read_bytes(), (
        f"{snapshot.name} differs: run with --update-snapshots and review the diff"
    )


@pytest.fixture(scope="module")
def fixture_outputs() -> dict[str, bytes]:
    """Each fixture's part of one folder check and one folder ``fix --diff``, by file name,
    and the runs' headers and stderr under ``""``."""
    with _cwd(ROOT):
        checked = _run(["check", "--no-cache", "--format", "json-lines", FOLDER], ROOT)
        fixed = _run(["fix", "--diff", "--unsafe-fixes", FOLDER], ROOT)
    parts = {path.name: b"" for path in AIRFRAMES}
    for line in checked[1].splitlines(keepends=True):
        parts[Path(json.loads(line)["path"]).name] += line
    for chunk in re.split(rb"(?m)^(?=--- a/)", fixed[1]):
        if chunk:
            header = chunk.split(b"\n", 1)[0].rstrip(b"\r")
            parts[Path(os.fsdecode(header[len(b"--- a/") :])).name] += chunk
    parts[""] = checked[0] + checked[2] + fixed[0] + fixed[2]
    return parts


@pytest.mark.parametrize("airframe", AIRFRAMES, ids=[path.name for path in AIRFRAMES])
def test_fixture_snapshot(
    airframe: Path, fixture_outputs: dict[str, bytes], request: pytest.FixtureRequest
) -> None:
    snapshot = FIXTURE_SNAPSHOTS / f"{airframe.stem}.txt"
    _compare(
        snapshot, fixture_outputs[airframe.name], request.config.getoption("--update-snapshots")
    )


def test_fixture_runs_snapshot(
    fixture_outputs: dict[str, bytes], request: pytest.FixtureRequest
) -> None:
    _compare(RUN_SNAPSHOT, fixture_outputs[""], request.config.getoption("--update-snapshots"))


def test_no_snapshot_without_its_fixture() -> None:
    stems = {path.stem for path in AIRFRAMES}
    orphans = sorted(path.name for path in FIXTURE_SNAPSHOTS.iterdir() if path.stem not in stems)
    assert not orphans, f"snapshots with no fixture (delete them): {orphans}"


@pytest.mark.slow
def test_corpus_findings_snapshot(request: pytest.FixtureRequest) -> None:
    """The findings over the whole Paparazzi corpus: a change that is not meant to change
    findings leaves this file as it is."""
    if not CORPUS.is_dir():
        pytest.skip("the shared Paparazzi corpus is not present")
    tree = CORPUS.resolve().parents[1]
    with _cwd(CORPUS):
        head, out, err = _run(
            ["check", "--no-cache", "-j", "1", "--format", "json-lines", "."], tree
        )
    _compare(CORPUS_SNAPSHOT, head + out + err, request.config.getoption("--update-snapshots"))
