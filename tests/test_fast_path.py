"""The expat-driven fast builder and the lossless scanner give the same tree and findings."""

from __future__ import annotations

import pytest

from airlint.rules.engine import lint_bytes
from airlint.source.scanner import Document, scan
from airlint.source.xmlcheck import first_error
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
        b'<airframe v="1"w="2"/>',  # not well-formed: the lossless reading
        b"<airframe>&#169;&copy;</airframe>",
        b"",
    ],
)
def test_other_files_are_read_losslessly(data: bytes) -> None:
    document = _same(data, "a.xml")
    if first_error(data) is not None or b">" in data[10:-11]:
        assert not document.fast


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
