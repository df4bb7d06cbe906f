"""Helpers that build byte-span edits on a document's original bytes."""

from __future__ import annotations

from typing import Protocol

from airlint.findings import Edit
from airlint.source.attributes import Attribute
from airlint.source.scanner import Document, Element


def replace_value(document: Document, attribute: Attribute, text: str) -> Edit:
    """Replace the inner text of an attribute value."""
    return Edit(attribute.value_start, attribute.value_end, text.encode(document.encoding))


def remove_element(document: Document, element: Element) -> Edit:
    """Remove an element; when it stands alone on its line(s), remove those whole lines."""
    data = document.data
    start, end = element.start, element.outer_end
    line_start = data.rfind(b"\n", 0, start) + 1
    line_end = data.find(b"\n", end)
    line_end = len(data) if line_end < 0 else line_end + 1
    if not data[line_start:start].strip() and not data[end:line_end].strip():
        return Edit(line_start, line_end, b"")
    return Edit(start, end, b"")


def line_indent(document: Document, offset: int) -> bytes:
    """The whitespace that starts the line holding ``offset``."""
    data = document.data
    line_start = data.rfind(b"\n", 0, offset) + 1
    end = line_start
    while end < len(data) and data[end] in b" \t":
        end += 1
    return data[line_start:end]


def line_ending(document: Document) -> bytes:
    """The file's line ending: CRLF if its first line ends with one, CR in a file with CR
    and no LF (classic Mac), else LF."""
    first = document.data.find(b"\n")
    if first < 0 and b"\r" in document.data:
        return b"\r"
    return b"\r\n" if first > 0 and document.data[first - 1 : first] == b"\r" else b"\n"


class Span(Protocol):
    """Anything with a byte span of the original file, such as an array entry."""

    @property
    def start(self) -> int: ...

    @property
    def end(self) -> int: ...


def replace_entry(document: Document, entry: Span, value: int) -> Edit:
    """Replace an array entry by ``value``, keeping its column width when the value fits.

    A longer number takes spaces from before the entry, but one space after the separator
    always stays (``72, 72`` becomes ``72, -72``); a shorter one is padded on the left, so
    aligned columns (``  72,  -72``) keep their width.
    """
    data = document.data
    new = str(value).encode("ascii")
    start = entry.start
    while data[start - 2 : start] == b"  " and entry.end - start < len(new):
        start -= 1
    width = entry.end - start
    return Edit(start, entry.end, new.rjust(width) if len(new) <= width else new)
