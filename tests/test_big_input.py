"""Big and odd input: a 50 MB airframe, 100 000 nested elements, 10 000 motors, megabyte lines.

Each runs without RecursionError, in memory bounded by a multiple of the input size (tracemalloc
peak), and in linear time. The suite makes no timing assertion: linearity is shown by counting
work (tokens, Python lines executed, bytes decoded, read-backs computed) at one size and at
twice that size. ``bench/bench_scaling.py`` measures the times at 1x, 2x and 4x sizes.
"""

from __future__ import annotations

import io
import math
import sys
import tracemalloc
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from types import FrameType
from typing import Any, Callable

import pytest
from hypothesis import example, given, settings
from hypothesis import strategies as st

import airlint
from airlint.analysis import judgements
from airlint.fixes.loop import FixOptions, fix_bytes
from airlint.math import mixmath
from airlint.model.airframe import Airframe, build
from airlint.reporters import get
from airlint.reporters.result import RunResult
from airlint.rules.linting import FileReport, lint_bytes
from airlint.source import text as source_text
from airlint.source.scanner import scan

pytestmark = pytest.mark.slow

MB = 1_000_000
PACKAGE = str(Path(airlint.__file__).resolve().parent)


@contextmanager
def peak_memory() -> Iterator[list[int]]:
    """Measure the tracemalloc peak of the block; the value is in the yielded list."""
    result: list[int] = []
    tracemalloc.start()
    try:
        yield result
    finally:
        result.append(tracemalloc.get_traced_memory()[1])
        tracemalloc.stop()


def python_work(function: Callable[[], Any]) -> int:
    """How many lines of airlint's own Python code ``function`` executes: a measure of work
    that does not depend on the machine's speed."""
    count = 0
    cache: dict[str, bool] = {}

    def tracer(frame: FrameType, event: str, arg: Any) -> Callable[..., Any] | None:
        nonlocal count
        filename = frame.f_code.co_filename
        inside = cache.get(filename)
        if inside is None:
            inside = cache[filename] = filename.startswith(PACKAGE)
        if not inside:
            return None
        if event == "line":
            count += 1
        return tracer

    previous = sys.gettrace()
    sys.settrace(tracer)
    try:
        function()
    finally:
        sys.settrace(previous)
    return count


def assert_linear(work: Callable[[int], int], size: int) -> None:
    """Doubling the size at most doubles the work (plus a little for constant costs)."""
    small, large = work(size), work(2 * size)
    assert small > 0
    assert large <= 2.2 * small, f"work {small} at size {size}, {large} at {2 * size}"


# --- a 50 MB airframe ------------------------------------------------------------------------

MIXING = b"""  <section name="MIXING" prefix="MOTOR_MIXING_">
    <define name="NB_MOTOR" value="6"/>
    <define name="SCALE" value="256"/>
    <define name="ROLL_COEF" value="{ 181, -181, -181, 181 }"/>
    <define name="PITCH_COEF" value="{ 181, 181, -181, -181 }"/>
    <define name="YAW_COEF" value="{ -128, 128, -128, 128 }"/>
    <define name="THRUST_COEF" value="{ 256, 256, 256, 256 }"/>
  </section>
"""


def big_airframe(size: int) -> bytes:
    """An airframe of about ``size`` bytes: a mixing table with one error (AL101), 1 MB of
    sections, the rest in a description, comments and one long define value."""
    dense_unit = (
        b'  <section name="S" prefix="S_">\n'
        + b'    <define name="GAIN" value="12.5" unit="m"/>\n' * 8
        + b"  </section>\n"
    )
    dense = dense_unit * (min(MB, size // 10) // len(dense_unit))
    rest = max(size - len(dense) - 1000, 0)
    text_line = b"A long description of a long airframe, with <b>markup</b> &amp; entities.\n"
    description = text_line * (rest // 3 // len(text_line))
    comment = b"  <!-- " + b"c" * 65_000 + b" -->\n"
    comments = comment * (rest // 3 // len(comment))
    blob = b"x" * max(rest - len(description) - len(comments), 0)
    return (
        b'<?xml version="1.0"?>\n<airframe name="big">\n'
        + MIXING
        + dense
        + b"  <description>\n"
        + description
        + b"  </description>\n"
        + comments
        + b'  <section name="BLOB"><define name="DATA" value="'
        + blob
        + b'"/></section>\n'
        + b"</airframe>\n"
    )


def test_fifty_megabyte_airframe() -> None:
    data = big_airframe(50 * MB)
    assert len(data) >= 49 * MB
    lint_bytes(big_airframe(100_000), "warm.xml")
    with peak_memory() as peak:
        report = lint_bytes(data, "big.xml")
    assert [finding.code for finding in report.findings] == ["AL101"]
    assert report.document is not None
    tokens = report.document.tokens
    assert tokens[0].start == 0 and tokens[-1].end == len(data)
    assert all(a.end == b.start for a, b in zip(tokens, tokens[1:]))
    assert peak[0] < 8 * len(data), f"peak {peak[0] / MB:.0f} MB for {len(data) / MB:.0f} MB"


def test_big_airframe_work_is_linear() -> None:
    def tokens(size: int) -> int:
        return len(scan(big_airframe(size)).tokens)

    assert_linear(tokens, 2 * MB)
    assert_linear(
        lambda size: python_work(lambda: lint_bytes(big_airframe(size), "b.xml")), 200_000
    )


# --- 100 000 nested elements ------------------------------------------------------------

DEPTH = 100_000


def nested(depth: int, close: bytes = b"</a>") -> bytes:
    """``depth`` nested elements inside the firmware of an airframe, closed by ``close``."""
    return (
        b'<airframe name="deep">\n<firmware name="rotorcraft">'
        + b"<a>" * depth
        + b'<module name="motor_mixing"/>'
        + close * depth
        + b"</firmware>\n"
        + MIXING
        + b"</airframe>\n"
    )


def test_hundred_thousand_nested_elements() -> None:
    data = nested(DEPTH)
    with peak_memory() as peak:
        report = lint_bytes(data, "deep.xml")
    assert [finding.code for finding in report.findings] == ["AL101"]
    assert report.airframe is not None
    assert [module.name for module in report.airframe.modules] == ["motor_mixing"]
    root = report.airframe.root
    assert root is not None and sum(1 for _ in root.iter()) == DEPTH + 10
    assert peak[0] < 400 * len(data)
    outcome = fix_bytes(data, "deep.xml", FixOptions())
    assert outcome.error is None and outcome.changed  # the safe fix: NB_MOTOR 6 -> 4
    assert outcome.data == data.replace(b'"NB_MOTOR" value="6"', b'"NB_MOTOR" value="4"')


@pytest.mark.parametrize(
    "close",
    [b"</a>", b"</b>", b"", b"</a   >", b"</firmware>"],
    ids=["closed", "stray", "unclosed", "spaced", "outer"],
)
def test_nesting_depth_never_recurses(close: bytes) -> None:
    data = nested(DEPTH, close)
    report = lint_bytes(data, "deep.xml")
    assert report.findings
    assert len([f for f in report.findings if f.code == "AL002"]) <= 5
    assert all(len(f.message) < 1000 for f in report.findings)  # not every open element named
    build(scan(data))


@pytest.mark.parametrize(
    "close",
    [b"</a>", b"</b>", b"", b"</firmware>"],
    ids=["closed", "stray", "unclosed", "outer"],
)
def test_nesting_work_is_linear(close: bytes) -> None:
    """End tags were matched against a list of all open names: O(depth) each, O(n^2) in all;
    and each stray end tag after one that closed them all, against a list of those it closed."""
    assert_linear(lambda depth: python_work(lambda: scan(nested(depth, close))), 5_000)


# --- 10 000 motors ---------------------------------------------------------------------

MOTORS = 10_000


def many_motors(count: int, typo: bool = True) -> bytes:
    """A table of ``count`` motors on a ring, with servos and command laws for each; with
    ``typo`` roll entries have the wrong sign (one in a small table, one in twenty in a big
    one, which also gets uneven yaw entries that no layout explains), so that ROLL_COEF does
    not sum to 0."""
    table = mixmath.compute_table(
        [math.cos(2 * math.pi * i / count) for i in range(count)],
        [math.sin(2 * math.pi * i / count) for i in range(count)],
        [1 if i % 2 else -1 for i in range(count)],
        "paparazzi",
        256,
        "3dof",
    )
    roll, yaw = list(table.roll), list(table.yaw)
    if typo:
        positive = [i for i, value in enumerate(roll) if value > 50]
        for index in positive[: 1 if count <= 32 else count // 20]:
            roll[index] = -roll[index]
        if count > 32:
            yaw[::7] = [value // 2 for value in yaw[::7]]

    def array(values: Any) -> str:
        return "{ " + ", ".join(str(value) for value in values) + " }"

    servos = "".join(
        f'    <servo name="M{i}" no="{i}" min="1000" neutral="1100" max="1900"/>\n'
        for i in range(count)
    )
    laws = "".join(
        f'    <set servo="M{i}" value="motor_mixing.commands[{i}]"/>\n' for i in range(count)
    )
    return (
        '<airframe name="many">\n'
        '  <firmware name="rotorcraft"><module name="motor_mixing"/></firmware>\n'
        f'  <servos driver="Pwm">\n{servos}  </servos>\n'
        "  <command_laws>\n"
        '    <call fun="motor_mixing_run(autopilot_get_motors_on(),FALSE,values)"/>\n'
        f"{laws}  </command_laws>\n"
        '  <section name="MIXING" prefix="MOTOR_MIXING_">\n'
        f'    <define name="NB_MOTOR" value="{count}"/>\n'
        '    <define name="SCALE" value="256"/>\n'
        f'    <define name="ROLL_COEF" value="{array(roll)}"/>\n'
        f'    <define name="PITCH_COEF" value="{array(table.pitch)}"/>\n'
        f'    <define name="YAW_COEF" value="{array(yaw)}"/>\n'
        f'    <define name="THRUST_COEF" value="{array(table.thrust)}"/>\n'
        "  </section>\n</airframe>\n"
    ).encode()


@pytest.fixture
def read_backs(monkeypatch: pytest.MonkeyPatch) -> list[int]:
    """Record the motor count of every implied layout (the read-back's, and each repair
    candidate's, one at a time or in a stack) the geometry rules compute, none of them kept
    from an earlier test (a table is judged once per process)."""
    calls: list[int] = []
    original, stacked = mixmath.implied_layout, mixmath.implied_layouts

    def counting(*args: Any, **kwargs: Any) -> mixmath.ImpliedLayout:
        calls.append(len(args[0]))
        return original(*args, **kwargs)

    def counting_stack(tables: Sequence[mixmath.Table]) -> list[mixmath.ImpliedLayout | None]:
        calls.extend(table.nb_motor for table in tables)
        return stacked(tables)

    monkeypatch.setattr(mixmath, "implied_layout", counting)
    monkeypatch.setattr(mixmath, "implied_layouts", counting_stack)
    judgements._read_back.cache_clear()
    judgements._implied.cache_clear()
    return calls


def test_ten_thousand_motors(read_backs: list[int]) -> None:
    data = many_motors(MOTORS)
    lint_bytes(many_motors(8), "warm.xml")
    read_backs.clear()
    with peak_memory() as peak:
        report = lint_bytes(data, "many.xml")
    assert peak[0] < 100 * len(data)
    coupling = [finding for finding in report.findings if finding.code == "AL202"]
    assert len(coupling) == 1
    # the skipped search is visible in the message
    assert "no single-entry repair was searched" in coupling[0].message
    assert f"{MOTORS} motors" in coupling[0].message
    # the read-back is computed a bounded number of times, not once per motor
    assert 1 <= len(read_backs) <= 4, read_backs


def test_small_tables_still_get_the_single_entry_repair(read_backs: list[int]) -> None:
    report = lint_bytes(many_motors(8), "eight.xml")
    coupling = [finding for finding in report.findings if finding.code == "AL202"]
    # the negated rotor 5 and its mirror image of the same spin, rotor 3, are alternatives
    assert len(coupling) == 1 and "one of ROLL_COEF[3] = 181, ROLL_COEF[5] = 181" in (
        coupling[0].message
    )
    assert len(read_backs) > 1  # the table's, then one per candidate entry until one fits


def test_many_motors_work_is_linear(monkeypatch: pytest.MonkeyPatch) -> None:
    """Everything but the numpy math, which is linear in the motor count for a bounded number
    of read-backs (above): servo lookups were a linear scan per law, O(n^2) in all."""
    assert_linear(
        lambda count: python_work(lambda: build(scan(many_motors(count))).servo("M1")), 500
    )

    lookups = 0
    original = Airframe.servo

    def counting(self: Airframe, name: str) -> Any:
        nonlocal lookups
        lookups += 1
        return original(self, name)

    monkeypatch.setattr(Airframe, "servo", counting)
    airframe = build(scan(many_motors(2_000, typo=False)))
    work = python_work(lambda: [airframe.servo(f"M{i}") for i in range(2_000)])
    assert lookups == 2_000
    assert work < 40 * 2_000  # an index: a few lines per lookup, not one per servo


# --- lines of a megabyte ----------------------------------------------------------------


def one_line_airframe(entries: int, text: str = "") -> bytes:
    """The whole airframe on one line; every 50th entry is a name airlint cannot evaluate
    (AL108), so that the line holds thousands of findings."""
    array = "{" + ",".join("X" if i % 50 == 0 else "100" for i in range(entries)) + "}"
    return (
        f'<airframe name="line"><!-- {text} --><section name="MIXING" prefix="MOTOR_MIXING_">'
        f'<define name="NB_MOTOR" value="{entries}"/><define name="SCALE" value="256"/>'
        + "".join(
            f'<define name="{name}" value="{array}"/>'
            for name in ("ROLL_COEF", "PITCH_COEF", "YAW_COEF", "THRUST_COEF")
        )
        + "</section></airframe>\n"
    ).encode()


def reference_column(data: bytes, encoding: str, offset: int) -> int:
    """The column as the definition says: characters decoded from the start of the line."""
    begin = data.rfind(b"\n", 0, offset) + 1
    if begin == 0 and data.startswith(b"\xef\xbb\xbf"):
        begin = min(3, offset)
    return len(data[begin:offset].decode(encoding, "replace")) + 1


@pytest.mark.parametrize("text", ["ascii only", "non-ASCII: é ü ∑ 🚁"], ids=["ascii", "utf8"])
def test_megabyte_line(text: str) -> None:
    data = one_line_airframe(70_000, text)
    assert len(data) > MB and data.count(b"\n") == 1
    with peak_memory() as peak:
        report = lint_bytes(data, "line.xml")
    assert peak[0] < 200 * len(data)
    unevaluated = [finding for finding in report.findings if finding.code == "AL108"]
    assert len(unevaluated) == 4 * 70_000 // 50
    assert report.document is not None
    encoding = report.document.encoding
    for finding in unevaluated[:: len(unevaluated) // 50]:
        assert finding.line == 1
        assert finding.column == reference_column(data, encoding, finding.start)
        assert finding.end_column == reference_column(data, encoding, finding.end)


@pytest.mark.parametrize(
    "format_name", ["text", "concise", "json", "sarif", "github", "gitlab", "junit", "json-lines"]
)
def test_output_on_a_long_line_is_linear(format_name: str) -> None:
    """Each finding may quote its source line, but not a whole megabyte line: 400 findings on
    an 80 kB line must not print 400 copies of the line (a 600-fold flood of a CI log)."""

    data = one_line_airframe(5_000)
    report = lint_bytes(data, "line.xml")
    assert len(report.findings) == 400
    stream = io.StringIO()
    get(format_name)(RunResult([report]), stream, False)
    assert len(stream.getvalue()) < 2 * len(data) + 2_000 * len(report.findings)


class CountingBytes(bytes):
    """Bytes that count how many bytes their slices hold: a measure of decoding work."""

    sliced = 0

    def __getitem__(self, key: Any) -> Any:
        result: Any = super().__getitem__(key)
        if isinstance(key, slice):
            CountingBytes.sliced += len(result)
        return result


@pytest.mark.parametrize("text", ["ascii only", "non-ASCII: é ü ∑ 🚁"], ids=["ascii", "utf8"])
def test_columns_on_a_long_line_decode_little(text: str) -> None:
    """A column used to decode the line from its start: O(line) per finding, O(n^2) in all."""
    data = one_line_airframe(60_000, text)
    document = scan(data)
    document.data = CountingBytes(data)
    CountingBytes.sliced = 0
    offsets = range(0, len(data), len(data) // 2_000)
    columns = [document.position(offset)[1] for offset in offsets]
    assert CountingBytes.sliced <= len(data) + 2 * len(offsets) * source_text._MARK_BYTES
    sample = list(zip(offsets, columns))[::100]
    assert all(column == reference_column(data, document.encoding, o) for o, column in sample)


_ODD_BYTES = st.lists(
    st.sampled_from(
        [
            b"a",
            b"\n",
            b"\xc3\xa9",
            b"\xe2\x82\xac",
            b"\xf0\x9f\x9a\x81",
            b"\xc3",
            b"\x80",
            b"\xff",
            b"\xef\xbb\xbf",
            b"<a>",
            b" ",
        ]
    ),
    max_size=200,
).map(b"".join)


@settings(max_examples=200, deadline=None, database=None, derandomize=True)
@given(
    _ODD_BYTES,
    st.sampled_from([b"", b"\xef\xbb\xbf", b"<?xml encoding='latin-1'?>"]),
    st.integers(1, 40),
)
@example(b"\xc3\xa9" * 50, b"", 3)
@example(b"\x80" * 100 + b"a", b"\xef\xbb\xbf", 5)
def test_positions_match_the_definition(body: bytes, head: bytes, mark_bytes: int) -> None:
    """With tiny marks every path of the column computation is taken; columns stay exact."""
    data = head + body
    saved = source_text._MARK_BYTES
    source_text._MARK_BYTES = mark_bytes
    try:
        document = scan(data)
        for offset in list(range(len(data) + 1)) + list(range(len(data), -1, -7)):
            line, column = document.position(offset)
            assert line == data.count(b"\n", 0, offset) + 1
            assert column == reference_column(data, document.encoding, offset)
    finally:
        source_text._MARK_BYTES = saved


# --- odd constructs repeated ------------------------------------------------------------


@pytest.mark.parametrize(
    "unit",
    [
        b"<!DOCTYPE",
        b"<!DOCTYPE [",
        b"<!--",
        b"<![CDATA[",
        b"<?",
        b'<a x="',
        b"<a x='",
        b'<a x="\\',
        b'<a x="1" ',
        b"</",
        b"<",
        b"&",
        b"<a b='-->",
    ],
    ids=lambda unit: unit.decode(),
)
def test_unterminated_constructs_repeated(unit: bytes) -> None:
    """Each unterminated construct, 100 000 times: lossless, findings, linear token count."""
    data = b'<airframe name="x">' + unit * 100_000
    report = lint_bytes(data, "odd.xml")
    assert any(finding.code == "AL002" for finding in report.findings)
    assert report.document is not None
    tokens = report.document.tokens
    assert b"".join(data[t.start : t.end] for t in tokens) == data
    assert len(tokens) <= 3 * 100_000 + 2
    assert_linear(lambda count: python_work(lambda: scan(unit * count)), 2_000)


def test_unterminated_doctype_is_one_token() -> None:
    """A DOCTYPE without its ``>`` used to be rescanned to the end of the file from every
    later ``<!DOCTYPE``: quadratic. It now ends the scan as one error token."""
    data = b"<airframe>" + b"<!DOCTYPE [" * 50_000
    document = scan(data)
    assert [token.kind for token in document.tokens] == ["start", "error"]
    assert document.problems[0].message == "construct is not terminated"


def test_an_element_with_a_hundred_thousand_attributes() -> None:
    attributes = b" ".join(b'a%d="%d"' % (i, i) for i in range(100_000))
    data = b"<airframe name='wide' " + attributes + b">\n" + MIXING + b"</airframe>\n"
    report: FileReport = lint_bytes(data, "wide.xml")
    assert [finding.code for finding in report.findings] == ["AL101"]
    assert report.airframe is not None and report.airframe.root is not None
    assert report.airframe.root.get("a99999") == "99999"
