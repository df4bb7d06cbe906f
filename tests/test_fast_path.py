"""The fast builder (expat proves the file well-formed, one pattern cuts it) and the lossless
scanner give the same tree and findings."""

from __future__ import annotations

import pytest
from hypothesis import given
from hypothesis import strategies as st

from airlint.rules.linting import lint_bytes
from airlint.source.scanner import Document, scan
from airlint.source.xmlcheck import first_error
from airlint.source.xmllight import first_error as xml_light_error
from tests.conftest import CORPUS, FIXTURES, corpus_files


def _tree(document: Document) -> list[tuple[object, ...]]:
    return [
        (
            element.name,
            element.start,
            element.end,
            element.close,
            element.self_closing,
            element.parent.start if element.parent else None,
            element.attributes,
        )
        for root in document.roots
        for element in root.iter()
    ]


def _findings(data: bytes, path: str, lossless: bool) -> list[tuple[object, ...]]:
    report = lint_bytes(data, path, lossless=lossless)
    return [
        (f.code, f.start, f.end, f.line, f.column, f.severity, f.message, f.fix)
        for f in report.findings
    ]


def _same(data: bytes, path: str) -> Document:
    fast, lossless = scan(data), scan(data, lossless=True)
    assert not lossless.fast
    assert _tree(fast) == _tree(lossless)
    assert fast.problems == lossless.problems
    assert fast.tokens == lossless.tokens
    assert _findings(data, path, False) == _findings(data, path, True)
    return fast


@pytest.mark.slow
def test_fixtures_read_alike() -> None:
    for path in sorted(FIXTURES.glob("*.xml")):
        _same(path.read_bytes(), str(path))


@pytest.mark.parametrize(
    "data",
    [
        b'<airframe name="a"><servos><servo name="M" no="1"/></servos></airframe>\n',
        b'<?xml version="1.0"?>\n<!DOCTYPE airframe SYSTEM "a.dtd">\n<!-- c -->\n<airframe/>',
        b'<airframe name="a"><!-- a -> b & c --><x v="1 > 0"/></airframe>',
        b"<airframe><![CDATA[ x > y ]]><?pi ok?></airframe >",
    ],
)
def test_well_formed_files_take_the_fast_path(data: bytes) -> None:
    assert _same(data, "a.xml").fast


@pytest.mark.parametrize(
    "data",
    [
        b"<airframe>a > b</airframe>",  # xml-light rejects a '>' in text
        b'<airframe><d value="\\" x="1"/></airframe>',  # xml-light's escaped quote
        b'<airframe><d v="\\"/><e w=">"/></airframe>',  # ... read over a tag XML sees
        b'<airframe v="1"w="2"/>',  # not well-formed: the lossless reading
        b"<airframe>&#169;&copy;</airframe>",
        b"",
    ],
)
def test_other_files_are_read_losslessly(data: bytes) -> None:
    document = _same(data, "a.xml")
    if first_error(data) is not None or b">" in data[10:-11]:
        assert not document.fast


@pytest.mark.parametrize(
    "data",
    [
        b"<airframe><a.b/></airframe>",  # XML names that xml-light does not read
        b'<airframe a.b="1"/>',
        b"<airframe>\n  <d\xc3\xa9f/>\n</airframe>",
        b"<!DOCTYPE airframe>\n<airframe/>",  # DOCTYPEs that xml-light rejects
        b'<!DOCTYPE airframe SYSTEM "a.dtd" []>\n<airframe/>',
        b'<!DOCTYPE air.frame SYSTEM "a.dtd">\n<airframe/>',
    ],
)
def test_well_formed_files_that_xml_light_rejects_are_read_losslessly(data: bytes) -> None:
    assert first_error(data) is None
    assert xml_light_error(data) is not None
    assert not _same(data, "a.xml").fast


@pytest.mark.slow  # whole-corpus or heavy: the full suite and CI run it
def test_corpus_fast_and_lossless_agree() -> None:
    """Every well-formed file of the shared corpus: the same findings, positions included."""
    files = [path for path in corpus_files() if path.suffix == ".xml"]
    fast = 0
    for path in files:
        data = path.read_bytes()
        if first_error(data) is not None:
            continue
        fast += _same(data, str(path.relative_to(CORPUS))).fast
    assert fast > 0


_PIECES = st.sampled_from(
    [b"a", b" ", b"\n", b">", b"&", b"&amp;", b"&#65;", b"&x;", b"<", b'"', b"'", b"\\", b"]]>"]
)
_TEXT = st.lists(_PIECES, max_size=6).map(b"".join)


@st.composite
def near_xml(draw: st.DrawFn, depth: int = 0) -> bytes:
    """An element tree, mostly well-formed, with the bytes xml-light and expat read apart."""
    name = draw(
        st.sampled_from([b"airframe", b"section", b"define", b"a:b", b"a.b", b"1a", b"-a", b"a-1"])
    )
    attributes = b"".join(
        draw(st.sampled_from([b" ", b"", b"\t", b"\n  "]))
        + key
        + draw(st.sampled_from([b"=", b" = ", b"\t="]))
        + quote
        + draw(_TEXT)
        + quote
        for key, quote in draw(
            st.lists(
                st.tuples(
                    st.sampled_from([b"name", b"value", b"x", b"x.y", b"2", b"-x"]),
                    st.sampled_from([b'"', b"'"]),
                ),
                max_size=3,
            )
        )
    )
    if depth >= 2 or draw(st.booleans()):
        return b"<" + name + attributes + b"/>"
    parts = draw(
        st.lists(
            st.one_of(
                _TEXT,
                _TEXT.map(lambda text: b"<!--" + text + b"-->"),
                _TEXT.map(lambda text: b"<![CDATA[" + text + b"]]>"),
                _TEXT.map(lambda text: b"<?pi " + text + b"?>"),
                near_xml(depth + 1),
            ),
            max_size=4,
        )
    )
    return b"<" + name + attributes + b">" + b"".join(parts) + b"</" + name + b">"


_PROLOGS = st.sampled_from(
    [
        b"",
        b'<?xml version="1.0"?>\n',
        b'<?xml version="1.0" encoding="ISO-8859-1"?>\n',
        b'<!DOCTYPE airframe SYSTEM "airframe.dtd">\n',
        b'<!DOCTYPE airframe PUBLIC "-//p" "airframe.dtd" >\n',
        b"<!DOCTYPE airframe>\n",
        b'<!DOCTYPE airframe SYSTEM "a.dtd" []>\n',
        b'<!DOCTYPE air.frame SYSTEM "a.dtd">\n',
        b"<!DOCTYPE airframe [<!-- c -->]>\n",
        b'<!DOCTYPE airframe [<!ENTITY x "y">]>\n',
        b"<!DOCTYPE airframe [<!ELEMENT airframe ANY>]>\n",
        b"<!-- c -->\n",
    ]
)


@pytest.mark.slow
@given(st.tuples(_PROLOGS, near_xml(), _TEXT).map(b"".join))
def test_the_fast_path_means_strictly_well_formed(data: bytes) -> None:
    """AL001 trusts the fast builder's expat pass instead of parsing again, and AL002 trusts
    that xml-light reads what it reads: sound only if no file it accepts is one that the
    strict pass or xml-light rejects; and both builders read it alike."""
    document = scan(data)
    if document.fast:
        assert first_error(data) is None
        assert xml_light_error(data) is None
    lossless = scan(data, lossless=True)
    assert _tree(document) == _tree(lossless)
    assert document.problems == lossless.problems
    assert document.doctype_span == lossless.doctype_span
