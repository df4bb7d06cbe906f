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
``airlint fix`` and ``check --add-suppressions`` write through :func:`write_locked`, into a
file that :func:`locked` opened without following symlinks and serializes airlint processes on
with ``flock``; the result cache uses :func:`write_atomic` with ``durable=False``.
"""

from __future__ import annotations

import errno
import os
import stat
import sys
from collections.abc import Iterator
from contextlib import contextmanager, suppress
from dataclasses import dataclass
from typing import BinaryIO, Callable

from airlint.fixes import pieces
from airlint.paths import relative, repository
from airlint.source.regular_files import DEFAULT_MAX_BYTES, Outside, open_regular, read_capped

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


class WriteError(Exception):
    """The fixed file could not be written; the original is unchanged. One line."""


@dataclass
class Locked:
    """A file opened and locked for fixing: its bytes as read under the lock, the folder it is
    in (opened, every folder from the repository down, without following a symlink) and the
    file's identity and status as read."""

    path: str
    data: bytes
    mode: int
    folder_fd: int = -1
    name: str = ""
    status: os.stat_result | None = None
    fd: int = -1


_NOFOLLOW = getattr(os, "O_NOFOLLOW", 0)


@contextmanager
def locked(path: str, max_bytes: int = DEFAULT_MAX_BYTES) -> Iterator[Locked]:
    """Open ``path``, take an exclusive ``flock`` on it and read it; released on exit.

    The file's real path must lie in its repository (:func:`airlint.paths.repository`); the
    folders from there down to the file, and the file itself, are opened with ``O_NOFOLLOW``
    (through ``dir_fd``), so a folder or the file swapped for a symlink meanwhile is not
    followed out. Another airlint that replaced the file meanwhile leaves this one holding a
    lock on a dead inode, so the lock is retaken until it is on the file the name holds. Only
    a regular file is opened (a FIFO would block forever) and at most ``max_bytes`` are read;
    OSError otherwise.
    """
    real = os.path.realpath(path)
    bound = repository(path)
    inside = relative(real, bound)
    if inside is None or inside == ".":
        raise Outside(errno.EXDEV, f"it leads to {real}, outside its repository {bound}")
    *folders, name = inside.split("/")
    folder_fd = _open_folders(bound, folders)
    try:
        while True:
            with open_regular(name, dir_fd=folder_fd, follow=False) as handle:
                _flock(handle.fileno())
                status = os.fstat(handle.fileno())
                current = os.stat(name, dir_fd=folder_fd, follow_symlinks=False)
                if (status.st_dev, status.st_ino) == (current.st_dev, current.st_ino):
                    data = read_capped(handle, max_bytes)
                    mode = stat.S_IMODE(status.st_mode)
                    yield Locked(path, data, mode, folder_fd, name, status, handle.fileno())
                    return
    finally:
        os.close(folder_fd)


def _open_folders(root: str, folders: list[str]) -> int:
    """The folder ``root/folders...`` opened, each part below ``root`` with ``O_NOFOLLOW``."""
    fd = os.open(root, _FOLDER)
    try:
        for folder in folders:
            below = os.open(folder, _FOLDER | _NOFOLLOW, dir_fd=fd)
            os.close(fd)
            fd = below
    except BaseException:
        os.close(fd)
        raise
    return fd


def _flock(fd: int) -> None:
    try:
        import fcntl  # noqa: PLC0415 (POSIX only)
    except ImportError:  # pragma: no cover - not on POSIX: no advisory lock
        return
    fcntl.flock(fd, fcntl.LOCK_EX)


def write_locked(locked_file: Locked, data: bytes) -> None:
    """Replace the locked file's content by ``data``, or raise :class:`WriteError`.

    Everything goes through the folder and the file opened by :func:`locked`, never through a
    path. The file must still be the one read (same device and inode, not a symlink) and hold
    the bytes read under the lock (another writer is detected, just before the rename and,
    where names can be exchanged atomically, again just after it, the exchange then undone),
    be writable (its permission bits, not only ``access``, so that root respects them too) and
    have no other hard link (a new file would leave the other names with the old content).
    Owner, group, every mode bit (set-ID too) and the extended attributes are kept.
    """
    folder_fd, name, status = locked_file.folder_fd, locked_file.name, locked_file.status
    assert status is not None, "a Locked made by locked()"
    if not status.st_mode & 0o222 or not os.access(
        name, os.W_OK, dir_fd=folder_fd, follow_symlinks=False
    ):
        raise WriteError("the file is read-only")
    folder_status = os.fstat(folder_fd)
    if not folder_status.st_mode & 0o222 or not os.access(".", os.W_OK, dir_fd=folder_fd):
        raise WriteError("its folder is read-only")
    if status.st_nlink > 1:
        raise WriteError(
            f"the file has {status.st_nlink} hard links, and replacing it would leave the "
            "other names with the old content"
        )
    identity = (status.st_dev, status.st_ino)

    def still_ours(current: str) -> None:
        try:
            with open_regular(current, dir_fd=folder_fd, follow=False) as handle:
                seen = os.fstat(handle.fileno())
                if (seen.st_dev, seen.st_ino) == identity and _holds(handle, locked_file.data):
                    return
        except OSError:
            pass
        raise WriteError("the file changed on disk while airlint was fixing it")

    try:
        write_in(
            folder_fd,
            name,
            data,
            mode=stat.S_IMODE(status.st_mode),
            owner=status,
            attributes_of=locked_file.fd,
            before_rename=lambda: still_ours(name),
            after_exchange=still_ours,
        )
    except TempFileError as error:
        raise WriteError(f"cannot create a temporary file: {error.strerror or error}") from None
    except OSError as error:
        raise WriteError(f"cannot write it: {error.strerror or error}") from None


def _holds(handle: BinaryIO, data: bytes) -> bool:
    """Whether what is left to read from ``handle`` is ``data``, read a piece at a time (not
    another copy of the file)."""
    position = 0
    while True:
        piece = handle.read(pieces.COMPARED_BYTES)
        if not piece:
            return position == len(data)
        if not pieces.same(data, position, piece, 0, len(piece)):
            return False
        position += len(piece)
