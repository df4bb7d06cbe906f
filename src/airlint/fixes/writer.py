"""The one way airlint replaces a file: atomically, through a temporary file beside it.

:func:`write_atomic` writes the new bytes to ``.<name>.airlint-tmp-<random>`` in the target's
folder, optionally fsyncs it, gives it the owner and then the permission bits wanted (in that
order: ``chown`` clears set-user-ID and set-group-ID bits), runs a last check, and renames it
over the target; the target is then either what it was or the whole new content, whatever
happens. Any failure removes the temporary file.

Where the system can exchange two names atomically (Linux ``renameat2`` with
``RENAME_EXCHANGE``), the rename is an exchange followed by ``after_exchange`` on the old
content, now under the temporary name: an edit that reached the target between the last
check and the rename is then seen, the names are exchanged back, and the edit is kept.
``airlint fix`` and ``check --add-suppressions`` write through :func:`write_atomic`; the
result cache uses it with ``durable=False``.
"""

from __future__ import annotations

import errno
import os
import sys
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
    after_exchange: Callable[[str], None] | None = None,
    durable: bool = True,
) -> None:
    """Replace (or create) ``path`` with ``data``; raises OSError and leaves ``path`` as it was.

    ``mode`` sets the permission bits (default: the temporary file's, 0600); ``owner`` gives the
    file that stat's owner where allowed; ``before_rename`` may raise to abort at the last
    moment; ``after_exchange`` (given the name that now holds the old content) may raise to
    undo the exchange, where exchanges exist; ``durable`` fsyncs the file and then its folder (a
    cache skips that).
    """
    folder, name = os.path.split(path)
    folder = folder or "."
    import tempfile  # noqa: PLC0415 (with shutil, bz2, lzma, random: only when writing)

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
        if owner is not None and hasattr(os, "chown"):
            with suppress(OSError):  # not allowed to give it away: it stays ours
                os.chown(temp, owner.st_uid, owner.st_gid)
        if mode is not None:
            os.chmod(temp, mode)  # after chown, which drops the set-ID bits
        if before_rename is not None:
            before_rename()
        if after_exchange is not None and os.path.lexists(path) and exchange(temp, path):
            try:
                after_exchange(temp)
            except BaseException:
                exchange(temp, path)  # the old content back under its name
                raise
            with suppress(OSError):
                os.unlink(temp)  # the old content
        else:
            os.replace(temp, path)
    except BaseException:
        with suppress(OSError):
            os.unlink(temp)
        raise
    if durable:
        fsync_folder(folder)


_RENAME_EXCHANGE = 2
_AT_FDCWD = -100
_renameat2: list[Callable[..., int] | None] = []  # renameat2, once looked up (None: absent)


def exchange(first: str, second: str) -> bool:
    """Exchange the two names atomically (both must exist); False where the system cannot,
    OSError when it fails."""
    if not _renameat2:
        _renameat2.append(_find_renameat2())
    renameat2 = _renameat2[0]
    if renameat2 is None:
        return False
    result = renameat2(
        _AT_FDCWD, os.fsencode(first), _AT_FDCWD, os.fsencode(second), _RENAME_EXCHANGE
    )
    if result == 0:
        return True
    import ctypes  # noqa: PLC0415 (only where renameat2 exists)

    number = ctypes.get_errno()
    if number in (errno.ENOSYS, errno.EINVAL, errno.ENOTSUP, errno.EOPNOTSUPP):
        return False  # a file system without exchanges: rename instead
    raise OSError(number, os.strerror(number), second)


def _find_renameat2() -> Callable[..., int] | None:
    if not sys.platform.startswith("linux"):
        return None
    try:
        import ctypes  # noqa: PLC0415 (only on Linux)

        libc = ctypes.CDLL(None, use_errno=True)
        function = libc.renameat2
    except (ImportError, OSError, AttributeError):
        return None
    function.argtypes = [
        ctypes.c_int, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p, ctypes.c_uint,
    ]  # fmt: skip
    function.restype = ctypes.c_int
    return function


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
