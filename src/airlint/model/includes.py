"""``<include href>`` resolution against a Paparazzi root, never leaving it.

Paparazzi resolves ``href`` relative to the root of its source tree (``PAPARAZZI_HOME``), not
to the airframe's folder, and substitutes only ``$AC_ID``. airlint finds the root from
``--paparazzi-home``, the ``PAPARAZZI_HOME`` environment variable, or by walking up from the
airframe to a folder that holds ``conf/airframes``. It follows includes only inside that root:
an ``href`` that climbs out with ``..``, or a symlink that points out, is refused, and so is a
chain of includes that comes back to a file already on it.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from pathlib import Path

AC_ID = "$AC_ID"
MAX_DEPTH = 16
MAX_INCLUDE_BYTES = 64 * 1024 * 1024


@dataclass(frozen=True)
class Resolution:
    """Where an include leads: ``path`` when it can be followed, else ``problem`` says why.

    ``kind`` is ``ok``, ``ac-id``, ``missing``, ``escapes`` or ``cycle``.
    """

    kind: str
    path: Path | None = None
    problem: str = ""


def find_home(airframe: str | None, configured: str | None) -> Path | None:
    """The Paparazzi root: configured, then ``PAPARAZZI_HOME``, then the nearest ancestor with
    ``conf/airframes``."""
    for candidate in (configured, os.environ.get("PAPARAZZI_HOME")):
        if candidate:
            return Path(candidate).resolve()
    if not airframe or airframe == "-":
        return None
    folder = Path(airframe).resolve().parent
    for parent in (folder, *folder.parents):
        if (parent / "conf" / "airframes").is_dir():
            return parent
    return None


def resolve(href: str, home: Path, chain: tuple[Path, ...] = ()) -> Resolution:
    """Resolve one ``href`` under ``home``; ``chain`` holds the files that led here."""
    shown = _shown(home)
    if AC_ID in href:
        return Resolution(
            "ac-id", problem=f"{href!r} depends on $AC_ID, which only the build knows"
        )
    root = home.resolve()
    target = (root / href).resolve()
    if root not in (target, *target.parents):
        return Resolution("escapes", problem=f"{href!r} leads outside the Paparazzi root {shown}")
    if target in chain:
        return Resolution("cycle", target, f"{href!r} comes back to {target.name}: a cycle")
    if len(chain) >= MAX_DEPTH:
        return Resolution("cycle", target, f"{href!r} is nested more than {MAX_DEPTH} deep")
    if not target.is_file():
        return Resolution("missing", target, f"{href!r} is not in the Paparazzi root {shown}")
    return Resolution("ok", target)


def _shown(home: Path) -> str:
    """The root as the user would name it: relative to the working folder when inside it."""
    try:
        return os.path.relpath(home) + os.sep
    except ValueError:  # another drive
        return str(home)


def read_include(path: Path) -> bytes | None:
    """The bytes of an included file, or None if it cannot be read or is unreasonably large."""
    try:
        if path.stat().st_size > MAX_INCLUDE_BYTES:
            return None
        return path.read_bytes()
    except OSError:
        return None
