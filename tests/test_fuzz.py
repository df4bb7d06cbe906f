"""Fuzzing with hypothesis: mutated airframes and random bytes through scanner, model, rules,
suppressions, reporters and the fixer.

Properties, for any input whatsoever:

* nothing raises;
* scanning is lossless: the tokens cover every byte, in order, and join to the input;
* the input ends in findings or a clear error: an empty file, one that Paparazzi's parser
  rejects or whose root is not ``<airframe>`` has AL002; one that strict XML parsers reject has
  AL001 or AL002;
* every finding and every fix edit lies inside the file;
* a fix changes bytes only inside its edit spans, its result re-scans losslessly, and it never
  makes a readable airframe unreadable.

The number of examples is small by default so that this file runs in well under 30 s in CI; set
``AIRLINT_FUZZ_EXAMPLES`` (e.g. ``AIRLINT_FUZZ_EXAMPLES=5000``) to fuzz longer on demand.
Inputs that once crashed airlint are kept as ``fixtures/airframes/crash_*.xml`` and replayed.
"""

from __future__ import annotations

import io
import os
import re
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from airlint.fixes.loop import FixOptions, fix_bytes
from airlint.fixes.pieces import splice
from airlint.model.airframe import build, law_references
from airlint.model.coefs import evaluate
from airlint.reporters import FORMATS, get
from airlint.reporters.result import RunResult
from airlint.rules.base import LintOptions
from airlint.rules.file.facts import OTHER_DOCUMENTS
from airlint.rules.linting import FileReport, lint_bytes
from airlint.rules.suppressions import apply as apply_suppressions
from airlint.source.scanner import scan
from airlint.source.xmlcheck import first_error
from airlint.source.xmllight import first_error as xml_light_error
from tests.conftest import FIXTURES, ROOT, assert_only_inside_edits

EXAMPLES = int(os.environ.get("AIRLINT_FUZZ_EXAMPLES", "150"))
FUZZ = settings(
    max_examples=EXAMPLES,
    deadline=None,
    suppress_health_check=[HealthCheck.too_slow, HealthCheck.data_too_large],
    derandomize="AIRLINT_FUZZ_EXAMPLES" not in os.environ,  # CI: the same examples every run
    database=None,
)

SEEDS = sorted(path for path in FIXTURES.glob("*.xml") if not path.name.startswith("crash_"))
SEED_BYTES = [path.read_bytes() for path in SEEDS]
CRASHES = sorted(FIXTURES.glob("crash_*.xml"))

XMLISH = [
    b"<",
    b">",
    b"/>",
    b"</",
    b"<!--",
    b"-->",
    b"--",
    b"<![CDATA[",
    b"]]>",
    b"<?",
    b"?>",
    b"<?xml version='1.0' encoding='latin-1'?>",
    b"<?xml version='1.0' encoding='x-none'?>",
    b'<?xml version="1.0" encoding="shift_jis"?>',
    b"<?xml encoding='idna'?>",
    b"<?xml encoding='utf-16'?>",
    b"<!DOCTYPE airframe [",
    b"<!ENTITY a 'b'>",
    b"]>",
    b"[",
    b"]",
    b'"',
    b"'",
    b"\\",
    b'\\"',
    b"&",
    b"&amp;",
    b"&lt;",
    b"&#0;",
    b"=",
    b" ",
    b"\n",
    b"\r",
    b"\r\n",
    b"\t",
    b"\x00",
    b"\xff",
    b"\xe9",
    b"\xef\xbb\xbf",
    b"\xc3\xa9",
    b"\xe2\x82",
    b"<airframe>",
    b"</airframe>",
    b"<airframe name='x'>",
    b"<section ",
    b"</section>",
    b'<section name="MIXING" prefix="MOTOR_MIXING_">',
    b'prefix="SUPERVISION_"',
    b"<define ",
    b'<define name="TYPE" value="QUAD_X"/>',
    b'name="',
    b'value="',
    b"<servos>",
    b"</servos>",
    b'<servo name="FRONT" no="0" min="0" neutral="1" max="2"/>',
    b"<command_laws>",
    b'<set servo="FRONT" value="motor_mixing.commands[0]"/>',
    b"<include href='",
    b"$AC_ID",
    b"motor_mixing.commands[",
    b"actuators_pprz[",
    b"<!-- airlint: disable=AL101 -->",
    b"<!-- noqa -->",
    b"<firmware name='rotorcraft'>",
    b"<module name='motor_mixing'/>",
]
COEF_TOKENS = [
    b"0",
    b"-0",
    b"1",
    b"256",
    b"-256",
    b"181",
    b"-128",
    b"1e999",
    b"-1e999",
    b"1e-999",
    b"nan",
    b"inf",
    b"(",
    b")",
    b"*",
    b"/",
    b"/0",
    b"+",
    b"-",
    b"--",
    b"MAX_PPRZ",
    b"MOTOR_MIXING_SCALE",
    b"\xb9",
    b"\xc2\xb2",
    b"\xd9\xa1",
    b"\xef\xbc\x91",  # digits str.isdigit() likes and int() may not
    b"SCALE",
    b"0.5",
    b"1.",
    b".5",
    b"9" * 40,
    b"0x10",
    b"1f",
    b"",
    b" ",
    b",",
    b"{",
    b"}",
    b'"',
]
_ARRAY_RE = re.compile(rb"\{[^{}\"']*\}")


@st.composite
def mutated_airframes(draw: st.DrawFn) -> bytes:
    """A bundled fixture with a few mutations: byte flips, XML-ish insertions, truncations,
    duplicated, deleted or swapped lines, and edits of coefficient arrays."""
    data = bytearray(draw(st.sampled_from(SEED_BYTES)))
    for _ in range(draw(st.integers(1, 6))):
        kind = draw(
            st.sampled_from(
                ["flip", "insert", "delete", "truncate", "lines", "coef", "coef", "coef"]
            )
        )
        size = len(data)
        if kind == "flip" and size:
            at = draw(st.integers(0, size - 1))
            data[at] ^= 1 << draw(st.integers(0, 7))
        elif kind == "insert":
            at = draw(st.integers(0, size))
            data[at:at] = draw(st.sampled_from(XMLISH)) * draw(st.integers(1, 3))
        elif kind == "delete" and size:
            at = draw(st.integers(0, size - 1))
            del data[at : at + draw(st.integers(1, 16))]
        elif kind == "truncate" and size:
            del data[draw(st.integers(0, size - 1)) :]
        elif kind == "lines":
            data = bytearray(_mutate_lines(draw, bytes(data)))
        elif kind == "coef":
            data = bytearray(_mutate_array(draw, bytes(data)))
    return bytes(data)


def _mutate_lines(draw: st.DrawFn, data: bytes) -> bytes:
    lines = data.splitlines(keepends=True)
    if not lines:
        return data
    at = draw(st.integers(0, len(lines) - 1))
    operation = draw(st.sampled_from(["duplicate", "delete", "swap", "repeat"]))
    if operation == "duplicate":
        lines.insert(at, lines[at])
    elif operation == "delete":
        del lines[at]
    elif operation == "swap":
        other = draw(st.integers(0, len(lines) - 1))
        lines[at], lines[other] = lines[other], lines[at]
    else:
        lines[at:at] = [lines[at]] * draw(st.integers(2, 40))
    return b"".join(lines)


def _mutate_array(draw: st.DrawFn, data: bytes) -> bytes:
    """Edit one ``{ ... }`` initialiser: change, add, drop or garble entries, or its braces."""
    arrays = list(_ARRAY_RE.finditer(data))
    if not arrays:
        return data
    match = draw(st.sampled_from(arrays))
    entries = match.group()[1:-1].split(b",")
    operation = draw(st.sampled_from(["set", "add", "drop", "garble", "braces", "many"]))
    at = draw(st.integers(0, len(entries) - 1))
    token = draw(st.sampled_from(COEF_TOKENS))
    if operation == "set":
        entries[at] = b" " + token
    elif operation == "add":
        entries.insert(at, b" " + token)
    elif operation == "drop":
        del entries[at]
    elif operation == "garble":
        entries[at] = entries[at] + token + draw(st.sampled_from(COEF_TOKENS))
    elif operation == "many":
        entries = entries * draw(st.integers(2, 30))
    inner = b",".join(entries)
    if operation == "braces":
        text = draw(st.sampled_from([b"{" + inner, inner + b"}", b"{{" + inner + b"}", inner]))
    else:
        text = b"{" + inner + b"}"
    return data[: match.start()] + text + data[match.end() :]


xml_soup = st.lists(st.sampled_from(XMLISH + COEF_TOKENS), max_size=80).map(b"".join)


# --- the properties -----------------------------------------------------------------------


def assert_lossless(data: bytes) -> None:
    document = scan(data)
    cursor = 0
    for token in document.tokens:
        assert token.start == cursor and token.end > token.start
        cursor = token.end
    assert cursor == len(data)
    assert b"".join(data[token.start : token.end] for token in document.tokens) == data


def assert_inside(data: bytes, report: FileReport) -> None:
    for finding in report.findings:
        assert 0 <= finding.start <= finding.end <= len(data), finding
        assert finding.line >= 1 and finding.column >= 1
        assert (finding.end_line, finding.end_column) >= (finding.line, finding.column)
        assert finding.message and "\n" not in finding.message
        if finding.fix is not None:
            for edit in finding.fix.edits:
                assert 0 <= edit.start <= edit.end <= len(data), finding


def assert_findings_or_clear_error(data: bytes, report: FileReport) -> None:
    codes = {finding.code for finding in report.findings}
    document = scan(data)
    root = document.root
    if not data.strip() or document.problems or root is None or root.name != "airframe":
        other = root is not None and root.name in OTHER_DOCUMENTS and not document.problems
        if other and xml_light_error(data) is None:  # another Paparazzi document: skipped
            assert report.skipped and not codes
        else:
            assert "AL002" in codes
        return
    if first_error(data) is not None:
        assert "AL001" in codes


def assert_fix_properties(data: bytes, unsafe: bool) -> None:
    outcome = fix_bytes(data, "fuzz.xml", FixOptions(unsafe=unsafe))
    assert outcome.original == data
    if outcome.error is not None:  # a clear one-line reason, and nothing changed
        assert outcome.error.strip() and "\n" not in outcome.error
        assert outcome.data == data
        return
    assert splice(data, outcome.changes) == outcome.data
    assert_only_inside_edits(data, outcome.data, outcome.changes)
    assert_lossless(outcome.data)
    if outcome.changed and not scan(data).problems:
        assert not scan(outcome.data).problems  # a fix never breaks what xml-light read


def run_pipeline(data: bytes) -> None:
    """Everything airlint does with one file's bytes; asserts every property."""
    assert_lossless(data)
    document = scan(data)
    airframe = build(document)
    law_references(airframe)
    for named in (True, False):
        report = lint_bytes(data, "fuzz.xml", LintOptions(named=named))
        assert_inside(data, report)
        if named:
            assert_findings_or_clear_error(data, report)
            suppressed = apply_suppressions(report, LintOptions())
            assert_inside(data, suppressed)
            render_all(suppressed)
    assert_fix_properties(data, unsafe=False)
    assert_fix_properties(data, unsafe=True)


def render_all(report: FileReport) -> None:
    result = RunResult([report])
    for name in FORMATS:
        stream = io.StringIO()
        get(name)(result, stream, False)


# --- the fuzz tests -------------------------------------------------------------------------


@pytest.mark.slow
@FUZZ
@given(mutated_airframes())
def test_mutated_airframes(data: bytes) -> None:
    run_pipeline(data)


@pytest.mark.slow
@FUZZ
@given(st.binary(max_size=1500))
@example(b"")
@example(b"\xef\xbb\xbf")
@example(b"<")
@example(b"<airframe")
@example(b"<airframe/>")
def test_random_bytes(data: bytes) -> None:
    run_pipeline(data)


@pytest.mark.slow
@FUZZ
@given(xml_soup)
def test_xml_token_soup(data: bytes) -> None:
    run_pipeline(data)


@FUZZ
@given(st.binary(max_size=20_000))
def test_scanner_is_lossless_on_arbitrary_bytes(data: bytes) -> None:
    assert_lossless(data)


@FUZZ
@given(st.lists(st.sampled_from(XMLISH + COEF_TOKENS), max_size=400).map(b"".join))
def test_scanner_is_lossless_on_token_soup(data: bytes) -> None:
    assert_lossless(data)


# --- crashes found so far, replayed ---------------------------------------------------------


@pytest.mark.parametrize("path", CRASHES, ids=lambda path: path.stem)
def test_crash_fixture(path: Path) -> None:
    run_pipeline(path.read_bytes())


def test_crash_unary_minus_gives_findings() -> None:
    """Thousands of unary signs once raised RecursionError in the coefficient evaluator."""
    data = (FIXTURES / "crash_unary_minus.xml").read_bytes()
    report = lint_bytes(data, "crash_unary_minus.xml")
    assert report.findings

    assert evaluate(b"-" * 100_001 + b"1", lambda name: None) == -1.0
    assert evaluate(b"-" * 100_000 + b"1", lambda name: None) == 1.0
    assert evaluate(b"+-" * 50_000 + b"(2)", lambda name: None) == 2.0


@pytest.mark.parametrize(
    "encoding",
    [
        "ISO-4429-1",
        "x",
        "shift_jis",
        "utf-7",
        "utf-32",
        "rot13",
        "base64",
        "idna",
        "punycode",
        "undefined",
        "utf-16",
        "cp037",
        "cp1252",
    ],
)
def test_any_declared_encoding_gives_a_finding_not_a_crash(encoding: str) -> None:
    """expat raised LookupError, ValueError or UnicodeError (not ExpatError) for encodings that
    Python does not know or cannot hand to it; found by the atheris harness."""
    data = (
        f'<?xml version="1.0" encoding="{encoding}"?>\n<airframe name="caf\xe9">\n'
        '  <section name="MIXING" prefix="MOTOR_MIXING_">\n'
        '    <define name="TYPE" value="QUAD_X"/>\n  </section>\n</airframe>\n'
    ).encode("latin-1")
    error = first_error(data)
    assert error is None or (error[1] and "\n" not in error[1])
    run_pipeline(data)


def test_crash_superscript_type_is_an_unknown_type() -> None:
    """TYPE "\u00b9" (Latin-1 B9): str.isdigit() said yes, int() raised; found by atheris."""
    data = (FIXTURES / "crash_superscript_type.xml").read_bytes()
    report = lint_bytes(data, "crash_superscript_type.xml")
    assert [finding.code for finding in report.findings] == ["AL104"]


def test_crash_superscript_servo_number_is_not_a_channel() -> None:
    """A servo ``no="\u00b9"`` in a legacy airframe: the SUPERVISION_ migration's int() raised,
    and ``airlint check`` of a folder holding the file stopped there; found by atheris."""
    data = (FIXTURES / "crash_superscript_servo.xml").read_bytes()
    report = lint_bytes(data, "crash_superscript_servo.xml")
    assert "AL109" in {finding.code for finding in report.findings}


def test_crash_unknown_encoding_is_reported() -> None:
    data = (FIXTURES / "crash_unknown_encoding.xml").read_bytes()
    report = lint_bytes(data, "crash_unknown_encoding.xml")
    assert [finding.code for finding in report.findings] == ["AL001"]
    assert "ISO-4429-1" in report.findings[0].message


def test_deep_parentheses_are_refused_not_recursed() -> None:

    assert evaluate(b"(" * 100_000 + b"1" + b")" * 100_000, lambda name: None) is None
    assert evaluate(b"(" * 10 + b"-1" + b")" * 10, lambda name: None) == -1.0


# --- the atheris harness's fallback loop -----------------------------------------------------


@pytest.mark.slow
def test_fuzz_harness_fallback_loop_runs() -> None:
    """``fuzz/fuzz_lint.py`` without atheris: a plain random loop, for a few seconds."""
    harness = ROOT / "fuzz" / "fuzz_lint.py"
    done = subprocess.run(
        [
            sys.executable,
            str(harness),
            "--no-atheris",
            "--iterations",
            "300",
            "--seconds",
            "4",
            "--seed",
            "1",
        ],
        capture_output=True,
        timeout=300,
        cwd=ROOT,
    )
    assert done.returncode == 0, done.stderr.decode(errors="replace")
    assert b"fuzz_lint: " in done.stdout and b"inputs, no crash" in done.stdout
