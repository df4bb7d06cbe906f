"""The JSBSim model an airframe's NPS section names, found in its Paparazzi tree and read once
per file, for the model rules (AL502, AL503)."""

from __future__ import annotations

import functools
import os
from dataclasses import dataclass

from airlint.model.airframe import Airframe, Define
from airlint.model.includes import locate_home
from airlint.model.nps import nps_define
from airlint.paths import real
from airlint.rules.base import Context

MODEL_FOLDER = ("conf", "simulator", "jsbsim", "aircraft")
NPS_UNCHECKED = "nps-unchecked"
"""The note of a file whose NPS model could not be looked for (no whole Paparazzi tree holds
it): the run says once how many simulators it did not check."""


@dataclass(frozen=True)
class ModelLookup:
    """The NPS_JSBSIM_MODEL define of an airframe, and where its model was looked for."""

    define: Define
    name: str
    path: str | None
    """Where the model is or would be, None when no Paparazzi tree is known or the name leads
    outside the tree's model folder."""
    found: bool
    complete_tree: bool


def model_define(airframe: Airframe) -> Define | None:
    """``NPS_JSBSIM_MODEL``: ``JSBSIM_MODEL`` in an ``NPS_`` section (the last one wins)."""
    return nps_define(airframe, "JSBSIM_MODEL")


def model_name(define: Define) -> str | None:
    """The model's name without the C string quotes around it; None when it is not a plain
    name (a macro, an empty or odd value)."""
    text = (define.value or "").strip()
    for quote in ('\\"', '"', "&quot;"):
        if len(text) > 2 * len(quote) and text.startswith(quote) and text.endswith(quote):
            text = text[len(quote) : -len(quote)].strip()
            break
    if not text or any(c in text for c in '"\\<>|*?') or text.startswith("/"):
        return None
    return text


def model_path(home: str, name: str) -> str | None:
    """``<home>/conf/simulator/jsbsim/aircraft/<name>.xml``, as JSBSim's LoadModel composes
    it; None when the name climbs out of that folder."""
    folder = os.path.join(home, *MODEL_FOLDER)
    path = os.path.normpath(os.path.join(folder, name + ".xml"))
    return path if path.startswith(folder + os.sep) else None


def lookup_of(context: Context) -> ModelLookup | None:
    """Where the model the airframe names is; None when it names none it can be looked for by."""
    return find_model(context.path, context.airframe, context.options.paparazzi_home)


def find_model(path: str, airframe: Airframe, configured: str | None) -> ModelLookup | None:
    """Where the model that ``airframe`` at ``path`` names is, in its Paparazzi tree (found as
    the DTD's and the includes' are); None when it names none it can be looked for by."""
    define = model_define(airframe)
    if define is None:
        return None
    name = model_name(define)
    if name is None:
        return None
    home = locate_home(path, configured)
    if home is None:
        return ModelLookup(define, name, None, False, False)
    where = model_path(home.path, name)
    found = where is not None and _is_model_file(where, os.path.join(home.path, *MODEL_FOLDER))
    return ModelLookup(define, name, where, found, home.complete)


def _is_model_file(path: str, folder: str) -> bool:
    """A regular file whose real path stays in the real model folder (no symlink out)."""
    found = real(path)
    return os.path.isfile(found) and found.startswith(os.path.realpath(folder) + os.sep)


@functools.lru_cache(maxsize=64)
def _read(path: str, size: int, mtime: int) -> object:
    from airlint.source.jsbsim import ModelError, read_model  # noqa: PLC0415 (lxml, only with a model)

    try:
        return read_model(path)
    except ModelError as error:
        return str(error)


def model_of(context: Context) -> object:
    """The :class:`~airlint.source.jsbsim.JsbsimModel` the airframe names, its reading error
    (a string), or None when it names none or it is not there."""
    return read_found(context.shared(lookup_of))


def read_found(lookup: ModelLookup | None) -> object:
    """The model ``lookup`` found (read once per process and file state), its reading error,
    or None."""
    if lookup is None or not lookup.found or lookup.path is None:
        return None
    status = os.stat(lookup.path)
    return _read(lookup.path, status.st_size, status.st_mtime_ns)


def model_identity(path: str, data: bytes, configured: str | None) -> str:
    """What the model findings of ``path`` depend on besides its bytes (a result cache keys on
    it): the model file's identity when the bytes name one."""
    if b"JSBSIM_MODEL" not in data or path in ("", "-"):
        return ""
    home = locate_home(path, configured)
    if home is None:
        return "no-tree"
    folder = os.path.join(home.path, *MODEL_FOLDER)
    try:
        names = sorted(os.listdir(folder))
    except OSError:
        return f"{home.path}:{home.complete}:no-models"
    parts = [f"{home.path}:{home.complete}"]
    for name in names:
        try:
            status = os.stat(os.path.join(folder, name))
        except OSError:
            continue
        parts.append(f"{name}:{status.st_ino}:{status.st_size}:{status.st_mtime_ns}")
    return "\n".join(parts)
