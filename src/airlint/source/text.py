"""A file's bytes as text: the encoding it is in, its lines and its columns."""

from __future__ import annotations

import re
from array import array
from bisect import bisect_right
from collections.abc import Sequence

from airlint.source.compact import offsets

_XML_DECL_ENCODING_RE = re.compile(rb"""^<\?xml[^>]*?encoding\s*=\s*["']([A-Za-z0-9._-]+)["']""")

BOM = b"\xef\xbb\xbf"
_MARK_BYTES = 4096
_CHARACTER_START_RE = re.compile(rb"[^\x80-\xbf]")  # any byte but a UTF-8 continuation byte


class Source:
    """A file's bytes with its encoding, lines and columns: what a report needs to quote it."""

    def __init__(self, data: bytes) -> None:
        self.data = data
        self.bom = data.startswith(BOM)
        self.encoding = _detect_encoding(data)
        self._line_starts: array[int] | None = None
        self._one_byte = self.encoding == "latin-1" or data.isascii()  # a byte is a character
        self._marks: dict[int, tuple[list[int], list[int]]] = {}  # long lines: (offsets, columns)

    def source(self) -> Source:
        """Just the text part, without a scanned tree: cheap to send to another process."""
        source = Source.__new__(Source)
        source.__dict__.update(
            (key, value) for key, value in self.__dict__.items() if key in _SOURCE_FIELDS
        )
        return source

    @property
    def blank(self) -> bool:
        """Whether the file holds only ASCII blanks, or nothing (``not data.strip()``, without a
        copy of the bytes)."""
        return not self.data or self.data.isspace()

    def text(self, start: int, end: int) -> str:
        """Decode the bytes ``[start, end)`` in the file's encoding."""
        return self.data[start:end].decode(self.encoding, "replace")

    def line_starts(self) -> Sequence[int]:
        """The offset where each line starts (compact: 4 bytes a line, 8 from 4 GB on)."""
        if self._line_starts is None:
            starts = offsets(len(self.data))
            starts.append(0)
            find = self.data.find
            position = find(b"\n")
            while position >= 0:
                starts.append(position + 1)
                position = find(b"\n", position + 1)
            self._line_starts = starts
        return self._line_starts

    def position(self, offset: int) -> tuple[int, int]:
        """1-based (line, column) of a byte offset; columns count decoded characters."""
        starts = self.line_starts()
        line = bisect_right(starts, offset) - 1
        begin = starts[line]
        if line == 0 and self.bom:
            begin = min(len(BOM), offset)
        return line + 1, self._characters(begin, offset) + 1

    def _characters(self, begin: int, offset: int) -> int:
        """How many characters the bytes ``[begin, offset)`` of one line decode to.

        Constant time when a byte is a character; otherwise a long line keeps a mark every
        :data:`_MARK_BYTES` bytes (at a character start, where decoding can be split exactly),
        so each call decodes at most that much: no quadratic time on megabyte lines.
        """
        data, offset = self.data, min(offset, len(self.data))
        if offset <= begin:
            return 0
        if self._one_byte:
            return offset - begin
        if offset - begin <= _MARK_BYTES:
            return len(data[begin:offset].decode(self.encoding, "replace"))
        offsets, columns = self._marks.setdefault(begin, ([begin], [0]))
        while offsets[-1] + _MARK_BYTES < offset:
            mark = _CHARACTER_START_RE.search(data, offsets[-1] + _MARK_BYTES, offset)
            if mark is None:
                break
            at = mark.start()
            columns.append(
                columns[-1] + len(data[offsets[-1] : at].decode(self.encoding, "replace"))
            )
            offsets.append(at)
        index = bisect_right(offsets, offset) - 1
        return columns[index] + len(data[offsets[index] : offset].decode(self.encoding, "replace"))

    def line_text(self, line: int) -> str:
        """The text of 1-based ``line`` without its line ending."""
        starts = self.line_starts()
        begin = starts[line - 1]
        end = starts[line] if line < len(starts) else len(self.data)
        return self.text(begin, end).rstrip("\r\n")


_SOURCE_FIELDS = ("data", "bom", "encoding", "_line_starts", "_one_byte", "_marks")


def _detect_encoding(data: bytes) -> str:
    if data.startswith(BOM):
        return "utf-8"
    declared = _XML_DECL_ENCODING_RE.match(data)
    if declared:
        name = declared.group(1).decode("ascii").lower()
        if name in ("iso-8859-1", "latin-1", "latin1", "iso8859-1"):
            return "latin-1"
    if data.isascii() or _is_utf8(data):
        return "utf-8"
    return "latin-1"  # undeclared Latin-1, as several real airframes have


_UTF8_PIECE = 1 << 20
"""How many bytes :func:`_is_utf8` decodes at a time (at least 4, the longest character)."""


def _is_utf8(data: bytes) -> bool:
    """Whether ``data`` is valid UTF-8, decoded a piece of about a megabyte at a time (the text
    of the whole file would be up to four times its size). Pieces end before a byte that
    starts a character, where a valid text splits into valid pieces."""
    start = 0
    while start < len(data):
        end = min(start + _UTF8_PIECE, len(data))
        back = 0
        while end < len(data) and back < 3 and 0x80 <= data[end] < 0xC0:
            end, back = end - 1, back + 1
        try:
            data[start:end].decode("utf-8")
        except UnicodeDecodeError:
            return False
        start = end
    return True
