"""Lossless scanner: airframe bytes -> tokens and an element tree, keeping every byte.

The scanner accepts what Paparazzi's own parser (OCaml xml-light) accepts: raw ``<`` and ``&``
inside attribute values, single or double quotes, and ``\\"`` escapes in quoted values. It never
decodes entities. Every byte of the input belongs to exactly one token, in order, so
``b"".join(data[t.start:t.end] for t in tokens) == data`` for any input whatsoever.

Structural problems that xml-light rejects too (mismatched or unclosed tags, an end tag in
another case, a stray ``<``, an unterminated comment or tag, text outside the root element, a
``>`` or a ``&`` that starts no entity in text, no root element) are reported as
:class:`Problem` data; strict XML well-formedness is judged separately by
:mod:`airlint.source.xmlcheck`.
"""

from __future__ import annotations

import functools
import re
from array import array
from bisect import bisect_right
from collections import Counter, namedtuple
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass
from sys import intern
from typing import TYPE_CHECKING, NamedTuple, overload
from xml.parsers import expat

# xml-light's lexical rules, not XML's: a name is a run of ``identchar`` (letters, digits,
# ``_``, ``:`` and ``-``, in any order, no ``.``); its blanks (``ignore_spaces``) are space,
# tab, CR and LF, and only space and tab around ``=`` and after ``<`` or ``</``.
_NAME = rb"[A-Za-z0-9_:-]+"
_BLANKS = rb"[ \t\r\n]"
# Attributes are separated by blanks, or follow a closing quote directly, as xml-light allows
# (``value="0.08"unit="rad"``; strict XML rejects that, which AL001 reports).
_ATTR_GAP = rb"""(?:""" + _BLANKS + rb"""+|(?<=["']))"""
# A start tag whose quoted values hold no backslash: the common case, matched in one go.
# Each repetition is deterministic, so a failing match costs linear time.
_FAST_ATTR = _ATTR_GAP + _NAME + rb"""[ \t]*=[ \t]*(?:"[^"\\]*"|'[^'\\]*')"""
# A quoted literal as xml-light's ``dq_string``/``q_string`` read it: a backslash escapes the
# quote and itself (and is kept before any other byte).
_LITERAL = rb"""(?:"(?:[^"\\]|\\["\\]|\\(?!["\\]))*"|'(?:[^'\\]|\\['\\]|\\(?!['\\]))*')"""
_CDATA_OPEN = rb"<!\[[cC][dD][aA][tT][aA]\["  # xml-light reads the keyword in any case
_DOCTYPE = rb"<!DOCTYPE(?:[^>\[\"']|" + _LITERAL + rb"|\[(?:[^\]\"']|" + _LITERAL + rb")*\])*>"


@functools.cache
def _token_pattern() -> re.Pattern[bytes]:
    """The lossless tokenizer's pattern, compiled on first use (about 1 ms): the fast path
    needs it only for what asks for tokens."""
    return re.compile(
        rb"(?P<text>[^<]+)"
        rb"|(?P<start><[ \t]*" + _NAME + rb"(?:" + _FAST_ATTR + rb")*" + _BLANKS + rb"*/?>)"
        rb"|(?P<end><[ \t]*/[ \t]*" + _NAME + _BLANKS + rb"*>)"
        rb"|(?P<comment><!--.*?-->)"
        rb"|(?P<cdata>" + _CDATA_OPEN + rb".*?\]\]>)"
        rb"|(?P<pi><\?.*?\?>)"
        rb"|(?P<doctype>" + _DOCTYPE + rb")"
        rb"|(?P<slowtag><[ \t]*" + _NAME + rb")"
        rb"|(?P<unterminated><!--.*|" + _CDATA_OPEN + rb".*|<\?.*|<!DOCTYPE.*)"
        rb"|(?P<stray><)",
        re.DOTALL,
    )


_NAME_RE = re.compile(_NAME)
_START_NAME_RE = re.compile(rb"<[ \t]*(" + _NAME + rb")")
_PLAIN_ATTR_RE = re.compile(
    _ATTR_GAP + rb"""(""" + _NAME + rb""")[ \t]*=[ \t]*(?:"([^"\\]*)"|'([^'\\]*)')"""
)
_ATTR_HEAD_RE = re.compile(rb"(" + _ATTR_GAP + rb")(" + _NAME + rb")[ \t]*=[ \t]*([\"'])")
_BARE_AMPERSAND_RE = re.compile(rb"&(?![A-Za-z0-9]+;|#[0-9]+;)")  # xml-light's entities
_TAG_CLOSE_RE = re.compile(_BLANKS + rb"*(/?)>")
_END_NAME_RE = re.compile(rb"<[ \t]*/[ \t]*(" + _NAME + rb")")
_XML_DECL_ENCODING_RE = re.compile(rb"""^<\?xml[^>]*?encoding\s*=\s*["']([A-Za-z0-9._-]+)["']""")
_BLANK_BYTES = b" \t\r\n"
_BOM = b"\xef\xbb\xbf"
_MARK_BYTES = 4096
_CHARACTER_START_RE = re.compile(rb"[^\x80-\xbf]")  # any byte but a UTF-8 continuation byte


if TYPE_CHECKING:

    class Token(NamedTuple):
        """A run of input bytes ``[start, end)`` of one kind.

        Kinds: ``text``, ``start`` (a start or empty-element tag), ``end``, ``comment``, ``cdata``,
        ``pi``, ``doctype`` and ``error`` (bytes that form no construct).
        """

        kind: str
        start: int
        end: int

else:  # the same tuple, without importing typing
    Token = namedtuple("Token", ("kind", "start", "end"))


KINDS = ("text", "start", "end", "comment", "cdata", "pi", "doctype", "error")
_KIND_CODES = {kind: code for code, kind in enumerate(KINDS)}


def _offsets(limit: int) -> array[int]:
    """An empty array for offsets (or indices) up to ``limit``: 4 bytes an item when they
    fit, else 8."""
    small = array("I")
    return small if small.itemsize == 4 and limit < 1 << 32 else array("q")


class Tokens(Sequence[Token]):
    """A document's tokens, kept compact (a kind byte and an end offset each; a token starts
    where the one before it ends): a :class:`Token` is made only when one is read, so the
    list costs 5 bytes a token (9 from 4 GB on) instead of a tuple and its integers.
    ``size`` is the length of the document."""

    __slots__ = ("_ends", "_kinds")

    def __init__(self, size: int = 0) -> None:
        self._kinds = bytearray()
        self._ends = _offsets(size)

    def add(self, kind: str, end: int) -> None:
        """Append the token of ``kind`` that runs from the last one's end to ``end``."""
        self._kinds.append(_KIND_CODES[kind])
        self._ends.append(end)

    def __len__(self) -> int:
        return len(self._ends)

    if TYPE_CHECKING:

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


@dataclass(frozen=True)
class Problem:
    """A place where the input is not what xml-light accepts. ``[start, end)`` are byte offsets."""

    start: int
    end: int
    message: str


if TYPE_CHECKING:

    class Attribute(NamedTuple):
        """One ``name="value"`` pair. ``start``/``end`` span it all; ``value_start``/``value_end`` the inner text."""

        name: str
        start: int
        end: int
        value_start: int
        value_end: int
        quote: bytes
        value: str

else:
    Attribute = namedtuple(
        "Attribute", ("name", "start", "end", "value_start", "value_end", "quote", "value")
    )


_ATTRIBUTES_KEPT = 4096
"""How many elements' parsed attributes a document keeps (the most recently read ones): all
of a small file's, and a bounded number of a big one's, whose other elements are reparsed."""


class ElementTable:
    """A document's element tree as flat arrays, one item per element in document order.

    That order is a preorder: an element's descendants are the elements after it, up to
    ``after`` of it, so a walk of a subtree is a range and a child's next sibling is its own
    ``after``. An element costs about 30 bytes (against some 170 as an object with its
    offsets); :class:`Element` is a view of one item, made when read.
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

    def __init__(self, size: int) -> None:
        self.starts = _offsets(size)
        self.ends = _offsets(size)
        self.close_starts = _offsets(size)  # both 0 when the element has no end tag
        self.close_ends = _offsets(size)
        self.after = _offsets(size)  # the index just past the element's last descendant
        self.parents = array("i" if self.starts.typecode == "I" else "q")  # -1 for a root
        self.name_ids = _offsets(size)
        self.self_closing = bytearray()
        self.names: list[str] = []  # each distinct name once, interned
        self.roots: list[int] = []
        self._ids: dict[str, int] = {}
        self.count = 0  # elements appended; the columns have zeroed room for more until finish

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
        more = max(64, len(self.starts))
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


_EMPTY_TABLE = ElementTable(0)


class Element:
    """An element: ``start``/``end`` span its start tag; ``close`` spans its end tag, if any.

    A view of one item of its document's :class:`ElementTable`, made when read: two views of
    one element are equal, not identical.
    """

    __slots__ = ("document", "index")

    def __init__(self, document: Document, index: int) -> None:
        self.document = document
        self.index = index

    def __repr__(self) -> str:
        return f"Element({self.name!r}, {self.start}, {self.end})"

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Element):
            return NotImplemented
        return self.index == other.index and self.document is other.document

    def __hash__(self) -> int:
        return hash((id(self.document), self.index))

    @property
    def name(self) -> str:
        table = self.document.table
        return table.names[table.name_ids[self.index]]

    @property
    def start(self) -> int:
        return self.document.table.starts[self.index]

    @property
    def end(self) -> int:
        return self.document.table.ends[self.index]

    @property
    def name_end(self) -> int:
        """The offset just past the name in the start tag: xml-light allows blanks after
        ``<`` (``< section``)."""
        data, at = self.document.data, self.start + 1
        while data[at : at + 1] in (b" ", b"\t"):
            at += 1
        return at + len(self.name)

    @property
    def self_closing(self) -> bool:
        return bool(self.document.table.self_closing[self.index])

    @property
    def close(self) -> tuple[int, int] | None:
        table, index = self.document.table, self.index
        end = table.close_ends[index]
        return (table.close_starts[index], end) if end else None

    @property
    def outer_end(self) -> int:
        """End of the whole element, end tag included."""
        table, index = self.document.table, self.index
        return table.close_ends[index] or table.ends[index]

    @property
    def parent(self) -> Element | None:
        parent = self.document.table.parents[self.index]
        return None if parent < 0 else Element(self.document, parent)

    @property
    def children(self) -> list[Element]:
        document, after = self.document, self.document.table.after
        children, child, end = [], self.index + 1, after[self.index]
        while child < end:
            children.append(Element(document, child))
            child = after[child]
        return children

    @property
    def attributes(self) -> list[Attribute]:
        return self.document.attributes_of(self.index)

    def attr(self, name: str) -> Attribute | None:
        """The attribute called ``name``, looked up as xml-light's ``Xml.attrib`` does:
        case-insensitively, and the first of duplicates wins (``value="1000" value="mA"``
        reads 1000)."""
        wanted = name.lower()
        for attribute in self.document.attributes_of(self.index):
            if attribute.name == wanted or attribute.name.lower() == wanted:
                return attribute
        return None

    def get(self, name: str, default: str | None = None) -> str | None:
        attribute = self.attr(name)
        return default if attribute is None else attribute.value

    def iter(self, name: str | None = None) -> Iterator[Element]:
        """This element and its descendants in document order, optionally only those called ``name``."""
        document, index = self.document, self.index
        table = document.table
        span = range(index, table.after[index])
        if name is None:
            for at in span:
                yield Element(document, at)
            return
        wanted, name_ids = table.name_id(name), table.name_ids
        for at in span:
            if name_ids[at] == wanted:
                yield Element(document, at)

    def descendants(self, *names: str) -> list[Element]:
        """The descendants called one of ``names`` (not this element), in document order."""
        document, table = self.document, self.document.table
        wanted = {table.name_id(name) for name in names} - {-1}
        name_ids = table.name_ids
        return [
            Element(document, at)
            for at in range(self.index + 1, table.after[self.index])
            if name_ids[at] in wanted
        ]

    def find_all(self, name: str) -> list[Element]:
        return list(self.children_named(name))

    def children_named(self, name: str) -> Iterator[Element]:
        """The children called ``name``, one at a time (an element may have millions)."""
        document, table = self.document, self.document.table
        wanted, name_ids, after = table.name_id(name), table.name_ids, table.after
        child, end = self.index + 1, after[self.index]
        while child < end:
            if name_ids[child] == wanted:
                yield Element(document, child)
            child = after[child]


class Source:
    """A file's bytes with its encoding, lines and columns: what a report needs to quote it."""

    def __init__(self, data: bytes) -> None:
        self.data = data
        self.bom = data.startswith(_BOM)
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
            starts = _offsets(len(self.data))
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
            begin = min(len(_BOM), offset)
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


class Document(Source):
    """The scanned file: the original bytes, its tokens, its element tree and its problems.

    Two builders give the same tree: the lossless one (:class:`_Builder`, pure Python, for any
    input) and, unless ``lossless`` is asked, a fast one driven by expat (C) for files that are
    well-formed XML and that xml-light reads the same way. ``fast`` says which one ran; on the
    fast path the token list is made on first use, by the lossless tokenizer.
    """

    def __init__(self, data: bytes, lossless: bool = False) -> None:
        super().__init__(data)
        self._tokens: Tokens | None = None
        self.problems: list[Problem] = []
        self.table = _EMPTY_TABLE
        self.doctype_span: tuple[int, int] | None = None
        """The DOCTYPE declaration before the first start tag, as xml-light reads it."""
        self._attributes: dict[int, list[Attribute]] = {}
        self.fast = not lossless and _fast_build(self)
        if not self.fast:
            self.table = ElementTable(len(data))
            self.doctype_span = None
            self._tokens = Tokens(len(data))
            _Builder(self).run()
            self.table.finish()

    @property
    def tokens(self) -> Tokens:
        if self._tokens is None:  # the fast path: tokenize, without a second tree
            self._tokens = Tokens(len(self.data))
            _Builder(self).run(build=False)
        return self._tokens

    @property
    def roots(self) -> list[Element]:
        """The root elements: one in a sound file."""
        return [Element(self, index) for index in self.table.roots]

    @property
    def root(self) -> Element | None:
        roots = self.table.roots
        return Element(self, roots[0]) if roots else None

    def comments(self) -> Iterator[Token]:
        return (token for token in self.tokens if token.kind == "comment")

    def attributes_of(self, index: int) -> list[Attribute]:
        """The attributes of element ``index``, parsed on first use and kept for the last
        :data:`_ATTRIBUTES_KEPT` elements read."""
        attributes = self._attributes.get(index)
        if attributes is None:
            table = self.table
            data, end = self.data, table.ends[index]
            name_end = Element(self, index).name_end
            if self.fast and data.find(b"\\", name_end, end) < 0:
                attributes = _plain_attributes(data, name_end, end, self.encoding)
            else:
                attributes, _ = _parse_tag_attributes(data, name_end, self)
            if len(self._attributes) >= _ATTRIBUTES_KEPT:
                self._attributes.clear()
            self._attributes[index] = attributes
        return attributes


def tokens_between(data: bytes, start: int, end: int) -> Iterator[Token]:
    """The lossless tokens of ``data[start:end]``, a range that holds no tag and begins and
    ends on token boundaries (the content between two tags): the text, comment, CDATA and PI
    tokens the whole file's token list holds there, without tokenizing the rest of the file."""
    position, token_at = start, _token_pattern().match
    while position < end:
        match = token_at(data, position, end)
        assert match is not None  # the alternatives cover every byte
        yield Token(match.lastgroup or "stray", position, match.end())
        position = match.end()


def scan(data: bytes, lossless: bool = False) -> Document:
    """Scan ``data``. Never raises for any input. ``lossless`` forces the pure-Python builder
    (the result is the same; this is for tests and measurements)."""
    return Document(data, lossless)


# A start tag as xml-light reads it when no quoted value holds a backslash; the tag name is
# matched at the position expat gives, so this only has to find the tag's end.
_START_TAG_RE = re.compile(rb"<" + _NAME + rb"(?:" + _FAST_ATTR + rb")*" + _BLANKS + rb"*/?>")
# A DOCTYPE in the one form xml-light reads as expat does: a root name, SYSTEM with one
# literal or PUBLIC with two, no internal subset, no backslash in the literals. xml-light
# rejects ``<!DOCTYPE airframe>``, ``SYSTEM "a.dtd" [...]`` and a root name with a ``.``,
# which expat accepts; any other DOCTYPE is left to the lossless builder.
_PLAIN_LITERAL = rb"""(?:"[^"\\]*"|'[^'\\]*')"""
_DOCTYPE_RE = re.compile(
    rb"<!DOCTYPE" + _BLANKS + rb"*" + _NAME + _BLANKS + rb"*(?:SYSTEM" + _BLANKS + rb"*"
    + _PLAIN_LITERAL + rb"|PUBLIC" + _BLANKS + rb"*" + _PLAIN_LITERAL + _BLANKS + rb"*"
    + _PLAIN_LITERAL + rb")" + _BLANKS + rb"*>"
)  # fmt: skip


class _NotFast(Exception):
    """The fast builder cannot prove that it reads the file as the lossless one does."""


def _fast_build(document: Document) -> bool:
    """Build the element tree with expat; False (tree left empty) where the lossless builder
    must run instead.

    The fast path is taken only where it provably gives the lossless builder's tree and no
    problem: the file is well-formed XML (so no tag is mismatched, unclosed or outside the
    root), every construct ends where xml-light's reading ends it (checked against the next
    construct's offset), and the text between constructs holds no ``>`` and no ``&`` that
    xml-light rejects.
    """
    data = document.data
    parser = expat.ParserCreate()
    parser.SetParamEntityParsing(expat.XML_PARAM_ENTITY_PARSING_NEVER)
    parser.ordered_attributes = True  # a list is cheaper to build than a dict; both unread
    table = ElementTable(len(data))
    stack: list[int] = []  # the open elements' indices
    open_element, ends, self_closed = table.open, table.ends, table.self_closing
    start_match = _START_TAG_RE.match
    name_of = _NAME_RE.match
    find = data.find
    spans = _offsets(len(data))  # start, end, start, end... of every construct, in order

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
            _, closing = _parse_tag_attributes(data, head.end(), document)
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
        begin = find(b"<!DOCTYPE", spans[-1] if spans else 0)
        match = _DOCTYPE_RE.match(data, begin) if begin >= 0 else None
        if match is None or not begin < parser.CurrentByteIndex <= match.end():
            raise _NotFast
        mark(begin, match.end())
        document.doctype_span = (begin, match.end())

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
        return False
    finally:
        for event in handlers:  # they hold the parser: leave no cycle to the garbage collector
            setattr(parser, event, None)
    suspect = data.count(b">") * 2 != len(spans) or _BARE_AMPERSAND_RE.search(data) is not None
    if not table.roots or (suspect and _text_has_problem(data, spans)):
        return False
    table.finish()
    document.table = table
    return True


def _text_has_problem(data: bytes, spans: Sequence[int]) -> bool:
    """Whether the text outside the constructs ``spans`` (flat start, end pairs) holds a ``>``
    or an ``&`` that xml-light rejects."""
    find, ampersand = data.find, _BARE_AMPERSAND_RE.search
    starts = [*spans[0::2], len(data)]
    ends = [0, *spans[1::2]]
    for begin, end in zip(ends, starts):
        if find(b">", begin, end) >= 0 or ampersand(data, begin, end) is not None:
            return True
    return False


def _detect_encoding(data: bytes) -> str:
    if data.startswith(_BOM):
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


def _plain_attributes(data: bytes, position: int, end: int, encoding: str) -> list[Attribute]:
    """The attributes of a start tag the fast builder matched whole with ``_START_TAG_RE``
    (quoted values without a backslash), from ``position`` (just after the name) to its
    ``end``: there each attribute begins where the one before it ends, so one pass of the
    pattern finds what :func:`_parse_tag_attributes` does, in some 3/4 of its time."""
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


def _parse_tag_attributes(
    data: bytes, position: int, document: Document | None
) -> tuple[list[Attribute], tuple[int, bool] | None]:
    """Parse attributes from ``position`` (just after the tag name) to the tag's ``>``.

    Returns the attributes and ``(end, self_closing)`` where ``end`` is just past ``>``, or
    ``None`` when the tag is not terminated properly.
    """
    encoding = document.encoding if document else "utf-8"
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


class _Builder:
    """Tokenizes a document and builds its element tree, recording problems as it goes."""

    def __init__(self, document: Document) -> None:
        self.document = document
        self.table = document.table
        self.stack: list[int] = []  # the open elements' indices
        self.open_names: Counter[str] = Counter()  # names on the stack: O(1) end-tag matching
        self.broken_tag = False  # the last token was bytes that form no construct
        self.sealed: list[str] = []  # the elements the last mismatched end tag closed

    def run(self, build: bool = True) -> None:
        """Tokenize the document and, with ``build``, build its tree and record its problems."""
        document, data = self.document, self.document.data
        tokens, problem = document._tokens, self.problem
        assert tokens is not None
        add = tokens.add
        position, length, token_at = 0, len(data), _token_pattern().match
        while position < length:
            match = token_at(data, position)
            assert match is not None  # the alternatives cover every byte
            kind = match.lastgroup or "stray"
            end = match.end()
            if kind == "start":
                if build:
                    name = _START_NAME_RE.match(data, position)
                    assert name is not None
                    self.open(position, end, name.span(1), data[end - 2] == 0x2F)
            elif kind == "slowtag":
                name_end = match.end()
                _, closing = _parse_tag_attributes(data, name_end, document)
                if closing is None:
                    kind = "error"
                    end = position + 1
                    if build:
                        problem(position, name_end, "start tag is not terminated properly")
                else:
                    kind = "start"
                    end = closing[0]
                    if build:
                        name = _START_NAME_RE.match(data, position)
                        assert name is not None
                        self.open(position, end, name.span(1), closing[1])
            elif kind == "unterminated":
                kind = "error"
                if build:
                    problem(position, min(end, position + 4), "construct is not terminated")
            elif kind == "stray":
                kind = "error"
                if build:
                    problem(position, end, "'<' does not start a tag")
            elif not build:
                pass
            elif kind == "end":
                self.close(position, end)
            elif kind == "text":
                self.text(position, end)
            elif kind == "doctype" and not self.table.roots and document.doctype_span is None:
                document.doctype_span = (position, end)
            elif kind == "cdata" and not self.stack and not self.broken_tag:
                problem(position, position + 1, "text outside the root element (a CDATA section)")
            add(kind, end)
            self.broken_tag = kind == "error"
            position = end
        if not build:
            return
        table = self.table
        if self.stack:  # one cause: the end of the file leaves them all open
            for index in self.stack:
                table.seal(index)
            innermost = self.stack[-1]
            problem(
                table.starts[innermost],
                table.ends[innermost],
                f"element <{self.name(innermost)}> is never closed"
                + self.around(self.stack[:-1], "nor is", "nor are"),
            )
        if not table.roots:
            if not document.problems:  # else a consequence of the problems already found
                problem(0, min(length, 1), "no root element")
        else:
            for extra in table.roots[1:]:
                problem(table.starts[extra], table.ends[extra], "more than one root element")

    def problem(self, start: int, end: int, message: str) -> None:
        self.document.problems.append(Problem(start, end, message))

    def text(self, start: int, end: int) -> None:
        """Character data: xml-light rejects any outside the root element, a ``>`` and a ``&``
        that starts no entity."""
        data = self.document.data
        if self.broken_tag:  # the rest of a tag already reported: one cause, one problem
            return
        if start == 0 and data.startswith(_BOM):
            start = len(_BOM)
        if not self.stack:
            if data[start:end].strip(_BLANK_BYTES):
                offset = start + len(data[start:end]) - len(data[start:end].lstrip(_BLANK_BYTES))
                self.problem(offset, offset + 1, "text outside the root element")
            return
        greater = data.find(b">", start, end)
        if greater >= 0:
            stray = "a stray '/>' after an element" if data[greater - 1] == 0x2F else "a stray '>'"
            self.problem(greater, greater + 1, f"'>' outside a tag ({stray})")
        ampersand = _BARE_AMPERSAND_RE.search(data, start, end)
        if ampersand is not None:
            at = ampersand.start()
            self.problem(at, at + 1, "'&' in text starts no entity (write &amp;)")

    def name(self, index: int) -> str:
        return self.table.names[self.table.name_ids[index]]

    def open(self, start: int, end: int, name_span: tuple[int, int], self_closing: bool) -> None:
        """Open the element whose start tag spans ``[start, end)``, its name ``name_span``."""
        name = self.document.data[name_span[0] : name_span[1]].decode("ascii")
        parent = self.stack[-1] if self.stack else -1
        index = self.table.open(name, start, end, parent, self_closing)
        if not self_closing:
            self.stack.append(index)
            self.open_names[name] += 1

    def close(self, start: int, end: int) -> None:
        head = _END_NAME_RE.match(self.document.data, start)
        assert head is not None
        name = head.group(1).decode("ascii")
        table, stack = self.table, self.stack
        if not self.open_names[name]:
            if name in self.sealed:  # the end tag of an element an earlier one sealed: one cause
                self.sealed.remove(name)
                return
            if stack and self.name(stack[-1]).lower() == name.lower():
                index = stack.pop()  # read as meant, so that one cause is one problem
                self.open_names[self.name(index)] -= 1
                table.close(index, start, end)
                self.problem(
                    start, end, f"end tag </{name}> closes <{self.name(index)}> in another case"
                )
                return
            self.problem(start, end, f"end tag </{name}> matches no open element")
            return
        sealed = []
        while stack:
            index = stack.pop()
            self.open_names[self.name(index)] -= 1
            if self.name(index) == name:
                table.close(index, start, end)
                break
            table.seal(index)
            sealed.append(index)
        if sealed:  # one cause, one problem: at the innermost element the end tag closes
            self.sealed = [self.name(index) for index in sealed]
            self.problem(
                table.starts[sealed[0]],
                table.ends[sealed[0]],
                f"element <{self.name(sealed[0])}> is closed by </{name}>"
                + self.around(sealed[:0:-1], "as is", "as are"),
            )

    def around(self, outer: list[int], one: str, many: str) -> str:
        """``, as is the <a> around it``: the other elements (outermost first) that the same
        cause leaves open, or nothing."""
        if not outer:
            return ""
        names = ", ".join(f"<{self.name(index)}>" for index in outer)
        return f", {one if len(outer) == 1 else many} the {names} around it"
