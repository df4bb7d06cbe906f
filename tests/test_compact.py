"""The compact structures that keep memory per byte of input small give what the plain ones
they replace give.

- :class:`~airlint.source.elements.ElementTable` (the tree as arrays, elements as views)
  against a tree of plain objects built from the same open and close steps;
- the fixer's comparisons a megabyte at a time against comparing whole slices, and
  :func:`~airlint.fixes.pieces.splice` against joining copied runs;
- UTF-8 validated a piece at a time against decoding the whole text.
"""

from __future__ import annotations

import gc
import io
import weakref
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from dataclasses import dataclass, field

import pytest
from hypothesis import given
from hypothesis import strategies as st

from airlint.findings import Edit
from airlint.fixes import pieces, writer
from airlint.source import compact, scanner, text
from airlint.source.elements import ElementTable, expected_elements
from airlint.source.scanner import Element, scan
from tests.conftest import FIXTURES

FIXTURE = FIXTURES / "AL101_coef_count_pass.xml"

# --- the element table against plain objects --------------------------------------------------


@dataclass
class Plain:
    """The tree as objects, as the scanner kept it before the table."""

    name: str
    start: int
    end: int
    self_closing: bool
    parent: Plain | None
    children: list[Plain] = field(default_factory=list)
    close: tuple[int, int] | None = None

    def iter(self) -> list[Plain]:
        return [self, *(element for child in self.children for element in child.iter())]


NAMES = ("a", "b", "section", "define")
# a step: open a child (name, self-closing), close the innermost open element, or seal it
# (closed by a mismatched end tag: no end tag of its own)
STEPS = st.lists(
    st.one_of(
        st.tuples(st.just("open"), st.sampled_from(NAMES), st.booleans()),
        st.just(("close",)),
        st.just(("seal",)),
    ),
    max_size=60,
)


def build(
    steps: Sequence[tuple[object, ...]], reserved: int = 0
) -> tuple[ElementTable, list[Plain]]:
    """Run ``steps`` on a table and on plain objects alike; offsets grow by one a step. The
    table is made for bytes with ``reserved`` start tags, the room it makes at once."""
    table = ElementTable(b"<e/>" * reserved + b" " * (1000 + 32 * reserved))
    roots: list[Plain] = []
    open_indices: list[int] = []
    open_plain: list[Plain] = []
    for offset, step in enumerate(steps, start=1):
        if step[0] == "open":
            name, self_closing = str(step[1]), bool(step[2])
            parent = open_plain[-1] if open_plain else None
            plain = Plain(name, offset, offset + 1, self_closing, parent)
            (parent.children if parent else roots).append(plain)
            index = table.open(
                name, offset, offset + 1, open_indices[-1] if open_indices else -1, self_closing
            )
            if not self_closing:
                open_indices.append(index)
                open_plain.append(plain)
        elif open_indices:
            index, plain = open_indices.pop(), open_plain.pop()
            if step[0] == "close":
                table.close(index, offset, offset + 1)
                plain.close = (offset, offset + 1)
            else:
                table.seal(index)
    for index in reversed(open_indices):  # never closed
        table.seal(index)
    table.finish()
    assert len(table.starts) == len(table.self_closing) == table.count
    return table, roots


def same(element: Element, plain: Plain) -> None:
    assert (element.name, element.start, element.end) == (plain.name, plain.start, plain.end)
    assert element.self_closing == plain.self_closing and element.close == plain.close
    assert element.outer_end == (plain.close[1] if plain.close else plain.end)
    parent = element.parent
    assert (parent.start if parent else None) == (plain.parent.start if plain.parent else None)
    assert [child.start for child in element.children] == [c.start for c in plain.children]
    for name in NAMES:
        assert [e.start for e in element.find_all(name)] == [
            c.start for c in plain.children if c.name == name
        ]
        assert [e.start for e in element.iter(name)] == [
            e.start for e in plain.iter() if e.name == name
        ]
    assert [e.start for e in element.iter()] == [e.start for e in plain.iter()]
    assert list(element.iter("nowhere")) == []
    wanted = (*NAMES[:2], "nowhere")
    assert [e.start for e in element.descendants(*wanted)] == [
        e.start for e in plain.iter()[1:] if e.name in wanted
    ]


@given(STEPS, st.integers(0, 200), st.integers(0, 100))
def test_the_table_reads_as_a_tree_of_objects(
    steps: list[tuple[object, ...]], leaves: int, reserved: int
) -> None:
    # a root with many leaves first: the columns grow past the room made at first, or not
    steps = [("open", "a", False), *[("open", "define", True)] * leaves, *steps]
    table, roots = build(steps, reserved)
    document = scan(b"")
    document.table = table
    assert [root.start for root in document.roots] == [root.start for root in roots]
    for root, plain_root in zip(document.roots, roots):
        for element, plain in zip(root.iter(), plain_root.iter()):
            same(element, plain)


def test_views_of_one_element_are_equal_and_hash_alike() -> None:
    document = scan(b'<airframe name="a"><section name="S"/><section name="S"/></airframe>')
    first, second = document.roots[0].children
    assert first == document.roots[0].children[0] and first != second
    assert hash(first) == hash(document.roots[0].children[0])
    assert len({first, second, *document.roots[0].children}) == 2
    assert first != scan(document.data).roots[0].children[0]  # another document
    assert first.parent == document.root


@pytest.mark.parametrize("lossless", [False, True])
def test_a_scanned_document_is_freed_without_the_garbage_collector(lossless: bool) -> None:
    """No reference cycle holds a document (the expat handlers that saw it are cleared), so
    a big file's tree goes as soon as its lint is done."""
    data = FIXTURE.read_bytes()
    enabled = gc.isenabled()
    gc.disable()
    try:
        document = scan(data, lossless)
        assert document.fast is not lossless
        [element.attributes for element in document.roots[0].iter()]
        freed = weakref.ref(document)
        del document
        assert freed() is None
    finally:
        if enabled:
            gc.enable()


def test_offsets_take_four_bytes_below_four_gigabytes() -> None:
    assert compact.offsets(100).itemsize == 4
    assert compact.offsets(1 << 32).itemsize == 8


def test_attributes_are_kept_for_a_bounded_number_of_elements(
    monkeypatch: pytest.MonkeyPatch,
) -> None:
    monkeypatch.setattr(scanner, "_ATTRIBUTES_KEPT", 4)
    data = b"<airframe>" + b'<define name="N" value="1"/>' * 10 + b"</airframe>"
    document = scan(data)
    defines = document.roots[0].children
    values = [define.get("value") for define in defines]
    assert values == ["1"] * 10 and len(document._attributes) <= 4
    assert [define.get("name") for define in defines] == ["N"] * 10  # read again


# --- the fixer's comparisons ------------------------------------------------------------------

DATA = st.binary(max_size=40)


def plain_splice(data: bytes, edits: Sequence[Edit]) -> bytes:
    parts, cursor = [], 0
    for edit in edits:
        parts += [data[cursor : edit.start], edit.content]
        cursor = edit.end
    parts.append(data[cursor:])
    return b"".join(parts)


def plain_only_inside(old: bytes, new: bytes, edits: Sequence[Edit]) -> bool:
    position, cursor = 0, 0
    for edit in edits:
        run = old[cursor : edit.start]
        if new[position : position + len(run)] != run:
            return False
        position += len(run) + len(edit.content)
        cursor = edit.end
    tail = old[cursor:]
    return new[position:] == tail and len(new) == position + len(tail)


@st.composite
def edited(draw: st.DrawFn) -> tuple[bytes, list[Edit]]:
    """Bytes and edits on them, sorted by start; some end past the bytes or overlap."""
    data = draw(DATA)
    edits = []
    for _ in range(draw(st.integers(0, 4))):
        start = draw(st.integers(0, len(data) + 2))
        end = draw(st.integers(start, len(data) + 3))
        edits.append(Edit(start, end, draw(st.binary(max_size=5))))
    return data, sorted(edits, key=lambda edit: edit.start)


@contextmanager
def small_pieces() -> Iterator[None]:
    """Compare three bytes at a time and decode four (the longest character), so that short
    inputs cross many pieces."""
    saved = pieces.COMPARED_BYTES, text._UTF8_PIECE
    pieces.COMPARED_BYTES, text._UTF8_PIECE = 3, 4
    try:
        yield
    finally:
        pieces.COMPARED_BYTES, text._UTF8_PIECE = saved


@given(edited(), DATA)
def test_splicing_and_comparing_by_pieces_agree_with_slices(
    case: tuple[bytes, list[Edit]], other: bytes
) -> None:
    data, edits = case
    spliced = plain_splice(data, edits)
    with small_pieces():
        assert pieces.splice(data, edits) == spliced
        assert pieces.splices_to(data, edits, spliced)
        assert pieces.splices_to(data, edits, other) == (other == spliced)
        for new in (spliced, other):
            assert pieces.only_inside(data, new, edits) == plain_only_inside(data, new, edits)


@given(DATA, DATA, st.integers(0, 45), st.integers(0, 45), st.integers(0, 45))
def test_same_compares_as_slices(
    data: bytes, other: bytes, start: int, other_start: int, length: int
) -> None:
    length = max(0, min(length, len(other) - other_start))  # a range that other holds
    expected = data[start : start + length] == other[other_start : other_start + length]
    with small_pieces():
        assert pieces.same(data, start, other, other_start, length) == expected


@given(DATA, DATA)
def test_a_file_is_compared_with_the_bytes_read_under_the_lock(data: bytes, other: bytes) -> None:
    with small_pieces():
        assert writer._holds(io.BytesIO(data), data)
        assert writer._holds(io.BytesIO(other), data) == (other == data)


# --- UTF-8 a piece at a time ------------------------------------------------------------------

UTF8_BYTES = st.one_of(
    st.binary(max_size=30),
    st.text(max_size=12).map(lambda text: text.encode("utf-8")),
    st.lists(
        st.sampled_from(
            [b"a", b"\xc3\xa9", b"\xe2\x82\xac", b"\xf0\x9d\x84\x9e", b"\x80", b"\xc3"]
        ),
        max_size=12,
    ).map(b"".join),
)


@given(UTF8_BYTES)
def test_utf8_is_validated_by_pieces_as_a_whole(data: bytes) -> None:
    try:
        data.decode("utf-8")
        valid = True
    except UnicodeDecodeError:
        valid = False
    with small_pieces():
        assert text._is_utf8(data) == valid


@pytest.mark.parametrize(
    ("data", "expected"),
    [
        (b"", 0),
        (b'<a><b x="1"/></a>' + b" " * 64, 2),  # end tags are no elements
        (b"<!-- c --><?pi?><!DOCTYPE a><a/>" + b" " * 96, 1),  # nor comments, PIs, DOCTYPEs
        (b"<a>" + b"<" * 6400 + b"</a>", 200),  # text full of '<': one per 32 bytes at most
    ],
)
def test_the_room_made_at_first_is_the_start_tags_within_a_bound(
    data: bytes, expected: int
) -> None:
    assert expected_elements(data) == expected
    assert len(ElementTable(data).starts) == expected
