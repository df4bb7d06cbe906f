"""The fast builder: the element tree by expat (C), for a file that is well-formed XML and that
xml-light reads the same way."""

from __future__ import annotations

import re
from collections.abc import Callable, Sequence
from xml.parsers import expat

from airlint.source.attributes import parse_tag_attributes
from airlint.source.compact import offsets
from airlint.source.elements import ElementTable
from airlint.source.tokens import BARE_AMPERSAND_RE, BLANKS, FAST_ATTR, NAME, NAME_RE

# A start tag as xml-light reads it when no quoted value holds a backslash; the tag name is
# matched at the position expat gives, so this only has to find the tag's end.
_START_TAG_RE = re.compile(rb"<" + NAME + rb"(?:" + FAST_ATTR + rb")*" + BLANKS + rb"*/?>")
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


class _NotFast(Exception):
    """The fast builder cannot prove that it reads the file as the lossless one does."""


def fast_build(data: bytes, encoding: str) -> tuple[ElementTable, tuple[int, int] | None] | None:
    """The element tree built with expat, and the span of the DOCTYPE before the first start
    tag; None where the lossless builder must run instead.

    The fast path is taken only where it provably gives the lossless builder's tree and no
    problem: the file is well-formed XML (so no tag is mismatched, unclosed or outside the
    root), every construct ends where xml-light's reading ends it (checked against the next
    construct's offset), and the text between constructs holds no ``>`` and no ``&`` that
    xml-light rejects.
    """
    parser = expat.ParserCreate()
    parser.SetParamEntityParsing(expat.XML_PARAM_ENTITY_PARSING_NEVER)
    parser.ordered_attributes = True  # a list is cheaper to build than a dict; both unread
    table = ElementTable(data)
    stack: list[int] = []  # the open elements' indices
    open_element, ends, self_closed = table.open, table.ends, table.self_closing
    start_match = _START_TAG_RE.match
    name_of = NAME_RE.match
    find = data.find
    spans = offsets(len(data))  # start, end, start, end... of every construct, in order
    doctype_span: tuple[int, int] | None = None

    def mark(start: int, end: int) -> None:
        if end <= start or (spans and start < spans[-1]):
            raise _NotFast
        spans.append(start)
        spans.append(end)

    def start(name: str, _attributes: object) -> None:
        position = parser.CurrentByteIndex
        match = start_match(data, position)
        if match is not None:  # the whole name matched: expat's name is xml-light's
            end = match.end()
            self_closing = data[end - 2] == 0x2F
        else:  # a backslash in a value (or a name xml-light does not read): as xml-light does
            head = name_of(data, position + 1)
            if head is None:
                raise _NotFast
            _, closing = parse_tag_attributes(data, head.end(), encoding)
            if closing is None:
                raise _NotFast
            end, self_closing = closing
            name = data[position + 1 : head.end()].decode("ascii")
        mark(position, end)
        stack.append(open_element(name, position, end, stack[-1] if stack else -1, self_closing))

    def end(_name: str) -> None:
        position = parser.CurrentByteIndex
        index = stack.pop()
        if self_closed[index]:
            if position != ends[index]:
                raise _NotFast
            return
        close = find(b">", position) + 1
        mark(position, close)
        table.close(index, position, close)

    def closed_by(terminator: bytes) -> None:
        position = parser.CurrentByteIndex
        at = find(terminator, position)
        if at < 0:
            raise _NotFast
        mark(position, at + len(terminator))

    def doctype(*_: object) -> None:
        nonlocal doctype_span
        begin = find(b"<!DOCTYPE", spans[-1] if spans else 0)
        match = _DOCTYPE_RE.match(data, begin) if begin >= 0 else None
        if match is None or not begin < parser.CurrentByteIndex <= match.end():
            raise _NotFast
        mark(begin, match.end())
        doctype_span = (begin, match.end())

    def refuse(*_: object) -> None:
        raise _NotFast

    handlers: dict[str, Callable[..., None]] = {
        "StartElementHandler": start,
        "EndElementHandler": end,
        "CommentHandler": lambda _text: closed_by(b"-->"),
        "ProcessingInstructionHandler": lambda _target, _data: closed_by(b"?>"),
        "XmlDeclHandler": lambda *_: closed_by(b"?>"),
        "StartCdataSectionHandler": lambda: closed_by(b"]]>"),
        "StartDoctypeDeclHandler": doctype,
        "EntityDeclHandler": refuse,
        "ElementDeclHandler": refuse,
        "AttlistDeclHandler": refuse,
        "NotationDeclHandler": refuse,
    }
    for event, handler in handlers.items():
        setattr(parser, event, handler)
    try:
        parser.Parse(data, True)
    except (_NotFast, expat.ExpatError, LookupError, ValueError):
        return None
    finally:
        for event in handlers:  # they hold the parser: leave no cycle to the garbage collector
            setattr(parser, event, None)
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
