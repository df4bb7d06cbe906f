"""Lossless scanner: airframe bytes -> tokens and an element tree, keeping every byte.

The scanner accepts what Paparazzi's own parser (OCaml xml-light) accepts (see
:mod:`~airlint.source.tokens` and :mod:`~airlint.source.attributes`). It never decodes
entities. Two builders give the same tree: the lossless one (:mod:`~airlint.source.lossless`,
for any input, which also records the input's :class:`~airlint.source.lossless.Problem`) and
the fast one (:mod:`~airlint.source.fastpath`, expat). :class:`Document` is the result, and
:class:`Element` a view of one of its elements.
"""

from __future__ import annotations

from collections.abc import Iterator

from airlint.source.attributes import Attribute, parse_tag_attributes, plain_attributes
from airlint.source.elements import EMPTY_TABLE, ElementTable
from airlint.source.fastpath import fast_build
from airlint.source.lossless import LosslessBuilder, Problem
from airlint.source.text import Source
from airlint.source.tokens import Token, Tokens

_ATTRIBUTES_KEPT = 4096
"""How many elements' parsed attributes a document keeps (the most recently read ones): all
of a small file's, and a bounded number of a big one's, whose other elements are reparsed."""


_TAG_BLANKS = b" \t"
"""What xml-light allows between ``<`` and a tag's name."""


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
        return self.document.attribute_named(self.index, name)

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


class Document(Source):
    """The scanned file: the original bytes, its tokens, its element tree and its problems.

    Two builders give the same tree: the lossless one (:class:`LosslessBuilder`, pure Python,
    for any input) and, unless ``lossless`` is asked, a fast one driven by expat (C) for files that are
    well-formed XML and that xml-light reads the same way. ``fast`` says which one ran; on the
    fast path the token list is made on first use, by the lossless tokenizer.
    """

    def __init__(self, data: bytes, lossless: bool = False) -> None:
        super().__init__(data)
        self._tokens: Tokens | None = None
        self.problems: list[Problem] = []
        self.table = EMPTY_TABLE
        self.doctype_span: tuple[int, int] | None = None
        """The DOCTYPE declaration before the first start tag, as xml-light reads it."""
        self._attributes: dict[int, list[Attribute]] = {}
        self._named: dict[int, dict[str, Attribute]] = {}  # by lowercased name, first wins
        built = None if lossless else fast_build(data, self.encoding)
        self.fast = built is not None
        if built is not None:
            self.table, self.doctype_span = built
        else:
            self.table = ElementTable(data)
            self._tokens = Tokens(len(data))
            builder = LosslessBuilder(data, self.encoding, self._tokens, self.table)
            builder.run()
            self.problems, self.doctype_span = builder.problems, builder.doctype_span
            self.table.finish()

    @property
    def tokens(self) -> Tokens:
        if self._tokens is None:  # the fast path: tokenize, without a second tree
            self._tokens = Tokens(len(self.data))
            LosslessBuilder(self.data, self.encoding, self._tokens, self.table).run(build=False)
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
            data, start, end = self.data, table.starts[index], table.ends[index]
            if data[start + 1] in _TAG_BLANKS:  # ``< section``: as Element.name_end reads it
                name_end = Element(self, index).name_end
            else:
                name_end = start + 1 + len(table.names[table.name_ids[index]])
            if self.fast and data.find(b"\\", name_end, end) < 0:
                attributes = plain_attributes(data, name_end, end, self.encoding)
            else:
                attributes, _ = parse_tag_attributes(data, name_end, self.encoding)
            if len(self._attributes) >= _ATTRIBUTES_KEPT:
                self._attributes.clear()
            self._attributes[index] = attributes
        return attributes

    def attribute_named(self, index: int, name: str) -> Attribute | None:
        """The attribute ``name`` of element ``index``, as :meth:`Element.attr` reads it; the
        lookup is kept with the attributes."""
        named = self._named.get(index)
        if named is None:
            named = {}
            for attribute in self.attributes_of(index):
                named.setdefault(attribute.name.lower(), attribute)
            if len(self._named) >= _ATTRIBUTES_KEPT:
                self._named.clear()
            self._named[index] = named
        return named.get(name.lower())


def scan(data: bytes, lossless: bool = False) -> Document:
    """Scan ``data``. Never raises for any input. ``lossless`` forces the pure-Python builder
    (the result is the same; this is for tests and measurements)."""
    return Document(data, lossless)
