"""A document's element tree as flat arrays."""

from __future__ import annotations

from array import array
from sys import intern

from airlint.source.compact import offsets


def expected_elements(data: bytes) -> int:
    """The elements ``data`` may hold, so that the columns are made their size once: its
    start tags (a ``<`` before no ``/``, ``!`` or ``?``), at most one per 32 bytes, so that
    text full of ``<`` reserves no more than the file's size (beyond it the columns double)."""
    starts = data.count(b"<") - data.count(b"</") - data.count(b"<!") - data.count(b"<?")
    return max(0, min(starts, len(data) // 32))


class ElementTable:
    """A document's element tree as flat arrays, one item per element in document order.

    That order is a preorder: an element's descendants are the elements after it, up to
    ``after`` of it, so a walk of a subtree is a range and a child's next sibling is its own
    ``after``. An element costs about 30 bytes (against some 170 as an object with its
    offsets); :class:`~airlint.source.scanner.Element` is a view of one item, made when read.
    """

    __slots__ = (
        "_ids",
        "after",
        "close_ends",
        "close_starts",
        "count",
        "ends",
        "name_ids",
        "names",
        "parents",
        "roots",
        "self_closing",
        "starts",
    )  # fmt: skip

    def __init__(self, data: bytes) -> None:
        size = len(data)
        self.starts = offsets(size)
        self.ends = offsets(size)
        self.close_starts = offsets(size)  # both 0 when the element has no end tag
        self.close_ends = offsets(size)
        self.after = offsets(size)  # the index just past the element's last descendant
        self.parents = array("i" if self.starts.typecode == "I" else "q")  # -1 for a root
        self.name_ids = offsets(size)
        self.self_closing = bytearray()
        self.names: list[str] = []  # each distinct name once, interned
        self.roots: list[int] = []
        self._ids: dict[str, int] = {}
        self.count = 0  # elements appended; the columns have zeroed room for more until finish
        self._make_room(expected_elements(data))

    def open(self, name: str, start: int, end: int, parent: int, self_closing: bool) -> int:
        """Append an element (a child of ``parent``, or a root when it is -1); its index.
        A self-closing element is sealed at once, any other by :meth:`seal`."""
        index = self.count
        if index == len(self.starts):
            self._grow()
        name_id = self._ids.get(name)
        if name_id is None:
            name_id = self._ids[name] = len(self.names)
            self.names.append(intern(name))
        self.starts[index] = start
        self.ends[index] = end
        self.after[index] = index + 1 if self_closing else 0
        self.parents[index] = parent
        self.name_ids[index] = name_id
        self.self_closing[index] = self_closing
        self.count = index + 1
        if parent < 0:
            self.roots.append(index)
        return index

    def _grow(self) -> None:
        """Double the room of every column: a few big reallocations, not one per sixteenth
        of growth, which left the allocator's heap fragmented (a fifth of the file's size on
        the second lint of ``fix``)."""
        self._make_room(max(64, len(self.starts)))

    def _make_room(self, more: int) -> None:
        for column in self._columns():
            if isinstance(column, array):
                column.frombytes(bytes(more * column.itemsize))
            else:
                column.extend(bytes(more))

    def _columns(self) -> tuple[array[int] | bytearray, ...]:
        return (
            self.starts, self.ends, self.close_starts, self.close_ends,
            self.after, self.parents, self.name_ids, self.self_closing,
        )  # fmt: skip

    def finish(self) -> None:
        """Cut every column to the elements appended (the builders call it once, at the end)."""
        for column in self._columns():
            del column[self.count :]

    def close(self, index: int, start: int, end: int) -> None:
        """Record the end tag ``[start, end)`` of element ``index`` and seal it."""
        self.close_starts[index] = start
        self.close_ends[index] = end
        self.seal(index)

    def seal(self, index: int) -> None:
        """Element ``index`` has all its descendants: those appended since it."""
        self.after[index] = self.count

    def name_id(self, name: str) -> int:
        """The id of ``name`` in :attr:`name_ids`, or -1 when no element has it."""
        return self._ids.get(name, -1)


EMPTY_TABLE = ElementTable(b"")
