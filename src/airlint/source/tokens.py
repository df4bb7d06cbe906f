"""xml-light's lexical rules, and the lossless token list they cut a file into.

Every byte of the input belongs to exactly one token, in order, so
``b"".join(data[t.start:t.end] for t in tokens) == data`` for any input whatsoever.
"""

from __future__ import annotations

import functools
import re
from collections.abc import Iterator, Sequence
from typing import NamedTuple, overload

from airlint.source.compact import offsets

# xml-light's lexical rules, not XML's: a name is a run of ``identchar`` (letters, digits,
# ``_``, ``:`` and ``-``, in any order, no ``.``); its blanks (``ignore_spaces``) are space,
# tab, CR and LF, and only space and tab around ``=`` and after ``<`` or ``</``.
NAME = rb"[A-Za-z0-9_:-]+"
BLANKS = rb"[ \t\r\n]"
# Attributes are separated by blanks, or follow a closing quote directly, as xml-light allows
# (``value="0.08"unit="rad"``; strict XML rejects that, which AL001 reports).
ATTR_GAP = rb"""(?:""" + BLANKS + rb"""+|(?<=["']))"""
# A start tag whose quoted values hold no backslash: the common case, matched in one go.
# Each repetition is deterministic, so a failing match costs linear time.
FAST_ATTR = ATTR_GAP + NAME + rb"""[ \t]*=[ \t]*(?:"[^"\\]*"|'[^'\\]*')"""
# A quoted literal as xml-light's ``dq_string``/``q_string`` read it: a backslash escapes the
# quote and itself (and is kept before any other byte).
_LITERAL = rb"""(?:"(?:[^"\\]|\\["\\]|\\(?!["\\]))*"|'(?:[^'\\]|\\['\\]|\\(?!['\\]))*')"""
_CDATA_OPEN = rb"<!\[[cC][dD][aA][tT][aA]\["  # xml-light reads the keyword in any case
_DOCTYPE = rb"<!DOCTYPE(?:[^>\[\"']|" + _LITERAL + rb"|\[(?:[^\]\"']|" + _LITERAL + rb")*\])*>"


@functools.cache
def token_pattern() -> re.Pattern[bytes]:
    """The lossless tokenizer's pattern, compiled on first use (about 1 ms): the fast path
    needs it only for what asks for tokens."""
    return re.compile(
        rb"(?P<text>[^<]+)"
        rb"|(?P<start><[ \t]*" + NAME + rb"(?:" + FAST_ATTR + rb")*" + BLANKS + rb"*/?>)"
        rb"|(?P<end><[ \t]*/[ \t]*" + NAME + BLANKS + rb"*>)"
        rb"|(?P<comment><!--.*?-->)"
        rb"|(?P<cdata>" + _CDATA_OPEN + rb".*?\]\]>)"
        rb"|(?P<pi><\?.*?\?>)"
        rb"|(?P<doctype>" + _DOCTYPE + rb")"
        rb"|(?P<slowtag><[ \t]*" + NAME + rb")"
        rb"|(?P<unterminated><!--.*|" + _CDATA_OPEN + rb".*|<\?.*|<!DOCTYPE.*)"
        rb"|(?P<stray><)",
        re.DOTALL,
    )


NAME_RE = re.compile(NAME)
START_NAME_RE = re.compile(rb"<[ \t]*(" + NAME + rb")")
BARE_AMPERSAND_RE = re.compile(rb"&(?![A-Za-z0-9]+;|#[0-9]+;)")  # xml-light's entities
END_NAME_RE = re.compile(rb"<[ \t]*/[ \t]*(" + NAME + rb")")


class Token(NamedTuple):
    """A run of input bytes ``[start, end)`` of one kind.

    Kinds: ``text``, ``start`` (a start or empty-element tag), ``end``, ``comment``, ``cdata``,
    ``pi``, ``doctype`` and ``error`` (bytes that form no construct).
    """

    kind: str
    start: int
    end: int


KINDS = ("text", "start", "end", "comment", "cdata", "pi", "doctype", "error")
_KIND_CODES = {kind: code for code, kind in enumerate(KINDS)}


class Tokens(Sequence[Token]):
    """A document's tokens, kept compact (a kind byte and an end offset each; a token starts
    where the one before it ends): a :class:`Token` is made only when one is read, so the
    list costs 5 bytes a token (9 from 4 GB on) instead of a tuple and its integers.
    ``size`` is the length of the document."""

    __slots__ = ("_ends", "_kinds")

    def __init__(self, size: int = 0) -> None:
        self._kinds = bytearray()
        self._ends = offsets(size)

    def add(self, kind: str, end: int) -> None:
        """Append the token of ``kind`` that runs from the last one's end to ``end``."""
        self._kinds.append(_KIND_CODES[kind])
        self._ends.append(end)

    def __len__(self) -> int:
        return len(self._ends)

    @overload
    def __getitem__(self, index: int) -> Token: ...

    @overload
    def __getitem__(self, index: slice) -> list[Token]: ...

    def __getitem__(self, index: int | slice) -> Token | list[Token]:
        if isinstance(index, slice):
            return [self[at] for at in range(*index.indices(len(self)))]
        end = self._ends[index]  # IndexError as a list's
        at = index + len(self) if index < 0 else index
        return Token(KINDS[self._kinds[at]], self._ends[at - 1] if at else 0, end)

    def __iter__(self) -> Iterator[Token]:
        start = 0
        for code, end in zip(self._kinds, self._ends):
            yield Token(KINDS[code], start, end)
            start = end

    def __eq__(self, other: object) -> bool:
        if isinstance(other, Tokens):
            return self._kinds == other._kinds and self._ends == other._ends
        if isinstance(other, list):
            return list(self) == other
        return NotImplemented

    __hash__ = None  # type: ignore[assignment]  # mutable, as a list

    def __repr__(self) -> str:
        return f"Tokens({list(self)!r})"


def tokens_between(data: bytes, start: int, end: int) -> Iterator[Token]:
    """The lossless tokens of ``data[start:end]``, a range that holds no tag and begins and
    ends on token boundaries (the content between two tags): the text, comment, CDATA and PI
    tokens the whole file's token list holds there, without tokenizing the rest of the file."""
    position, token_at = start, token_pattern().match
    while position < end:
        match = token_at(data, position, end)
        assert match is not None  # the alternatives cover every byte
        yield Token(match.lastgroup or "stray", position, match.end())
        position = match.end()
