"""airlint.fixes.writer: the one atomic file writer (fix, --add-suppressions, the cache)."""

from __future__ import annotations

import os
import stat
from pathlib import Path

import pytest

from airlint.fixes import writer

SRC = Path(__file__).resolve().parents[1] / "src" / "airlint"


def _temps(folder: Path) -> list[Path]:
    return [path for path in folder.iterdir() if writer.TEMP_MARKER in path.name]


def test_replaces_keeping_the_mode_asked(tmp_path: Path) -> None:
    target = tmp_path / "a.xml"
    target.write_bytes(b"old")
    target.chmod(0o640)
    writer.write_atomic(str(target), b"new", mode=stat.S_IMODE(target.stat().st_mode))
    assert target.read_bytes() == b"new"
    assert stat.S_IMODE(target.stat().st_mode) == 0o640
    assert _temps(tmp_path) == []


def test_creates_a_new_file(tmp_path: Path) -> None:
    target = tmp_path / "entry.json"
    writer.write_atomic(str(target), b"{}", durable=False)
    assert target.read_bytes() == b"{}" and _temps(tmp_path) == []


def test_an_aborted_write_leaves_the_original_and_no_temp(tmp_path: Path) -> None:
    target = tmp_path / "a.xml"
    target.write_bytes(b"old")

    def abort() -> None:
        raise RuntimeError("changed meanwhile")

    with pytest.raises(RuntimeError):
        writer.write_atomic(str(target), b"new", before_rename=abort)
    assert target.read_bytes() == b"old" and _temps(tmp_path) == []


def test_a_failed_rename_leaves_the_original(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    target = tmp_path / "a.xml"
    target.write_bytes(b"old")

    def failing(*args: object, **folders: int) -> None:
        raise OSError(5, "Input/output error")

    monkeypatch.setattr(os, "replace", failing)
    with pytest.raises(OSError):
        writer.write_atomic(str(target), b"new")
    assert target.read_bytes() == b"old" and _temps(tmp_path) == []


def test_no_temporary_file_is_a_temp_file_error(tmp_path: Path) -> None:
    with pytest.raises(writer.TempFileError):
        writer.write_atomic(str(tmp_path / "missing" / "a.xml"), b"new")


def test_nothing_else_replaces_files() -> None:
    """One owner: no other module renames temporary files over others."""
    others = [
        path.relative_to(SRC).as_posix()
        for path in SRC.rglob("*.py")
        if path.name != "writer.py"
        and any(word in path.read_text(encoding="utf-8") for word in ("mkstemp(", "os.replace("))
    ]
    assert others == []
