"""Analyses the command-law rules share, computed once per file (:meth:`Context.shared`)."""

from __future__ import annotations

from airlint.analysis.crosswiring import Crosswiring, analyse
from airlint.model.wiring import Wiring
from airlint.rules.base import Context


def wiring_of(context: Context) -> Wiring:
    """The wiring of the file's command laws, with the declared geometry's names if any, and
    the entries of its table that the geometry rules report as a typo or a broken table
    doubted (:attr:`~airlint.analysis.judgements.TableJudgement.doubted`): the typo is their
    finding, not also a motor it misplaces (AL303, AL304, AL501, AL503)."""
    wiring = Wiring(context.airframe, context.geometry)
    if wiring.table is not None and wiring.preset is None:
        from airlint.analysis.judgements import judge_tables  # noqa: PLC0415 (a table only)

        for judgement in context.shared(judge_tables):
            if judgement.columns.table is wiring.table:
                wiring.doubted = judgement.doubted
    return wiring


def line_of(context: Context, offset: int) -> int:
    """The 1-based line of ``offset``, for messages."""
    return context.document.position(offset)[0]


def crosswiring_of(context: Context) -> Crosswiring:
    """The causes of motor servo names that disagree with the table (AL304, AL501)."""
    return analyse(context.shared(wiring_of))
