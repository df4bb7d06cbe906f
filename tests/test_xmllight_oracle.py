"""AL002 and AL006 agree with Paparazzi's own parser, xml-light 2.4, on what it rejects.

The oracles are built from ``tests/xmllight_verdict.ml`` (the parser alone, DTD off) and
``tests/xmllight_prove.ml`` (``Xml.parse_file``: the DTD the DOCTYPE names, proved) when the
Debian packages ``libxml-light-ocaml-dev ocaml-nox ocaml-findlib`` are installed (``.ci/run``
installs them where it can); otherwise these tests are skipped with a message. The verdicts
recorded in ``test_recorded_verdicts`` are checked without them.
"""

from __future__ import annotations

import re
import shutil
import subprocess
from dataclasses import dataclass
from pathlib import Path

import pytest
from hypothesis import HealthCheck, Phase, given, settings
from hypothesis import strategies as st

from airlint.rules.base import Context, LintOptions
from airlint.rules.engine import lint_bytes
from airlint.rules.file.reading import dtd_proof
from airlint.source.scanner import scan
from airlint.source.xmllight import first_error
from tests.conftest import CORPUS, ROOT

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
