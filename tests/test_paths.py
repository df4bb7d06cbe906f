"""Paths that fail: each gives one line on stderr and exit status 2, and the others are checked.

The failing paths are a missing file, a file that cannot be read, a folder with no XML file, a
symlink loop and a file name that is not UTF-8. In every case the good file named beside it is
still checked: its finding appears on stdout.
"""

from __future__ import annotations

import builtins
import errno
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path
from typing import Any, Union

import pytest

from airlint.rules import linting
from tests.conftest import FIXTURES, run_cli

GOOD = "AL101_coef_count_fail.xml"
"""A fixture with one error (AL101 on NB_MOTOR): proof that the good path was checked."""

PathArg = Union[str, bytes]


def airlint(cwd: Path, *argv: PathArg) -> tuple[int, str, str]:
    """Run ``python -m airlint`` in a fresh process, as a user would, with a UTF-8 locale."""
    env = {key: value for key, value in os.environ.items() if key != "PAPARAZZI_HOME"}
    env["LC_ALL"] = "C.UTF-8"
    env.pop("PYTHONIOENCODING", None)
    done = subprocess.run(
        [sys.executable, "-m", "airlint", *argv],
        cwd=cwd,
        env=env,
        capture_output=True,
        timeout=300,
    )
    return (
        done.returncode,
        done.stdout.decode("utf-8", "replace"),
        done.stderr.decode("utf-8", "replace"),
    )


@pytest.fixture
def good(tmp_path: Path) -> str:
    shutil.copy(FIXTURES / GOOD, tmp_path / "good.xml")
    return "good.xml"


def assert_one_error_line(status: int, out: str, err: str, named: str) -> None:
    """Exit 2, exactly one error line on stderr (naming the path), no traceback; good checked."""
    assert status == 2, (out, err)
    assert "Traceback" not in err
    lines = [line for line in err.splitlines() if line.strip()]
    errors = [line for line in lines if line.startswith("airlint: error:")]
    assert len(errors) == 1, err
    assert named in errors[0], err
    assert "good.xml" in out and "AL101" in out, out


def test_missing_path(tmp_path: Path, good: str) -> None:
    status, out, err = airlint(tmp_path, "check", "--isolated", "missing.xml", good)
    assert_one_error_line(status, out, err, "missing.xml")


def test_missing_path_after_the_good_one(tmp_path: Path, good: str) -> None:
    status, out, err = airlint(tmp_path, "check", "--isolated", good, "missing.xml")
    assert_one_error_line(status, out, err, "missing.xml")


def _readable(path: Path) -> bool:
    try:
        with open(path, "rb"):
            return True
    except OSError:
        return False


def test_permission_denied(tmp_path: Path, good: str) -> None:
    locked = tmp_path / "locked.xml"
    shutil.copy(FIXTURES / GOOD, locked)
    locked.chmod(0)
    try:
        if _readable(locked):
            pytest.skip("running with privileges that read a mode 000 file (root)")
        status, out, err = airlint(tmp_path, "check", "--isolated", "locked.xml", good)
        assert_one_error_line(status, out, err, "locked.xml")
        assert "ermission" in err
    finally:
        locked.chmod(0o644)


def test_permission_denied_simulated(
    tmp_path: Path,
    good: str,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    """The same failure where root reads everything: opening the file raises EACCES."""

    locked = tmp_path / "locked.xml"
    shutil.copy(FIXTURES / GOOD, locked)
    real_open = builtins.open

    def guarded(file: object, *args: object, **kwargs: object) -> object:
        if isinstance(file, (str, bytes, os.PathLike)) and os.path.abspath(
            os.fsdecode(file)
        ) == str(locked):
            raise PermissionError(errno.EACCES, os.strerror(errno.EACCES), os.fsdecode(file))
        return real_open(file, *args, **kwargs)  # type: ignore[call-overload]

    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("PAPARAZZI_HOME", raising=False)
    real_os_open = os.open

    def guarded_os_open(file: object, *args: object, **kwargs: object) -> object:
        if isinstance(file, (str, bytes, os.PathLike)) and os.path.abspath(
            os.fsdecode(file)
        ) == str(locked):
            raise PermissionError(errno.EACCES, os.strerror(errno.EACCES), os.fsdecode(file))
        return real_os_open(file, *args, **kwargs)  # type: ignore[arg-type]

    monkeypatch.setattr(builtins, "open", guarded)
    monkeypatch.setattr(os, "open", guarded_os_open)
    status, out, err = run_cli(capsys, "check", "--isolated", "locked.xml", good)
    assert_one_error_line(status, out, err, "locked.xml")
    assert "ermission" in err


def test_permission_denied_folder(tmp_path: Path, good: str) -> None:
    folder = tmp_path / "closed"
    folder.mkdir()
    shutil.copy(FIXTURES / GOOD, folder / "inner.xml")
    folder.chmod(0)
    try:
        if os.access(folder, os.R_OK | os.X_OK):
            pytest.skip("running with privileges that list a mode 000 folder (root)")
        status, out, err = airlint(tmp_path, "check", "--isolated", "closed", good)
        assert_one_error_line(status, out, err, "closed")
    finally:
        folder.chmod(0o755)


def test_permission_denied_folder_simulated(
    tmp_path: Path,
    good: str,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
) -> None:
    """Listing the folder raises EACCES, as it does for a user without read permission."""

    folder = tmp_path / "closed"
    folder.mkdir()
    shutil.copy(FIXTURES / GOOD, folder / "inner.xml")
    real_scandir = os.scandir

    def guarded(path: object = ".") -> object:
        if os.path.abspath(os.fsdecode(path)) == str(folder):  # type: ignore[arg-type]
            raise PermissionError(errno.EACCES, os.strerror(errno.EACCES), os.fsdecode(path))  # type: ignore[arg-type]
        return real_scandir(path)  # type: ignore[call-overload]

    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("PAPARAZZI_HOME", raising=False)
    monkeypatch.setattr(os, "scandir", guarded)
    status, out, err = run_cli(capsys, "check", "--isolated", "closed", good)
    assert_one_error_line(status, out, err, "closed")
    assert "ermission" in err


def test_folder_without_xml(tmp_path: Path, good: str) -> None:
    empty = tmp_path / "notes"
    empty.mkdir()
    (empty / "readme.txt").write_text("no airframe here\n")
    status, out, err = airlint(tmp_path, "check", "--isolated", "notes", good)
    assert_one_error_line(status, out, err, "notes")


def test_symlink_loop(tmp_path: Path, good: str) -> None:
    (tmp_path / "loop.xml").symlink_to("loop.xml")
    status, out, err = airlint(tmp_path, "check", "--isolated", "loop.xml", good)
    assert_one_error_line(status, out, err, "loop.xml")


def test_symlink_loop_between_two_names(tmp_path: Path, good: str) -> None:
    (tmp_path / "a.xml").symlink_to("b.xml")
    (tmp_path / "b.xml").symlink_to("a.xml")
    status, out, err = airlint(tmp_path, "check", "--isolated", "a.xml", good)
    assert_one_error_line(status, out, err, "a.xml")


def test_folder_with_a_symlink_loop_inside_still_ends(tmp_path: Path, good: str) -> None:
    """A folder that links back to itself is walked once; its airframe is found."""
    tree = tmp_path / "tree"
    tree.mkdir()
    shutil.copy(FIXTURES / GOOD, tree / "inner.xml")
    (tree / "again").symlink_to(tree)
    status, out, err = airlint(tmp_path, "check", "--isolated", "tree", good)
    assert status == 1, err
    assert "Traceback" not in err
    assert out.count("AL101") == 2  # inner.xml once (not again through the link), good.xml once


NON_UTF8 = b"caf\xe9.xml"  # Latin-1 bytes: not valid UTF-8


def _non_utf8_names_supported(tmp_path: Path) -> None:
    try:
        with open(os.path.join(os.fsencode(tmp_path), b"probe\xe9"), "wb"):
            pass
    except (OSError, UnicodeError):
        pytest.skip("this file system does not take file names that are not UTF-8")


def test_missing_non_utf8_name(tmp_path: Path, good: str) -> None:
    _non_utf8_names_supported(tmp_path)
    status, out, err = airlint(tmp_path, "check", "--isolated", b"gone\xe9.xml", good)
    assert_one_error_line(status, out, err, "gone")


@pytest.mark.parametrize(
    "format_name", ["text", "concise", "json", "json-lines", "sarif", "github", "gitlab", "junit"]
)
def test_existing_non_utf8_name_is_checked(tmp_path: Path, good: str, format_name: str) -> None:
    """A file whose name is not UTF-8 is checked like any other, in every format."""
    _non_utf8_names_supported(tmp_path)
    shutil.copy(os.fsencode(FIXTURES / GOOD), os.path.join(os.fsencode(tmp_path), NON_UTF8))
    status, out, err = airlint(
        tmp_path, "check", "--isolated", "--format", format_name, NON_UTF8, good
    )
    assert "Traceback" not in err, err
    assert status == 1, err
    assert out.count("AL101") >= 2, out  # both files reported
    assert "caf" in out
    if format_name in ("json", "sarif", "gitlab"):
        json.loads(out)


def test_non_utf8_name_in_a_folder(tmp_path: Path, good: str) -> None:
    _non_utf8_names_supported(tmp_path)
    folder = os.path.join(os.fsencode(tmp_path), b"dir")
    os.mkdir(folder)
    shutil.copy(os.fsencode(FIXTURES / GOOD), os.path.join(folder, NON_UTF8))
    status, out, err = airlint(tmp_path, "check", "--isolated", "--format", "concise", "dir", good)
    assert "Traceback" not in err, err
    assert status == 1, err
    assert out.count("AL101") == 2, out


def test_every_failing_path_at_once(tmp_path: Path, good: str) -> None:
    """All the failures in one run: one line for each, and the good file still checked."""
    (tmp_path / "loop.xml").symlink_to("loop.xml")
    (tmp_path / "notes").mkdir()
    status, out, err = airlint(
        tmp_path, "check", "--isolated", "missing.xml", "loop.xml", "notes", good
    )
    assert status == 2
    assert "Traceback" not in err
    errors = [line for line in err.splitlines() if line.startswith("airlint: error:")]
    assert len(errors) == 3, err
    for named in ("missing.xml", "loop.xml", "notes"):
        assert sum(named in line for line in errors) == 1, err
    assert "good.xml" in out and "AL101" in out


def test_an_internal_error_is_one_line_and_the_other_files_are_checked(
    tmp_path: Path, good: str, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """A defect that raises on one file costs that file only: exit 2, one line, the rest checked."""

    real = linting.lint_bytes

    def failing(data: bytes, path: str, options: Any = None) -> Any:
        if path.endswith("boom.xml"):
            raise ZeroDivisionError("division by zero")
        return real(data, path, options)

    monkeypatch.setattr("airlint.run.runner.lint_bytes", failing)
    (tmp_path / "boom.xml").write_bytes(b"<airframe/>")
    monkeypatch.chdir(tmp_path)
    status, out, err = run_cli(capsys, "check", "--isolated", "boom.xml", good)
    assert_one_error_line(status, out, err, "boom.xml")
    assert "internal error (ZeroDivisionError" in err
