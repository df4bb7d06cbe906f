"""File-system paths as strings, with :mod:`os.path`: what airlint used ``pathlib`` for.

Importing :mod:`pathlib` (with ``urllib.parse`` and ``ipaddress``, which it imports) was some
17 million instructions, about 4 ms, of a one-file check: an eighth of what airlint adds to the
interpreter's start. Paths are plain ``str`` here; the few operations on them that need more
than :mod:`os.path` are these.
"""

from __future__ import annotations

import os
from collections.abc import Iterator


def ancestors(path: str) -> Iterator[str]:
    """``path`` (made absolute) and each folder above it, up to the root, as
    ``Path(path).absolute()`` and its ``parents``."""
    current = os.path.abspath(path)
    while True:
        yield current
        parent = os.path.dirname(current)
        if parent == current:
            return
        current = parent


def within(path: str, root: str) -> bool:
    """Whether the absolute, normalized ``path`` is ``root`` or lies below it."""
    return path == root or path.startswith(root.rstrip(os.sep) + os.sep)


def relative(path: str, root: str) -> str | None:
    """``path`` relative to ``root`` with ``/`` separators (both absolute and normalized), or
    None when it does not lie below it; ``.`` for ``root`` itself."""
    if path == root:
        return "."
    prefix = root.rstrip(os.sep) + os.sep
    if not path.startswith(prefix):
        return None
    return path[len(prefix) :].replace(os.sep, "/")


def lexical(path: str) -> str:
    """``str(Path(path))``: repeated separators and ``.`` parts dropped, ``..`` kept, as
    ``pathlib`` spells a path (two leading slashes stay two, as POSIX allows)."""
    if path.startswith("//") and not path.startswith("///"):
        head = "//"
    else:
        head = "/" if path.startswith("/") else ""
    body = "/".join(part for part in path.split("/") if part and part != ".")
    return head + body if head or body else "."


def without_suffix(path: str) -> str:
    """``Path(path).with_suffix("")``, spelled as :func:`lexical`: the last part without its
    last ``.suffix`` (a name's leading dot and a trailing dot are no suffix)."""
    shown = lexical(path)
    folder, slash, name = shown.rpartition("/")
    dot = name.rfind(".")
    if 0 < dot < len(name) - 1:
        name = name[:dot]
    return folder + slash + name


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
