"""Worker processes for a run over many files: forked here, fed chunks of indices over pipes.

``multiprocessing.Pool`` did this before, at two costs. Its thread that watches the workers
wakes whenever a result waits in the pipe: over the corpus (988 files, two workers) the parent
spent some 0.29 s of CPU on the pool against 0.12 s here, on a machine with two cores that the
workers need. And a worker that ended early (the kernel's out-of-memory killer, a crash in a C
library) lost its task, so the pool waited for it forever: the run hung. Here the parent waits
on the result pipes only, and each item's result is its own message, so a worker that ends was
on the first item it did not answer: that item is reported as failed, and a new worker takes
the items it had not begun.
"""

from __future__ import annotations

import contextlib
import os
import signal
from collections import deque
from collections.abc import Callable, Generator
from multiprocessing.connection import Connection, Pipe, wait
from typing import TypeVar

T = TypeVar("T")

CHUNKS_PER_WORKER = 8
"""Chunks per worker over a run: enough for the fast ones to take over the slow ones' share."""
MAX_CHUNK = 16
AHEAD = 2
"""Chunks handed to a worker before it has answered the first, so it never waits for work."""


class _Worker:
    def __init__(self, pid: int, tasks: Connection, results: Connection) -> None:
        self.pid = pid
        self.tasks = tasks
        self.results = results
        self.chunks: deque[deque[int]] = deque()  # handed out, the items not answered yet


def fork_map(
    count: int,
    run: Callable[[int], T],
    workers: int,
    lost: Callable[[int, str], T],
) -> Generator[tuple[int, T], None, None]:
    """``(index, run(index))`` for every index below ``count``, in order, computed in
    ``workers`` forked processes (which inherit ``run`` and what it reads).

    ``run`` must return a picklable value; an exception it raises is raised here once the
    workers are stopped. When a worker ends before answering, its current item yields
    ``lost(index, why)`` (``why``: "the worker process linting it was killed by signal 9").
    """
    size = max(1, min(MAX_CHUNK, count // (workers * CHUNKS_PER_WORKER)))
    work: deque[list[int]] = deque(
        list(range(start, min(start + size, count))) for start in range(0, count, size)
    )
    done: dict[int, T] = {}
    live: dict[Connection, _Worker] = {}
    following = 0
    try:
        with contextlib.suppress(OSError):  # a process limit: as many workers as it allows
            for _ in range(min(workers, len(work))):
                _feed(_spawn(live, run), work)
        while following < count:
            if live:
                for ready in wait(list(live)):
                    _receive(live, live[ready], work, done, lost, run)  # type: ignore[index]
            else:  # no worker could be forked: the rest is computed in this process
                for index in (index for chunk in work for index in chunk):
                    done[index] = run(index)
                work.clear()
            while following in done:
                yield following, done.pop(following)
                following += 1
    finally:
        _stop(live, finished=following == count)


def _spawn(live: dict[Connection, _Worker], run: Callable[[int], object]) -> _Worker:
    """Fork a worker and add it to ``live``; it closes the pipe ends the parent holds, so that
    each worker sees the end of its own task pipe when the parent goes."""
    task_reader, task_writer = Pipe(duplex=False)
    result_reader, result_writer = Pipe(duplex=False)
    try:
        pid = os.fork()
    except OSError:
        for end in (task_reader, task_writer, result_reader, result_writer):
            end.close()
        raise
    if pid == 0:  # the worker: answer until told to stop, then leave without cleanup
        code = 1
        try:
            signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent handles Ctrl-C
            for other in live.values():
                other.tasks.close()
                other.results.close()
            task_writer.close()
            result_reader.close()
            code = _serve(task_reader, result_writer, run)
        finally:
            os._exit(code)
    task_reader.close()
    result_writer.close()
    worker = live[result_reader] = _Worker(pid, task_writer, result_reader)
    return worker


def _serve(tasks: Connection, results: Connection, run: Callable[[int], object]) -> int:
    """The worker's loop: one message per item, ``(index, True, value)``, or ``(index, False,
    exception)`` for an exception ``run`` raised, which ends the worker."""
    while True:
        try:
            chunk = tasks.recv()
        except EOFError:
            return 0
        if chunk is None:
            return 0
        for index in chunk:
            try:
                value = run(index)
            except BaseException as error:
                results.send((index, False, _picklable(error)))
                return 1
            results.send((index, True, value))


def _picklable(error: BaseException) -> BaseException:
    import pickle  # noqa: PLC0415 (only for an exception to send)

    try:
        pickle.dumps(error)
    except Exception:  # an exception that cannot cross: say what it was
        return RuntimeError(f"{type(error).__name__}: {error}")
    return error


def _feed(worker: _Worker, work: deque[list[int]]) -> None:
    """Hand ``worker`` chunks until it holds :data:`AHEAD`."""
    while len(worker.chunks) < AHEAD and work:
        chunk = work.popleft()
        try:
            worker.tasks.send(chunk)
        except OSError:  # it ended: its result pipe says how, and the chunk goes to another
            work.appendleft(chunk)
            return
        worker.chunks.append(deque(chunk))


def _receive(
    live: dict[Connection, _Worker],
    worker: _Worker,
    work: deque[list[int]],
    done: dict[int, T],
    lost: Callable[[int, str], T],
    run: Callable[[int], object],
) -> None:
    """Take one message from ``worker``, or its end: its current item is then lost, and the
    items it had not begun go to a new worker; an exception it sent is raised."""
    try:
        index, ok, value = worker.results.recv()
    except (EOFError, OSError):
        del live[worker.results]
        worker.tasks.close()
        worker.results.close()
        why = _ended(worker)
        if worker.chunks:
            current = worker.chunks[0].popleft()
            done[current] = lost(current, f"the worker process linting it {why}")
            work.extendleft(reversed([list(chunk) for chunk in worker.chunks if chunk]))
            worker.chunks.clear()
        if work:
            with contextlib.suppress(OSError):  # no process left to fork: the others go on
                _feed(_spawn(live, run), work)
        return
    if not ok:
        raise value
    done[index] = value
    chunk = worker.chunks[0]
    chunk.popleft()
    if not chunk:
        worker.chunks.popleft()
        _feed(worker, work)


def _ended(worker: _Worker) -> str:
    """How ``worker`` ended, for a message; it is waited for."""
    try:
        _, status = os.waitpid(worker.pid, 0)
    except ChildProcessError:
        return "ended"
    finally:
        worker.pid = 0
    if os.WIFSIGNALED(status):
        return f"was killed by signal {os.WTERMSIG(status)}"
    return f"ended with exit status {os.waitstatus_to_exitcode(status)}"


def _stop(live: dict[Connection, _Worker], finished: bool) -> None:
    """End every worker and wait for it: told to stop after a whole run, else terminated."""
    for worker in live.values():
        with contextlib.suppress(OSError):  # one that has just ended
            if finished:
                worker.tasks.send(None)
            elif worker.pid:
                os.kill(worker.pid, signal.SIGTERM)
        worker.tasks.close()
        worker.results.close()
    for worker in live.values():
        if worker.pid:  # never 0: waitpid(0) would wait for any child of the process group
            with contextlib.suppress(ChildProcessError):
                os.waitpid(worker.pid, 0)
