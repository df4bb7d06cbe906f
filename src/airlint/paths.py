"""The repository: the real folder that nothing a named path leads airlint to may leave.

Paths travel through airlint as ``str`` (they are reported, cached and sent to workers as
such); :mod:`pathlib` does what :mod:`os.path` does not.
"""

from __future__ import annotations

import functools
import os
from collections.abc import Iterator
from pathlib import Path, PurePosixPath


def real(path: str) -> str:
    """``os.path.realpath(path)``, its folder resolved once per run (:func:`forget_folders`):
    a run names hundreds of files in a few folders, and resolving each folder anew costs a
    system call per component. The file itself is still looked at: a symlink is followed."""
    folder, name = os.path.split(path)
    if name in ("", os.curdir, os.pardir) or os.path.islink(path):
        return os.path.realpath(path)
    absolute = folder if os.path.isabs(folder) else os.path.join(os.getcwd(), folder)
    return os.path.join(_real_folder(absolute), name)


@functools.lru_cache(maxsize=1024)
def _real_folder(folder: str) -> str:
    return os.path.realpath(folder)


def forget_folders() -> None:
    """Resolve folders afresh from now on (a run starts: its tree may have changed)."""
    _real_folder.cache_clear()


def ancestors(path: str) -> Iterator[str]:
    """``path`` made absolute, then each folder above it up to the root."""
    absolute = Path(path).absolute()
    for folder in (absolute, *absolute.parents):
        yield str(folder)


def relative(path: str, root: str) -> str | None:
    """``path`` relative to ``root`` with ``/`` separators (both absolute and normalized), or
    None when it does not lie below it; ``.`` for ``root`` itself."""
    try:
        return PurePosixPath(path).relative_to(root).as_posix()
    except ValueError:
        return None


def within(path: str, root: str) -> bool:
    """Whether the absolute, normalized ``path`` is ``root`` or lies below it."""
    return PurePosixPath(path).is_relative_to(root)


def work_tree(folder: str) -> str | None:
    """The git work tree holding the real folder ``folder``: the nearest folder at or above
    it with a ``.git``; None outside any."""
    for candidate in ancestors(folder):
        if os.path.lexists(os.path.join(candidate, ".git")):
            return candidate
    return None


def repository(path: str) -> str:
    """The repository of a path named on the command line: the real folder that nothing the
    path leads airlint to (a symlink, a DOCTYPE, a sidecar, a configuration file) may leave.

    For a path inside the current folder, as written, it is the git work tree holding the
    current folder, else the current folder; for a path elsewhere, the git work tree holding
    its real folder (a named folder, or the folder of a named file), else that folder.
    """
    here = os.getcwd()  # the kernel's answer: a real path
    if within(os.path.abspath(path), here):
        return work_tree(here) or here
    folder = path if os.path.isdir(path) else os.path.dirname(path) or os.curdir
    real = os.path.realpath(folder)
    return work_tree(real) or real
