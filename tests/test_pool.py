"""The worker pool of a big run: every result in order, and a worker that ends early loses
only the item it was on, never the run; Ctrl-C, an exception or a killed parent leave no
process behind."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from airlint.run import runner
from airlint.run.pool import pool_map
from airlint.run.runner import Target
from tests.conftest import FIXTURES

pytestmark = pytest.mark.skipif(not hasattr(os, "fork"), reason="workers are forked")


def _children() -> set[int]:
    """This process's child processes (Linux: /proc), to show that none is left."""
    found: set[int] = set()
    for task in Path(f"/proc/{os.getpid()}/task").iterdir():
        try:
            found.update(int(pid) for pid in (task / "children").read_text().split())
        except FileNotFoundError:  # a thread that has just ended (the pool's own)
            continue
    return found


def _lost(index: int, why: str) -> object:
    return ("lost", index, why)


@settings(max_examples=25, deadline=None)
@given(count=st.integers(0, 60), workers=st.integers(1, 3), slow=st.sets(st.integers(0, 59)))
def test_every_result_comes_back_in_order(count: int, workers: int, slow: set[int]) -> None:
    before = _children()

    def run(index: int) -> int:
        if index in slow:
            time.sleep(0.001)  # finishing out of order across workers
        return index * index

    assert list(pool_map(count, run, workers, _lost)) == [(i, i * i) for i in range(count)]
    assert _children() == before


@pytest.mark.parametrize(
    ("end", "why"),
    [
        (lambda: os._exit(3), "the worker process linting it ended with exit status 3"),
        (lambda: os.kill(os.getpid(), signal.SIGKILL), "was killed by signal 9"),
    ],
)
def test_a_worker_that_ends_loses_only_its_item(end: object, why: str) -> None:
    before = _children()

    def run(index: int) -> int:
        if index in (7, 30):
            end()  # type: ignore[operator]
        return index

    results = dict(pool_map(40, run, 2, _lost))
    assert sorted(results) == list(range(40))
    for index, value in results.items():
        if index in (7, 30):
            assert value[:2] == ("lost", index) and why in value[2]  # type: ignore[index]
        else:
            assert value == index
    assert _children() == before


def test_an_exception_is_raised_and_the_workers_are_stopped() -> None:
    before = _children()

    def run(index: int) -> int:
        if index == 25:
            raise ValueError("bad item")
        return index

    with pytest.raises(ValueError, match="bad item"):
        list(pool_map(60, run, 2, _lost))
    assert _children() == before


def test_stopping_early_stops_the_workers() -> None:
    before = _children()

    def run(index: int) -> int:
        time.sleep(0.001)
        return index

    results = pool_map(1000, run, 2, _lost)
    assert next(results) == (0, 0)
    results.close()
    assert _children() == before


def test_without_a_process_to_fork_the_items_are_computed_here(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    def refuse() -> int:
        raise BlockingIOError(11, "Resource temporarily unavailable")

    monkeypatch.setattr(os, "fork", refuse)
    assert list(pool_map(30, lambda index: index + 1, 2, _lost)) == [
        (index, index + 1) for index in range(30)
    ]


def test_when_a_second_worker_is_refused_one_does_the_run(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    before = _children()
    fork, forks = os.fork, 0
    here = os.getpid()

    def once() -> int:
        nonlocal forks
        forks += 1
        if forks == 2:  # the pool's second worker
            raise BlockingIOError(11, "Resource temporarily unavailable")
        return fork()

    monkeypatch.setattr(os, "fork", once)
    assert list(pool_map(50, lambda index: (index, os.getpid() != here), 2, _lost)) == [
        (index, (index, True)) for index in range(50)
    ]
    assert _children() == before


def _as_a_terminal() -> None:
    """Ctrl-C's default action, as a terminal's process has it: a shell that starts a job in
    the background (``.ci/run &``) starts it with SIGINT ignored, which its children inherit."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def test_ctrl_c_stops_the_workers() -> None:
    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        _ctrl_c_stops_the_workers()
    finally:
        signal.signal(signal.SIGINT, previous)


def _ctrl_c_stops_the_workers() -> None:
    before = _children()

    def run(index: int) -> int:
        time.sleep(0.01)
        return index

    results = pool_map(2000, run, 2, _lost)
    assert next(results) == (0, 0)
    threading.Timer(0.1, os.kill, (os.getpid(), signal.SIGINT)).start()
    with pytest.raises(KeyboardInterrupt):
        for _ in results:
            pass
    assert _children() == before


def test_a_run_names_the_file_whose_worker_ended(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setattr(runner, "BYTES_PER_WORKER", 1)  # the fixtures alone get workers
    targets = [Target(str(path), True) for path in sorted(FIXTURES.glob("*.xml"))[:40]]
    victim = targets[12].path

    def job(target: Target) -> int:
        if target.path == victim:
            os.kill(os.getpid(), signal.SIGKILL)
        return len(target.path)

    outcomes = list(runner.map_targets(targets, job, 2))
    assert [target for target, _, _ in outcomes] == targets
    for target, result, failure in outcomes:
        if target.path == victim:
            assert result is None and failure is not None
            assert failure.startswith(f"{victim}: the worker process linting it was killed")
        else:
            assert (result, failure) == (len(target.path), None)


def _group(leader: int) -> set[int]:
    """The processes of the process group ``leader`` leads (Linux: /proc)."""
    found = set()
    for entry in Path("/proc").iterdir():
        try:
            stat = (entry / "stat").read_text()
        except OSError:
            continue
        if entry.name.isdigit() and int(stat.rpartition(")")[2].split()[2]) == leader:
            found.add(int(entry.name))
    return found


def _until(condition: Iterator[bool], what: str) -> None:
    """Wait for ``condition``; failing after a minute: a hang, not a slow machine."""
    for _ in range(600):
        if next(condition):
            return
        time.sleep(0.1)
    raise AssertionError(what)


@pytest.fixture
def big_folder(tmp_path: Path) -> Path:
    """Some 3 MB of airframes: enough for a run with two workers."""
    data = (FIXTURES / "crash_unary_minus.xml").read_bytes()
    for number in range(3_000_000 // len(data)):
        (tmp_path / f"{number:03d}.xml").write_bytes(data)
    return tmp_path


def _check_in_own_group(folder: Path) -> subprocess.Popen[bytes]:
    process = subprocess.Popen(
        [sys.executable, "-m", "airlint", "check", "--no-cache", "-j", "2", str(folder)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
        start_new_session=True,  # its own process group, which its workers join
        preexec_fn=_as_a_terminal,
    )
    _until((len(_group(process.pid)) >= 3 or process.poll() is not None for _ in iter(int, 1)),
           "no workers")  # fmt: skip
    if process.poll() is not None:
        pytest.skip("the run ended before it could be stopped; the machine is too fast")
    return process


@pytest.mark.slow
@pytest.mark.skipif(os.cpu_count() == 1, reason="one core: no workers")
def test_ctrl_c_on_a_run_leaves_no_process(big_folder: Path) -> None:
    process = _check_in_own_group(big_folder)
    os.killpg(process.pid, signal.SIGINT)  # as a terminal sends it: to the whole group
    assert process.wait() == 130
    _until((not _group(process.pid) for _ in iter(int, 1)), "a worker outlived the run")


@pytest.mark.slow
@pytest.mark.skipif(os.cpu_count() == 1, reason="one core: no workers")
def test_the_workers_of_a_killed_run_end(big_folder: Path) -> None:
    process = _check_in_own_group(big_folder)
    process.send_signal(signal.SIGKILL)  # the parent alone
    assert process.wait() == -signal.SIGKILL
    _until((not _group(process.pid) for _ in iter(int, 1)), "a worker outlived the run")
