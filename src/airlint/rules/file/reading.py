"""What the file rules find out once per file and share with the other rules.

:func:`readability` decides whether the file can be read as an airframe; :func:`include_walk`
follows its includes, so that the other families see what they bring (``context.included``)
even when AL003-AL005 are not enabled.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

from airlint.model.includes import IncludeWalk, walk_includes

if TYPE_CHECKING:
    from airlint.rules.base import Context

MAX_STRUCTURE_PROBLEMS = 5
"""At most this many structural problems are reported per file: the first ones tell the cause."""


@dataclass(frozen=True)
class Readability:
    """Whether the other families may lint the file, and the AL002 findings ``(start, end,
    message)`` that say why not."""

    lint: bool
    problems: list[tuple[int, int, str]] = field(default_factory=list)


def readability(context: Context) -> Readability:
    """Judge the file as Paparazzi's parser would: empty, structurally broken, or not an airframe."""
    document, data = context.document, context.document.data
    if not data.strip():
        return Readability(False, [(0, len(data), "the file is empty")])
    if document.problems:
        return Readability(
            False,
            [(p.start, p.end, p.message) for p in document.problems[:MAX_STRUCTURE_PROBLEMS]],
        )
    root = document.root
    assert root is not None  # a document without problems has a root
    if root.name != "airframe":
        problems = []
        if context.options.named:
            problems.append(
                (
                    root.start,
                    root.start + 1 + len(root.name),
                    f"the root element is <{root.name}>, not <airframe>",
                )
            )
        return Readability(False, problems)
    return Readability(True)


def include_walk(context: Context) -> IncludeWalk:
    """The airframe's includes, followed inside the Paparazzi root."""
    return walk_includes(context.airframe, context.path, context.options.paparazzi_home)
