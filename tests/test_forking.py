"""The forked workers of a big run: every result in order, and a worker that ends early loses
only the item it was on, never the run (no hang, no process left behind)."""

from __future__ import annotations

import os
import signal
import time
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from airlint.run import runner
from airlint.run.forking import fork_map
from airlint.run.runner import Target
from tests.conftest import FIXTURES

pytestmark = pytest.mark.skipif(not hasattr(os, "fork"), reason="workers are forked")


def _children() -> set[int]:
    """This process's child processes (Linux: /proc), to show that none is left."""
    found: set[int] = set()
    for task in Path(f"/proc/{os.getpid()}/task").iterdir():
        found.update(int(pid) for pid in (task / "children").read_text().split())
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

    assert list(fork_map(count, run, workers, _lost)) == [(i, i * i) for i in range(count)]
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

    results = dict(fork_map(40, run, 2, _lost))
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
        list(fork_map(60, run, 2, _lost))
    assert _children() == before


def test_stopping_early_stops_the_workers() -> None:
    before = _children()

    def run(index: int) -> int:
        time.sleep(0.001)
        return index

    results = fork_map(1000, run, 2, _lost)
    assert next(results) == (0, 0)
    results.close()
    assert _children() == before


def test_without_a_process_to_fork_the_items_are_computed_here(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    def refuse() -> int:
        raise BlockingIOError(11, "Resource temporarily unavailable")

    monkeypatch.setattr(os, "fork", refuse)
    assert list(fork_map(30, lambda index: index + 1, 2, _lost)) == [
        (index, index + 1) for index in range(30)
    ]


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
