"""Reading a start tag's attributes as xml-light does: raw ``<`` and ``&`` inside values,
single or double quotes, ``\\"`` escapes in quoted values, and no entity decoded."""

from __future__ import annotations

import re
from sys import intern
from typing import NamedTuple

from airlint.source.tokens import ATTR_GAP, BLANKS, NAME

_PLAIN_ATTR_RE = re.compile(
    ATTR_GAP + rb"""(""" + NAME + rb""")[ \t]*=[ \t]*(?:"([^"\\]*)"|'([^'\\]*)')"""
)
_ATTR_HEAD_RE = re.compile(rb"(" + ATTR_GAP + rb")(" + NAME + rb")[ \t]*=[ \t]*([\"'])")

_TAG_CLOSE_RE = re.compile(BLANKS + rb"*(/?)>")


class Attribute(NamedTuple):
    """One ``name="value"`` pair. ``start``/``end`` span it all; ``value_start``/``value_end`` the inner text."""

    name: str
    start: int
    end: int
    value_start: int
    value_end: int
    quote: bytes
    value: str


def _find_closing_quote(data: bytes, start: int, quote: int) -> int:
    """Offset of the quote that ends a value starting at ``start``, or -1.

    As in xml-light 2.4, a backslash escapes the next quote or backslash, so a quote ends the
    value when an even number of backslashes precedes it.
    """
    mark = bytes((quote,))
    position = start
    while True:
        end = data.find(mark, position)
        if end < 0:
            return -1
        run = end
        while run > start and data[run - 1] == 0x5C:
            run -= 1
        if (end - run) % 2 == 0:
            return end
        position = end + 1


def _unescape(raw: bytes, quote: bytes) -> bytes:
    if b"\\" not in raw:
        return raw
    return re.sub(rb"\\([" + re.escape(quote) + rb"\\])", rb"\1", raw)


def plain_attributes(data: bytes, position: int, end: int, encoding: str) -> list[Attribute]:
    """The attributes of a start tag that the fast builder matched whole (quoted values
    without a backslash), from ``position`` (just after the name) to its
    ``end``: there each attribute begins where the one before it ends, so one pass of the
    pattern finds what :func:`parse_tag_attributes` does, in some 3/4 of its time."""
    attributes = []
    for plain in _PLAIN_ATTR_RE.finditer(data, position, end):
        group = plain.lastindex or 0
        name_start, name_end = plain.span(1)
        value_start, value_end = plain.span(group)
        fields = (
            intern(data[name_start:name_end].decode("ascii")),
            name_start,
            plain.end(),
            value_start,
            value_end,
            b'"' if group == 2 else b"'",
            data[value_start:value_end].decode(encoding, "replace"),
        )
        attributes.append(_new_tuple(Attribute, fields))  # without namedtuple's Python __new__
    return attributes


_new_tuple = tuple.__new__


def parse_tag_attributes(
    data: bytes, position: int, encoding: str
) -> tuple[list[Attribute], tuple[int, bool] | None]:
    """Parse attributes from ``position`` (just after the tag name) to the tag's ``>``.

    Returns the attributes and ``(end, self_closing)`` where ``end`` is just past ``>``, or
    ``None`` when the tag is not terminated properly.
    """
    attributes: list[Attribute] = []
    while True:
        plain = _PLAIN_ATTR_RE.match(data, position)
        if plain is not None:  # the common case: a quoted value with no backslash
            group = 2 if plain.start(2) >= 0 else 3
            attributes.append(
                Attribute(
                    intern(plain.group(1).decode("ascii")),
                    plain.start(1),
                    plain.end(),
                    plain.start(group),
                    plain.end(group),
                    b'"' if group == 2 else b"'",
                    plain.group(group).decode(encoding, "replace"),
                )
            )
            position = plain.end()
            continue
        head = _ATTR_HEAD_RE.match(data, position)
        if head is None:
            close = _TAG_CLOSE_RE.match(data, position)
            if close is None:
                return attributes, None
            return attributes, (close.end(), close.group(1) == b"/")
        quote = head.group(3)
        value_start = head.end()
        value_end = _find_closing_quote(data, value_start, quote[0])
        if value_end < 0:
            return attributes, None
        raw = _unescape(data[value_start:value_end], quote)
        attributes.append(
            Attribute(
                name=intern(head.group(2).decode("ascii")),
                start=head.start(2),
                end=value_end + 1,
                value_start=value_start,
                value_end=value_end,
                quote=quote,
                value=raw.decode(encoding, "replace"),
            )
        )
        position = value_end + 1
