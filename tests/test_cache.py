"""The result cache: warm runs report exactly what cold ones do, and nothing stale is reused."""

from __future__ import annotations

import shutil
from pathlib import Path

import pytest

from airlint.rules.base import LintOptions
from airlint.rules.engine import FileReport
from airlint.run import runner
from tests.conftest import FIXTURES, run_cli


@pytest.fixture
def counted(monkeypatch: pytest.MonkeyPatch) -> list[str]:
    """The paths actually linted (cache misses) during a test."""
    linted: list[str] = []
    real = runner.lint_data

    def counting(data: bytes, path: str, options: LintOptions) -> FileReport:
        linted.append(Path(path).name)
        return real(data, path, options)

    monkeypatch.setattr(runner, "lint_data", counting)
    return linted


@pytest.fixture
def tree(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    for name in (
        "AL202_thrust_coupling_fail.xml",
        "AL101_coef_count_pass.xml",
        "eco_suppressed.xml",
    ):
        shutil.copy(FIXTURES / name, tmp_path / name)
    monkeypatch.chdir(tmp_path)
    return tmp_path


def check(capsys: pytest.CaptureFixture[str], *argv: str) -> str:
    status, out, err = run_cli(capsys, "check", "--isolated", "--format", "json", "-j", "1", *argv)
    assert status in (0, 1), err
    return out


def test_a_warm_run_reports_the_same_without_linting(
    tree: Path, counted: list[str], capsys: pytest.CaptureFixture[str], private_cache: Path
) -> None:
    cold = check(capsys, ".")
    assert sorted(counted) == sorted(p.name for p in tree.glob("*.xml"))
    counted.clear()
    warm = check(capsys, ".")
    assert warm == cold and counted == []
    assert (private_cache / "CACHEDIR.TAG").is_file()


def test_changed_bytes_options_or_geometry_are_linted_again(
    tree: Path, counted: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    check(capsys, ".")
    target = tree / "AL101_coef_count_pass.xml"
    target.write_bytes(target.read_bytes().replace(b'value="4"', b'value="6"'))
    counted.clear()
    assert "AL101" in check(capsys, ".") and counted == ["AL101_coef_count_pass.xml"]
    counted.clear()
    check(capsys, "--select", "AL2", ".")
    assert len(counted) == 3
    counted.clear()
    check(capsys, "--geometry", "QUAD_X", "AL202_thrust_coupling_fail.xml")
    assert counted == ["AL202_thrust_coupling_fail.xml"]


def test_no_cache_reads_and_writes_nothing(
    tree: Path, counted: list[str], capsys: pytest.CaptureFixture[str], private_cache: Path
) -> None:
    check(capsys, "--no-cache", ".")
    check(capsys, "--no-cache", ".")
    assert len(counted) == 6 and not any(private_cache.iterdir())


def test_files_with_includes_are_never_cached(
    tmp_path: Path,
    counted: list[str],
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.chdir(tmp_path)
    (tmp_path / "a.xml").write_bytes(b'<airframe><include href="conf/x.xml"/></airframe>\n')
    check(capsys, "a.xml")
    check(capsys, "a.xml")
    assert counted == ["a.xml", "a.xml"]


def test_a_damaged_entry_is_ignored(
    tree: Path, counted: list[str], capsys: pytest.CaptureFixture[str], private_cache: Path
) -> None:
    cold = check(capsys, ".")
    for entry in private_cache.rglob("*.json"):
        entry.write_text("{not json")
    counted.clear()
    assert check(capsys, ".") == cold and len(counted) == 3
