"""The fast builder: for a file that expat (C) proves well-formed, the element tree cut by one
pattern, where xml-light reads the file the same way."""

from __future__ import annotations

import re
from collections.abc import Sequence
from xml.parsers import expat

from airlint.source.attributes import parse_tag_attributes
from airlint.source.compact import offsets
from airlint.source.elements import ElementTable
from airlint.source.tokens import BARE_AMPERSAND_RE, BLANKS, FAST_ATTR, NAME, NAME_RE

# What a ``<`` starts in a well-formed file, told apart by the last group matched: 2 a start
# tag as xml-light reads it when no quoted value holds a backslash (1 its name, 2 its ``/``),
# 3 an end tag, 4 a comment, processing instruction or CDATA section, 5 a DOCTYPE; no group,
# any other start tag (a backslash in a value, or a name xml-light does not read), read as
# xml-light does. The empty last branch makes every ``<`` a match, so none is passed over.
_CONSTRUCT_RE = re.compile(
    rb"<(?:(" + NAME + rb")(?:" + FAST_ATTR + rb")*" + BLANKS + rb"*(/?)>"
    rb"|(/)" + NAME + BLANKS + rb"*>"
    rb"|(!--.*?-->|\?.*?\?>|!\[CDATA\[.*?\]\]>)"
    rb"|(!DOCTYPE)"
    rb"|)",
    re.DOTALL,
)
_START_TAG, _END_TAG, _DOCTYPE = 2, 3, 5  # 4 (a comment, PI or CDATA) is only a span
# A DOCTYPE in the one form xml-light reads as expat does: a root name, SYSTEM with one
# literal or PUBLIC with two, no internal subset, no backslash in the literals. xml-light
# rejects ``<!DOCTYPE airframe>``, ``SYSTEM "a.dtd" [...]`` and a root name with a ``.``,
# which expat accepts; any other DOCTYPE is left to the lossless builder.
_PLAIN_LITERAL = rb"""(?:"[^"\\]*"|'[^'\\]*')"""
_DOCTYPE_RE = re.compile(
    rb"<!DOCTYPE" + BLANKS + rb"*" + NAME + BLANKS + rb"*(?:SYSTEM" + BLANKS + rb"*"
    + _PLAIN_LITERAL + rb"|PUBLIC" + BLANKS + rb"*" + _PLAIN_LITERAL + BLANKS + rb"*"
    + _PLAIN_LITERAL + rb")" + BLANKS + rb"*>"
)  # fmt: skip


class _InternalSubset(Exception):
    """The DOCTYPE declares an internal subset."""


def _refuse_internal_subset(
    _name: str, _system: str | None, _public: str | None, internal: bool
) -> None:
    if internal:
        raise _InternalSubset


def well_formed(data: bytes) -> bool:
    """Whether expat reads ``data`` as well-formed XML with no internal DTD subset. The fast
    path never takes a subset (xml-light reads none alike), so expat stops at its start and
    expands none of its entities; no external DTD is read."""
    parser = expat.ParserCreate()
    parser.SetParamEntityParsing(expat.XML_PARAM_ENTITY_PARSING_NEVER)
    parser.StartDoctypeDeclHandler = _refuse_internal_subset
    try:
        parser.Parse(data, True)
    except (_InternalSubset, expat.ExpatError, LookupError, ValueError):
        return False
    return True


def fast_build(data: bytes, encoding: str) -> tuple[ElementTable, tuple[int, int] | None] | None:
    """The element tree, and the span of the DOCTYPE before the first start tag; None where
    the lossless builder must run instead.

    The fast path is taken only where it provably gives the lossless builder's tree and no
    problem. The file is well-formed XML: no tag is mismatched, unclosed or outside the root,
    and no ``<`` is in a value or in text, so each ``<`` outside comments, processing
    instructions and CDATA sections starts a construct, and the pattern cuts the constructs
    as XML does. Where xml-light reads a construct to another end (a backslash in a value, a
    DOCTYPE), that end is taken only if no ``<`` lies before it; and the text between
    constructs holds no ``>`` and no ``&`` that xml-light rejects.
    """
    if not well_formed(data):
        return None
    table = ElementTable(data)
    open_element, close, name_of = table.open, table.close, NAME_RE.match
    spans = offsets(len(data))  # start, end, start, end... of every construct, in order
    add = spans.append
    stack = [-1]  # the open elements' indices, over the roots' parent
    push, pop = stack.append, stack.pop
    doctype_span: tuple[int, int] | None = None
    for match in _CONSTRUCT_RE.finditer(data):
        kind = match.lastindex
        begin, end = match.span()
        if kind == _START_TAG:
            index = open_element(match[1].decode("ascii"), begin, end, stack[-1], bool(match[2]))
            if not match[2]:
                push(index)
        elif kind == _END_TAG:
            close(pop(), begin, end)
        elif kind == _DOCTYPE:
            doctype = _DOCTYPE_RE.match(data, begin)
            if doctype is None or data.find(b"<", begin + 1, doctype.end()) >= 0:
                return None
            end = doctype.end()
            doctype_span = (begin, end)
        elif kind is None:  # a start tag only xml-light's reading of values ends
            head = name_of(data, begin + 1)
            if head is None:
                return None
            _, closing = parse_tag_attributes(data, head.end(), encoding)
            if closing is None or data.find(b"<", begin + 1, closing[0]) >= 0:
                return None
            end, self_closing = closing
            name = data[begin + 1 : head.end()].decode("ascii")
            index = open_element(name, begin, end, stack[-1], self_closing)
            if not self_closing:
                push(index)
        add(begin)
        add(end)
    suspect = data.count(b">") * 2 != len(spans) or BARE_AMPERSAND_RE.search(data) is not None
    if not table.roots or (suspect and _text_has_problem(data, spans)):
        return None
    table.finish()
    return table, doctype_span


def _text_has_problem(data: bytes, spans: Sequence[int]) -> bool:
    """Whether the text outside the constructs ``spans`` (flat start, end pairs) holds a ``>``
    or an ``&`` that xml-light rejects."""
    find, ampersand = data.find, BARE_AMPERSAND_RE.search
    starts = [*spans[0::2], len(data)]
    ends = [0, *spans[1::2]]
    for begin, end in zip(ends, starts):
        if find(b">", begin, end) >= 0 or ampersand(data, begin, end) is not None:
            return True
    return False
