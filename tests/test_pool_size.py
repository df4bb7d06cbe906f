"""The worker count follows the input's bytes and the cores, not the file count."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from airlint.run import runner
from airlint.run.runner import Target, pool_size


def _targets(folder: Path, count: int, size: int) -> list[Target]:
    targets = []
    for index in range(count):
        path = folder / f"f{index}.xml"
        path.write_bytes(b" " * size)
        targets.append(Target(str(path), False))
    return targets


def test_small_runs_stay_in_one_process(tmp_path: Path) -> None:
    assert pool_size(_targets(tmp_path, 107, 8_000), 8) == 1
    assert pool_size(_targets(tmp_path, 3, 10_000_000), 8) == 1  # too few files
    assert pool_size(_targets(tmp_path, 40, 1), 1) == 1


def test_big_runs_get_workers_up_to_the_limits(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.setattr(runner, "BYTES_PER_WORKER", 1000)
    targets = _targets(tmp_path, 20, 500)  # 10 workers' worth of bytes
    monkeypatch.setattr(os, "sched_getaffinity", lambda _pid: {0, 1, 2, 3}, raising=False)
    assert pool_size(targets, 8) == 4  # the cores
    assert pool_size(targets, 3) == 3  # -j
    monkeypatch.setattr(runner, "BYTES_PER_WORKER", 4000)
    assert pool_size(targets, 8) == 2  # the bytes
