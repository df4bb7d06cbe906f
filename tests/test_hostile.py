"""Hostile input: entities, DTDs, XInclude and includes never load anything, never leak a byte.

airlint reads the named files and, under the Paparazzi root, the files they include; nothing
else. It never expands an entity, never loads a DTD or an external entity, never follows an
XInclude and never opens a socket. The tests below attack each of these promises with files
that try to read a local secret or reach the network, and prove that the secret's content
appears in no output, that the secret file is never opened (an audit hook in a subprocess
records every ``open``), and that no socket is created (a guard in-process, and the same audit
hook in the subprocess).
"""

from __future__ import annotations

import builtins
import json
import os
import socket
import subprocess
import sys
import tracemalloc
from pathlib import Path
from typing import Any, NoReturn

import pytest

import airlint.model.includes
from airlint.fixes.loop import FixOptions, fix_bytes
from airlint.paths import ancestors
from airlint.rules.base import LintOptions
from airlint.rules.linting import lint_bytes
from airlint.source.xmlcheck import first_error
from tests.conftest import run_cli

SECRET = "AIRLINT-SECRET-4f1c9e27"
"""The content of the secret file: it must never show up in any output."""

_MIXING = """  <section name="MIXING" prefix="MOTOR_MIXING_">
    <define name="NB_MOTOR" value="3"/>
    <define name="SCALE" value="256"/>
    <define name="SCALE" value="256"/>
    <define name="ROLL_COEF" value="{ 256, -256, -256, 256 }"/>
    <define name="PITCH_COEF" value="{ 256, 256, -256, -256 }"/>
    <define name="YAW_COEF" value="{ -256, 256, -256, 256 }"/>
    <define name="THRUST_COEF" value="{ 256, 256, 256, 256 }"/>
  </section>
  <section name="SUPERVISION" prefix="SUPERVISION_">
    <define name="MIN_MOTOR" value="3"/>
    <define name="TRIM_A" value="0"/>
  </section>
"""
"""A section with safe fixes (NB_MOTOR, a duplicate SCALE) and a legacy one with unsafe fixes,
so that ``fix --unsafe-fixes`` has work to do on every hostile file."""


def billion_laughs() -> bytes:
    """Ten levels of ten references: 10**9 copies of "lol" if anything expanded them."""
    levels = "".join(
        f'  <!ENTITY lol{i} "{(f"&lol{i - 1};" if i > 1 else "&lol;") * 10}">\n'
        for i in range(1, 10)
    )
    return (
        '<?xml version="1.0"?>\n<!DOCTYPE airframe [\n  <!ENTITY lol "lol">\n' + levels + "]>\n"
        '<airframe name="&lol9;">\n  <description>&lol9;</description>\n'
        + _MIXING
        + "</airframe>\n"
    ).encode()


def quadratic_blowup() -> bytes:
    """One 50 kB entity referenced 50 000 times: 2.5 GB if expanded."""
    return (
        '<!DOCTYPE airframe [<!ENTITY a "' + "a" * 50_000 + '">]>\n<airframe name="q">\n'
        "  <description>" + "&a;" * 50_000 + "</description>\n" + _MIXING + "</airframe>\n"
    ).encode()


def parameter_entity_laughs() -> bytes:
    """The billion laughs through parameter entities, expanded inside the DTD itself."""
    levels = "".join(
        f'  <!ENTITY % p{i} "{(f"%p{i - 1};" if i > 1 else "x") * 10}">\n' for i in range(1, 10)
    )
    return (
        "<!DOCTYPE airframe [\n" + levels + "  %p9;\n]>\n"
        '<airframe name="pe">\n' + _MIXING + "</airframe>\n"
    ).encode()


def hostile_files(secret: Path) -> dict[str, bytes]:
    """Airframes that try to read ``secret`` or reach the network in every way XML allows."""
    uri = secret.as_uri()
    files = {
        "xxe_general.xml": (
            '<?xml version="1.0"?>\n<!DOCTYPE airframe [\n'
            f'  <!ENTITY leak SYSTEM "{uri}">\n]>\n'
            '<airframe name="&leak;">\n  <description>&leak;</description>\n'
            + _MIXING
            + "</airframe>\n"
        ),
        "xxe_parameter.xml": (
            f'<!DOCTYPE airframe [\n  <!ENTITY % dtd SYSTEM "{uri}">\n  %dtd;\n]>\n'
            '<airframe name="&exfiltrate;">\n' + _MIXING + "</airframe>\n"
        ),
        "external_dtd.xml": (
            f'<!DOCTYPE airframe SYSTEM "{uri}">\n<airframe name="&fromdtd;">\n'
            + _MIXING
            + "</airframe>\n"
        ),
        "remote_dtd.xml": (
            '<!DOCTYPE airframe PUBLIC "-//airlint//x//EN" "http://127.0.0.1:9/airframe.dtd">\n'
            '<airframe name="&remote;">\n' + _MIXING + "</airframe>\n"
        ),
        "remote_entity.xml": (
            '<!DOCTYPE airframe [<!ENTITY r SYSTEM "http://127.0.0.1:9/leak?x">]>\n'
            '<airframe name="&r;">\n' + _MIXING + "</airframe>\n"
        ),
        "xinclude.xml": (
            '<airframe name="xi" xmlns:xi="http://www.w3.org/2001/XInclude">\n'
            f'  <xi:include href="{uri}" parse="text"/>\n'
            f'  <xi:include href="{secret}" parse="xml"/>\n'
            '  <xi:include href="http://127.0.0.1:9/leak.xml"/>\n' + _MIXING + "</airframe>\n"
        ),
        "stylesheet.xml": (
            f'<?xml-stylesheet type="text/xsl" href="{uri}"?>\n'
            '<airframe name="xsl" xsi:schemaLocation="x http://127.0.0.1:9/s.xsd" '
            'xmlns:xsi="http://www.w3.org/2001/XMLSchema-instance">\n' + _MIXING + "</airframe>\n"
        ),
    }
    out = {name: text.encode() for name, text in files.items()}
    out["billion_laughs.xml"] = billion_laughs()
    out["quadratic_blowup.xml"] = quadratic_blowup()
    out["parameter_laughs.xml"] = parameter_entity_laughs()
    return out


@pytest.fixture
def world(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> dict[str, Any]:
    """A Paparazzi root with hostile airframes, a secret outside it, and hostile includes."""
    monkeypatch.delenv("PAPARAZZI_HOME", raising=False)
    monkeypatch.chdir(tmp_path)
    outside = tmp_path / "outside"
    outside.mkdir()
    secret = outside / "secret.xml"
    secret.write_text(f'<airframe name="{SECRET}"><description>{SECRET}</description></airframe>\n')
    root = tmp_path / "pprz"
    airframes = root / "conf" / "airframes"
    airframes.mkdir(parents=True)
    calib = root / "conf" / "calib"
    calib.mkdir()
    (root / "conf" / "modules").mkdir()  # a whole tree, where a missing include is reported
    (root / "sw").mkdir()
    (calib / "imu.xml").write_text('<airframe name="imu"><servos/></airframe>\n')
    link = calib / "link.xml"
    link.symlink_to(secret)
    files = hostile_files(secret)
    files["includes.xml"] = (
        '<airframe name="inc">\n'
        f'  <include href="{secret}"/>\n'
        '  <include href="../outside/secret.xml"/>\n'
        "  <include href='conf/../../outside/secret.xml'/>\n"
        '  <include href="conf/calib/link.xml"/>\n'
        f'  <include href="{secret.as_uri()}"/>\n'
        '  <include href="conf/calib/imu.xml"/>\n' + _MIXING + "</airframe>\n"
    ).encode()
    for name, data in files.items():
        (airframes / name).write_bytes(data)
    return {
        "secret": secret,
        "root": root,
        "airframes": airframes,
        "files": sorted(airframes / name for name in files),
        "allowed_include": calib / "imu.xml",
    }


class NetworkUsed(AssertionError):
    pass


@pytest.fixture
def no_network(monkeypatch: pytest.MonkeyPatch) -> list[str]:
    """Make every way of opening a connection raise, and record the attempts."""
    attempts: list[str] = []

    def refuse(name: str) -> Any:
        def guard(*args: object, **kwargs: object) -> NoReturn:
            attempts.append(name)
            raise NetworkUsed(f"airlint tried to use the network: socket.{name}{args!r}")

        return guard

    for name in ("socket", "create_connection", "getaddrinfo", "gethostbyname", "socketpair"):
        monkeypatch.setattr(socket, name, refuse(name))
    return attempts


def _assert_secret_absent(*texts: str | bytes) -> None:
    for text in texts:
        content = text.decode("utf-8", "replace") if isinstance(text, bytes) else text
        assert SECRET not in content


# --- the strict parser refuses entity declarations: nothing is ever expanded ---------------


@pytest.mark.parametrize(
    "make", [billion_laughs, quadratic_blowup, parameter_entity_laughs], ids=lambda f: f.__name__
)
def test_entity_bombs_stop_at_the_first_declaration(make: Any) -> None:
    data = make()
    error = first_error(data)
    assert error is not None
    offset, message = error
    assert message == "entity declarations are not allowed in an airframe"
    # expat stopped inside the DTD, before the first reference in the document was reached
    assert offset < data.index(b"<airframe")


@pytest.mark.parametrize(
    "make", [billion_laughs, quadratic_blowup, parameter_entity_laughs], ids=lambda f: f.__name__
)
def test_entity_bombs_give_findings_in_bounded_memory(make: Any) -> None:
    data = make()
    lint_bytes(data, "warm-up.xml")  # imports and caches are not the file's cost
    fix_bytes(data, "warm-up.xml", FixOptions(unsafe=True))
    tracemalloc.start()
    try:
        report = lint_bytes(data, "bomb.xml")
        fixed = fix_bytes(data, "bomb.xml", FixOptions(unsafe=True))
        _, peak = tracemalloc.get_traced_memory()
    finally:
        tracemalloc.stop()
    assert peak < 64 * len(data) + 4_000_000  # the expansions would be 10**9 or 2.5 * 10**9 bytes
    codes = {finding.code for finding in report.findings}
    assert "AL001" in codes  # the DTD is reported, not obeyed
    assert any(  # and xml-light cannot read it either
        f.code == "AL002" and f.message.startswith("xml-light: Invalid DTD tag (line ")
        for f in report.findings
    )
    assert any(
        f.message.endswith("entity declarations are not allowed in an airframe")
        for f in report.findings
    )
    assert fixed.error is None and fixed.changed  # the mixing section is still fixed
    assert fixed.data.count(b"&") == data.count(b"&")  # the entity references are kept as written


def test_entity_references_stay_raw_in_the_model(tmp_path: Path) -> None:
    secret = tmp_path / "secret.txt"
    secret.write_text(SECRET)
    data = hostile_files(secret)["xxe_general.xml"]
    report = lint_bytes(data, "xxe.xml")
    assert report.airframe is not None and report.airframe.root is not None
    assert report.airframe.root.get("name") == "&leak;"
    _assert_secret_absent(*(finding.message for finding in report.findings))


# --- nothing is read beyond the named files and their includes, nothing leaks ----------------


@pytest.mark.parametrize(
    "format_name", ["text", "concise", "json", "json-lines", "sarif", "github", "gitlab", "junit"]
)
def test_the_secret_never_appears_in_any_output(
    world: dict[str, Any],
    no_network: list[str],
    capsys: pytest.CaptureFixture[str],
    format_name: str,
) -> None:
    status, out, err = run_cli(
        capsys, "check", "--isolated", "--format", format_name, str(world["airframes"])
    )
    assert status == 1, err  # findings, and no path error
    assert out.strip()
    _assert_secret_absent(out, err)
    assert not no_network


@pytest.mark.parametrize("format_name", ["text", "concise", "github", "json-lines"])
def test_terminal_control_sequences_are_not_echoed(
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
    format_name: str,
) -> None:
    """Escape sequences in a file (clear the screen, set the title, move the cursor) must not
    reach the terminal raw through a quoted source line or a message."""
    monkeypatch.chdir(tmp_path)
    (tmp_path / "ansi.xml").write_bytes(
        b'<airframe name="ansi">\n<section name="M" prefix="MOTOR_MIXING_">'
        b"<!-- \x1b]0;owned\x07\x1b[2J\x1b[1A\r\x08 -->"
        b'<define name="TYPE" value="\x1b[31mQUAD_XX\x9b2J"/></section>\n</airframe>\n'
    )
    status, out, err = run_cli(capsys, "check", "--isolated", "--format", format_name, "ansi.xml")
    assert status == 1
    for control in ("\x1b", "\x07", "\x08", "\r", "\x9b"):
        assert control not in out and control not in err, (control, out)


def test_hostile_includes_are_refused(world: dict[str, Any]) -> None:
    path = world["airframes"] / "includes.xml"
    report = lint_bytes(path.read_bytes(), str(path), LintOptions())
    include_findings = sorted(
        (finding.line, finding.code)
        for finding in report.findings
        if finding.code in ("AL003", "AL004")
    )
    # absolute path, '..', '..' after a folder, a symlink out of the root: AL004; file:// URI
    # does not name a file in the root: AL003. The in-root include is followed silently.
    assert include_findings == [
        (2, "AL004"),
        (3, "AL004"),
        (4, "AL004"),
        (5, "AL004"),
        (6, "AL003"),
    ]
    _assert_secret_absent(*(finding.message for finding in report.findings))


@pytest.mark.parametrize("format_name", ["text", "json", "sarif"])
def test_a_symlink_out_of_a_named_folder_is_not_read(
    tmp_path: Path,
    monkeypatch: pytest.MonkeyPatch,
    capsys: pytest.CaptureFixture[str],
    format_name: str,
) -> None:
    """A pull request can add ``conf/airframes/x.xml -> /proc/self/environ`` (or a key file):
    checking the folder must not print the target's first line in a finding's source line."""

    monkeypatch.delenv("PAPARAZZI_HOME", raising=False)
    monkeypatch.chdir(tmp_path)
    secret = tmp_path / "outside" / "environ"
    secret.parent.mkdir()
    secret.write_text(f"TOKEN={SECRET}\n")
    folder = tmp_path / "repo" / "conf" / "airframes"
    folder.mkdir(parents=True)
    (folder / "leak.xml").symlink_to(secret)
    (folder / "good.xml").write_text('<airframe name="good"/>\n')
    opened: list[str] = []
    real_open = builtins.open

    def recording(file: Any, *args: Any, **kwargs: Any) -> Any:
        if isinstance(file, (str, bytes, os.PathLike)):
            opened.append(os.path.realpath(os.fsdecode(file)))
        return real_open(file, *args, **kwargs)

    real_os_open = os.open

    def recording_os_open(file: Any, *args: Any, **kwargs: Any) -> Any:
        if isinstance(file, (str, bytes, os.PathLike)):
            opened.append(os.path.realpath(os.fsdecode(file)))
        return real_os_open(file, *args, **kwargs)

    monkeypatch.setattr(builtins, "open", recording)
    monkeypatch.setattr(os, "open", recording_os_open)
    _status, out, err = run_cli(
        capsys, "check", "--isolated", "--format", format_name, "repo/conf/airframes"
    )
    _assert_secret_absent(out, err)
    assert os.path.realpath(secret) not in opened
    assert os.path.realpath(folder / "good.xml") in opened


def test_a_lattice_of_includes_is_followed_once_per_file(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Twenty files, each including the next three times: 3**16 paths, 20 files. Every path
    used to be followed, reading and scanning the same files ~10**7 times: a hang."""

    monkeypatch.delenv("PAPARAZZI_HOME", raising=False)
    airframes = tmp_path / "conf" / "airframes"
    airframes.mkdir(parents=True)
    for level in range(20):
        nested = f'<include href="conf/airframes/l{level + 1}.xml"/>' * 3
        (airframes / f"l{level}.xml").write_text(f'<airframe name="l{level}">{nested}</airframe>')
    (airframes / "l20.xml").write_text('<airframe name="end"/>')
    reads: list[str] = []
    original = airlint.model.includes.read_include

    def counting(path: str) -> bytes | None:
        reads.append(path)
        return original(path)

    monkeypatch.setattr(airlint.model.includes, "read_include", counting)
    top = airframes / "l0.xml"
    report = lint_bytes(top.read_bytes(), str(top), LintOptions(paparazzi_home=str(tmp_path)))
    assert len(reads) == len(set(reads)) <= 20
    too_deep = [f for f in report.findings if f.code == "AL004"]
    assert too_deep and all("nested more than 16 deep" in f.message for f in too_deep)


def test_check_and_fix_use_no_network(
    world: dict[str, Any], no_network: list[str], capsys: pytest.CaptureFixture[str]
) -> None:
    before = {path: path.read_bytes() for path in world["files"]}
    status, out, err = run_cli(capsys, "check", "--isolated", str(world["airframes"]))
    assert status == 1, err
    status, out, err = run_cli(
        capsys, "fix", "--isolated", "--unsafe-fixes", "--show-fixes", str(world["airframes"])
    )
    assert status in (0, 1), err
    _assert_secret_absent(out, err)
    changed = [path for path in world["files"] if path.read_bytes() != before[path]]
    assert changed  # the fixes ran on the hostile files
    for path in world["files"]:  # the entity references and DTDs are kept exactly
        assert path.read_bytes().count(b"&") == before[path].count(b"&")
    for name, data in before.items():
        fixed = fix_bytes(data, str(name), FixOptions(unsafe=True))
        assert fixed.error is None
        _assert_secret_absent(fixed.data)
    assert not no_network


_AUDITED_RUN = r"""
import json, os, sys

events = []
recording = True

resolved = []  # an os.open in a folder opened before: recorded by its full path
real_open = os.open

def os_open(path, flags, mode=0o777, *, dir_fd=None):
    if dir_fd is not None and recording and not isinstance(path, int):
        folder = os.readlink(f"/proc/self/fd/{dir_fd}")
        events.append(["open", os.path.join(folder, os.fsdecode(path))])
        resolved.append(True)
    return real_open(path, flags, mode, dir_fd=dir_fd)

os.open = os_open

def hook(event, args):
    if not recording:
        return
    if event == "open" and resolved:
        resolved.pop()  # the event of the os.open just recorded
    elif event == "open" and not isinstance(args[0], int):
        events.append(["open", os.fsdecode(args[0])])
    elif event in ("os.listdir", "os.scandir") and args and args[0] is not None:
        events.append([event, os.fsdecode(args[0]) if not isinstance(args[0], int) else ""])
    elif event.startswith(("socket.", "urllib.", "http.", "ftplib.", "smtplib.", "webbrowser")):
        events.append(["network", event])
    elif event in ("subprocess.Popen", "os.system", "os.exec", "os.posix_spawn"):
        events.append(["process", event])

sys.addaudithook(hook)

from airlint.cli import main

runs, log = json.loads(sys.argv[1]), sys.argv[2]
statuses = [main(argv) for argv in runs]
recording = False
with open(log, "w") as handle:
    json.dump({"statuses": statuses, "events": events}, handle)
"""


def test_audit_hook_sees_no_access_beyond_the_named_files(world: dict[str, Any]) -> None:
    """In a fresh process, record every file opened, folder listed and socket made."""
    tmp = world["root"].parent
    folder = str(world["airframes"])
    serial = ["--isolated", "-j", "1"]  # forked workers would record their events elsewhere
    runs = [
        ["check", *serial, folder],
        ["check", *serial, "--format", "json", folder],
        ["check", *serial, "--format", "sarif", folder],
        ["fix", "--isolated", "--diff", "--unsafe-fixes", folder],
        ["fix", "--isolated", "--unsafe-fixes", folder],
        ["check", *serial, *map(str, world["files"])],
    ]
    log = tmp / "audit.json"
    env = {key: value for key, value in os.environ.items() if key != "PAPARAZZI_HOME"}
    done = subprocess.run(
        [sys.executable, "-c", _AUDITED_RUN, json.dumps(runs), str(log)],
        cwd=tmp,
        env=env,
        capture_output=True,
        timeout=600,
    )
    assert done.returncode == 0, done.stderr.decode(errors="replace")
    _assert_secret_absent(done.stdout, done.stderr)
    record = json.loads(log.read_text())
    assert record["statuses"][:3] == [1, 1, 1]
    assert record["statuses"][3] == 1  # --diff: there are fixes to show
    events = record["events"]
    assert [event for event in events if event[0] in ("network", "process")] == []

    secret = os.path.realpath(world["secret"])
    airframes = os.path.realpath(world["airframes"])
    allowed_files = {os.path.realpath(path) for path in world["files"]}
    allowed_files.add(os.path.realpath(world["allowed_include"]))
    tmp_real = os.path.realpath(tmp)
    on_the_way = set(ancestors(os.path.dirname(airframes)))  # the writer opens them, down
    for kind, path in events:
        real = os.path.realpath(os.path.join(tmp, path)) if path else ""
        assert real != secret, f"{kind} {path}: the secret was touched"
        assert not real.startswith(os.path.realpath(world["secret"].parent) + os.sep)
        if not real.startswith(tmp_real + os.sep):
            continue  # Python's own modules, the airlint package
        if kind == "open":
            name = os.path.basename(real)
            beside = os.path.dirname(real) == airframes
            assert (
                real in allowed_files
                or real == airframes  # the folder the file is replaced in
                or (kind == "open" and real in on_the_way)
                or (beside and ".airlint-tmp-" in name)  # the atomic write's temporary file
            ), f"airlint opened {path}, which is neither named nor an include in the root"
        else:
            assert real == airframes, f"airlint listed {path}"
    opened = {os.path.realpath(os.path.join(tmp, path)) for kind, path in events if kind == "open"}
    assert os.path.realpath(world["allowed_include"]) in opened  # includes in the root are read
