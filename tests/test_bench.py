"""The benchmark script runs in its quick mode and prints its figures (no timing is asserted)."""

from __future__ import annotations

import importlib.util
import sys
from types import ModuleType

import pytest

from tests.conftest import ROOT


def _bench(name: str) -> ModuleType:
    """The script ``bench/<name>.py``, imported as the module ``name``."""
    spec = importlib.util.spec_from_file_location(name, ROOT / "bench" / f"{name}.py")
    assert spec is not None and spec.loader is not None
    module = importlib.util.module_from_spec(spec)
    sys.modules[name] = module
    spec.loader.exec_module(module)
    return module


@pytest.mark.slow  # whole-corpus or heavy: the full suite and CI run it
def test_bench_corpus_quick(capsys: pytest.CaptureFixture[str]) -> None:
    module = _bench("bench_corpus")
    assert module.main(["--quick"]) == 0
    out = capsys.readouterr().out
    for figure in ("machine:", "airlint -j 1", "over python -c pass", "default -j", "peak memory"):
        assert figure in out
    if "xmllint not found" not in out:
        assert "xmllint" in out.split("target:")[0]
    budgeted = [line for line in out.splitlines() if "(target <= +150 ms)" in line]
    assert len(budgeted) == 1 and "with a table in a Paparazzi tree" in budgeted[0]


@pytest.mark.slow
def test_bench_memory_quick(capsys: pytest.CaptureFixture[str]) -> None:
    module = _bench("bench_memory")
    assert module.main(["--quick", "--formats", "text"]) == 0
    out = capsys.readouterr().out
    assert "machine:" in out and "parent MiB" in out
    assert [line.split()[2] for line in out.splitlines() if line.startswith("text ")] == [
        "1x", "2x", "1x", "2x"
    ]  # fmt: skip


@pytest.mark.slow
def test_bench_startup_quick(capsys: pytest.CaptureFixture[str]) -> None:
    module = _bench("bench_startup")
    assert module.main(["--quick"]) == 0
    out = capsys.readouterr().out
    for case in module.CASES.values():
        line = next(line for line in out.splitlines() if line.startswith(case))
        assert "+" in line and "(" in line  # a time over python -c pass and a module count
    budgeted = [line for line in out.splitlines() if "budget <= +150" in line]
    assert [line.startswith(module.CASES["tree_table"]) for line in budgeted] == [True]
    made = next(line for line in out.splitlines() if line.startswith(module.CASES["classes"]))
    assert int(made.rsplit("(", 1)[1].split()[0]) > 0  # the data classes the check makes
