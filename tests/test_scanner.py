"""The lossless scanner: every byte kept, spans exact, xml-light's tolerance."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from airlint.model.airframe import build
from airlint.source.scanner import scan
from tests.conftest import corpus_files

XML_ALPHABET = st.sampled_from(
    [
        b"<",
        b">",
        b"/",
        b"=",
        b'"',
        b"'",
        b"\\",
        b"&",
        b"!",
        b"-",
        b"?",
        b"[",
        b"]",
        b" ",
        b"\n",
        b"a",
        b"define",
        b"name",
        b"<!--",
        b"-->",
        b"<![CDATA[",
        b"]]>",
        b"\xe9",
        b"\xef\xbb\xbf",
    ]
)


def joined(data: bytes) -> bytes:
    return b"".join(data[token.start : token.end] for token in scan(data).tokens)


@pytest.mark.slow  # whole-corpus: the full suite and CI run it
def test_round_trip_corpus() -> None:
    files = corpus_files()
    failures = [path for path in files if joined(path.read_bytes()) != path.read_bytes()]
    print(
        f"scanner round trip: {len(files) - len(failures)} of {len(files)} corpus files byte-exact"
    )
    assert not failures
    assert len(files) > 900


@settings(max_examples=300, deadline=None)
@given(st.binary(max_size=400))
def test_round_trip_arbitrary_bytes(data: bytes) -> None:
    assert joined(data) == data


@settings(max_examples=300, deadline=None)
@given(st.lists(XML_ALPHABET, max_size=60).map(b"".join))
def test_round_trip_xml_like_bytes(data: bytes) -> None:
    document = scan(data)
    assert joined(data) == data
    positions = [token.start for token in document.tokens]
    assert positions == sorted(positions)


def test_tolerant_attribute_values_and_spans() -> None:
    data = (
        b"<airframe>\n  <set servo='A' value=\"($roll < 0 ? 1 : D) && @X\"/>\n"
        b'  <define name="S" value="say \\"hi\\""/>\n</airframe>\n'
    )
    document = scan(data)
    assert not document.problems
    root = document.root
    assert root is not None and root.name == "airframe"
    law, define = root.children
    value = law.attr("value")
    assert value is not None and value.value == "($roll < 0 ? 1 : D) && @X"
    assert data[value.value_start : value.value_end] == b"($roll < 0 ? 1 : D) && @X"
    assert law.attr("SERVO") is not None and law.get("servo") == "A"  # case-insensitive lookup
    assert define.get("value") == 'say "hi"'
    assert document.position(value.value_start) == (2, 25)


def test_reports_mismatched_and_unclosed_tags() -> None:
    data = b"<airframe>\n<firmware>\n<module name='x'>\n</firmware>\n</airframe>"
    document = scan(data)
    messages = [problem.message for problem in document.problems]
    assert messages == ["element <module> is closed by </firmware>"]
    assert document.position(document.problems[0].start) == (3, 1)


def test_encodings_keep_bytes_and_count_characters() -> None:
    latin = b"<airframe name='caf\xe9'><section name='\xe9'/></airframe>"
    document = scan(latin)
    assert document.encoding == "latin-1"
    assert document.root is not None and document.root.get("name") == "caf\xe9"
    bom = b"\xef\xbb\xbf<airframe name='\xc3\xa9x'/>"
    document = scan(bom)
    assert document.encoding == "utf-8" and document.bom
    assert document.position(len(bom) - 3) == (1, 19)
    assert joined(bom) == bom


def test_the_first_of_duplicate_attributes_wins_as_in_xml_light() -> None:
    """xml-light 2.4's ``Xml.attrib`` returns the first match, case-insensitively: a typo such
    as ``value="1000" value="mA"`` (for ``unit="mA"``) leaves the build reading 1000."""
    data = b'<airframe><define name="MILLIAMP" value="1000" value="mA"/><d VALUE="1" value="2"/></airframe>'
    root = scan(data).root
    assert root is not None
    define, other = root.children
    assert define.get("value") == "1000"
    assert other.get("value") == "1"


def test_the_model_reads_the_value_paparazzi_reads() -> None:

    data = (
        b'<airframe><section name="BAT" prefix="BAT_">'
        b'<define name="MILLIAMP_AT_IDLE_THROTTLE" value="1000" value="mA"/>'
        b"</section></airframe>"
    )
    (section,) = build(scan(data)).sections
    define = section.lookup("MILLIAMP_AT_IDLE_THROTTLE")
    assert define is not None and define.value == "1000"
    assert section.number("MILLIAMP_AT_IDLE_THROTTLE") == 1000
