"""``airlint fix`` on disk: atomic writes, errors that leave the original intact, SIGKILL, and
two fixers running at once."""

from __future__ import annotations

import errno
import os
import shutil
import signal
import stat
import subprocess
import sys
import time
from pathlib import Path

import pytest

from airlint.cli import main
from airlint.fixes import loop, writer
from airlint.fixes.loop import FixOptions, FixOutcome, fix_bytes
from airlint.fixes.writer import TEMP_MARKER
from airlint.rules.base import LintOptions
from airlint.run import runner
from tests.conftest import FIXTURES, run_cli

NAMES = sorted(path.name for path in FIXTURES.glob("fix_*.xml"))


def fixed_bytes(data: bytes) -> bytes:
    """What ``airlint fix --unsafe-fixes FOLDER`` makes of a file found in a folder."""
    return fix_bytes(data, "x.xml", FixOptions(LintOptions(named=False), unsafe=True)).data


def make_tree(root: Path, copies: int) -> dict[Path, tuple[bytes, bytes]]:
    """``copies`` fixture copies in a few folders; each path -> (original, fixed)."""
    states = {name: (FIXTURES / name).read_bytes() for name in NAMES}
    fixed = {name: fixed_bytes(data) for name, data in states.items()}
    tree = {}
    for number in range(copies):
        name = NAMES[number % len(NAMES)]
        folder = root / f"set{number % 4}"
        folder.mkdir(parents=True, exist_ok=True)
        path = folder / f"{number:03d}_{name}"
        path.write_bytes(states[name])
        tree[path] = (states[name], fixed[name])
    assert sum(1 for original, new in tree.values() if original != new) > copies // 2
    return tree


def temp_files(root: Path) -> list[Path]:
    return [path for path in root.rglob("*") if TEMP_MARKER in path.name]


def assert_states(tree: dict[Path, tuple[bytes, bytes]], require_fixed: bool = False) -> int:
    """Every file is its original or its fully fixed bytes; returns how many are fixed."""
    done = 0
    for path, (original, new) in tree.items():
        data = path.read_bytes()
        assert data in ((new,) if require_fixed else (original, new)), path
        done += data == new != original
    return done


def airlint(*args: str) -> subprocess.Popen[bytes]:
    return subprocess.Popen(
        [sys.executable, "-m", "airlint", "fix", *args],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.PIPE,
    )


# --- one file ------------------------------------------------------------------------------------


def test_permission_bits_are_kept_and_no_temp_file_remains(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "a.xml"
    shutil.copyfile(FIXTURES / "fix_latin1.xml", path)
    path.chmod(0o640)
    assert run_cli(capsys, "fix", str(path))[0] == 0
    assert stat.S_IMODE(path.stat().st_mode) == 0o640
    assert path.read_bytes() == fix_bytes((FIXTURES / "fix_latin1.xml").read_bytes(), "a").data
    assert temp_files(tmp_path) == []


def test_a_symlink_stays_a_symlink(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    target = tmp_path / "real.xml"
    shutil.copyfile(FIXTURES / "fix_latin1.xml", target)
    link = tmp_path / "link.xml"
    link.symlink_to(target)
    assert run_cli(capsys, "fix", str(link))[0] == 0
    assert link.is_symlink() and b'"TRIM_YAW"' in target.read_bytes()
    assert target.read_bytes().count(b'"TRIM_YAW"') == 1


def _two_files(tmp_path: Path) -> tuple[Path, Path, bytes]:
    bad, good = tmp_path / "bad.xml", tmp_path / "good.xml"
    for path in (bad, good):
        shutil.copyfile(FIXTURES / "fix_latin1.xml", path)
    return bad, good, bad.read_bytes()


def _assert_refused(
    status: int, err: str, bad: Path, good: Path, original: bytes, why: str
) -> None:
    assert status == 2
    lines = [line for line in err.splitlines() if line.startswith("airlint: error:")]
    assert lines == [f"airlint: error: {bad}: not fixed: {why}; the original is unchanged"]
    assert bad.read_bytes() == original
    assert good.read_bytes() != original  # the other file was still fixed
    assert temp_files(bad.parent) == []


def test_a_read_only_file_is_left_alone(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    bad, good, original = _two_files(tmp_path)
    bad.chmod(0o444)
    status, _, err = run_cli(capsys, "fix", str(bad), str(good))
    _assert_refused(status, err, bad, good, original, "the file is read-only")


def test_a_read_only_folder_is_reported(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    folder = tmp_path / "locked"
    folder.mkdir()
    bad, good, original = _two_files(tmp_path)
    bad = Path(shutil.move(str(bad), str(folder / "bad.xml")))
    folder.chmod(0o555)
    try:
        status, _, err = run_cli(capsys, "fix", str(bad), str(good))
    finally:
        folder.chmod(0o755)
    _assert_refused(status, err, bad, good, original, "its folder is read-only")


def test_a_full_disk_leaves_the_original(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    bad, good, original = _two_files(tmp_path)
    real_write = os.write

    def write(fd: int, data: bytes) -> int:
        if os.path.basename(os.readlink(f"/proc/self/fd/{fd}")).startswith(".bad.xml"):
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return real_write(fd, data)

    if not os.path.isdir("/proc/self/fd"):
        pytest.skip("needs /proc to tell the temporary file's descriptor")
    monkeypatch.setattr(os, "write", write)
    status, _, err = run_cli(capsys, "fix", str(bad), str(good))
    _assert_refused(status, err, bad, good, original, "cannot write it: No space left on device")


def test_a_failed_rename_leaves_the_original(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    bad, good, original = _two_files(tmp_path)
    real_replace = os.replace

    def replace(source: str, target: str, **folders: int) -> None:
        if os.path.basename(target) == "bad.xml":
            raise OSError(errno.EXDEV, os.strerror(errno.EXDEV))
        real_replace(source, target, **folders)

    monkeypatch.setattr(os, "replace", replace)
    monkeypatch.setattr(writer, "exchange", lambda folder, first, second: False)  # a rename
    status, _, err = run_cli(capsys, "fix", str(bad), str(good))
    _assert_refused(
        status, err, bad, good, original, f"cannot write it: {os.strerror(errno.EXDEV)}"
    )


def test_a_file_changed_on_disk_meanwhile_is_not_overwritten(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    bad, good, original = _two_files(tmp_path)
    edited = original.replace(b"Fran\xe7ois", b"Fran\xe7oise")
    real_fix = loop.fix_bytes

    def fix_while_someone_edits(data: bytes, path: str, options: FixOptions) -> FixOutcome:
        if path == str(bad):
            bad.write_bytes(edited)  # an editor saves while airlint works
        return real_fix(data, path, options)

    monkeypatch.setattr(loop, "fix_bytes", fix_while_someone_edits)
    status, _, err = run_cli(capsys, "fix", str(bad), str(good))
    assert status == 2
    assert f"{bad}: not fixed: the file changed on disk while airlint was fixing it" in err
    assert bad.read_bytes() == edited and good.read_bytes() != original
    assert temp_files(tmp_path) == []


# --- many files, killed or concurrent ------------------------------------------------------------


@pytest.mark.slow
def test_sigkill_leaves_every_file_original_or_fully_fixed(tmp_path: Path) -> None:
    tree = make_tree(tmp_path / "tree", 200)
    interrupted = 0
    for delay in (0.4, 0.8, 1.2, 1.6, 2.2):
        process = airlint("--unsafe-fixes", str(tmp_path / "tree"))
        time.sleep(delay)
        if process.poll() is None:
            interrupted += 1
        process.send_signal(signal.SIGKILL)
        process.communicate()
        done = assert_states(tree)
        for temp in temp_files(tmp_path):  # what a SIGKILL may leave: named as airlint's
            assert temp.name.startswith(".") and TEMP_MARKER in temp.name
        print(f"killed after {delay}s: {done} of {len(tree)} files fixed")
    left = temp_files(tmp_path)  # airlint cannot prove they are its own: they stay
    finish = airlint("--unsafe-fixes", str(tmp_path / "tree"))
    _, err = finish.communicate()
    assert finish.returncode in (0, 1), err
    assert_states(tree, require_fixed=True)
    assert temp_files(tmp_path) == left
    assert interrupted, "every run finished before its kill; the machine is too fast for this test"


@pytest.mark.slow
def test_two_concurrent_runs_lose_no_edit(tmp_path: Path) -> None:
    tree = make_tree(tmp_path / "tree", 120)
    runs = [airlint("--unsafe-fixes", str(tmp_path / "tree")) for _ in range(2)]
    errors = [run.communicate()[1].decode() for run in runs]
    for run, err in zip(runs, errors):
        assert run.returncode in (0, 1), err
        assert "airlint: error" not in err, err
    assert_states(tree, require_fixed=True)
    assert temp_files(tmp_path) == []
    # the runs shared the work: together they fixed each changed file exactly once
    fixed = [int(err.rsplit(" in ", 1)[1].split()[0]) for err in errors]
    assert sum(fixed) == sum(1 for original, new in tree.values() if original != new)


@pytest.mark.slow
@pytest.mark.parametrize("mode", [(), ("--diff",), ("--unsafe-fixes", "--show-fixes")])
def test_a_parallel_fix_does_what_a_serial_one_does(
    tmp_path: Path,
    capsysbinary: pytest.CaptureFixture[bytes],
    monkeypatch: pytest.MonkeyPatch,
    mode: tuple[str, ...],
) -> None:
    """``-j 2`` fixes the files in forked workers: the same bytes written, the same output in
    the same order, the same exit status as ``-j 1``."""
    serial, parallel = tmp_path / "serial", tmp_path / "parallel"
    shutil.copytree(FIXTURES, serial)
    shutil.copytree(FIXTURES, parallel)
    monkeypatch.chdir(serial)
    by_one = main(["fix", "--isolated", "-j", "1", *mode, "."]), capsysbinary.readouterr()
    monkeypatch.setattr(runner, "BYTES_PER_WORKER", 1)  # the small fixtures get a pool too
    assert runner.pool_size(runner.discover(["."], []), 2) == 2 or os.cpu_count() == 1
    monkeypatch.chdir(parallel)
    by_two = main(["fix", "--isolated", "-j", "2", *mode, "."]), capsysbinary.readouterr()
    assert by_two == by_one and by_one[1].out  # a diff of non-UTF-8 files too: bytes
    written = _contents(serial)
    assert written == _contents(parallel)
    assert (written == _contents(FIXTURES)) == ("--diff" in mode)  # fixed, unless a diff


def _contents(folder: Path) -> dict[str, bytes]:
    return {str(p.relative_to(folder)): p.read_bytes() for p in folder.rglob("*") if p.is_file()}
