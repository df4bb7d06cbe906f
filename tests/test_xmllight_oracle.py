"""AL002, AL006, AL007 and the DTD reader agree with Paparazzi's own parser, xml-light 2.4.

The oracles are built from ``tests/xmllight_verdict.ml`` (the parser alone, DTD off),
``tests/xmllight_prove.ml`` (``Xml.parse_file``: the DTD the DOCTYPE names, proved) and
``tests/xmllight_dtd.ml`` (``Dtd.parse_file`` and ``Dtd.check`` on a DTD) when the
Debian packages ``libxml-light-ocaml-dev ocaml-nox ocaml-findlib`` are installed (``.ci/run``
installs them where it can); otherwise these tests are skipped with a message. The verdicts
recorded in ``test_recorded_verdicts`` are checked without them.
"""

from __future__ import annotations

import os
import random
import re
import shutil
import subprocess
import time
from dataclasses import dataclass
from pathlib import Path

import pytest
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st

from airlint.rules.base import Context, LintOptions
from airlint.rules.file.facts import dtd_proof
from airlint.rules.linting import lint_bytes
from airlint.source.dtd import AttributeDecl, DtdError, ElementDecl, parse_dtd, read_dtd
from airlint.source.scanner import scan
from airlint.source.xmllight import first_error
from tests.conftest import CORPUS, ROOT
from tests.test_dtd_reader import DTD_PROBES

RUN_SEEDS = [int(time.time())] if os.environ.get("AIRLINT_HYPOTHESIS_PROFILE") == "random" else []
"""A seed of this run besides the fixed one, only when new examples are asked for: CI draws the
same variants every time, so that it cannot fail by chance (a failure prints its seed)."""

PROBES: list[tuple[bytes, bool]] = [
    # (file, whether xml-light 2.4 accepts it), as the oracle answered
    (b"<airframe><b/>/></airframe>", False),
    (b"<airframe><b/>/</airframe>", True),
    (b"<airframe>x > y</airframe>", False),
    (b"<airframe>x / y</airframe>", True),
    (b"<airframe>&amp; &foo;</airframe>", True),
    (b"<airframe>a & b</airframe>", False),
    (b"junk<airframe/>", False),
    (b"<airframe/>junk", False),
    (b'<?xml version="1.0"?>\n<!-- c -- d -->\n<airframe/>', True),
    (b"<airframe><!-- x <!-- y --> z --></airframe>", False),
    (b'<airframe b="1"c="2"/>', True),
    (b"<airframe b='1'/>", True),
    (b"<airframe b=1/>", False),
    (b"<airframe></AIRFRAME>", False),
    (b"<airframe><![CDATA[x<y]]></airframe>", True),
    (b'<airframe b="x\ny"/>', True),
    (b'<airframe><set value="$r < 0 && 1"/></airframe>', True),
    (b'<airframe><define name="A" value="\\"x\\""/></airframe>', True),
    (b'<airframe><define name="A" value="1" value="2"/></airframe>', True),
    (b"<airframe><a/ ></airframe>", False),
    (b"<firmware/></airframe>", False),
    (b"\xef\xbb\xbf<airframe/>", True),
]


def airlint_accepts(data: bytes) -> bool:
    """Whether AL002 has nothing to say; files that are XML but not airframes are not its
    concern here (xml-light reads them)."""
    report = lint_bytes(data, "probe.xml", LintOptions(named=False))
    return not [f for f in report.findings if f.code == "AL002"]


@pytest.mark.parametrize(("data", "accepted"), PROBES)
def test_recorded_verdicts(data: bytes, accepted: bool) -> None:
    assert airlint_accepts(data) == accepted


def build(tmp_path_factory: pytest.TempPathFactory, name: str) -> Path:
    """Compile ``tests/<name>.ml`` against xml-light, or skip saying why it cannot be."""
    if shutil.which("ocamlfind") is None:
        pytest.skip(
            "xml-light is not installed (apt-get install libxml-light-ocaml-dev ocaml-nox "
            "ocaml-findlib): the oracle tests are skipped"
        )
    folder = tmp_path_factory.mktemp("xmllight")
    source = folder / "verdict.ml"
    shutil.copy(ROOT / "tests" / f"{name}.ml", source)
    built = subprocess.run(
        [
            "ocamlfind",
            "ocamlopt",
            "-package",
            "xml-light",
            "-linkpkg",
            "verdict.ml",
            "-o",
            "verdict",
        ],
        cwd=folder,
        capture_output=True,
        check=False,
    )
    if built.returncode != 0:
        pytest.skip(f"xml-light could not be built against: {built.stderr.decode()[:200]}")
    return folder / "verdict"


@pytest.fixture(scope="module")
def oracle(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return build(tmp_path_factory, "xmllight_verdict")


@pytest.fixture(scope="module")
def prover(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return build(tmp_path_factory, "xmllight_prove")


@dataclass(frozen=True)
class Answer:
    """What the oracle said of one file: accepted, or rejected with ``Xml.error_msg``,
    ``Xml.line``, ``Xml.range`` and ``Xml.abs_range`` (``kind`` ``xml``), with the text of
    ``Dtd.parse_error`` (``kind`` ``dtd``), or with another exception (``kind`` ``other``)."""

    accepted: bool
    kind: str = ""
    message: str = ""
    line: int = 0
    range: tuple[int, int] = (0, 0)
    abs_range: tuple[int, int] = (0, 0)
    text: str = ""


def parse_answer(line: str) -> Answer:
    if line == "OK":
        return Answer(True)
    fields = line.split("\t")
    if fields[1] == "dtd":
        return Answer(False, "dtd", fields[2].rsplit(" line ", 1)[0], text=fields[2])
    if fields[1] == "other":
        return Answer(False, "other", text=fields[2])
    first, last = (int(n) for n in fields[3].split("-"))
    abs_first, abs_last = (int(n) for n in fields[4].split("-"))
    return Answer(
        False, "xml", fields[1], int(fields[2]), (first, last), (abs_first, abs_last), fields[5]
    )


def answers(oracle: Path, paths: list[Path]) -> list[Answer]:
    result = subprocess.run([str(oracle), *map(str, paths)], capture_output=True, check=True)
    lines = result.stdout.decode("utf-8", "replace").splitlines()
    assert len(lines) == len(paths)
    return [parse_answer(line) for line in lines]


def verdicts(oracle: Path, paths: list[Path]) -> list[bool]:
    return [answer.accepted for answer in answers(oracle, paths)]


_DQ = rb'(?:[^"\\]|\\["\\]|\\(?!["\\]))*'  # xml-light's dq_string: \" and \\ escape
_Q = rb"(?:[^'\\]|\\['\\]|\\(?!['\\]))*"
_QUOTED_LINE_BREAK_RE = re.compile(
    rb'=[ \t]*(?:"' + _DQ + rb"\n" + _DQ + rb"\"|'" + _Q + rb"\n" + _Q + rb"')"
)


def disagreement(data: bytes, answer: Answer) -> str | None:
    """How AL002 and the port of xml-light's lexer differ from the oracle's answer, or None.

    The port must give xml-light's message, line and both ranges exactly. AL002's first
    finding must quote xml-light's message and position, start where xml-light's range does,
    and sit on xml-light's line at its column (columns count characters, xml-light bytes: the
    column is compared on ASCII lines), except where xml-light's line lags because it does not
    count the line breaks inside quoted values (``docs/design/xml-light.md``).
    """
    if answer.kind == "other":
        return f"the oracle raised {answer.text}"
    error = first_error(data)
    if answer.accepted or error is None:
        return None if answer.accepted and error is None else f"port: {error}"
    if answer.kind == "dtd":
        if not error.dtd or error.text() != answer.text:
            return f"port: {error.text()} (dtd {error.dtd})"
    elif (error.message, error.line, error.range, (error.first, error.last), error.text()) != (
        answer.message, answer.line, answer.range, answer.abs_range, answer.text,
    ):  # fmt: skip
        return f"port: {error}"
    report = lint_bytes(data, "probe.xml", LintOptions(named=False))
    quoted = [
        f for f in report.findings if f.code == "AL002" and f.message.startswith("xml-light: ")
    ]
    if len(quoted) != 1:
        return f"{len(quoted)} findings quote xml-light"
    finding = quoted[0]
    where = error.where().replace(" character", ", character", 1)
    if not finding.message.startswith(f"xml-light: {answer.message} ({where}): "):
        return f"message: {finding.message}"
    if answer.kind == "dtd":
        return None
    if finding.start != answer.abs_range[0]:
        return f"start {finding.start}, xml-light {answer.abs_range[0]}"
    if finding.line != answer.line:
        if _QUOTED_LINE_BREAK_RE.search(data, 0, finding.start) is None:
            return f"line {finding.line}, xml-light {answer.line}"
        return None
    line_start = answer.abs_range[0] - answer.range[0]
    if data[line_start : finding.start].isascii() and finding.column != answer.range[0] + 1:
        return f"column {finding.column}, xml-light {answer.range[0]}"
    return None


def test_the_recorded_verdicts_are_the_oracle_s(oracle: Path, tmp_path: Path) -> None:
    paths = []
    for index, (data, _) in enumerate(PROBES):
        path = tmp_path / f"probe{index}.xml"
        path.write_bytes(data)
        paths.append(path)
    assert verdicts(oracle, paths) == [accepted for _, accepted in PROBES]


@pytest.mark.slow  # whole-corpus or heavy: the full suite and CI run it
def test_al002_rejects_what_xml_light_rejects_on_the_corpus_with_its_message(oracle: Path) -> None:
    if not CORPUS.is_dir():
        pytest.skip("the shared Paparazzi corpus is not present")
    paths = sorted(path for path in CORPUS.rglob("*.xml") if path.is_file())
    assert len(paths) > 900
    disagree = []
    rejected = 0
    for path, answer in zip(paths, answers(oracle, paths)):
        data = path.read_bytes()
        rejected += not answer.accepted
        if airlint_accepts(data) != answer.accepted:
            disagree.append((str(path.relative_to(CORPUS)), answer.text or "OK"))
        elif (why := disagreement(data, answer)) is not None:
            disagree.append((str(path.relative_to(CORPUS)), why))
    assert rejected > 0
    assert disagree == []


# -- Generated variants: what the parser rejects ---------------------------------------------

FRAGMENTS = [
    '<define name="A" value="1"/>',
    '<define name="A" value="1"/>/>',  # a stray '/>'
    "stray text",
    "x > y",
    "a && b",
    "&amp; &foo;",
    "<section>",  # unclosed
    "</section>",  # closes nothing
    "<a><b></a></b>",  # misnested
    '<define name="A"value="1"/>',  # attributes glued together
    "<define name='A' value='1'/>",  # single quotes
    '<define name="A" value="x\'y"/>',
    '<define name="A" value="\\"q\\""/>',  # backslash-escaped quotes
    "<define name=A/>",  # unquoted
    '<define name="A/>',  # unterminated value
    "<!-- c -- d -->",
    "<![CDATA[x<y]]>",
    "<a/ >",
    "<SECTION></section>",
    "&#x41; &#65;",  # xml-light reads no hexadecimal reference
    "&a_b;",  # nor an entity name with '_'
    '<define name="A"\n value="1"/>',
    '<define name\n="A"/>',  # a line break before '=': xml-light wants a value there
    '<define name="A" value="x\ny"/>',  # xml-light does not count this line break
    "<!-- c\n d -->",
]
OUTSIDE = [
    "", "", "junk", "<!-- c -->", "<other/>", '<?xml version="1.0"?>', "<![CDATA[x]]>",
    '<!DOCTYPE airframe SYSTEM "a.dtd">',
    "<!DOCTYPE airframe [\n<!ELEMENT airframe ANY>\n<!ATTLIST airframe name CDATA #IMPLIED>\n]>",
    "<!DOCTYPE airframe [ <!-- c --> <!ELEMENT airframe ANY>]>",  # no blank after a comment
    '<!DOCTYPE airframe [<!ENTITY x "y">]>',
    "<!DOCTYPE airframe [<!ELEMENT airframe (a|)*>]>",
]  # fmt: skip


@st.composite
def documents(draw: st.DrawFn) -> bytes:
    before = draw(st.sampled_from(OUTSIDE))
    inside = draw(st.lists(st.sampled_from(FRAGMENTS), max_size=4))
    after = draw(st.sampled_from(OUTSIDE))
    root = draw(st.sampled_from(["airframe", "airframe", ""]))  # "": the root is missing
    body = "\n  ".join(inside)
    middle = f"<{root}>\n  {body}\n</{root}>" if root else body
    return f"{before}\n{middle}\n{after}".encode()


def test_al002_agrees_with_xml_light_on_generated_variants(oracle: Path, tmp_path: Path) -> None:
    @settings(
        max_examples=12,
        deadline=None,
        suppress_health_check=list(HealthCheck),
        phases=[Phase.generate],
    )
    @given(st.lists(documents(), min_size=25, max_size=25))
    def agree(batch: list[bytes]) -> None:
        paths = []
        for index, data in enumerate(batch):
            path = tmp_path / f"g{index}.xml"
            path.write_bytes(data)
            paths.append(path)
        disagree = []
        for data, answer in zip(batch, answers(oracle, paths)):
            if is_airframe(data) and airlint_accepts(data) != answer.accepted:
                disagree.append((data, answer.text or "OK"))
            elif (why := disagreement(data, answer)) is not None:
                disagree.append((data, why))
        assert disagree == []

    agree()


def is_airframe(data: bytes) -> bool:
    """Whether the file's first element is ``<airframe>``. xml-light reads a file of text
    alone, or another root, without complaint; AL002 reports those as not airframes, since the
    build then fails on them (``Xml.tag`` of a text node), so they are not compared here."""
    root = scan(data).root
    return root is not None and root.name == "airframe"


# -- Generated variants: what the prover rejects ---------------------------------------------

QUIRKS_DTD = """<!-- Content models that exercise the prover's greedy matching. -->
<!ELEMENT airframe (description?, (servos|section)+, firmware*, (commands, command_laws)?)>
<!ELEMENT description (#PCDATA)>
<!ELEMENT servos (servo)*>
<!ELEMENT servo EMPTY>
<!ELEMENT section (define?, define)>
<!ELEMENT define EMPTY>
<!ELEMENT firmware (#PCDATA|module)*>
<!ELEMENT module ANY>
<!ELEMENT commands (axis)+>
<!ELEMENT axis EMPTY>
<!ELEMENT command_laws EMPTY>
<!ATTLIST airframe name CDATA #REQUIRED>
<!ATTLIST servo name ID #REQUIRED no NMTOKEN #IMPLIED>
<!ATTLIST define name CDATA #REQUIRED value CDATA #IMPLIED type (int|float) "float">
<!ATTLIST module name CDATA #REQUIRED ref IDREF #IMPLIED>
<!ATTLIST axis name CDATA #FIXED "ROLL">
"""
NAMES = [
    "description", "servos", "servo", "section", "define", "firmware", "module", "commands",
    "axis", "command_laws", "target", "subsystem", "makefile", "linear", "SECTION", "Define",
]  # fmt: skip
ATTRIBUTES = [
    ('name="a"', 4), ('name="b"', 2), ('value="1"', 2), ('type="int"', 1), ('type="x"', 1),
    ('no="3"', 1), ('no="3 4"', 1), ('unit="V"', 1), ('NAME="c"', 1), ('ref="a"', 1),
    ('name="ROLL"', 1), ('board="b"', 1),
]  # fmt: skip
ATTRIBUTE_CHOICES = [text for text, weight in ATTRIBUTES for _ in range(weight)]


@st.composite
def elements(draw: st.DrawFn, depth: int = 0) -> str:
    name = draw(st.sampled_from(NAMES))
    attributes = draw(st.lists(st.sampled_from(ATTRIBUTE_CHOICES), max_size=3, unique=True))
    head = " ".join([name, *attributes])
    children = []
    if depth < 2:
        children = draw(
            st.lists(st.one_of(elements(depth + 1), st.sampled_from(["text", "  "])), max_size=3)
        )
    if not children and draw(st.booleans()):
        return f"<{head}/>"
    return f"<{head}>" + "".join(children) + f"</{name}>"


@st.composite
def proved_documents(draw: st.DrawFn) -> tuple[str, bytes]:
    dtd = draw(st.sampled_from(["old", "v6", "quirks", "inline"]))
    children = draw(st.lists(elements(), max_size=5))
    name = draw(st.sampled_from(['name="q"', "", 'name="q" bogus="1"']))
    body = "\n  ".join(children)
    doctype = f'SYSTEM "{dtd}.dtd"'
    if dtd == "inline":  # the internal subset: xml-light proves against it too
        doctype = "[\n" + QUIRKS_DTD.split("\n", 1)[1] + "]"  # no comment: see the design note
    doc = f"<!DOCTYPE airframe {doctype}>\n<airframe {name}>\n  {body}\n</airframe>\n"
    return dtd, doc.encode()


def first_al006(data: bytes, path: Path) -> str | None:
    """xml-light's message for what AL006 rejects first in the prover's order (findings are
    listed by position, and a missing child is reported at its parent's start tag), or None
    when AL006 has nothing."""
    report = lint_bytes(data, str(path), LintOptions(named=False))
    found = {f.message.rsplit("; xml-light: ", 1)[-1] for f in report.findings if f.code == "AL006"}
    proof = dtd_proof(Context(str(path), scan(data), LintOptions(named=False)))
    if not proof.rejections:
        return None
    first = proof.rejections[0].xml_light
    assert first in found
    return first


@pytest.mark.slow
def test_al006_agrees_with_xml_light_s_prover(prover: Path, tmp_path: Path) -> None:
    dtds = ROOT / "fixtures" / "airframes" / "dtd"
    shutil.copy(dtds / "old" / "airframe.dtd", tmp_path / "old.dtd")
    shutil.copy(dtds / "v6" / "airframe.dtd", tmp_path / "v6.dtd")
    (tmp_path / "quirks.dtd").write_text(QUIRKS_DTD)

    @settings(
        max_examples=20,
        deadline=None,
        suppress_health_check=list(HealthCheck),
        phases=[Phase.generate],
    )
    @given(st.lists(proved_documents(), min_size=25, max_size=25))
    def agree(batch: list[tuple[str, bytes]]) -> None:
        paths = []
        for index, (_, data) in enumerate(batch):
            path = tmp_path / f"p{index}.xml"
            path.write_bytes(data)
            paths.append(path)
        result = subprocess.run([str(prover), *map(str, paths)], capture_output=True, check=True)
        lines = result.stdout.decode().splitlines()
        disagree = []
        for (_, data), path, line in zip(batch, paths, lines):
            if line.startswith("REJECT\tparse"):
                continue  # the parser's verdict is AL002's, tested above
            expected = None if line == "OK" else line.split("\t")[2]
            if first_al006(data, path) != expected:
                disagree.append((data.decode(), line, first_al006(data, path)))
        assert disagree == []

    agree()


def test_the_fixture_dtds_prove_the_fixtures_as_xml_light_does(prover: Path) -> None:
    fixtures = sorted((ROOT / "fixtures" / "airframes").glob("AL00[67]_*.xml"))
    result = subprocess.run([str(prover), *map(str, fixtures)], capture_output=True, check=True)
    for path, line in zip(fixtures, result.stdout.decode().splitlines()):
        assert (line == "OK") == ("_pass" in path.name), (path.name, line)


# -- The DTD reader against xml-light's own (Dtd.parse_file, Dtd.check) ----------------------


@pytest.fixture(scope="module")
def dtd_reader(tmp_path_factory: pytest.TempPathFactory) -> Path:
    return build(tmp_path_factory, "xmllight_dtd")


def _escaped(value: str) -> str:
    """OCaml's ``String.escaped`` of the value's bytes."""
    named = {0x22: '\\"', 0x5C: "\\\\", 0x0A: "\\n", 0x09: "\\t", 0x0D: "\\r", 0x08: "\\b"}
    return "".join(
        named.get(byte, chr(byte) if 32 <= byte < 127 else f"\\{byte:03d}")
        for byte in value.encode("utf-8", "surrogateescape")
    )


def _item(item: ElementDecl | AttributeDecl) -> str:
    if isinstance(item, ElementDecl):
        return f"element {item.written} " + (item.model.written() if item.model else item.kind)
    kind = f"enum({'|'.join(item.values)})" if item.type == "enumeration" else item.type
    default = item.default
    if item.value is not None:
        default = ("fixed:" if default == "fixed" else "default:") + _escaped(item.value)
    return f"attribute {item.written[0]} {item.written[1]} {kind} {default}"


def reader_line(data: bytes) -> str:
    """What the port says of the DTD ``data``, in the words tests/xmllight_dtd.ml prints."""
    items = parse_dtd("t.dtd", data)
    if isinstance(items, DtdError):
        if items.kind == "xml":  # Dtd.parse_file lets the lexer's own exception through
            return "REJECT\tother\tXml_lexer.Error(0)"
        return f"REJECT\tparse\t{items.message}"
    shown = ";".join(_item(item) for item in items)
    read = read_dtd("t.dtd", data)
    if isinstance(read, DtdError):
        return f"REJECT\tcheck\t{read.message}\t{shown}"
    return f"OK\t{shown}"


def dtd_answers(dtd_reader: Path, folder: Path, batch: list[bytes]) -> list[str]:
    paths = []
    for index, data in enumerate(batch):
        path = folder / f"d{index}.dtd"
        path.write_bytes(data)
        paths.append(path)
    result = subprocess.run([str(dtd_reader), *map(str, paths)], capture_output=True, check=True)
    lines = result.stdout.decode("latin-1").splitlines()
    assert len(lines) == len(batch)
    return lines


def dtd_disagreements(dtd_reader: Path, folder: Path, batch: list[bytes]) -> list[object]:
    """The DTDs of ``batch`` on which the port and xml-light differ, each minimized."""
    found: list[object] = []
    for data, line in zip(batch, dtd_answers(dtd_reader, folder, batch)):
        if reader_line(data) != line.encode("latin-1").decode("utf-8", "replace"):
            found.append(minimized(dtd_reader, folder, data))
    return found


def minimized(dtd_reader: Path, folder: Path, data: bytes) -> tuple[bytes, str, str]:
    """A smallest-found DTD on which the port still differs from xml-light (chunks removed
    while the disagreement stays), with both answers."""

    def differs(candidate: bytes) -> bool:
        [line] = dtd_answers(dtd_reader, folder / "min", [candidate])
        return reader_line(candidate) != line.encode("latin-1").decode("utf-8", "replace")

    (folder / "min").mkdir(exist_ok=True)
    size = max(1, len(data) // 2)
    while size >= 1:
        start = 0
        while start < len(data):
            candidate = data[:start] + data[start + size :]
            if candidate != data and differs(candidate):
                data = candidate
            else:
                start += size
        size //= 2
    [line] = dtd_answers(dtd_reader, folder / "min", [data])
    return data, line, reader_line(data)


def test_the_recorded_dtd_verdicts_are_the_oracle_s(dtd_reader: Path, tmp_path: Path) -> None:
    lines = dtd_answers(dtd_reader, tmp_path, [data for data, _ in DTD_PROBES])
    told = [
        "OK" if line.startswith("OK") else line.split("\t")[2] for line in lines
    ]  # an unterminated comment is the lexer's Error 0, EUnterminatedComment
    expected = [
        text if text != "Unterminated comment" else "Xml_lexer.Error(0)" for _, text in DTD_PROBES
    ]
    assert told == expected
    assert dtd_disagreements(dtd_reader, tmp_path, [data for data, _ in DTD_PROBES]) == []


def test_every_dtd_of_the_trees_is_read_as_xml_light_reads_it(
    dtd_reader: Path, tmp_path: Path
) -> None:
    paths = sorted((ROOT / "fixtures").rglob("*.dtd"))
    paths += sorted(CORPUS.parent.parent.rglob("*.dtd")) if CORPUS.is_dir() else []
    assert paths
    batch = [path.read_bytes() for path in paths]
    assert dtd_disagreements(dtd_reader, tmp_path, batch) == []
    assert all(line.startswith("OK") for line in dtd_answers(dtd_reader, tmp_path, batch))


# Generated DTDs: a grammar of what xml-light and XML write, then the mutations the issue's
# fuzz found to matter ('.' in names, PIs, BOMs, blanks after '<!', #DEFAULT, glued keywords,
# names starting with a digit, #PCDATA anywhere, '--' in comments, entities, unclosed strings
# and comments, multi-line declarations).

DTD_NAMES = ["airframe", "a", "b", "Define", "x_1", "1a", "c.d", "sec:tion", "-", "servo"]
DTD_BLANKS = ["", " ", "  ", "\t", "\n", "\r\n ", "\n  "]
DTD_PIECES = [
    "<!ELEMENT", "<!ATTLIST", "<! ELEMENT", "<!--", "-->", "--", '<?xml version="1.0"?>',
    "\ufeff", " ", "\n", "\t", "(", ")", "|", ",", "*", "+", "?", ">", "#PCDATA", "EMPTY",
    "ANY", "CDATA", "ID", "IDREF", "IDREFS", "NMTOKEN", "ENTITY", "#REQUIRED", "#IMPLIED",
    "#FIXED", "#DEFAULT", '"v"', "'w'", '"a\\"b"', '"', "'", "%s;", "a.b", "1x",
    '<!ENTITY % s SYSTEM "/dev/zero">', "<!NOTATION n SYSTEM 'x'>", "<![INCLUDE[", "]]>", "&",
]  # fmt: skip


@st.composite
def content_models(draw: st.DrawFn, names: list[str], depth: int = 0) -> str:
    occur = draw(st.sampled_from(["", "", "?", "*", "+", "*?"]))
    if depth >= 2 or draw(st.booleans()):
        return draw(st.sampled_from([*names, "#PCDATA"])) + occur
    items = draw(st.lists(content_models(names, depth + 1), min_size=1, max_size=3))
    separator = draw(st.sampled_from([",", "|"]))
    blank = draw(st.sampled_from(DTD_BLANKS))
    return "(" + (blank + separator + blank).join(items) + ")" + occur


@st.composite
def element_declaration(draw: st.DrawFn, name: str, names: list[str]) -> str:
    blank = draw(st.sampled_from(DTD_BLANKS[1:]))
    spec = draw(st.sampled_from(["EMPTY", "ANY", "model", "model"]))
    if spec == "model":
        spec = draw(content_models(names))
        spec = spec if spec.startswith("(") else f"({spec})"
    return f"<!ELEMENT{blank}{name}{blank}{spec}>"


@st.composite
def attribute_list(draw: st.DrawFn, name: str) -> str:
    blank = draw(st.sampled_from(DTD_BLANKS[1:]))
    definitions = []
    for attribute in draw(st.lists(st.sampled_from(DTD_NAMES), min_size=1, max_size=3)):
        kind = draw(
            st.sampled_from(["CDATA", "CDATA", "ID", "IDREF", "NMTOKEN", "(p|q)", "( p | 1-q )"])
        )
        default = draw(
            st.sampled_from(["#REQUIRED", "#IMPLIED", '#FIXED "k"', '"d"', "#DEFAULT 'e'"])
        )
        gap = draw(st.sampled_from(DTD_BLANKS))
        definitions.append(f"{blank}{attribute}{blank}{kind}{gap}{default}")
    return f"<!ATTLIST{blank}{name}{''.join(definitions)}>"


@st.composite
def generated_dtds(draw: st.DrawFn) -> bytes:
    """Mostly DTDs that xml-light can use (each name declared once), now and then mutated."""
    names = draw(st.lists(st.sampled_from(DTD_NAMES[1:]), max_size=4, unique=True))
    names.insert(draw(st.integers(0, len(names))), "airframe")
    parts = [draw(element_declaration(name, names)) for name in names]
    for name in draw(st.lists(st.sampled_from(names), max_size=3)):
        parts.insert(draw(st.integers(0, len(parts))), draw(attribute_list(name)))
    if draw(st.integers(0, 3)) == 0:
        comment = draw(st.sampled_from(["<!-- c -->", "<!-- a -- b -->", "<!---->"]))
        parts.insert(draw(st.integers(0, len(parts))), comment)
    text = "".join(draw(st.sampled_from(DTD_BLANKS)) + part for part in parts)
    for _ in range(draw(st.sampled_from([0, 0, 1, 2]))):  # a mutation now and then
        at = draw(st.integers(0, len(text)))
        if draw(st.booleans()):
            text = text[:at] + draw(st.sampled_from(DTD_PIECES)) + text[at:]
        else:
            text = text[:at] + text[at + draw(st.integers(1, 4)) :]
    return text.encode("utf-8")


def test_generated_dtds_are_read_as_xml_light_reads_them(dtd_reader: Path, tmp_path: Path) -> None:
    @settings(
        max_examples=20,
        deadline=None,
        suppress_health_check=list(HealthCheck),
        phases=[Phase.generate],
    )
    @given(st.lists(generated_dtds(), min_size=50, max_size=50))
    def agree(batch: list[bytes]) -> None:
        assert dtd_disagreements(dtd_reader, tmp_path, batch) == []

    agree()


def mutated_dtd(rng: random.Random, base: bytes) -> bytes:
    """``base`` with one to four byte, token or piece mutations."""
    data = bytearray(base)
    for _ in range(rng.randint(1, 4)):
        at = rng.randint(0, len(data))
        operation = rng.randrange(5)
        if operation == 0:
            data[at:at] = rng.choice(DTD_PIECES).encode()
        elif operation == 1:
            del data[at : at + rng.randint(1, 6)]
        elif operation == 2:
            data[at : at + rng.randint(1, 3)] = rng.choice(DTD_PIECES).encode()
        elif operation == 3:
            data[at:at] = bytes([rng.randrange(256)])
        else:  # a declaration moved: duplicates, order
            lines = bytes(data).split(b"\n")
            line = lines.pop(rng.randrange(len(lines)))
            lines.insert(rng.randrange(len(lines) + 1), line)
            data = bytearray(b"\n".join(lines))
    return bytes(data)


@pytest.mark.slow  # thousands of variants: the full suite and CI run it
@pytest.mark.parametrize("seed", [20261223, *RUN_SEEDS])
def test_mutated_real_dtds_are_read_as_xml_light_reads_them(
    dtd_reader: Path, tmp_path: Path, seed: int
) -> None:
    """Real DTDs, mutated; the seed is printed so that a failure can be replayed."""
    print(f"DTD mutation seed: {seed}")
    rng = random.Random(seed)
    bases = [path.read_bytes() for path in sorted((ROOT / "fixtures").rglob("*.dtd"))]
    bases += [QUIRKS_DTD.encode()]
    for _ in range(6):
        batch = [mutated_dtd(rng, rng.choice(bases)) for _ in range(500)]
        assert dtd_disagreements(dtd_reader, tmp_path, batch) == [], f"seed {seed}"


# -- The whole build's DTD stage: Xml.parse_file against AL006/AL007 -------------------------

PIPELINE_CASES: list[tuple[bytes | None, str]] = [
    # (the DTD, or None for none at all; the airframe's body after its DOCTYPE)
    (b'<?xml version="1.0"?>\n<!ELEMENT airframe ANY>\n', '<airframe name="a">\n<x>\n</airframe>'),
    (None, '<airframe name="a">\n<x>\n</airframe>'),  # missing, and a syntax error after
    (b"<!ELEMENT airframe ANY>\n<!-- never closed\n", "<airframe/>"),
    (b"<!ELEMENT airframe (x)*>\n<!ELEMENT x EMPTY>\n<!ATTLIST x name CDATA #REQUIRED>\n",
     '<airframe><x nam="a"/></airframe>'),
    (b"<!ELEMENT airframe (z, b)>\n<!ELEMENT b (y)>\n", "<airframe/>"),
    (b'<!ENTITY % s SYSTEM "/dev/zero">\n%s;\n', "<airframe/>"),
    (b'<?pi <!-- ?>\n<!ENTITY % s SYSTEM "/dev/zero">\n%s;\n<!-- -->\n', "<airframe/>"),
    (b"<!ELEMENT airframe (x?, x)>\n<!ELEMENT x EMPTY>\n", "<airframe><x/></airframe>"),
    (b"<!ELEMENT airframe (#PCDATA, #PCDATA)>\n", "<airframe/>"),
    (b"<!ELEMENT airframe (x)*>\n<!ELEMENT x EMPTY>\n<!ATTLIST x r IDREF #IMPLIED>\n",
     '<airframe><x r="b"/><x r="a"/></airframe>'),
    # an error after the root: xml-light has proved the root before it lexes on
    (b"<!ELEMENT airframe EMPTY>\n", "<airframe><x/></airframe>>"),
    (b"<!ELEMENT airframe EMPTY>\n", "<airframe><x/></airframe>\n<!-- never closed"),
    (b"<!ELEMENT airframe EMPTY>\n", "<airframe><x/></airframe>\n<y/>"),
    (b"<!ELEMENT airframe EMPTY>\n", "<airframe><x/>></airframe>"),
]  # fmt: skip


def whole_tree(root: Path) -> Path:
    (root / "conf" / "modules").mkdir(parents=True)
    (root / "sw").mkdir()
    (root / "conf" / "airframes").mkdir()
    return root / "conf" / "airframes"


def pipeline_disagreement(data: bytes, path: Path, line: str) -> str | None:
    """How airlint's DTD findings differ from what ``Xml.parse_file`` raised first."""
    if scan(data).problems and first_error(data) is None:
        return None  # airlint's reading and xml-light's differ: AL002's, tested above
    report = lint_bytes(data, str(path), LintOptions(named=False))
    dtd = [f for f in report.findings if f.code in ("AL006", "AL007")]
    kind, _, message = line.partition("\t")[2].partition("\t")
    if line == "OK" or (kind == "parse" and not any("XML error" in f.message for f in dtd)):
        return None if not dtd else f"airlint: {dtd[0].message}"  # AL002's, tested above
    if kind == "notfound":
        return None if [f.code for f in dtd] == ["AL007"] else f"airlint: {dtd}"
    checked = any("DTD check error: " in f.message for f in dtd)
    if kind == "prove" or (kind == "dtdcheck" and not checked):  # the root: Dtd.prove's
        told = first_al006(data, path)
        return None if told == message else f"airlint: {told}"
    expected = {
        "dtdparse": f"DTD parse error: {message}",
        "dtdcheck": f"DTD check error: {message}",
        "parse": f"XML error: {message}",
        "other": "Error loading xml file: Is a directory" if "Is a directory" in message else "?",
    }[kind]
    if len(dtd) == 1 and dtd[0].message.endswith(f"; xml-light: {expected}"):
        return None
    return f"airlint: {[f.message for f in dtd]}"


def prove_all(prover: Path, airframes: Path, cases: list[tuple[bytes | None, str]]) -> list[object]:
    paths, datas = [], []
    for index, (dtd, body) in enumerate(cases):
        name = f"d{index}.dtd" if dtd is not None else f"missing{index}.dtd"
        if dtd is not None:
            (airframes / name).write_bytes(dtd)
        data = f'<!DOCTYPE airframe SYSTEM "{name}">\n{body}\n'.encode()
        path = airframes / f"p{index}.xml"
        path.write_bytes(data)
        paths.append(path)
        datas.append(data)
    result = subprocess.run([str(prover), *map(str, paths)], capture_output=True, check=True)
    lines = result.stdout.decode("utf-8", "replace").splitlines()
    found: list[object] = []
    for data, path, line in zip(datas, paths, lines):
        why = pipeline_disagreement(data, path, line)
        if why is not None:
            found.append((data, line, why))
    return found


def test_the_crafted_dtd_cases_stop_the_build_as_xml_light_does(
    prover: Path, tmp_path: Path
) -> None:
    airframes = whole_tree(tmp_path / "pprz")
    (airframes / "folder.dtd").mkdir()
    cases = [*PIPELINE_CASES]
    assert prove_all(prover, airframes, cases) == []
    data = b'<!DOCTYPE airframe SYSTEM ".">\n<airframe/>\n'  # "Is a directory", not missing
    (airframes / "dot.xml").write_bytes(data)
    result = subprocess.run([str(prover), str(airframes / "dot.xml")], capture_output=True)
    line = result.stdout.decode().strip()
    assert "Is a directory" in line
    assert pipeline_disagreement(data, airframes / "dot.xml", line) is None


def test_airframes_against_generated_dtds_stop_the_build_as_xml_light_does(
    prover: Path, tmp_path: Path
) -> None:
    airframes = whole_tree(tmp_path / "pprz")
    bodies = st.sampled_from(
        [
            '<airframe name="a"/>',
            "<airframe><a/><b/></airframe>",
            '<airframe><servo name="s"/><Define value="1"/></airframe>',
            "<airframe>text<a/></airframe>",
            "<airframe>\n<a>\n</airframe>",  # a syntax error after the DOCTYPE
        ]
    )

    @settings(
        max_examples=10,
        deadline=None,
        suppress_health_check=list(HealthCheck),
        phases=[Phase.generate],
    )
    @given(st.lists(st.tuples(generated_dtds(), bodies), min_size=30, max_size=30))
    def agree(batch: list[tuple[bytes | None, str]]) -> None:
        assert prove_all(prover, airframes, batch) == []

    agree()


@pytest.mark.slow  # thousands of variants: the full suite and CI run it
@pytest.mark.parametrize("seed", [20261224, 1798047381, *RUN_SEEDS])
def test_real_airframes_against_mutated_real_dtds_stop_the_build_as_xml_light_does(
    prover: Path, tmp_path: Path, seed: int
) -> None:
    """The fixtures' airframes, now and then mutated, against their DTDs, mutated; the seed is
    printed so that a failure can be replayed."""
    print(f"airframe and DTD mutation seed: {seed}")
    rng = random.Random(seed)
    dtds = [path.read_bytes() for path in sorted((ROOT / "fixtures").rglob("*.dtd"))]
    bodies = [
        re.sub(r"<!DOCTYPE[^>]*>\n", "", path.read_text())
        for path in sorted((ROOT / "fixtures" / "airframes").glob("AL006_*.xml"))
    ]
    airframes = whole_tree(tmp_path / "pprz")
    for _ in range(4):
        batch: list[tuple[bytes | None, str]] = []
        for _ in range(250):
            body = rng.choice(bodies)
            if rng.random() < 0.3:  # a syntax error, or an element or attribute renamed
                at = rng.randrange(len(body))
                body = body[:at] + rng.choice(["<", "</x>", "x", '"', " q", ">"]) + body[at:]
            batch.append((mutated_dtd(rng, rng.choice(dtds)), body))
        assert prove_all(prover, airframes, batch) == [], f"seed {seed}"
