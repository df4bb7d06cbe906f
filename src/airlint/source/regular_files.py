"""Reading a file that may be hostile: only a regular file, never more than a cap.

A FIFO would block ``open`` (and ``read``) forever, ``/dev/zero`` or ``/dev/urandom`` would
fill memory, and a file can grow while it is read. :func:`read_regular` opens without
blocking, refuses anything that is not a regular file, and reads at most ``cap`` bytes,
raising :class:`TooBig` past them; given the folder a file must stay in, it refuses one that a
symlink or ``..`` takes out of it. Every file airlint reads goes through it: airframes,
includes, configuration files, sidecars and geometry files (the DTD reader has its own).
"""

from __future__ import annotations

import errno
import os
import stat
from typing import BinaryIO

from airlint.paths import within

DEFAULT_MAX_BYTES = 64 * 1024 * 1024
"""The default cap of a named file (``--max-file-size``) and of an included one."""


class NotRegular(OSError):
    """The path names a FIFO, a device, a socket or a folder rather than a regular file."""


class TooBig(OSError):
    """The file holds more than the cap."""


def describe(mode: int) -> str:
    """What a non-regular file is, for a message ("a FIFO", "a character device", ...)."""
    for test, name in (
        (stat.S_ISFIFO, "a FIFO (named pipe)"),
        (stat.S_ISCHR, "a character device"),
        (stat.S_ISBLK, "a block device"),
        (stat.S_ISSOCK, "a socket"),
        (stat.S_ISDIR, "a folder"),
    ):
        if test(mode):
            return name
    return "not a regular file"


def open_regular(path: str, dir_fd: int | None = None, follow: bool = True) -> BinaryIO:
    """``path`` (relative to the folder ``dir_fd``, when given) opened for binary reading,
    without blocking on a FIFO; raises :class:`NotRegular` for anything but a regular file (and
    OSError as ``open`` does). With ``follow`` False a symlink is not followed (ELOOP)."""
    flags = os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0)
    if not follow:
        flags |= getattr(os, "O_NOFOLLOW", 0)
    fd = os.open(path, flags | getattr(os, "O_BINARY", 0) | _CLOEXEC, dir_fd=dir_fd)
    try:
        mode = os.fstat(fd).st_mode
        if not stat.S_ISREG(mode):
            raise NotRegular(
                errno.EINVAL, f"{describe(mode)}, not a regular file: airlint reads only files"
            )
        if hasattr(os, "set_blocking"):
            os.set_blocking(fd, True)
        return os.fdopen(fd, "rb")
    except BaseException:
        os.close(fd)
        raise


_CLOEXEC = getattr(os, "O_CLOEXEC", 0)


class Outside(OSError):
    """The path leads, through a symlink or ``..``, out of the folder it must stay in."""


def too_big(cap: int) -> TooBig:
    return TooBig(
        errno.EFBIG,
        f"larger than {cap} bytes, the most airlint reads (raise it with --max-file-size)",
    )


def read_capped(handle: BinaryIO, cap: int) -> bytes:
    """At most ``cap`` bytes of ``handle``; :class:`TooBig` when there are more."""
    data = handle.read(cap + 1)
    if len(data) > cap:
        raise too_big(cap)
    return data


def read_regular(path: str, cap: int = DEFAULT_MAX_BYTES, inside: str | None = None) -> bytes:
    """The bytes of the regular file ``path``; :class:`NotRegular` or :class:`TooBig` (both
    OSError) when it is not one or holds more than ``cap`` bytes.

    With ``inside`` (a real folder), the file's real path must lie in that folder: a symlink
    or ``..`` that leads out raises :class:`Outside` before anything is opened, and the file
    opened must be the one that was checked (a link swapped in meanwhile is refused)."""
    real = None
    if inside is not None:
        real = os.path.realpath(path)
        if not within(real, inside):
            raise Outside(errno.EXDEV, f"it leads to {real}, outside {inside}: not read")
    with open_regular(path if real is None else real, follow=real is None) as handle:
        status = os.fstat(handle.fileno())
        if status.st_size > cap:
            raise too_big(cap)
        return read_capped(handle, cap)
