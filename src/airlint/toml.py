"""TOML, read by the standard library's ``tomllib`` (``tomli`` before Python 3.11), imported on
first use: a run that reads no configuration and no geometry file never loads it (with
``datetime`` and ``typing``, some 3 ms of a one-file check)."""

from __future__ import annotations

import sys
from typing import Any


def tomllib() -> Any:
    """The TOML module: ``loads`` and ``TOMLDecodeError``, as in :mod:`tomllib`."""
    if sys.version_info >= (3, 11):
        import tomllib  # noqa: PLC0415

        return tomllib
    import tomli  # type: ignore[import-not-found, unused-ignore]  # noqa: PLC0415  # pragma: no cover

    return tomli  # pragma: no cover
