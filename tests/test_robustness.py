"""What a hostile repository, a shared CI runner and odd input must not break.

Each test names the guarantee it shows; docs/safety.md lists them.
"""

from __future__ import annotations

import errno
import io
import json
import os
import shutil
import stat
import sys
import threading
import time
import tracemalloc
from pathlib import Path
from typing import Any
from xml.etree import ElementTree

import pytest
from hypothesis import given
from hypothesis import strategies as st

from airlint.fixes import writer
from airlint.fixes.loop import FixOptions, fix_bytes
from airlint.model import includes
from airlint.model.airframe import build
from airlint.model.includes import resolve, walk_includes
from airlint.reporters import get
from airlint.reporters.base import escape_path, json_text
from airlint.reporters.result import RunResult
from airlint.rules.base import LintOptions
from airlint.rules.linting import lint_bytes
from airlint.run import runner
from airlint.run.cache import Cache
from airlint.source.scanner import scan
from airlint.source.text import Source
from tests.conftest import FIXTURES, run_cli

GOOD = FIXTURES / "AL101_coef_count_pass.xml"
FIXABLE = FIXTURES / "fix_latin1.xml"
FORMATS = ["text", "concise", "json", "json-lines", "sarif", "github", "gitlab", "junit"]


@pytest.fixture
def home(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A Paparazzi root (conf/airframes) as the current folder."""
    (tmp_path / "conf" / "airframes").mkdir(parents=True)
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("PAPARAZZI_HOME", raising=False)
    return tmp_path


# --- 1 and 16: include hrefs --------------------------------------------------------------


def test_p1_a_long_include_href_costs_linear_memory(home: Path) -> None:
    """An href of 200 000 path parts used to build every parent of the path (quadratic)."""
    href = "a/" * 100_000 + "x.xml"
    data = f'<airframe name="x"><include href="{href}"/></airframe>\n'.encode()
    tracemalloc.start()
    try:
        walk = walk_includes(build(scan(data)), str(home / "conf" / "airframes" / "x.xml"), None)
        peak = tracemalloc.get_traced_memory()[1]
    finally:
        tracemalloc.stop()
    assert peak < 40 * len(data)
    assert [problem.kind for problem in walk.problems] == ["invalid"]
    assert "more than the 4095 a path can be" in walk.problems[0].message


@pytest.mark.parametrize(
    ("href", "kind", "words"),
    [
        ("conf/a\0b.xml", "invalid", "holds a NUL byte"),
        ("conf/" + "n" * 300 + ".xml", "invalid", "a part of 304 bytes"),
        ("conf/loop/x.xml", "cycle", "loop of symlinks"),
        ("conf/" + "d/" * 2000 + "x.xml", "missing", "is not in the Paparazzi root"),
    ],
    ids=["nul", "long-name", "symlink-loop", "deep"],
)
def test_p16_odd_include_hrefs_are_findings(home: Path, href: str, kind: str, words: str) -> None:
    (home / "conf" / "loop").symlink_to(home / "conf" / "loop")
    resolution = resolve(href, str(home))
    assert resolution.kind == kind and words in resolution.problem


def test_p16_odd_include_hrefs_give_al003_not_an_internal_error(
    home: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (home / "conf" / "loop").symlink_to(home / "conf" / "loop")
    (home / "conf" / "airframes" / "x.xml").write_text(
        '<airframe name="x">\n  <include href="conf/a&#0;b.xml"/>\n'
        '  <include href="conf/loop/y.xml"/>\n'
        f'  <include href="conf/{"n" * 300}.xml"/>\n</airframe>\n'
    )
    (home / "conf" / "airframes" / "nul.xml").write_bytes(
        b'<airframe name="n">\n  <include href="conf/a\0b.xml"/>\n</airframe>\n'
    )
    _, out, err = run_cli(capsys, "check", "--isolated", "--format", "concise", ".")
    assert "internal error" not in out + err and "Traceback" not in err
    assert "loop of symlinks" in out and "a part of 304 bytes" in out
    assert "holds a NUL byte" in out


# --- 2: one long line ---------------------------------------------------------------------


def supervision_line(sections: int) -> bytes:
    section = (
        '<section name="S{}" prefix="SUPERVISION_"><define name="MIN_MOTOR" value="3"/>'
        '<define name="ROLL_COEF" value="{{ 256, -256, -256, 256 }}"/></section>'
    )
    body = "".join(section.format(i) for i in range(sections))
    return f'<airframe name="line">{body}</airframe>\n'.encode()


@pytest.mark.parametrize("format_name", FORMATS)
def test_p2_reporters_decode_a_long_line_once(
    format_name: str, monkeypatch: pytest.MonkeyPatch
) -> None:
    """A finding quotes its line; the line is decoded once per file, not once per finding."""
    report = lint_bytes(supervision_line(300), "line.xml")
    assert len(report.findings) >= 300
    calls = 0
    original = Source.line_text

    def counting(self: Source, line: int) -> str:
        nonlocal calls
        calls += 1
        return original(self, line)

    monkeypatch.setattr(Source, "line_text", counting)
    get(format_name)(RunResult([report]), io.StringIO(), False)
    assert calls <= 1


@pytest.mark.slow
def test_p2_many_supervision_sections_on_one_line_are_linear() -> None:
    """AL109 and the SUPERVISION_ migration used to rescan every section for each section."""
    from tests.test_big_input import assert_linear, python_work  # noqa: PLC0415 (slow helpers)

    assert_linear(lambda n: python_work(lambda: lint_bytes(supervision_line(n), "l.xml")), 400)


# --- 3: what is not a regular file, and size caps -----------------------------------------


@pytest.mark.parametrize("command", ["check", "fix"])
def test_p3_a_fifo_is_refused_without_blocking(
    tmp_path: Path, command: str, capsys: pytest.CaptureFixture[str]
) -> None:
    fifo = tmp_path / "pipe.xml"
    os.mkfifo(fifo)
    done: list[tuple[int, str, str]] = []
    thread = threading.Thread(
        target=lambda: done.append(run_cli(capsys, command, "--isolated", str(fifo))), daemon=True
    )
    thread.start()
    thread.join(20)
    if not done:  # unblock the thread before failing
        with open(os.open(fifo, os.O_WRONLY | os.O_NONBLOCK), "wb"):
            pass
        pytest.fail(f"{command} blocked on a FIFO")
    status, _, err = done[0]
    assert status == 2 and "a FIFO (named pipe), not a regular file" in err


@pytest.mark.parametrize("command", ["check", "fix"])
def test_p3_dev_zero_is_refused(command: str, capsys: pytest.CaptureFixture[str]) -> None:
    status, _, err = run_cli(capsys, command, "--isolated", "/dev/zero")
    assert status == 2 and "a character device, not a regular file" in err


@pytest.mark.parametrize("command", ["check", "fix"])
def test_p3_a_named_file_is_capped_and_the_flag_raises_the_cap(
    tmp_path: Path, command: str, capsys: pytest.CaptureFixture[str]
) -> None:
    path = tmp_path / "a.xml"
    shutil.copy(GOOD, path)
    size = path.stat().st_size
    status, _, err = run_cli(capsys, command, "--isolated", "--max-file-size", "100", str(path))
    assert status == 2
    assert "larger than 100 bytes, the most airlint reads (raise it with --max-file-size)" in err
    status, _, err = run_cli(capsys, command, "--isolated", f"--max-file-size={size}", str(path))
    assert status in (0, 1) and "larger than" not in err


def test_p3_standard_input_is_capped(
    monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.setattr(sys, "stdin", io.TextIOWrapper(io.BytesIO(b"<airframe/>" * 100)))
    status, _, err = run_cli(capsys, "check", "--isolated", "--max-file-size", "1K", "-")
    assert status == 2 and "larger than 1024 bytes" in err


def test_p3_a_bad_cap_is_a_usage_error(capsys: pytest.CaptureFixture[str]) -> None:
    status, _, err = run_cli(capsys, "check", "--max-file-size", "lots", "x.xml")
    assert status == 2 and "is not a size" in err


def test_p3_an_include_that_is_a_fifo_is_not_read(home: Path) -> None:
    os.mkfifo(home / "conf" / "pipe.xml")
    data = b'<airframe name="x"><include href="conf/pipe.xml"/></airframe>\n'
    walk = walk_includes(build(scan(data)), str(home / "conf" / "airframes" / "x.xml"), None)
    assert walk.airframes == []  # and it returned: nothing blocked


# --- 4: memory per byte of input ----------------------------------------------------------

MB = 1_000_000
CHECK_BYTES_PER_BYTE = 3.5  # measured 2.8: the bytes, the element table, the sections
FIX_BYTES_PER_BYTE = 5  # measured 4.2: the original and the result, one tree
DENSE_SECTION = (
    b'  <section name="S" prefix="S_">\n'
    + b'    <define name="GAIN" value="12.5" unit="m"/>\n' * 8
    + b"  </section>\n"
)
MEASURE_PEAK = (
    "import sys\n"
    "from airlint.cli import main\n"
    "try:\n"
    "    main(sys.argv[1:])\n"
    "except SystemExit:\n"
    "    pass\n"
    "status = open('/proc/self/status').read()\n"
    "sys.stderr.write(f\"peak={status.split('VmHWM:')[1].split()[0]}\\n\")\n"
)
"""Runs airlint and prints its peak resident memory in KiB: the process's own high-water mark
(``VmHWM``), not ``ru_maxrss``, which Linux carries over ``fork`` and ``exec`` from the parent
(a test suite grown to 600 MB would be measured instead of airlint)."""


def dense_airframe(size: int) -> bytes:
    """About ``size`` bytes of one-line defines in small sections, the densest elements a real
    airframe has, with a duplicated SCALE (AL107, a safe fix) in ten mixing tables."""
    mixing = GOOD.read_bytes().split(b"<airframe", 1)[1].split(b">", 1)[1].rsplit(b"</", 1)[0]
    fixable = mixing.replace(b'<define name="SCALE"', b'<define name="SCALE" value="256"/>\n'
                             b'    <define name="SCALE"', 1)  # fmt: skip
    assert fixable != mixing
    block = DENSE_SECTION * (size // 10 // len(DENSE_SECTION)) + fixable
    return b'<?xml version="1.0"?>\n<airframe name="big">\n' + block * 10 + b"</airframe>\n"


def peak_bytes(*arguments: str) -> int:
    """The peak resident memory of ``airlint ARGUMENTS`` run in a fresh process."""
    import subprocess  # noqa: PLC0415 (only this test starts a process)

    done = subprocess.run(
        [sys.executable, "-c", MEASURE_PEAK, *arguments],
        capture_output=True,
        text=True,
        check=False,
    )
    return int(done.stderr.rsplit("peak=", 1)[1]) * 1024  # VmHWM is in KiB


@pytest.mark.slow  # whole-corpus or heavy: the full suite and CI run it
@pytest.mark.skipif(not sys.platform.startswith("linux"), reason="/proc/self/status: Linux")
def test_p4_memory_per_byte_of_input_is_a_small_constant(tmp_path: Path) -> None:
    """Peak memory over the file's size, interpreter included, for a ~50 MB airframe."""
    path = tmp_path / "big.xml"
    data = dense_airframe(50 * MB)
    path.write_bytes(data)
    check = peak_bytes("check", "--isolated", "--no-cache", "--max-file-size", "1G", str(path))
    fix = peak_bytes("fix", "--isolated", "--max-file-size", "1G", str(path))
    fixed = path.read_bytes()
    assert fixed != data and len(fixed) < len(data)  # the fixes ran: ten duplicates removed
    assert check < CHECK_BYTES_PER_BYTE * len(data), f"check: {check / len(data):.1f}x"
    assert fix < FIX_BYTES_PER_BYTE * len(data), f"fix: {fix / len(data):.1f}x"


@pytest.mark.slow  # two ~50 MB lints in fresh processes: the full suite and CI run it
def test_p4_a_mixing_section_of_a_million_defines_costs_the_same_per_byte(
    tmp_path: Path,
) -> None:
    """The defines of one mixing section are looked up by name through an index of 8 bytes a
    define, not an object per define: 50 MB of them stay under the same bounds."""
    head = b'<airframe name="big">\n<section name="MIXING" prefix="MOTOR_MIXING_">\n'
    twice = b'<define name="SCALE" value="256"/>\n' * 2  # AL107, a safe fix
    line = b'<define name="D%07d" value="1"/>\n'
    count = 50 * MB // len(line % 0)
    data = b"".join(
        [head, twice, *(line % at for at in range(count)), b"</section>\n</airframe>\n"]
    )
    path = tmp_path / "big.xml"
    path.write_bytes(data)
    check = peak_bytes("check", "--isolated", "--no-cache", "--max-file-size", "1G", str(path))
    fix = peak_bytes("fix", "--isolated", "--max-file-size", "1G", str(path))
    assert path.read_bytes() == data.replace(twice, twice[: len(twice) // 2])
    assert check < CHECK_BYTES_PER_BYTE * len(data), f"check: {check / len(data):.1f}x"
    assert fix < FIX_BYTES_PER_BYTE * len(data), f"fix: {fix / len(data):.1f}x"


# --- 5: deep folders ----------------------------------------------------------------------


@pytest.mark.slow  # whole-corpus or heavy: the full suite and CI run it
def test_p5_a_folder_nested_1100_deep_is_walked(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    levels = [str(tmp_path)]
    for _ in range(1100):  # one level at a time: makedirs itself recurses
        levels.append(os.path.join(levels[-1], "d"))
        os.mkdir(levels[-1])
    shutil.copy(GOOD, os.path.join(levels[-1], "a.xml"))
    try:
        errors: list[str] = []
        targets = runner.discover([str(tmp_path)], errors)
        assert errors == [] and [Path(t.path).name for t in targets] == ["a.xml"]
    finally:  # pytest's clean-up (shutil.rmtree) would recurse too deep
        os.unlink(os.path.join(levels[-1], "a.xml"))
        for folder in reversed(levels[1:]):
            os.rmdir(folder)


def test_p5_a_folder_deeper_than_the_longest_path_is_said(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """Folders of 200-letter names, 25 deep, made one at a time relative to the one above (a
    path that long cannot be named whole): the walk says which folder it cannot open."""
    name = "d" * 200
    fds = [os.open(tmp_path, os.O_RDONLY)]
    try:
        for _ in range(25):
            os.mkdir(name, dir_fd=fds[-1])
            fds.append(os.open(name, os.O_RDONLY, dir_fd=fds[-1]))
        handle = os.open("a.xml", os.O_WRONLY | os.O_CREAT, 0o644, dir_fd=fds[-1])
        os.write(handle, GOOD.read_bytes())
        os.close(handle)
        errors: list[str] = []
        targets = runner.discover([str(tmp_path)], errors)
        assert targets == [] and len(errors) == 1
        assert errors[0].endswith("File name too long: the files below it are not checked")
        assert len(errors[0].split(":")[0]) > os.pathconf(tmp_path, "PC_PATH_MAX")
        status, _, err = run_cli(capsys, "check", "--isolated", str(tmp_path))
        assert status == 2 and "the files below it are not checked" in err
    finally:  # pytest's clean-up cannot name the deepest folders
        os.unlink("a.xml", dir_fd=fds[-1])
        for above, fd in zip(reversed(fds[:-1]), reversed(fds[1:])):
            os.close(fd)
            os.rmdir(name, dir_fd=above)
        os.close(fds[0])


# --- 6, 9, 10: the result cache -----------------------------------------------------------


def test_p6_a_symlinked_cache_folder_is_not_followed(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    repo = tmp_path / "repo"
    repo.mkdir()
    shutil.copy(GOOD, repo / "a.xml")
    (repo / ".gitignore").write_text("mine\n")
    (repo / ".airlint_cache").symlink_to("..")
    monkeypatch.chdir(repo)
    monkeypatch.delenv("AIRLINT_CACHE_DIR")
    status, _, err = run_cli(capsys, "check", "--isolated", "a.xml")
    assert status == 0 and "is a symlink, which airlint does not follow" in err
    assert (repo / ".gitignore").read_text() == "mine\n"
    assert not (tmp_path / "CACHEDIR.TAG").exists() and not (repo / "CACHEDIR.TAG").exists()


def test_p6_an_existing_folder_that_is_not_the_cache_is_left_alone(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    shutil.copy(GOOD, tmp_path / "a.xml")
    other = tmp_path / "other"
    other.mkdir()
    (other / ".gitignore").write_text("mine\n")
    monkeypatch.chdir(tmp_path)
    monkeypatch.setenv("AIRLINT_CACHE_DIR", str(other))
    status, _, err = run_cli(capsys, "check", "--isolated", "a.xml")
    assert status == 0 and "is not airlint's cache" in err
    assert sorted(os.listdir(other)) == [".gitignore"]
    assert (other / ".gitignore").read_text() == "mine\n"


def test_p6_a_fresh_cache_folder_is_private_and_tagged(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    shutil.copy(GOOD, tmp_path / "a.xml")
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("AIRLINT_CACHE_DIR")
    assert run_cli(capsys, "check", "--isolated", "a.xml")[0] == 0
    folder = tmp_path / ".airlint_cache"
    assert stat.S_IMODE(folder.stat().st_mode) == 0o700
    assert (folder / ".gitignore").read_text() == "*\n"
    assert (folder / "CACHEDIR.TAG").read_text().startswith("Signature: 8a477f597d28d172")


def test_p9_a_full_disk_leaves_no_temporary_or_empty_file(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    shutil.copy(GOOD, tmp_path / "a.xml")
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("AIRLINT_CACHE_DIR")
    real_write = os.write

    def full(fd: int, data: Any) -> int:
        if os.path.basename(os.readlink(f"/proc/self/fd/{fd}")).startswith("."):
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return real_write(fd, data)

    if not os.path.isdir("/proc/self/fd"):
        pytest.skip("needs /proc/self/fd")
    monkeypatch.setattr(os, "write", full)
    status, _, err = run_cli(capsys, "check", "--isolated", "a.xml")
    monkeypatch.setattr(os, "write", real_write)
    assert status == 0 and "No space left" in err
    left = [p.name for p in (tmp_path / ".airlint_cache").rglob("*")]
    assert left == []  # no temporary file, no 0-byte marker
    assert run_cli(capsys, "check", "--isolated", "a.xml")[0] == 0  # repaired on the next run
    assert (tmp_path / ".airlint_cache" / ".gitignore").read_text() == "*\n"


@pytest.mark.parametrize("failing", ["write", "replace"])
def test_p9_a_failed_entry_write_leaves_nothing_behind(
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
    private_cache: Path,
    failing: str,
) -> None:
    shutil.copy(GOOD, tmp_path / "a.xml")
    monkeypatch.chdir(tmp_path)
    assert run_cli(capsys, "check", "--isolated", "a.xml")[0] == 0  # the markers, an entry
    for entries in private_cache.glob("??"):
        shutil.rmtree(entries)
    markers = sorted(p.name for p in private_cache.iterdir())
    assert markers == [".gitignore", "CACHEDIR.TAG"]
    real = getattr(os, failing)

    def full(*args: Any, **kwargs: Any) -> Any:
        if any(".json" in str(arg) for arg in args) or failing == "write":
            raise OSError(errno.ENOSPC, os.strerror(errno.ENOSPC))
        return real(*args, **kwargs)

    monkeypatch.setattr(os, failing, full)
    status = run_cli(capsys, "check", "--isolated", "a.xml")[0]
    monkeypatch.setattr(os, failing, real)
    assert status == 0
    assert sorted(p.name for p in private_cache.iterdir()) == markers  # no entry folder left
    assert not [p for p in private_cache.rglob("*") if p.is_file() and p.name not in markers]


@pytest.mark.parametrize("damage", [b"", b"Signature: 8a47"])
def test_p9_markers_cut_short_are_repaired(
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
    damage: bytes,
) -> None:
    """What a full disk left with the old writer: an empty .gitignore, a tag cut short."""
    shutil.copy(GOOD, tmp_path / "a.xml")
    folder = tmp_path / ".airlint_cache"
    folder.mkdir(mode=0o700)
    (folder / "CACHEDIR.TAG").write_bytes(damage)
    (folder / ".gitignore").write_bytes(b"")
    (folder / "ab").mkdir()
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("AIRLINT_CACHE_DIR")
    status, _, err = run_cli(capsys, "check", "--isolated", "a.xml")
    assert status == 0 and err == ""
    assert (folder / "CACHEDIR.TAG").read_text().startswith("Signature: 8a477f597d28d172")
    assert (folder / ".gitignore").read_text() == "*\n"
    assert len(list(folder.rglob("*.json"))) == 1  # and the cache is used


@pytest.mark.parametrize("other", ["notes.txt", "public"])
def test_p9_a_damaged_tag_in_a_folder_not_airlint_s_is_not_repaired(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], other: str
) -> None:
    shutil.copy(GOOD, tmp_path / "a.xml")
    folder = tmp_path / ".airlint_cache"
    folder.mkdir(mode=0o700)
    (folder / "CACHEDIR.TAG").write_bytes(b"")
    if other == "public":
        folder.chmod(0o755)  # not a folder airlint made
    else:
        (folder / other).write_text("mine\n")
    before = sorted((p.name, p.read_bytes()) for p in folder.iterdir())
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("AIRLINT_CACHE_DIR")
    status, _, err = run_cli(capsys, "check", "--isolated", "a.xml")
    assert status == 0 and "is not airlint's cache" in err
    assert sorted((p.name, p.read_bytes()) for p in folder.iterdir()) == before


def _cached_tree(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    bad = tmp_path / "bad.xml"
    shutil.copy(FIXTURES / "AL202_thrust_coupling_fail.xml", bad)
    monkeypatch.chdir(tmp_path)
    return bad


def test_p10_a_forged_entry_is_not_believed(
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
    private_cache: Path,
) -> None:
    _cached_tree(tmp_path, monkeypatch)
    cold = run_cli(capsys, "check", "--isolated", "--format", "json", "bad.xml")
    assert '"findings": []' not in cold[1]
    for entry in private_cache.rglob("*.json"):
        mac, _, body = entry.read_bytes().partition(b"\n")
        forged = json.loads(body)
        forged["findings"] = []
        entry.write_bytes(mac + b"\n" + json.dumps(forged).encode())
    assert run_cli(capsys, "check", "--isolated", "--format", "json", "bad.xml") == cold


@pytest.mark.parametrize(
    "damage",
    [
        lambda e: e["findings"][0].update(line="x"),
        lambda e: e["findings"][0].update(start=-5),
        lambda e: e["findings"][0].update(severity=3),
        lambda e: e["findings"][0].pop("code"),
        lambda e: e.update(findings={"a": 1}),
        lambda e: e["findings"][0].update(fix={"applicability": "safe", "message": "m"}),
    ],
    ids=["line-type", "negative", "severity", "missing", "findings-type", "fix-keys"],
)
def test_p10_entries_with_wrong_types_are_ignored_even_with_a_valid_mac(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, private_cache: Path, damage: Any
) -> None:
    """Even an entry that passes the HMAC (a bug of airlint's own, say) is validated."""
    bad = _cached_tree(tmp_path, monkeypatch)
    cache = Cache(private_cache)
    options = LintOptions()
    data = bad.read_bytes()
    key = cache.key(data, "bad.xml", options)
    assert key is not None
    report = runner.lint_data(data, "bad.xml", options)
    cache.put(key, report)
    assert cache.get(key, data, "bad.xml") is not None
    entry = private_cache / key[:2] / f"{key}.json"
    body = json.loads(entry.read_bytes().partition(b"\n")[2])
    damage(body)
    raw = json.dumps(body).encode()
    entry.write_bytes(cache._mac(key, raw).encode() + b"\n" + raw)
    assert cache.get(key, data, "bad.xml") is None
    for name in FORMATS:  # and nothing crashes a reporter
        get(name)(RunResult([report]), io.StringIO(), False)


def test_p10_the_cache_key_lives_outside_the_repository(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, private_cache: Path
) -> None:
    monkeypatch.setenv("XDG_CACHE_HOME", str(tmp_path / "user-cache"))
    Cache(private_cache)
    key = tmp_path / "user-cache" / "airlint" / "cache-key"
    assert stat.S_IMODE(key.stat().st_mode) == 0o600 and len(key.read_bytes()) == 32
    assert not list(private_cache.rglob("*key*"))


# --- 7 and 8: writing ---------------------------------------------------------------------


def _fixable(tmp_path: Path, name: str = "a.xml") -> Path:
    path = tmp_path / name
    shutil.copy(FIXABLE, path)
    return path


@pytest.mark.parametrize("command", [("fix",), ("check", "--add-suppressions")])
def test_p7_p8_a_read_only_file_or_folder_is_refused(
    tmp_path: Path, command: tuple[str, ...], capsys: pytest.CaptureFixture[str]
) -> None:
    path = _fixable(tmp_path)
    original = path.read_bytes()
    path.chmod(0o444)
    status, _, err = run_cli(capsys, *command, "--isolated", str(path))
    assert status == 2 and "the file is read-only" in err and path.read_bytes() == original
    path.chmod(0o644)
    tmp_path.chmod(0o555)
    try:
        status, _, err = run_cli(capsys, *command, "--isolated", str(path))
    finally:
        tmp_path.chmod(0o755)
    assert status == 2 and "its folder is read-only" in err and path.read_bytes() == original


@pytest.mark.parametrize("command", [("fix",), ("check", "--add-suppressions")])
def test_p7_p8_a_hard_linked_file_is_refused(
    tmp_path: Path, command: tuple[str, ...], capsys: pytest.CaptureFixture[str]
) -> None:
    path = _fixable(tmp_path)
    original = path.read_bytes()
    os.link(path, tmp_path / "other.xml")
    status, _, err = run_cli(capsys, *command, "--isolated", str(path))
    assert status == 2 and "2 hard links" in err
    assert path.read_bytes() == original == (tmp_path / "other.xml").read_bytes()


def test_p7_add_suppressions_refuses_a_file_changed_after_the_check(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    path = _fixable(tmp_path)
    edited = path.read_bytes() + b"<!-- an edit made meanwhile -->\n"
    real_locked = writer.locked

    def editing(name: str, cap: int = 1 << 26) -> Any:  # airlint.fixes.writer.locked
        path.write_bytes(edited)
        return real_locked(name, cap)

    monkeypatch.setattr(writer, "locked", editing)
    status, _, err = run_cli(capsys, "check", "--isolated", "--add-suppressions", str(path))
    assert status == 2 and "changed on disk after it was checked" in err
    assert path.read_bytes() == edited


@pytest.mark.skipif(not hasattr(os, "geteuid") or os.geteuid() != 0, reason="needs chown")
def test_p7_add_suppressions_keeps_the_owner(
    tmp_path: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    path = _fixable(tmp_path)
    os.chown(path, 12345, 12346)
    assert run_cli(capsys, "check", "--isolated", "--add-suppressions", str(path))[0] == 0
    assert b"airlint: disable" in path.read_bytes()
    assert (path.stat().st_uid, path.stat().st_gid) == (12345, 12346)


def test_p8_set_id_bits_are_kept(tmp_path: Path, capsys: pytest.CaptureFixture[str]) -> None:
    path = _fixable(tmp_path)
    path.chmod(0o6755)
    assert run_cli(capsys, "fix", "--isolated", str(path))[0] == 0
    assert path.read_bytes() != FIXABLE.read_bytes()
    assert stat.S_IMODE(path.stat().st_mode) == 0o6755


def test_p8_an_edit_between_the_last_compare_and_the_rename_is_kept(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    """An edit lands right after the last compare: the exchange is undone and fix refuses."""
    path = _fixable(tmp_path)
    edited = path.read_bytes().replace(b"Fran\xe7ois", b"Fran\xe7oise")
    real_exchange = writer.exchange
    used: list[bool] = []

    def late_edit(folder: int, first: str, second: str) -> bool:
        if not used:
            with open(path, "r+b") as handle:  # an editor writing in place
                handle.write(edited)
        done = real_exchange(folder, first, second)
        used.append(done)
        return done

    monkeypatch.setattr(writer, "exchange", late_edit)
    status, _, err = run_cli(capsys, "fix", "--isolated", str(path))
    if not used[0]:
        pytest.skip("this file system cannot exchange names atomically")
    assert status == 2 and "changed on disk while airlint was fixing it" in err
    assert path.read_bytes() == edited
    assert [p.name for p in tmp_path.iterdir()] == ["a.xml"]


def test_p8_a_cr_only_file_keeps_cr_line_endings(tmp_path: Path) -> None:
    data = FIXABLE.read_bytes().replace(b"\r\n", b"\n").replace(b"\n", b"\r")
    outcome = fix_bytes(data, "a.xml", FixOptions(unsafe=True))
    assert outcome.changed and b"\n" not in outcome.data


# --- 11: named symlinks -------------------------------------------------------------------


@pytest.mark.parametrize("command", ["check", "fix"])
def test_p11_a_named_symlink_out_of_the_folder_is_not_read(
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
    command: str,
) -> None:
    secret = tmp_path / "outside" / "environ"
    secret.parent.mkdir()
    secret.write_text("TOKEN=AIRLINT-SECRET-4f1c9e27\n")
    repo = tmp_path / "repo"
    repo.mkdir()
    (repo / "e.xml").symlink_to(secret)
    (repo / "inside.xml").symlink_to(GOOD.name)
    shutil.copy(GOOD, repo / GOOD.name)
    monkeypatch.chdir(repo)
    status, out, err = run_cli(capsys, command, "--isolated", "e.xml", "inside.xml")
    assert status == 2 and "AIRLINT-SECRET" not in out + err
    assert "e.xml: a symlink to" in err and "does not follow it" in err
    assert "inside.xml" not in err  # a link that stays inside is followed


# --- 13 and 14: paths in every format -----------------------------------------------------

HOSTILE_NAMES = [
    "a\n::error file=x.xml,line=1::forged.xml",
    "esc\x1b[31mred.xml",
    os.fsdecode(b"bad\xff\xfe.xml"),
    "ctl\x01\x7f.xml",
]


@pytest.mark.parametrize("name", HOSTILE_NAMES, ids=["newline", "escape", "non-utf8", "control"])
@pytest.mark.parametrize("format_name", FORMATS)
def test_p13_p14_every_format_stays_valid_for_any_path_bytes(
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsysbinary: pytest.CaptureFixture[bytes],
    name: str,
    format_name: str,
) -> None:
    monkeypatch.chdir(tmp_path)
    Path(os.fsdecode(name)).write_bytes((FIXTURES / "AL202_thrust_coupling_fail.xml").read_bytes())
    from airlint.cli import main  # noqa: PLC0415

    main(["check", "--isolated", "--no-cache", "--format", format_name, name, "missing\n::x"])
    captured = capsysbinary.readouterr()
    for stream in (captured.out, captured.err):
        text = stream.decode("utf-8")  # valid UTF-8, whatever the path bytes
        assert "\x1b" not in text and "\x01" not in text and "\x7f" not in text
        assert not any(line.startswith("::error file=x.xml") for line in text.splitlines())
        assert "\n::x" not in text
    out = captured.out.decode("utf-8")
    if format_name in ("json", "sarif", "gitlab"):
        json.loads(out)
    elif format_name == "json-lines":
        [json.loads(line) for line in out.splitlines()]
    elif format_name == "junit":
        ElementTree.fromstring(captured.out)


def test_p13_fix_show_fixes_escapes_the_path(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    monkeypatch.chdir(tmp_path)
    name = "a\n::error file=x::forged.xml"
    shutil.copy(FIXABLE, name)
    status, out, err = run_cli(capsys, "fix", "--isolated", "--show-fixes", name)
    assert status in (0, 1)
    assert "a%0A::error file=x::forged.xml:" in out
    assert not any(line.startswith("::error file=x") for line in (out + err).splitlines())


def test_p13_escape_path_follows_github_escaping() -> None:
    assert escape_path("a%b\r\n\x1b.xml") == "a%25b%0D%0A%1B.xml"
    assert escape_path(os.fsdecode(b"\xff.xml")) == "%FF.xml"
    assert escape_path("plain/path.xml") == "plain/path.xml"


@given(st.text(), st.booleans())
def test_p13_escape_path_escapes_exactly_the_unsafe_characters(text: str, percent: bool) -> None:
    """Against the definition, one character at a time (the quick return for printable ASCII
    must not skip anything)."""

    bidi = "\u061c\u200e\u200f\u202a\u202b\u202c\u202d\u202e\u2066\u2067\u2068\u2069"

    def unsafe(c: str, first: bool) -> bool:
        return (
            c < " "
            or "\x7f" <= c <= "\x9f"
            or "\ud800" <= c <= "\udfff"
            or c in bidi
            or (percent and (c == "%" or (first and c == ":")))
        )

    def escaped(c: str) -> str:
        errors = "surrogateescape" if "\udc80" <= c <= "\udcff" else "surrogatepass"
        return "".join(f"%{byte:02X}" for byte in c.encode("utf-8", errors))

    expected = "".join(escaped(c) if unsafe(c, i == 0) else c for i, c in enumerate(text))
    assert escape_path(text, percent) == expected
    document = json.dumps({"path": text}, ensure_ascii=False)
    assert json.loads(json_text(document)) == {"path": text}
    assert all(
        not ("\x7f" <= c <= "\x9f" or "\ud800" <= c <= "\udfff") for c in json_text(document)
    )


# --- 12: the Paparazzi root a repository may choose ---------------------------------------


@pytest.fixture
def repo(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A repository (``.git``) with an airframe that includes ``secret.xml``, and a
    ``secret.xml`` outside it, as the current folder."""
    repo = tmp_path / "repo"
    (repo / ".git").mkdir(parents=True)
    (repo / "a.xml").write_bytes(
        GOOD.read_bytes().replace(b"</airframe>", b'<include href="secret.xml"/></airframe>')
    )
    (tmp_path / "secret.xml").write_text('<airframe name="s"/>\n')
    monkeypatch.chdir(repo)
    monkeypatch.delenv("PAPARAZZI_HOME", raising=False)
    return repo


@pytest.mark.parametrize("command", ["check", "fix"])
@pytest.mark.parametrize("value", ["/", "..", "link"])
def test_p12_a_configured_root_outside_the_repository_is_a_usage_error(
    repo: Path, capsys: pytest.CaptureFixture[str], command: str, value: str
) -> None:
    (repo / "link").symlink_to(repo.parent)  # inside by name, outside in fact
    (repo / "airlint.toml").write_text(f'paparazzi-home = "{value}"\n')
    status, out, err = run_cli(capsys, command, "a.xml")
    assert (status, out) == (2, "")
    assert err.startswith("airlint: error: airlint.toml: paparazzi-home ")
    assert "may send includes only into its own folder or repository" in err


def test_p12_the_invocation_may_name_a_root_outside_the_repository(
    repo: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str]
) -> None:
    (repo / "airlint.toml").write_text('paparazzi-home = ".."\n')
    monkeypatch.setenv("PAPARAZZI_HOME", str(repo.parent))  # the same tree: agreed
    assert run_cli(capsys, "check", "--no-cache", "a.xml")[0] == 0
    monkeypatch.delenv("PAPARAZZI_HOME")
    assert run_cli(capsys, "check", "--no-cache", "--paparazzi-home", "..", "a.xml")[0] == 0
    (repo / "airlint.toml").unlink()
    override = ["--config", 'paparazzi-home = ".."']
    assert run_cli(capsys, "check", "--no-cache", *override, "a.xml")[0] == 0
    elsewhere = repo.parent / "elsewhere"
    elsewhere.mkdir()
    (repo / "airlint.toml").write_text('paparazzi-home = ".."\n')
    monkeypatch.setenv("PAPARAZZI_HOME", str(elsewhere))  # another tree: not agreed
    assert run_cli(capsys, "check", "--no-cache", "a.xml")[0] == 2


def test_p12_a_root_inside_the_repository_is_accepted(
    repo: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (repo / "paparazzi").mkdir()
    (repo / "airlint.toml").write_text('paparazzi-home = "paparazzi"\n')
    assert run_cli(capsys, "check", "--no-cache", "a.xml")[0] == 0
    (repo / "airlint.toml").unlink()
    (repo / "conf").mkdir()  # a subfolder's configuration may name the work tree above it
    shutil.move(repo / "a.xml", repo / "conf" / "a.xml")
    (repo / "conf" / "airlint.toml").write_text('paparazzi-home = ".."\n')
    assert run_cli(capsys, "check", "--no-cache", "conf/a.xml")[0] == 0
    shutil.rmtree(repo / ".git")  # no work tree: the configuration's folder alone
    status, _, err = run_cli(capsys, "check", "--no-cache", "conf/a.xml")
    assert status == 2 and "paparazzi-home" in err


@pytest.mark.parametrize("command", ["check", "fix"])
def test_p12_a_paparazzi_home_that_does_not_exist_is_a_usage_error(
    repo: Path, monkeypatch: pytest.MonkeyPatch, capsys: pytest.CaptureFixture[str], command: str
) -> None:
    missing = repo / "no-such-tree"
    monkeypatch.setenv("PAPARAZZI_HOME", str(missing))
    status, out, err = run_cli(capsys, command, "a.xml")
    assert (status, out) == (2, "")
    assert err == f"airlint: error: PAPARAZZI_HOME {missing}: no such folder\n"
    assert run_cli(capsys, command, "--paparazzi-home", ".", "a.xml")[0] != 2  # not used


# --- keep the module honest ---------------------------------------------------------------


def test_includes_cap_is_the_reading_cap() -> None:
    from airlint.source.regular_files import DEFAULT_MAX_BYTES  # noqa: PLC0415

    assert includes.MAX_INCLUDE_BYTES == DEFAULT_MAX_BYTES


def test_exchange_swaps_two_names(tmp_path: Path) -> None:
    first, second = tmp_path / "a", tmp_path / "b"
    first.write_text("a")
    second.write_text("b")
    folder = os.open(tmp_path, os.O_RDONLY)
    try:
        if not writer.exchange(folder, "a", "b"):
            pytest.skip("no atomic exchange here")
    finally:
        os.close(folder)
    assert (first.read_text(), second.read_text()) == ("b", "a")


def test_time_is_not_spent_on_a_long_href(home: Path) -> None:
    started = time.process_time()
    resolve("a/" * 1_000_000, str(home))
    assert time.process_time() - started < 5
