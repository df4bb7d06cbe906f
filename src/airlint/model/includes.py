"""``<include href>`` resolution against a Paparazzi root, never leaving it.

Paparazzi resolves ``href`` relative to the root of its source tree (``PAPARAZZI_HOME``), not
to the airframe's folder, and substitutes only ``$AC_ID``. airlint finds the root from
``--paparazzi-home``, the ``PAPARAZZI_HOME`` environment variable, or by walking up from the
airframe to a folder that holds ``conf/airframes``. It follows includes only inside that root:
an ``href`` that climbs out with ``..``, or a symlink that points out, is refused, and so is a
chain of includes that comes back to a file already on it.
"""

from __future__ import annotations

import errno
import functools
import os
import stat
from dataclasses import dataclass, field, replace

from airlint.model.airframe import Airframe, build
from airlint.paths import ancestors, real, within
from airlint.source.regular_files import read_regular
from airlint.source.scanner import Element, scan

AC_ID = "$AC_ID"
MAX_DEPTH = 16
MAX_INCLUDE_BYTES = 64 * 1024 * 1024
MAX_HREF_BYTES = 4095
"""The longest path a POSIX system opens (PATH_MAX less its NUL); a longer ``href`` names no file."""
MAX_NAME_BYTES = 255
"""The longest name of one path part (NAME_MAX)."""


@dataclass(frozen=True)
class Resolution:
    """Where an include leads: ``path`` when it can be followed, else ``problem`` says why.

    ``kind`` is ``ok``, ``ac-id``, ``missing``, ``invalid`` (an ``href`` that no file system
    can hold: a NUL byte, a path or a part too long), ``escapes`` or ``cycle`` (also a
    symlink loop). A missing include
    is reported only in a complete tree (:attr:`Home.complete`): in a partial one it may well
    exist in Paparazzi, and :func:`walk_includes` leaves it out.
    """

    kind: str
    path: str | None = None
    problem: str = ""


@dataclass(frozen=True)
class Home:
    """A Paparazzi root and how it was found (``how``: "given by PAPARAZZI_HOME", ...)."""

    path: str
    how: str

    @property
    def complete(self) -> bool:
        """Whether it looks like a whole Paparazzi tree (``conf/modules`` and ``sw``), in
        which a missing include really stops the build; the shared corpora and many
        checkouts of airframes alone hold only ``conf/airframes``."""
        path = self.path
        return os.path.isdir(os.path.join(path, "conf", "modules")) and os.path.isdir(
            os.path.join(path, "sw")
        )


def locate_home(airframe: str | None, configured: str | None) -> Home | None:
    """The Paparazzi root: configured, then ``PAPARAZZI_HOME``, then the nearest ancestor with
    ``conf/airframes``."""
    if configured:
        return Home(os.path.realpath(configured), "given by --paparazzi-home or the configuration")
    environment = os.environ.get("PAPARAZZI_HOME")
    if environment:
        return Home(os.path.realpath(environment), "given by PAPARAZZI_HOME")
    if not airframe or airframe == "-":
        return None
    return _nearest_tree(os.path.dirname(real(airframe)))


@functools.lru_cache(maxsize=1024)
def _nearest_tree(folder: str) -> Home | None:
    """The nearest folder at or above ``folder`` (a real path) that holds ``conf/airframes``:
    looked up once per folder, as the airframes of one folder share it."""
    for parent in ancestors(folder):
        if os.path.isdir(os.path.join(parent, "conf", "airframes")):
            return Home(
                parent, "found as the nearest folder above the airframe that holds conf/airframes"
            )
    return None


def find_home(airframe: str | None, configured: str | None) -> str | None:
    """The path of :func:`locate_home`."""
    home = locate_home(airframe, configured)
    return None if home is None else home.path


def resolve(href: str, home: str, chain: tuple[str, ...] = ()) -> Resolution:
    """Resolve one ``href`` under ``home``; ``chain`` holds the files that led here."""
    shown_home = shown(home)
    if AC_ID in href:
        return Resolution(
            "ac-id", problem=f"{href!r} depends on $AC_ID, which only the build knows"
        )
    invalid = _invalid(href)
    if invalid:
        return Resolution("invalid", problem=f"{_shown_href(href)} {invalid}, so it names no file")
    root = os.path.realpath(home)
    try:
        target = os.path.realpath(os.path.join(root, href))
    except (OSError, ValueError):
        return Resolution("cycle", problem=f"{href!r} leads into a loop of symlinks")
    if not within(target, root):  # linear in the parts, not quadratic
        return Resolution(
            "escapes", problem=f"{href!r} leads outside the Paparazzi root {shown_home}"
        )
    if target in chain:
        name = os.path.basename(target)
        return Resolution("cycle", target, f"{href!r} comes back to {name}: a cycle")
    if len(chain) >= MAX_DEPTH:
        return Resolution("cycle", target, f"{href!r} is nested more than {MAX_DEPTH} deep")
    try:
        regular = stat.S_ISREG(os.stat(target).st_mode)
    except OSError as error:
        if error.errno == errno.ELOOP:
            return Resolution("cycle", target, f"{href!r} leads into a loop of symlinks")
        regular = False
    if not regular:
        return Resolution("missing", target, f"{href!r} is not in the Paparazzi root {shown_home}")
    return Resolution("ok", target)


def _invalid(href: str) -> str:
    """Why no file system can hold ``href`` (empty when one can)."""
    if "\0" in href:
        return "holds a NUL byte"
    encoded = os.fsencode(href)
    if len(encoded) > MAX_HREF_BYTES:
        return f"is {len(encoded)} bytes long, more than the {MAX_HREF_BYTES} a path can be"
    longest = max(len(part) for part in encoded.split(b"/"))
    if longest > MAX_NAME_BYTES:
        return f"has a part of {longest} bytes, more than the {MAX_NAME_BYTES} a name can be"
    return ""


def _shown_href(href: str) -> str:
    """``href`` quoted for a message, cut to its first and last 40 characters when long."""
    return repr(href) if len(href) <= 100 else f"{href[:40]!r}…{href[-40:]!r}"


def shown(home: str) -> str:
    """The root as messages show it: an absolute path, ending with a separator."""
    return os.path.join(home, "")


def read_include(path: str) -> bytes | None:
    """The bytes of an included file, or None if it cannot be read, is not a regular file (a
    FIFO, a device swapped in after :func:`resolve`) or is unreasonably large."""
    try:
        return read_regular(path, MAX_INCLUDE_BYTES)
    except OSError:
        return None


@dataclass(frozen=True)
class IncludeProblem:
    """An include that cannot be followed: ``kind`` as in :class:`Resolution`, at ``element``
    (the include of the airframe itself that leads to it), with ``message`` saying why."""

    kind: str
    element: Element
    message: str


@dataclass(frozen=True)
class Look:
    """One look at the file system that a walk rests on: ``href``, followed from the files of
    ``chain``, resolved to ``resolution``; ``digest`` is what the walk then read: the SHA-256
    of the file's bytes, :data:`UNREADABLE`, or empty when it read nothing."""

    href: str
    chain: tuple[str, ...]
    resolution: Resolution
    digest: bytes = b""


@dataclass
class IncludeTrace:
    """What a walk saw of the file system, all its airframes and problems rest on: whether it
    looked for the Paparazzi root (``sought``: the airframe has includes), the root it found
    (``home``) and whether that was a whole tree (``complete``), the airframe's real path
    (``own``, where a cycle starts), and each ``href`` it resolved (``looks``). A walk from the
    same airframe that sees the same (:func:`walk_unchanged`) finds the same."""

    sought: bool = False
    home: Home | None = None
    complete: bool = False
    own: str | None = None
    looks: list[Look] = field(default_factory=list)


@dataclass
class IncludeWalk:
    """What following an airframe's includes found: the airframes they bring, in the order
    they were read, the includes that could not be followed, and what it saw on the way."""

    airframes: list[Airframe] = field(default_factory=list)
    problems: list[IncludeProblem] = field(default_factory=list)
    trace: IncludeTrace = field(default_factory=IncludeTrace)


def walk_includes(airframe: Airframe, path: str, configured: str | None) -> IncludeWalk:
    """Follow the includes of ``airframe`` (read from ``path``), transitively, inside the
    Paparazzi root; each file is read and followed once, so a lattice of includes (each
    including the next twice) is not exponential."""
    walk = IncludeWalk()
    if not airframe.includes:
        return walk
    trace = walk.trace
    located = locate_home(path, configured)
    trace.sought = True
    if located is None:
        return walk
    home, complete = located.path, located.complete
    trace.home, trace.complete = located, complete
    own = trace.own = os.path.realpath(path) if path != "-" else None
    followed: set[str] = set()
    for include in airframe.includes:
        pending: list[tuple[str, tuple[str, ...]]] = [(include.href, (own,) if own else ())]
        while pending:
            href, chain = pending.pop()
            resolution = resolve(href, home, chain)
            trace.looks.append(Look(href, chain, resolution))
            if resolution.kind == "missing" and not complete:
                continue  # not in this partial tree: the command says so once per run
            if resolution.kind != "ok":
                hops = [os.path.basename(hop) for hop in chain[1:]]
                via = f" (through {' -> '.join(hops)})" if hops else ""
                walk.problems.append(
                    IncludeProblem(resolution.kind, include.element, resolution.problem + via)
                )
                continue
            assert resolution.path is not None
            if resolution.path in followed:
                continue  # already followed, its problems reported; a cycle is caught above
            followed.add(resolution.path)
            data = read_include(resolution.path)
            trace.looks[-1] = replace(trace.looks[-1], digest=_digest(data))
            if data is None:
                continue
            included = build(scan(data))
            walk.airframes.append(included)
            pending.extend(
                (nested.href, (*chain, resolution.path)) for nested in reversed(included.includes)
            )
    return walk


def walk_unchanged(trace: IncludeTrace, path: str, configured: str | None) -> bool:
    """Whether a walk from the airframe at ``path`` would see again what ``trace`` saw: the
    same root, each ``href`` resolved to the same place, and the same bytes in each file read.
    The airframe's own bytes, and so its own includes, are the caller's to compare."""
    if not trace.sought:
        return not trace.looks
    located = locate_home(path, configured)
    if located != trace.home or (located is not None and located.complete != trace.complete):
        return False
    if located is None:
        return not trace.looks
    if (os.path.realpath(path) if path != "-" else None) != trace.own:
        return False
    for look in trace.looks:
        if resolve(look.href, located.path, look.chain) != look.resolution:
            return False
        if look.digest:
            assert look.resolution.path is not None
            if _digest(read_include(look.resolution.path)) != look.digest:
                return False
    return True


UNREADABLE = b"unreadable"
"""The :attr:`Look.digest` of a file the walk could not read (never a SHA-256's 32 bytes)."""


def _digest(data: bytes | None) -> bytes:
    import hashlib  # noqa: PLC0415 (only for an airframe with includes)

    return UNREADABLE if data is None else hashlib.sha256(data).digest()
