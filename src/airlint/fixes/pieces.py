"""Byte-span edits and what they do to offsets: splicing them in, comparing the kept runs, the
piece table that composes a fix's rounds into net edits of the original, and the mapper that
takes an offset of the old bytes to the new ones."""

from __future__ import annotations

from bisect import bisect_left, bisect_right
from collections.abc import Sequence
from typing import Union

from airlint.findings import Edit


def splice(data: bytes, edits: Sequence[Edit]) -> bytes:
    """Apply non-overlapping edits (sorted by start, ties in the given order) to ``data``.

    The kept runs are views of ``data``: the result is the only copy made.
    """
    view, cursor = memoryview(data), 0
    parts: list[bytes | memoryview] = []
    for edit in edits:
        parts += [view[cursor : edit.start], edit.content]
        cursor = edit.end
    parts.append(view[cursor:])
    return b"".join(parts)


COMPARED_BYTES = 1 << 20
"""How many bytes :func:`same` compares at a time: long runs are not copied whole."""


def same(data: bytes, start: int, other: bytes, other_start: int, length: int) -> bool:
    """Whether ``data[start : start + length]`` equals ``other[other_start : other_start +
    length]``, a range that ``other`` holds; compared a piece at a time, without copying it."""
    if length == 0:
        return True
    if start + length > len(data):
        return False
    for offset in range(0, length, COMPARED_BYTES):
        size = min(COMPARED_BYTES, length - offset)
        at, other_at = start + offset, other_start + offset
        if data[at : at + size] != other[other_at : other_at + size]:
            return False
    return True


def _kept(data: bytes, start: int, stop: int | None) -> tuple[int, int]:
    """Where the run ``data[start:stop]`` begins, and its length."""
    begin, end, _ = slice(start, stop).indices(len(data))
    return begin, max(0, end - begin)


def splices_to(data: bytes, edits: Sequence[Edit], expected: bytes) -> bool:
    """Whether ``splice(data, edits) == expected``, without making the spliced copy."""
    position, cursor = 0, 0
    for edit in edits:
        start, length = _kept(data, cursor, edit.start)
        if not same(expected, position, data, start, length):
            return False
        position += length
        if not same(expected, position, edit.content, 0, len(edit.content)):
            return False
        position += len(edit.content)
        cursor = edit.end
    start, length = _kept(data, cursor, None)
    return position + length == len(expected) and same(expected, position, data, start, length)


def only_inside(old: bytes, new: bytes, edits: Sequence[Edit]) -> bool:
    """Whether ``new`` keeps every byte of ``old`` outside the edits, in order and in place.

    Independent of :func:`splice`: walks both byte strings and compares the kept runs.
    """
    position, cursor = 0, 0
    for edit in edits:
        start, length = _kept(old, cursor, edit.start)
        if not same(new, position, old, start, length):
            return False
        position += length + len(edit.content)
        cursor = edit.end
    start, length = _kept(old, cursor, None)
    return len(new) == position + length and same(new, position, old, start, length)


_Piece = Union[tuple[int, int], bytes]


class Pieces:
    """The current bytes as runs of the original (``(start, end)``) and new bytes."""

    def __init__(self, length: int, pieces: list[_Piece] | None = None) -> None:
        self.length = length
        self.pieces: list[_Piece] = [(0, length)] if pieces is None else pieces
        self._layout: tuple[list[int], list[int], list[int], list[int]] | None = None

    @staticmethod
    def _size(piece: _Piece) -> int:
        return piece[1] - piece[0] if isinstance(piece, tuple) else len(piece)

    def apply(self, edits: Sequence[Edit]) -> Pieces:
        """The pieces after ``edits`` (sorted, in current offsets): one pass over both."""
        out: list[_Piece] = []
        pieces, size_of = self.pieces, self._size
        index = base = cursor = 0  # pieces[index] starts at current offset base

        def take(upto: int) -> None:
            nonlocal index, base, cursor
            while cursor < upto and index < len(pieces):
                piece = pieces[index]
                size = size_of(piece)
                if base + size <= cursor:
                    index, base = index + 1, base + size
                    continue
                low, high = cursor - base, min(upto, base + size) - base
                out.append(
                    (piece[0] + low, piece[0] + high)
                    if isinstance(piece, tuple)
                    else piece[low:high]
                )
                cursor = base + high

        for edit in edits:
            take(edit.start)
            if edit.content:
                out.append(edit.content)
            cursor = max(cursor, edit.end)
        take(sum(size_of(piece) for piece in pieces))
        return Pieces(self.length, out)

    def changes(self, original: bytes) -> tuple[Edit, ...]:
        """The net edits in original offsets, trimmed to the bytes that really differ."""
        raw: list[Edit] = []
        cursor, pending = 0, b""
        for piece in self.pieces:
            if isinstance(piece, bytes):
                pending += piece
                continue
            if piece[0] != cursor or pending:
                raw.append(Edit(cursor, piece[0], pending))
            cursor, pending = piece[1], b""
        if cursor != self.length or pending:
            raw.append(Edit(cursor, self.length, pending))
        return tuple(edit for edit in (_trim(original, e) for e in raw) if edit is not None)

    def _laid_out(self) -> tuple[list[int], list[int], list[int], list[int]]:
        """Each piece's current start and end, the original end of the last original run before
        it (0 when none) and the original start of the first one after it (the original length
        when none): what :meth:`original_offset` looks up."""
        if self._layout is None:
            starts, ends, before, after = [], [], [], []
            position, last = 0, 0
            for piece in self.pieces:
                starts.append(position)
                position += self._size(piece)
                ends.append(position)
                before.append(last)
                if isinstance(piece, tuple):
                    last = piece[1]
            following = self.length
            for piece in reversed(self.pieces):
                after.append(following)
                if isinstance(piece, tuple):
                    following = piece[0]
            after.reverse()
            self._layout = (starts, ends, before, after)
        return self._layout

    def original_offset(self, offset: int, at_end: bool) -> int:
        """The original offset that a current ``offset`` comes from.

        Inside new bytes it is the start (for an end offset: the end) of the original span
        they replaced.
        """
        starts, ends, before, after = self._laid_out()
        # the first piece holding offset: [start, end), or [start, end] for an end offset
        index = bisect_left(ends, offset) if at_end else bisect_right(ends, offset)
        if index == len(ends) or starts[index] > offset:
            return self._last_original_end()
        piece = self.pieces[index]
        if isinstance(piece, tuple):
            return piece[0] + offset - starts[index]
        return after[index] if at_end else before[index]

    def _last_original_end(self) -> int:
        return next((p[1] for p in reversed(self.pieces) if isinstance(p, tuple)), 0)


def _trim(original: bytes, edit: Edit) -> Edit | None:
    old, new = original[edit.start : edit.end], edit.content
    head = 0
    while head < min(len(old), len(new)) and old[head] == new[head]:
        head += 1
    tail = 0
    while tail < min(len(old), len(new)) - head and old[-1 - tail] == new[-1 - tail]:
        tail += 1
    if head == len(old) == len(new):
        return None
    return Edit(edit.start + head, edit.end - tail, new[head : len(new) - tail])


class Mapper:
    """Where offsets of the old bytes land in the new bytes that ``edits`` (sorted, pairwise
    well-formed) make: each lookup is a binary search, not a walk over the edits."""

    def __init__(self, edits: Sequence[Edit]) -> None:
        self.edits = edits
        self.starts = [edit.start for edit in edits]
        self.deltas = [0]  # the length change of the edits before each one
        for edit in edits:
            self.deltas.append(self.deltas[-1] + len(edit.content) - (edit.end - edit.start))

    def __call__(self, offset: int, at_end: bool) -> int:
        """Where a start (or end) ``offset`` lands. An offset inside a replaced span goes to
        the start (or end) of its replacement."""
        count = (bisect_left if at_end else bisect_right)(self.starts, offset)
        if count == 0:
            return offset
        edit = self.edits[count - 1]  # only the last edit at or before offset can hold it
        if offset < edit.end or (at_end and offset == edit.end):
            return edit.start + self.deltas[count - 1] + (len(edit.content) if at_end else 0)
        return offset + self.deltas[count]
