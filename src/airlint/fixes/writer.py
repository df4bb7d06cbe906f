"""The one way airlint replaces a file: atomically, through a temporary file beside it.

:func:`write_atomic` writes the new bytes to ``.<name>.airlint-tmp-<random>`` in the target's
folder, optionally fsyncs it, gives it the permission bits (and owner) wanted, runs a last
check, and renames it over the target with ``os.replace``; the target is then either what it
was or the whole new content, whatever happens. Any failure removes the temporary file.
``airlint fix``, ``check --add-suppressions`` and the result cache all write through it.
"""

from __future__ import annotations

import errno
import os
import tempfile
from contextlib import suppress
from typing import Callable

TEMP_MARKER = ".airlint-tmp-"
"""Temporary files are ``.<name>.airlint-tmp-<random>`` beside the file they replace."""


class TempFileError(OSError):
    """The temporary file could not be created (nothing was written)."""


def write_atomic(
    path: str,
    data: bytes,
    *,
    mode: int | None = None,
    owner: os.stat_result | None = None,
    before_rename: Callable[[], None] | None = None,
    durable: bool = True,
) -> None:
    """Replace (or create) ``path`` with ``data``; raises OSError and leaves ``path`` as it was.

    ``mode`` sets the permission bits (default: the temporary file's, 0600); ``owner`` gives the
    file that stat's owner where allowed; ``before_rename`` may raise to abort at the last
    moment; ``durable`` fsyncs the file and then its folder (a cache skips that).
    """
    folder, name = os.path.split(path)
    folder = folder or "."
    try:
        fd, temp = tempfile.mkstemp(prefix=f".{name}{TEMP_MARKER}", dir=folder)
    except OSError as error:
        raise TempFileError(error.errno, error.strerror, error.filename) from None
    try:
        try:
            _write_all(fd, data)
            if durable:
                os.fsync(fd)
        finally:
            os.close(fd)
        if mode is not None:
            os.chmod(temp, mode)
        if owner is not None and hasattr(os, "chown"):
            with suppress(OSError):  # not allowed to give it away: it stays ours
                os.chown(temp, owner.st_uid, owner.st_gid)
        if before_rename is not None:
            before_rename()
        os.replace(temp, path)
    except BaseException:
        with suppress(OSError):
            os.unlink(temp)
        raise
    if durable:
        fsync_folder(folder)


def _write_all(fd: int, data: bytes) -> None:
    view = memoryview(data)
    while view:
        written = os.write(fd, view)
        if written <= 0:
            raise OSError(errno.EIO, "short write")
        view = view[written:]


def fsync_folder(folder: str) -> None:
    """Make a rename in ``folder`` durable, where folders can be opened; never raises."""
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)
