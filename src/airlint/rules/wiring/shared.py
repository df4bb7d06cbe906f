"""Analyses the command-law rules share, computed once per file (:meth:`Context.shared`)."""

from __future__ import annotations

from airlint.analysis.crosswiring import Crosswiring, analyse
from airlint.model.wiring import Wiring
from airlint.rules.base import Context


def wiring_of(context: Context) -> Wiring:
    """The wiring of the file's command laws, with the declared geometry's names if any."""
    return Wiring(context.airframe, context.geometry)


def line_of(context: Context, offset: int) -> int:
    """The 1-based line of ``offset``, for messages."""
    return context.document.position(offset)[0]


def crosswiring_of(context: Context) -> Crosswiring:
    """The causes of motor servo names that disagree with the table (AL304, AL501)."""
    return analyse(context.shared(wiring_of))
