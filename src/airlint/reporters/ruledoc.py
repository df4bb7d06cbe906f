"""Rule documentation, written in reStructuredText, as plain text and as Markdown.

Rule docstrings use a small part of reStructuredText: ``double backquotes`` around code, and
literal blocks introduced by ``::`` (``Failing example::`` followed by an indented block).
Terminals and SARIF's plain-text fields get :func:`plain`; ``docs/rules.md`` and SARIF's
Markdown help get :func:`markdown`.
"""

from __future__ import annotations

import re

from airlint.rules.base import Rule

_LITERAL_RE = re.compile(r"::\n\n((?:(?: {4}.*)?\n)+)", re.MULTILINE)
"""A paragraph ending in ``::`` and the indented literal block after it."""
_CODE_RE = re.compile(r"``(.+?)``", re.DOTALL)


def _split(documentation: str) -> list[tuple[str, bool]]:
    """The documentation as (text, is_literal_block) runs, the ``::`` marker resolved: ``x::``
    becomes ``x:``, a lone ``::`` paragraph disappears."""
    text = documentation.rstrip("\n") + "\n"
    runs: list[tuple[str, bool]] = []
    position = 0
    for match in _LITERAL_RE.finditer(text):
        before = text[position : match.start()]
        bare = before == "" or before.endswith("\n\n")  # a paragraph of its own: prints nothing
        runs.append((before.rstrip("\n") if bare else before + ":", False))
        block = "\n".join(line[4:] for line in match.group(1).rstrip("\n").split("\n"))
        runs.append((block, True))
        position = match.end()
    runs.append((text[position:].rstrip("\n"), False))
    return runs


def plain(documentation: str) -> str:
    """The documentation with its markup removed; literal blocks stay, indented by 4."""
    parts = []
    for text, literal in _split(documentation):
        if literal:
            indented = "\n".join(f"    {line}" if line else "" for line in text.split("\n"))
            parts.append(f"\n\n{indented}\n\n")
        else:
            parts.append(_CODE_RE.sub(r"\1", text))
    return "".join(parts).strip("\n")


def markdown(documentation: str) -> str:
    """The documentation in Markdown: inline code in backquotes, literal blocks fenced as XML."""
    parts = []
    for text, literal in _split(documentation):
        if literal:
            parts.append(f"\n\n```xml\n{text}\n```\n\n")
        else:
            parts.append(_CODE_RE.sub(lambda m: f"`{m.group(1)}`", text))
    return "".join(parts).strip("\n")


def paragraphs(documentation: str) -> list[str]:
    """The plain-text paragraphs, each on one line (literal blocks included, as they read)."""
    return [" ".join(part.split()) for part in plain(documentation).split("\n\n") if part.strip()]


def fix_summary(rule: type[Rule]) -> str:
    """Whether the rule's findings come with a fix, and how safe it is: ``sometimes (safe)``."""
    availability = rule.fix_availability.value
    if rule.fix_applicability is None or availability == "never":
        return availability
    return f"{availability} ({rule.fix_applicability})"
