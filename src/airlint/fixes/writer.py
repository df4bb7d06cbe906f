"""The one way airlint replaces a file: atomically, through a temporary file beside it.

:func:`write_in` works in a folder opened once (by the caller, who may have opened every
folder on the way with ``O_NOFOLLOW``): it creates ``.<name>.airlint-tmp-<random>`` there with
``O_EXCL | O_NOFOLLOW``, writes the new bytes through that descriptor, gives it the owner and
then the permission bits wanted (in that order: ``chown`` clears set-user-ID and set-group-ID
bits) and the extended attributes of the original, optionally fsyncs it, runs a last check, and
renames it over the target; the target is then either what it was or the whole new content,
whatever happens. A failure removes the temporary file, and only it: the name is removed only
while it is still the file this process created. A file that merely looks like one (an
``.<name>.airlint-tmp-*`` beside the target) is never touched, whoever made it.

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


_CREATE = os.O_WRONLY | os.O_CREAT | os.O_EXCL | getattr(os, "O_NOFOLLOW", 0)
_CREATE |= getattr(os, "O_CLOEXEC", 0) | getattr(os, "O_BINARY", 0)
_FOLDER = os.O_RDONLY | getattr(os, "O_DIRECTORY", 0) | getattr(os, "O_CLOEXEC", 0)


def write_atomic(
    path: str,
    data: bytes,
    *,
    mode: int | None = None,
    before_rename: Callable[[], None] | None = None,
    durable: bool = True,
) -> None:
    """Replace (or create) ``path`` with ``data``; raises OSError and leaves ``path`` as it was.

    ``mode`` sets the permission bits (default: the temporary file's, 0600); ``durable`` fsyncs
    the file and then its folder (a cache skips that). See :func:`write_in` for the rest.
    """
    folder, name = os.path.split(path)
    try:
        folder_fd = os.open(folder or ".", _FOLDER)
    except OSError as error:
        raise TempFileError(error.errno, error.strerror, error.filename) from None
    try:
        write_in(folder_fd, name, data, mode=mode, before_rename=before_rename, durable=durable)
    finally:
        os.close(folder_fd)


def write_in(
    folder_fd: int,
    name: str,
    data: bytes,
    *,
    mode: int | None = None,
    owner: os.stat_result | None = None,
    attributes_of: int | None = None,
    before_rename: Callable[[], None] | None = None,
    after_exchange: Callable[[str], None] | None = None,
    durable: bool = True,
) -> None:
    """Replace (or create) ``name`` in the open folder ``folder_fd`` with ``data``; raises
    OSError and leaves it as it was.

    The temporary file is created with ``O_EXCL | O_NOFOLLOW`` under a fresh name, written,
    and given its owner and mode through its own descriptor; only that file, still under its
    name, is ever removed. ``owner`` gives it that stat's owner where allowed; ``attributes_of``
    (an open file) lends it its extended attributes where the system has them;
    ``before_rename`` may raise to abort at the last moment; ``after_exchange`` (given the name,
    in the folder, that now holds the old content) may raise to undo the exchange, where
    exchanges exist; ``durable`` fsyncs the file and then the folder.
    """
    fd, temp = _create(folder_fd, name)
    ours = os.fstat(fd)
    try:
        try:
            _write_all(fd, data)
            if owner is not None and hasattr(os, "fchown"):
                with suppress(OSError):  # not allowed to give it away: it stays ours
                    os.fchown(fd, owner.st_uid, owner.st_gid)
            if mode is not None:
                os.fchmod(fd, mode)  # after chown, which drops the set-ID bits
            if attributes_of is not None:
                _copy_attributes(attributes_of, fd)
            if durable:
                os.fsync(fd)
        finally:
            os.close(fd)
        if before_rename is not None:
            before_rename()
        exists = _lstat(folder_fd, name) is not None
        if after_exchange is not None and exists and exchange(folder_fd, temp, name):
            try:
                after_exchange(temp)
            except BaseException:
                exchange(folder_fd, temp, name)  # the old content back under its name
                raise
            with suppress(OSError):
                os.unlink(temp, dir_fd=folder_fd)  # the old content, just checked
        else:
            os.replace(temp, name, src_dir_fd=folder_fd, dst_dir_fd=folder_fd)
    except BaseException:
        _remove_own(folder_fd, temp, ours)
        raise
    if durable:
        with suppress(OSError):
            os.fsync(folder_fd)


def _create(folder_fd: int, name: str) -> tuple[int, str]:
    """A new, empty file ``.<name>.airlint-tmp-<random>`` in the folder, open for writing."""
    for _ in range(100):
        temp = f".{name}{TEMP_MARKER}{os.urandom(6).hex()}"
        try:
            return os.open(temp, _CREATE, 0o600, dir_fd=folder_fd), temp
        except FileExistsError:
            continue
        except OSError as error:
            raise TempFileError(error.errno, error.strerror, temp) from None
    raise TempFileError(errno.EEXIST, "no free temporary name", name)


def _lstat(folder_fd: int, name: str) -> os.stat_result | None:
    try:
        return os.stat(name, dir_fd=folder_fd, follow_symlinks=False)
    except OSError:
        return None


def _remove_own(folder_fd: int, temp: str, ours: os.stat_result) -> None:
    """Remove ``temp`` only while it is still the file this process created."""
    current = _lstat(folder_fd, temp)
    if current is not None and (current.st_dev, current.st_ino) == (ours.st_dev, ours.st_ino):
        with suppress(OSError):
            os.unlink(temp, dir_fd=folder_fd)


def _copy_attributes(source: int, target: int) -> None:
    """The extended attributes of the open file ``source`` on ``target``, as far as allowed."""
    if not hasattr(os, "listxattr"):
        return
    try:
        names = os.listxattr(source)
    except OSError:
        return
    for attribute in names:
        with suppress(OSError):
            os.setxattr(target, attribute, os.getxattr(source, attribute))


_RENAME_EXCHANGE = 2
_renameat2: list[Callable[..., int] | None] = []  # renameat2, once looked up (None: absent)


def exchange(folder_fd: int, first: str, second: str) -> bool:
    """Exchange the two names of the open folder atomically (both must exist); False where
    the system cannot, OSError when it fails."""
    if not _renameat2:
        _renameat2.append(_find_renameat2())
    renameat2 = _renameat2[0]
    if renameat2 is None:
        return False
    result = renameat2(
        folder_fd, os.fsencode(first), folder_fd, os.fsencode(second), _RENAME_EXCHANGE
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
