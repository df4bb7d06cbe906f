"""The scanner, the fast path and AL002 read names, blanks, keywords and the DOCTYPE as xml-light
2.4's lexer does, not as XML does: crafted cases for each cause, and a differential test of
mutated fixture airframes against the real xml-light (skipped when it is not installed; see
``tests/test_xmllight_oracle.py``).
"""

from __future__ import annotations

import re
from pathlib import Path

import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from airlint.rules.base import LintOptions
from airlint.rules.linting import lint_bytes
from airlint.source.scanner import scan
from airlint.source.xmllight import first_error
from tests.conftest import FIXTURES
from tests.test_xmllight_oracle import (
    Answer,
    airlint_accepts,
    answers,
    build,
    disagreement,
    is_airframe,
)

CAUSES: list[tuple[bytes, bool]] = [
    # (file, whether xml-light 2.4 accepts it), as the oracle answered: issue #29's causes
    (b'<airframe><1a x="1"/></airframe>', True),  # a name may start with a digit
    (b'<airframe><a -x="1" 2="2"/></airframe>', True),  # or with '-'
    (b"<airframe><-a/></airframe>", True),
    (b"<airframe>< a/></airframe>", True),  # a blank after '<'
    (b"<airframe>\t<\ta></a></airframe>", True),
    (b"<airframe><a></ a></airframe>", True),  # blanks inside an end tag
    (b"<airframe><a>< /a></airframe>", True),
    (b"<airframe><a>< / a\n></airframe>", True),
    (b"<airframe><![cdata[x<y]]></airframe>", True),  # the CDATA keyword in any case
    (b"<airframe><![CData[x]]></airframe>", True),
    (b'<!DOCTYPE airframe SYSTEM "a\\"b.dtd">\n<airframe/>', True),  # an escaped quote
    (b"<!DOCTYPE airframe SYSTEM 'a\\'b\\\\'>\n<airframe/>", True),
    (b"<airframe><a.b/></airframe>", False),  # a '.' in a tag name
    (b'<airframe><a b.c="1"/></airframe>', False),  # in an attribute name
    (b'<airframe a.b="1"/>', False),
    (b"<!DOCTYPE airframe>\n<airframe/>", False),  # no SYSTEM, PUBLIC or subset
    (b'<!DOCTYPE airframe SYSTEM "a.dtd" []>\n<airframe/>', False),
    (b'<!DOCTYPE air.frame SYSTEM "a.dtd">\n<airframe/>', False),  # a '.' in the root name
    (b'<!DOCTYPE airframe PUBLIC "a.dtd">\n<airframe/>', False),  # PUBLIC wants two
    (b'<!DOCTYPEairframe SYSTEM"a.dtd">\n<airframe/>', True),  # no blank is needed
    (b'<!doctype airframe SYSTEM "a.dtd">\n<airframe/>', False),
    (b"<airframe><a\x0b/></airframe>", False),  # only space, tab, CR and LF are blanks
    (b"<airframe></airframe>\x0c", False),
    (b"<airframe>\n<description>quad<description>\n</airframe>\n", False),
    (b" ", False),
    (b"  \n ", False),
    # found by the differential test: a value that an escaped quote leaves open across a line
    # break, which xml-light does not count
    (b'<airframe a="x\\">\n<b c="1"/>\n<d e=1/></airframe>', False),
]


@pytest.mark.parametrize(("data", "accepted"), CAUSES)
def test_each_cause_is_judged_as_xml_light_judges_it(data: bytes, accepted: bool) -> None:
    assert airlint_accepts(data) == accepted
    assert (first_error(data) is None) == accepted
    if accepted:  # the scanner's own reading finds nothing either
        assert scan(data).problems == []
        assert scan(data, lossless=True).problems == []


def test_the_crafted_verdicts_are_the_oracle_s(oracle: Path, tmp_path: Path) -> None:
    paths = []
    for index, (data, _) in enumerate(CAUSES):
        path = tmp_path / f"cause{index}.xml"
        path.write_bytes(data)
        paths.append(path)
    found = answers(oracle, paths)
    assert [answer.accepted for answer in found] == [accepted for _, accepted in CAUSES]
    for (data, _), answer in zip(CAUSES, found):
        assert disagreement(data, answer) is None, data


def test_names_keep_their_blanks_out() -> None:
    """``< section>``: the element is ``section``, its name ends where xml-light's does."""
    document = scan(b'<airframe>< \tsection name="a"></ section></airframe>')
    section = document.root.children[0] if document.root else None
    assert section is not None and section.name == "section"
    assert section.get("name") == "a"
    assert document.data[section.name_end - 7 : section.name_end] == b"section"


@pytest.mark.parametrize(
    ("data", "messages"),
    [  # one cause, one finding: each is xml-light's one error, worded by airlint
        (
            b"<airframe>\n<description>quad<description>\n<section/>\n</airframe>\n",
            ["element <description> is closed by </airframe>, as is the <description> around"],
        ),
        (b"<airframe><a><b></a></b></airframe>", ["element <b> is closed by </a>"]),
        (b"<airframe><a><b>", ["element <b> is never closed, nor are the <airframe>, <a>"]),
        (b'<airframe a.b="1"/>', ["start tag is not terminated properly"]),
        (b'<airframe a.b="1">\n</airframe>', ["start tag is not terminated properly"]),
    ],
)
def test_one_cause_gives_one_finding(data: bytes, messages: list[str]) -> None:
    report = lint_bytes(data, "probe.xml", LintOptions(named=False))
    found = [f.message for f in report.findings if f.code == "AL002"]
    assert len(found) == len(messages)
    for message, expected in zip(found, messages):
        assert message.startswith("xml-light: ") and expected in message


def test_a_blank_file_is_reported_where_xml_light_stops() -> None:
    for data in (b" ", b"  \n ", b"\t\r\n"):
        error = first_error(data)
        assert error is not None
        report = lint_bytes(data, "probe.xml", LintOptions(named=False))
        (finding,) = [f for f in report.findings if f.code == "AL002"]
        assert finding.start == error.first == len(data)


# -- The differential test: mutated fixture airframes against xml-light ----------------------

SEEDS = [path.read_bytes() for path in sorted(FIXTURES.glob("*.xml"))]
BYTES = list(b"<>&\"'\\ \t\n\r.-0/![]=?;#xX")
DOCTYPES = [
    b'<!DOCTYPE airframe SYSTEM "airframe.dtd">',
    b"<!DOCTYPE airframe SYSTEM 'airframe.dtd' >",
    b'<!DOCTYPE airframe PUBLIC "-//P//A" "airframe.dtd">',
    b'<!DOCTYPE airframe PUBLIC "airframe.dtd">',
    b"<!DOCTYPE airframe>",
    b'<!DOCTYPE airframe SYSTEM "a.dtd" []>',
    b'<!DOCTYPE airframe SYSTEM "a.dtd" [<!ELEMENT airframe ANY>]>',
    b'<!DOCTYPE air.frame SYSTEM "a.dtd">',
    b'<!DOCTYPE 1air-frame SYSTEM "a.dtd">',
    b'<!DOCTYPE airframe SYSTEM "a\\"b.dtd">',
    b'<!DOCTYPE airframe SYSTEM "a\\\\">',
    b'<!DOCTYPEairframe SYSTEM"a.dtd">',
    b'<!DOCTYPE\n airframe\n SYSTEM\n "a.dtd"\n>',
    b'<!doctype airframe SYSTEM "a.dtd">',
    b"<!DOCTYPE airframe [ ]>",
    b"<!DOCTYPE airframe [\n<!ELEMENT airframe ANY>\n]>",
    b'<!DOCTYPE airframe SYSTEM "a.dtd"',
]
INSERTS = [
    b"<![CDATA[x]]>", b"<![cdata[x<y]]>", b"<![CData[", b"<!-- c -->", b"<!-- c", b"<?pi x?>",
    b"< a/>", b"<a.b/>", b"<1a/>", b"<-a/>", b"</ a>", b"< /a>", b"&amp;", b"&a.b;", b"&#x41;",
    b"\\", b">", b"/>", b"\x0b",
]  # fmt: skip
_TAG_RE = re.compile(rb"<(/?)([A-Za-z0-9_:.-]+)")
_ATTRIBUTE_RE = re.compile(rb"([ \t\n]+)([A-Za-z0-9_:.-]+)([ \t]*=[ \t]*)([\"'])")
_XML_DECL_RE = re.compile(rb"<\?xml[^>]*\?>\s*")


def _at(draw: st.DrawFn, data: bytes, pattern: re.Pattern[bytes]) -> re.Match[bytes] | None:
    found = list(pattern.finditer(data))
    return draw(st.sampled_from(found)) if found else None


def byte_level(draw: st.DrawFn, data: bytes) -> bytes:
    at = draw(st.integers(0, len(data)))
    byte = bytes([draw(st.sampled_from(BYTES))])
    how = draw(st.sampled_from(["insert", "delete", "replace"]))
    if how == "insert":
        return data[:at] + byte + data[at:]
    return data[:at] + (byte if how == "replace" else b"") + data[at + 1 :]


def token_level(draw: st.DrawFn, data: bytes) -> bytes:
    tokens = scan(data, lossless=True).tokens
    if not len(tokens):
        return data
    token = tokens[draw(st.integers(0, len(tokens) - 1))]
    how = draw(st.sampled_from(["delete", "double", "cut", "insert"]))
    if how == "delete":
        return data[: token.start] + data[token.end :]
    if how == "double":
        return data[: token.end] + data[token.start :]
    if how == "cut":
        return data[: token.end]
    return data[: token.start] + draw(st.sampled_from(INSERTS)) + data[token.start :]


def attribute_level(draw: st.DrawFn, data: bytes) -> bytes:
    match = _at(draw, data, _ATTRIBUTE_RE)
    if match is None:
        return data
    gap, name, equals, quote = match.groups()
    how = draw(st.integers(0, 8))
    if how == 0:
        name = b"1" + name
    elif how == 1:
        name = b"-" + name
    elif how == 2:
        name = name[:1] + b"." + name[1:]
    elif how == 3:
        equals = b"\n="
    elif how == 4:
        quote = b"'" if quote == b'"' else b'"'
    elif how == 5:
        quote = quote + b"\\" + quote
    elif how == 6:
        gap = b""
    elif how == 7:
        name = b""
    else:
        equals = b" "
    return data[: match.start()] + gap + name + equals + quote + data[match.end() :]


def tag_level(draw: st.DrawFn, data: bytes) -> bytes:
    match = _at(draw, data, _TAG_RE)
    if match is None:
        return data
    slash, name = match.groups()
    blank = draw(st.sampled_from([b" ", b"\t", b"\n", b"\r"]))
    how = draw(st.integers(0, 7))
    if how == 0:
        head = b"<" + blank + slash + name
    elif how == 1:
        head = b"<" + slash + blank + name
    elif how == 2:
        head = b"<" + slash + name[:1] + b"." + name[1:]
    elif how == 3:
        head = b"<" + slash + draw(st.sampled_from([b"1", b"-", b"_", b":"])) + name
    elif how == 4:
        head = b"<" + slash + name.upper()
    elif how == 5:
        head = b"<" + name  # an end tag turned into a start tag, or kept
    elif how == 6:
        head = b"<" + b"/" + name  # a start tag turned into an end tag
    else:
        return data[: match.start()] + data[match.end() :]
    return data[: match.start()] + head + data[match.end() :]


def doctype_level(draw: st.DrawFn, data: bytes) -> bytes:
    doctype = draw(st.sampled_from(DOCTYPES))
    begin = data.find(b"<!DOCTYPE")
    if begin >= 0 and draw(st.booleans()):
        end = data.find(b">", begin)
        return data[:begin] + doctype + data[end + 1 if end >= 0 else len(data) :]
    declaration = _XML_DECL_RE.match(data)
    at = declaration.end() if declaration is not None else 0
    return data[:at] + doctype + b"\n" + data[at:]


LEVELS = [byte_level, token_level, attribute_level, tag_level, doctype_level]


@st.composite
def mutants(draw: st.DrawFn) -> bytes:
    """A fixture airframe with one to three mutations, at byte, token, attribute, tag and
    DOCTYPE level."""
    data = draw(st.sampled_from(SEEDS))
    for level in draw(st.lists(st.sampled_from(LEVELS), min_size=1, max_size=3)):
        data = level(draw, data)
    return data


@pytest.fixture(scope="module")
def oracle(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return build(tmp_path_factory, "xmllight_verdict")


def differs(data: bytes, answer: Answer) -> str | None:
    """How airlint reads ``data`` otherwise than xml-light answered, or None: the port's error
    and AL002's first finding (:func:`disagreement`), AL002's verdict on an airframe, the
    scanner's reading (no problem where xml-light reads the file) and the fast path (taken only
    on files xml-light reads)."""
    why = disagreement(data, answer)
    if why is not None:
        return why
    document = scan(data)
    if document.fast and not answer.accepted:
        return "the fast path took a file xml-light rejects"
    if not is_airframe(data):
        return None
    if airlint_accepts(data) != answer.accepted:
        return f"AL002 says {'nothing' if answer.accepted else 'something'}"
    if answer.accepted and document.problems:
        return f"the scanner finds {document.problems[0]}"
    return None


def agree(oracle: Path, folder: Path, examples: int) -> None:
    @settings(max_examples=examples, deadline=None, suppress_health_check=list(HealthCheck))
    @given(mutants())
    def check(data: bytes) -> None:
        path = folder / "mutant.xml"
        path.write_bytes(data)
        (answer,) = answers(oracle, [path])
        assert differs(data, answer) is None, answer.text or "OK"

    check()


def test_mutated_airframes_read_as_xml_light_reads_them(oracle: Path, tmp_path: Path) -> None:
    agree(oracle, tmp_path, 150)


@pytest.mark.slow  # whole-corpus or heavy: the full suite and CI run it
def test_many_mutated_airframes_read_as_xml_light_reads_them(oracle: Path, tmp_path: Path) -> None:
    agree(oracle, tmp_path, 3000)
