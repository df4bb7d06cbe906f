"""The pure-Python DTD reader against its oracle, libxml2 through lxml: on every DTD it reads,
the same declarations; on every other, it steps aside and libxml2 reads."""

from __future__ import annotations

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from airlint.source import dtd
from tests.conftest import FIXTURES

# Mostly what the plain reader takes, now and then what it must leave to libxml2.
NAMES = st.sampled_from(["a", "b", "Define", "x_1", "c.d", "a", "b", "a", "sec:tion", "é"])
BLANK = st.sampled_from(["", " ", "  ", "\t", "\n", "\r\n "])
GAP = st.sampled_from([" ", "\t", "\n  ", " \n"])


@st.composite
def particles(draw: st.DrawFn, depth: int = 0) -> str:
    occur = draw(st.sampled_from(["", "", "", "?", "*", "+", "", "*+"]))
    if depth >= 2 or draw(st.booleans()):
        return draw(NAMES) + occur
    items = draw(st.lists(particles(depth + 1), min_size=1, max_size=3))
    separator = draw(st.sampled_from([",", "|"]))
    joined = ""
    for index, item in enumerate(items):
        if index:
            mixed = draw(st.integers(0, 9)) == 0  # now and then both separators in one group
            joined += draw(BLANK) + ("|" if mixed and separator == "," else separator)
        joined += draw(BLANK) + item
    return "(" + joined + draw(BLANK) + ")" + occur


@st.composite
def content_specs(draw: st.DrawFn) -> str:
    kind = draw(
        st.sampled_from(["EMPTY", "ANY", "mixed", "children", "children", "children", "bare"])
    )
    if kind in ("EMPTY", "ANY"):
        return kind
    if kind == "bare":
        return draw(NAMES)
    if kind == "mixed":
        names = draw(st.lists(NAMES, max_size=3))
        inner = "".join(draw(BLANK) + "|" + draw(BLANK) + name for name in names)
        return (
            "("
            + draw(BLANK)
            + "#PCDATA"
            + inner
            + draw(BLANK)
            + ")"
            + draw(st.sampled_from(["", "*", "*", "*", "+"]))
        )
    spec = draw(particles())
    return spec if spec.startswith("(") else "(" + spec + ")"


VALUES = st.sampled_from(["v", "", "a b", " a", "a  b", "1.5", "v", "t\tab", "&amp;", "x>y"])


@st.composite
def attribute_lists(draw: st.DrawFn, name: str) -> str:
    definitions = []
    for _ in range(draw(st.integers(0, 3))):
        kind = draw(
            st.sampled_from(
                ["CDATA", "CDATA", "CDATA", "ID", "IDREF", "NMTOKEN", "(p|q)", "( p | q-1 )",
                 "NMTOKENS", "ENTITY"]
            )
        )  # fmt: skip
        default = draw(st.sampled_from(["#REQUIRED", "#IMPLIED", "#FIXED ", ""]))
        if default in ("#FIXED ", ""):
            quote = draw(st.sampled_from(['"', "'"]))
            default += quote + draw(VALUES) + quote
        definitions.append(draw(GAP) + draw(NAMES) + draw(GAP) + kind + draw(GAP) + default)
    return f"<!ATTLIST{draw(GAP)}{name}{''.join(definitions)}{draw(BLANK)}>"


@st.composite
def dtds(draw: st.DrawFn) -> bytes:
    parts = []
    names = draw(st.lists(NAMES, min_size=1, max_size=4))
    for name in names:
        parts.append(f"<!ELEMENT{draw(GAP)}{name}{draw(GAP)}{draw(content_specs())}{draw(BLANK)}>")
        if draw(st.booleans()):
            parts.append(draw(attribute_lists(name)))
    if draw(st.integers(0, 9)) == 0:
        parts.insert(draw(st.integers(0, len(parts))), draw(attribute_lists(draw(NAMES))))
    if draw(st.integers(0, 3)) == 0:
        comment = draw(st.sampled_from(["<!-- c -->", "<!-- - -->", "<!---->", "<!-- a -- b -->"]))
        parts.insert(draw(st.integers(0, len(parts))), comment)
    if draw(st.integers(0, 9)) == 0:
        parts.insert(0, draw(st.sampled_from(['<?xml version="1.0"?>', "<!ENTITY e 'x'>"])))
    return "".join(draw(BLANK) + part for part in parts).encode("utf-8")


def _libxml2(data: bytes) -> object:
    return dtd._libxml2_declarations("t.dtd", data)


@pytest.mark.slow
@settings(max_examples=400, deadline=None)
@given(dtds())
def test_what_the_plain_reader_reads_libxml2_reads_alike(data: bytes) -> None:
    plain = dtd._plain_declarations(data)
    if plain is not None:
        assert plain == _libxml2(data)


@pytest.mark.slow
@settings(max_examples=200, deadline=None)
@given(dtds())
def test_a_dtd_is_modelled_as_libxml2_alone_models_it(data: bytes) -> None:
    """The whole reading (xml-light's own refusals included) with and without the plain reader."""
    with_plain = dtd._parse_dtd("t.dtd", data)
    with pytest.MonkeyPatch.context() as patch:
        patch.setattr(dtd, "_plain_declarations", lambda _data: None)
        assert dtd._parse_dtd("t.dtd", data) == with_plain


@pytest.mark.parametrize(
    "text",
    [
        "<!ELEMENT a (b, (c|d)*, e?, (f))><!ELEMENT b (#PCDATA)><!ELEMENT c (#PCDATA|b)*>"
        "<!ELEMENT d EMPTY><!ELEMENT e ANY><!ELEMENT f ((b,c),d)+><!ELEMENT g (#PCDATA)*>",
        "<!-- a DTD -->\n<!ELEMENT a (b)*>\n<!ELEMENT b EMPTY>\n"
        "<!ATTLIST a x CDATA #REQUIRED y (p|q) #IMPLIED z NMTOKEN #IMPLIED>\n"
        '<!ATTLIST a w ID #IMPLIED v CDATA #FIXED "k" x CDATA #IMPLIED>',
    ],
)
def test_plain_dtds_are_read_without_lxml(text: str) -> None:
    data = text.encode()
    plain = dtd._plain_declarations(data)
    assert plain is not None and plain == _libxml2(data)


def test_the_fixture_dtds_are_read_without_lxml() -> None:
    for path in sorted((FIXTURES / "dtd").rglob("*.dtd")):
        data = path.read_bytes()
        plain = dtd._plain_declarations(data)
        assert plain is not None and plain == _libxml2(data), path
