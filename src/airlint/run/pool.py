"""Worker processes for a run over many files: the standard library's process pool, forked.

Items go to the workers in chunks of contiguous indices, a few chunks per worker ahead of the
results, so that the parent wakes once per chunk rather than once per file, and holds at most
those chunks' results at a time. Each worker marks the item it is on in memory shared with the
parent. When a worker ends early (the kernel's out-of-memory killer, a crash in a C library),
the pool reports :class:`BrokenProcessPool` and stops the other workers: the item the dead
worker was on is reported with how it ended, and every item without a result goes to a new
pool. A worker stops as soon as the parent closes its end of a pipe, or ends: Ctrl-C, an
exception or a killed parent leave no process behind.
"""

from __future__ import annotations

import mmap
import os
import signal
import threading
from collections import deque
from collections.abc import Callable, Generator
from concurrent.futures import Future, ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from multiprocessing.context import ForkContext, ForkProcess
from typing import Any, TypeVar

T = TypeVar("T")

CHUNKS_PER_WORKER = 8
"""Chunks per worker over a run: enough for the fast ones to take over the slow ones' share."""
MAX_CHUNK = 16
AHEAD = 4
"""Chunks per worker handed out before the oldest has answered: the workers never wait for
work, and the parent keeps no more results than these chunks'."""

_task: Callable[[int], object] | None = None
"""What a worker computes for an index: set before the workers are forked, which inherit it."""
_on: memoryview | None = None
"""Per item: the pid of the worker on it, -1 once it is done, 0 before (shared memory)."""
_started: dict[int, ForkProcess] = {}
"""The workers of the current pool by pid, for their exit status."""


class _Process(ForkProcess):
    def start(self) -> None:
        super().start()
        if self.pid is not None:
            _started[self.pid] = self


class _Forking(ForkContext):
    """The fork start method, keeping each worker it starts."""

    Process = _Process


def pool_map(
    count: int, run: Callable[[int], T], workers: int, lost: Callable[[int, str], T]
) -> Generator[tuple[int, T], None, None]:
    """``(index, run(index))`` for every index below ``count``, in order, computed in up to
    ``workers`` forked processes (which inherit ``run`` and what it reads).

    ``run`` must return a picklable value; an exception it raises is raised here once the
    workers are stopped. When a worker ends before answering, its current item yields
    ``lost(index, why)`` (``why``: "the worker process linting it was killed by signal 9").
    When no process can be forked (a process limit), the items are computed here.
    """
    global _task, _on
    if count == 0:
        return
    size = max(1, min(MAX_CHUNK, count // (workers * CHUNKS_PER_WORKER)))
    todo = deque(list(range(start, min(start + size, count))) for start in range(0, count, size))
    shared = mmap.mmap(-1, 4 * count)  # anonymous and shared: the workers see it
    view = memoryview(shared)
    on = view.cast("i")
    _task, _on = run, on
    done: dict[int, T] = {}
    stopped_once: set[int] = set()  # items whose worker the pool stopped when another ended
    outstanding: deque[tuple[list[int], Future[list[Any]]]] = deque()
    pool: _Pool | None = None
    following = 0
    try:
        while following < count:
            if pool is None and workers > 0:
                pool = _Pool.start(workers)
                workers = workers if pool is not None else 0
            if pool is None:  # no worker: this process computes the rest, in order
                for index in todo.popleft():
                    done[index] = run(index)
            else:
                try:
                    while todo and len(outstanding) < workers * AHEAD:
                        outstanding.append((todo[0], pool.executor.submit(_work, todo[0])))
                        todo.popleft()  # once submitted: a refused fork leaves it to do
                    chunk, future = outstanding[0]
                    done.update(zip(chunk, future.result()))
                    outstanding.popleft()
                    del future  # its results live on in ``done`` only, until each is yielded
                    pool.answered = True
                except (BrokenProcessPool, OSError) as error:  # a worker ended, or a fork failed
                    pool.stop(at_once=False)  # the pool has stopped the others already
                    useful = _recover(pool, outstanding, todo, done, lost, stopped_once)
                    if isinstance(error, OSError):  # a process limit: as many as it allowed
                        workers = len(_started)
                    elif not useful:  # a pool that cannot work: this process does the rest
                        workers = 0
                    pool = None
            while following in done:
                yield following, done.pop(following)
                following += 1
    finally:
        if pool is not None:
            pool.stop(at_once=following < count)
        on.release()
        view.release()
        _task, _on = None, None
        _started.clear()
        shared.close()


class _Pool:
    """A process pool and the pipe its workers watch: they end when its write end closes."""

    def __init__(self, executor: ProcessPoolExecutor, lifeline: tuple[int, int]) -> None:
        self.executor = executor
        self.lifeline = lifeline
        self.answered = False  # a chunk came back
        self.stopped = False

    @classmethod
    def start(cls, workers: int) -> _Pool | None:
        """A pool of ``workers`` processes (forked on the first task); None when the system
        refuses the pipes or locks it needs."""
        _started.clear()
        try:
            lifeline = os.pipe()
        except OSError:
            return None
        try:
            executor = ProcessPoolExecutor(
                workers, mp_context=_Forking(), initializer=_begin, initargs=lifeline
            )
        except OSError:
            for end in lifeline:
                os.close(end)
            return None
        return cls(executor, lifeline)

    def stop(self, at_once: bool) -> None:
        """End the workers and wait for them: at once (in the middle of an item) when
        ``at_once``, else once the tasks handed out are done."""
        if self.stopped:
            return
        self.stopped = True
        reader, writer = self.lifeline
        if at_once:
            os.close(writer)
        self.executor.shutdown(wait=True, cancel_futures=True)
        if not at_once:
            os.close(writer)
        os.close(reader)
        for process in _started.values():  # those started before a refused fork, too
            process.join()


def _recover(
    pool: _Pool,
    outstanding: deque[tuple[list[int], Future[list[Any]]]],
    todo: deque[list[int]],
    done: dict[int, T],
    lost: Callable[[int, str], T],
    stopped_once: set[int],
) -> bool:
    """After a broken pool: keep the chunks that came back, report the item each dead worker
    was on, and put every other item back in ``todo``, in order. Returns whether the pool
    did anything (a chunk came back, or a worker was on an item when it ended)."""
    assert _on is not None
    redo: list[list[int]] = []
    on_a_worker = False
    while outstanding:
        chunk, future = outstanding.popleft()
        if future.done() and not future.cancelled():
            error = future.exception()
            if error is None:
                done.update(zip(chunk, future.result()))
                pool.answered = True
                continue
            if not isinstance(error, BrokenProcessPool):
                raise error
        again = []
        for index in chunk:
            pid = _on[index]
            if pid > 0:  # the item its worker was on
                on_a_worker = True
                process = _started.get(pid)
                code = process.exitcode if process is not None else None
                if code != -signal.SIGTERM or index in stopped_once:
                    done[index] = lost(index, f"the worker process linting it {_ended(code)}")
                    continue
                stopped_once.add(index)  # stopped by the pool, or by someone else: once more
            _on[index] = 0
            again.append(index)
        if again:
            redo.append(again)
    todo.extendleft(reversed(redo))
    return pool.answered or on_a_worker


def _ended(code: int | None) -> str:
    if code is None:
        return "ended"
    if code < 0:
        return f"was killed by signal {-code}"
    return f"ended with exit status {code}"


def _begin(reader: int, writer: int) -> None:
    """A worker's start: Ctrl-C is the parent's to handle, and the worker ends when the
    parent closes the lifeline's write end or ends."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    os.close(writer)
    threading.Thread(target=_watch, args=(reader,), daemon=True).start()


def _watch(reader: int) -> None:
    while os.read(reader, 1):
        pass
    os._exit(1)


def _work(chunk: list[int]) -> list[object]:
    """A worker's task: each item of ``chunk``, marked in the shared memory while on it."""
    assert _task is not None and _on is not None
    task, on, pid = _task, _on, os.getpid()
    results = []
    for index in chunk:
        on[index] = pid
        results.append(task(index))
        on[index] = -1
    return results
