"""Analyses the INDI rules share, computed once per file (:meth:`Context.shared`)."""

from __future__ import annotations

from airlint.model.indi import IndiTable, indi_table
from airlint.rules.base import Context


def indi_of(context: Context) -> IndiTable | None:
    """The file's INDI arrays, or None when it defines no G1 row."""
    return indi_table(context.airframe)
