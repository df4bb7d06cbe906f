"""The DTD reader: xml-light 2.4's own (``Dtd.parse_file``, then ``Dtd.check``), in Python.

The verdicts recorded here are the real library's (tests/xmllight_dtd.ml prints them; the
oracle tests in tests/test_xmllight_oracle.py check them and generated DTDs against it). The
hostile tests show that a DTD can make airlint open nothing but itself: xml-light knows no
entity, so neither does the reader.
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from airlint.rules.base import LintOptions
from airlint.rules.linting import lint_bytes
from airlint.source.dtd import AttributeDecl, DtdError, ElementDecl, parse_dtd, read_dtd
from tests.conftest import CORPUS, FIXTURES

DTD_PROBES: list[tuple[bytes, str]] = [
    # (DTD, what xml-light says of it: "OK" or its first error), as the oracle answered
    (b"<!ELEMENT a EMPTY>\n<!ATTLIST a x (p|q.r) #IMPLIED>",
     "Invalid DTD attribute declaration line 2 character 18"),  # '.' in an enumeration value
    (b"<!ELEMENT a.b EMPTY>", "Invalid DTD element declaration line 1 character 11"),
    (b'<?xml version="1.0"?>\n<!ELEMENT a EMPTY>', "DTD item expected line 1 character 0"),
    (b"\xef\xbb\xbf<!ELEMENT a EMPTY>", "DTD item expected line 1 character 0"),  # a BOM
    (b"<! ELEMENT a EMPTY>", "OK"),
    (b'<!ELEMENT a EMPTY>\n<!ATTLIST a x CDATA #DEFAULT "v">', "OK"),
    (b"<!ELEMENT a EMPTY>\n<!ATTLIST a x CDATA#IMPLIED>", "OK"),
    (b"<!ELEMENT 1a EMPTY>", "OK"),
    (b"<!ELEMENT a (x|#PCDATA)*>\n<!ELEMENT x EMPTY>", "OK"),
    (b"<!ELEMENT a (#PCDATA|x)>\n<!ELEMENT x EMPTY>", "OK"),
    (b"<!-- a -- b -->\n<!ELEMENT a EMPTY>", "OK"),
    (b"<!ELEMENT a (z, b)>\n<!ELEMENT b (y)>",  # the first undeclared name, not the first met
     "Element 'Y' referenced by 'B' is not declared"),
    (b"<!ELEMENT a EMPTY>\n<!ELEMENT a EMPTY>\n<!ELEMENT b (c d)>",  # parsed before checked
     "Invalid DTD element declaration line 3 character 15"),
    (b"<!ELEMENT a\n  (b,\n   c d)>",  # the line of the token, not of the declaration
     "Invalid DTD element declaration line 3 character 5"),
    (b'<!ENTITY % s SYSTEM "/dev/zero">\n%s;', "Invalid DTD tag line 1 character 2"),
    (b'<?pi <!-- ?>\n<!ENTITY % s SYSTEM "/dev/zero">\n%s;\n<!-- -->',
     "DTD item expected line 1 character 0"),
    (b'<!ELEMENT a EMPTY>\n<!ATTLIST a i ID "x">',
     "Attribute 'I' of type ID of element 'A' not defined with implicit value #REQUIRED or "
     "#IMPLIED"),
    (b"<!ELEMENT a EMPTY>\n<!ATTLIST a x CDATA #IMPLIED X CDATA #IMPLIED>",
     "Attribute 'X' of element 'A' defined twice"),
    (b"<!ELEMENT a EMPTY>\n<!ATTLIST b x CDATA #IMPLIED>",
     "Element 'B' needed but is not declared"),
    (b'<!ELEMENT a EMPTY>\n<!ATTLIST a x CDATA "never closed>',
     "Invalid DTD attribute declaration line 2 characters 0-34"),
    (b"<!ELEMENT a (b,c|d)>", "Invalid DTD element declaration line 1 character 16"),
    (b"<!ELEMENT a EMPTY>\n<!ATTLIST a x IDREFS #IMPLIED>",
     "Invalid DTD attribute declaration line 2 character 19"),
    (b"<!ELEMENT a (b)>\n<!ATTLIST b x CDATA #IMPLIED>\n<!ELEMENT b EMPTY>", "OK"),
    (b"<!ELEMENT a EMPTY>\n<!-- never closed", "Unterminated comment"),
]  # fmt: skip


def verdict(data: bytes) -> str:
    """What the reader says of ``data``, as :data:`DTD_PROBES` records it."""
    read = read_dtd("probe.dtd", data)
    return read.message if isinstance(read, DtdError) else "OK"


@pytest.mark.parametrize(("data", "expected"), DTD_PROBES)
def test_recorded_verdicts(data: bytes, expected: str) -> None:
    assert verdict(data) == expected


def test_the_model_is_xml_light_s_tree_as_written() -> None:
    """Groups stay nested as written, a one-item group is its item, and the first operator
    applies first (``c*?+`` is one-or-more of optional zero-or-more)."""
    items = parse_dtd("t.dtd", b"<!ELEMENT a ((b),(c,d)*?+, (e|#PCDATA))>")
    assert not isinstance(items, DtdError)
    [element] = items
    assert isinstance(element, ElementDecl) and element.model is not None
    assert element.model.written() == (
        "seq(tag:b,plus(opt(star(seq(tag:c,tag:d)))),choice(tag:e,pcdata))"
    )


def test_attribute_defaults_and_escapes() -> None:
    items = parse_dtd(
        "t.dtd",
        b'<!ATTLIST a\n  x CDATA #FIXED \'it\\\'s\'\n  y (p|q) #DEFAULT "q"\n  z CDATA "a\\\\b">',
    )
    assert not isinstance(items, DtdError)
    assert all(isinstance(item, AttributeDecl) for item in items)
    found = [(i.name, i.default, i.value, i.line) for i in items if isinstance(i, AttributeDecl)]
    assert found == [("X", "fixed", "it's", 2), ("Y", "none", "q", 3), ("Z", "none", "a\\b", 4)]


@settings(max_examples=300, deadline=None)
@given(
    st.binary(max_size=200)
    | st.text(alphabet="<!>()|,*+?#-' \"\nELMNTAYPCDISQRFXab", max_size=80).map(str.encode)
)
def test_any_bytes_give_a_dtd_or_an_error(data: bytes) -> None:
    read = read_dtd("t.dtd", data)
    if isinstance(read, DtdError):
        assert read.kind in ("parse", "check", "xml") and read.message
    else:
        assert all(name == name.upper() for name in read.elements)


def test_the_dtds_of_paparazzi_trees_are_usable() -> None:
    paths = sorted(FIXTURES.glob("dtd/*/airframe.dtd"))
    paths += sorted(CORPUS.parent.parent.glob("dtd-versions/*.dtd"))
    paths += sorted(CORPUS.rglob("*.dtd")) if CORPUS.is_dir() else []
    assert len(paths) >= 2
    for path in paths:
        read = read_dtd(str(path), path.read_bytes())
        assert not isinstance(read, DtdError), (path, read)
        assert "AIRFRAME" in read.elements


# -- Hostile DTDs ------------------------------------------------------------------------------

ENTITY = b'<!ENTITY % s SYSTEM "{target}">\n%s;\n'
HIDDEN = b'<?pi <!-- ?>\n<!ENTITY % s SYSTEM "{target}">\n%s;\n<!-- -->\n'
"""A parameter entity pointing at ``target``, plain and behind a PI that opens a comment."""


def hostile_tree(root: Path, target: str) -> Path:
    """A whole Paparazzi tree whose DTD declares (and refers to) an external parameter entity
    aimed at ``target``, in each of a few forms, one DTD per airframe."""
    (root / "conf" / "modules").mkdir(parents=True)
    (root / "sw").mkdir()
    airframes = root / "conf" / "airframes"
    airframes.mkdir()
    forms = {
        "entity": ENTITY,
        "hidden": HIDDEN,
        "after": b"<!ELEMENT airframe ANY>\n" + ENTITY,
        "hidden_after": b"<!ELEMENT airframe ANY>\n" + HIDDEN,
    }
    for name, text in forms.items():
        (airframes / f"{name}.dtd").write_bytes(text.replace(b"{target}", target.encode()))
        (airframes / f"{name}.xml").write_bytes(
            f'<!DOCTYPE airframe SYSTEM "{name}.dtd">\n<airframe name="{name}">\n'
            '  <section name="MIXING" prefix="MOTOR_MIXING_">\n'
            '    <define name="NB_MOTOR" value="3"/>\n'
            '    <define name="ROLL_COEF" value="{ 256, -256, -256, 256 }"/>\n'
            "  </section>\n</airframe>\n".encode()
        )
    return airframes


def test_an_external_entity_in_a_dtd_is_never_resolved(tmp_path: Path) -> None:
    airframes = hostile_tree(tmp_path / "pprz", "/dev/zero")
    for path in sorted(airframes.glob("*.xml")):
        report = lint_bytes(path.read_bytes(), str(path), LintOptions())
        found = [f.message for f in report.findings if f.code == "AL006"]
        assert len(found) == 1, (path.name, found)
        expected = "Invalid DTD tag" if "hidden" not in path.name else "DTD item expected"
        assert f"xml-light: DTD parse error: {expected} line " in found[0]


_AUDITED = r"""
import json, os, sys

events = []
sys.addaudithook(
    lambda event, args: events.append(os.fsdecode(args[0]))
    if event == "open" and not isinstance(args[0], int) else None
)
from airlint.cli import main

runs, log = json.loads(sys.argv[1]), sys.argv[2]
statuses = [main(argv) for argv in runs]
with open(log, "w") as handle:
    json.dump({"statuses": statuses, "events": events}, handle)
"""


@pytest.mark.parametrize("target", ["/dev/zero", "fifo", "secret.txt"])
def test_check_and_fix_open_nothing_a_dtd_names(tmp_path: Path, target: str) -> None:
    """In a fresh process with an audit hook: check and fix of the hostile tree finish and
    open no file but the airframes and their DTDs (a FIFO would hang a reader that opened it,
    ``/dev/zero`` would fill its memory)."""
    outside = tmp_path / "outside"
    outside.mkdir()
    if target == "fifo":
        os.mkfifo(outside / "fifo")
    if target != "/dev/zero":
        (outside / "secret.txt").write_text("<!ELEMENT leaked EMPTY>\n")
        target = str(outside / target)
    airframes = hostile_tree(tmp_path / "pprz", target)
    runs = [
        ["check", "--isolated", "-j", "1", str(airframes)],
        ["fix", "--isolated", "--unsafe-fixes", str(airframes)],
    ]
    log = tmp_path / "audit.json"
    done = subprocess.run(
        [sys.executable, "-c", _AUDITED, json.dumps(runs), str(log)],
        cwd=tmp_path,
        capture_output=True,
        timeout=600,  # a guard against a hang, which is the failure: not a timing assertion
    )
    assert done.returncode == 0, done.stderr.decode(errors="replace")
    record = json.loads(log.read_text())
    assert record["statuses"] == [1, 1]
    opened = {os.path.realpath(os.path.join(tmp_path, path)) for path in record["events"]}
    assert os.path.realpath(target) not in opened
    assert not [path for path in opened if path.startswith(str(outside.resolve()) + os.sep)]
    inside = {p for p in opened if p.startswith(str((tmp_path / "pprz").resolve()) + os.sep)}
    assert {os.path.realpath(p) for p in airframes.glob("*.dtd")} <= inside
    assert b"leaked" not in done.stdout + done.stderr


def test_a_dtd_that_is_a_special_file_is_not_read(tmp_path: Path) -> None:
    """A DTD path naming a FIFO is refused before it is opened; a directory fails as it
    fails in xml-light ("Is a directory")."""
    airframes = hostile_tree(tmp_path / "pprz", "/dev/zero")
    os.mkfifo(airframes / "fifo.dtd")
    (airframes / "folder.dtd").mkdir()
    messages = {}
    for name in ("fifo", "folder"):
        path = airframes / f"{name}.xml"
        data = f'<!DOCTYPE airframe SYSTEM "{name}.dtd">\n<airframe name="a"/>\n'.encode()
        report = lint_bytes(data, str(path), LintOptions())
        [messages[name]] = [f.message for f in report.findings if f.code in ("AL006", "AL007")]
    assert "not a regular file" in messages["fifo"] and "xml-light:" not in messages["fifo"]
    assert messages["folder"].endswith("xml-light: Error loading xml file: Is a directory")
