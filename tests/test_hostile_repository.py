"""What a hostile repository (a pull request checked on a shared CI runner) must not reach.

Every test plants an attack in a git work tree (a folder with ``.git``), runs airlint from its
top as CI does, and checks that nothing outside the tree is read, written or removed, and that
no file airlint did not make is deleted. See docs/safety.md.
"""

from __future__ import annotations

import builtins
import os
import shutil
import stat
from pathlib import Path
from typing import Any

import pytest

from airlint.fixes import loop
from airlint.fixes.writer import TEMP_MARKER
from tests.conftest import FIXTURES, run_cli

FIXABLE = FIXTURES / "fix_tabs.xml"
SECRET = "AIRLINT-SECRET-4f1c9e27"
CREDENTIALS = f'aws_secret_access_key = "{SECRET}"\n[rotor_token]\nvalue = 1\n'


@pytest.fixture
def repo(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """``tmp/repo`` (a git work tree, the current folder) with ``conf/airframes/a.xml``, and
    ``tmp/outside`` beside it holding a fixable airframe and a credentials file."""
    root = tmp_path / "repo"
    (root / ".git").mkdir(parents=True)
    (root / "conf" / "airframes").mkdir(parents=True)
    shutil.copy(FIXABLE, root / "conf" / "airframes" / "a.xml")
    outside = tmp_path / "outside"
    outside.mkdir()
    shutil.copy(FIXABLE, outside / "x.xml")
    (outside / "creds.toml").write_text(CREDENTIALS)
    monkeypatch.chdir(root)
    monkeypatch.delenv("PAPARAZZI_HOME", raising=False)
    monkeypatch.setenv("AIRLINT_CACHE_DIR", str(tmp_path / "cache"))
    return root


def _opened(monkeypatch: pytest.MonkeyPatch) -> list[str]:
    """The real path of every file opened from now on, by ``open`` or ``os.open``."""
    opened: list[str] = []
    real_open, real_os_open = builtins.open, os.open

    def recording(file: Any, *args: Any, **kwargs: Any) -> Any:
        if isinstance(file, (str, bytes, os.PathLike)):
            opened.append(os.path.realpath(os.fsdecode(file)))
        return real_open(file, *args, **kwargs)

    def recording_os_open(file: Any, *args: Any, dir_fd: int | None = None, **kwargs: Any) -> Any:
        folder = os.readlink(f"/proc/self/fd/{dir_fd}") if dir_fd is not None else ""
        opened.append(os.path.realpath(os.path.join(folder, os.fsdecode(file))))
        return real_os_open(file, *args, dir_fd=dir_fd, **kwargs)

    monkeypatch.setattr(builtins, "open", recording)
    monkeypatch.setattr(os, "open", recording_os_open)
    return opened


# --- data loss ---------------------------------------------------------------------------------


@pytest.mark.parametrize("diff", [False, True], ids=["fix", "fix --diff"])
def test_fix_removes_no_file_it_did_not_make(
    repo: Path, capsys: pytest.CaptureFixture[str], diff: bool
) -> None:
    """A file named like airlint's temporary file (``.a.xml.airlint-tmp-*``) is the user's:
    airlint cannot prove it made it, so it never removes it."""
    folder = repo / "conf" / "airframes"
    lookalikes = [folder / f".a.xml{TEMP_MARKER}{tail}" for tail in ("k1ll3d", "notes")]
    for lookalike in lookalikes:
        lookalike.write_bytes(b"precious")
    status, _, err = run_cli(capsys, "fix", *(["--diff"] if diff else []), "conf/airframes/a.xml")
    assert status in (0, 1), err
    assert [path.read_bytes() for path in lookalikes] == [b"precious", b"precious"]
    assert (folder / "a.xml").read_bytes() != FIXABLE.read_bytes() or diff


# --- symlinks out ------------------------------------------------------------------------------


@pytest.mark.parametrize(
    "command", [["fix"], ["check", "--add-suppressions"], ["check"]], ids=" ".join
)
def test_a_named_folder_that_is_a_symlink_out_is_not_followed(
    repo: Path, capsys: pytest.CaptureFixture[str], command: list[str]
) -> None:
    (repo / "conf" / "airframes" / "ext").symlink_to(repo.parent / "outside")
    status, out, err = run_cli(capsys, *command, "conf/airframes/ext")
    assert status == 2
    assert "conf/airframes/ext: a symlink to" in err and "outside its repository" in err
    assert (repo.parent / "outside" / "x.xml").read_bytes() == FIXABLE.read_bytes()
    assert "x.xml" not in out


@pytest.mark.parametrize("command", [["fix"], ["check", "--add-suppressions"]], ids=" ".join)
def test_a_named_file_behind_a_symlinked_folder_is_refused(
    repo: Path,
    capsys: pytest.CaptureFixture[str],
    monkeypatch: pytest.MonkeyPatch,
    command: list[str],
) -> None:
    (repo / "conf" / "airframes" / "linkdir").symlink_to(repo.parent / "outside")
    opened = _opened(monkeypatch)
    status, _, err = run_cli(capsys, *command, "conf/airframes/linkdir/x.xml")
    assert status == 2 and "outside its repository" in err
    assert (repo.parent / "outside" / "x.xml").read_bytes() == FIXABLE.read_bytes()
    assert str(repo.parent / "outside" / "x.xml") not in opened


def test_a_sidecar_that_is_a_symlink_out_is_not_read(
    repo: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    (repo / "conf" / "airframes" / "a.geometry.toml").symlink_to(
        repo.parent / "outside" / "creds.toml"
    )
    opened = _opened(monkeypatch)
    status, out, err = run_cli(capsys, "check", "conf/airframes/a.xml")
    assert status == 2 and "outside" in err
    assert SECRET not in out + err and "rotor_token" not in out + err
    assert str(repo.parent / "outside" / "creds.toml") not in opened


@pytest.mark.parametrize("swap", ["file", "folder"])
def test_a_file_swapped_for_a_symlink_out_during_fix_is_not_written(
    repo: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch, swap: str
) -> None:
    """Discovery saw a plain file; while it is being fixed the file (or its folder) becomes a
    symlink out. The writer works through the folder and file it opened without following
    links, and checks the file is still the one it read: the outside file is not touched."""
    target = repo / "conf" / "airframes" / "a.xml"
    outside = repo.parent / "outside"
    real_fix = loop.fix_bytes

    def swapping(*args: Any, **kwargs: Any) -> Any:
        if swap == "file":
            target.unlink()
            target.symlink_to(outside / "x.xml")
        else:
            (repo / "conf" / "airframes").rename(repo / "conf" / "moved")
            (repo / "conf" / "airframes").symlink_to(outside)
            shutil.copy(FIXABLE, outside / "a.xml")
        return real_fix(*args, **kwargs)

    monkeypatch.setattr(loop, "fix_bytes", swapping)
    run_cli(capsys, "fix", "conf/airframes/a.xml")
    assert (outside / "x.xml").read_bytes() == FIXABLE.read_bytes()
    assert (
        not (outside / "a.xml").exists() or (outside / "a.xml").read_bytes() == FIXABLE.read_bytes()
    )
    assert sorted(p.name for p in outside.iterdir()) in (
        ["creds.toml", "x.xml"],
        ["a.xml", "creds.toml", "x.xml"],
    )  # no temporary file left outside either


# --- DOCTYPE outside a Paparazzi tree ---------------------------------------------------------


@pytest.mark.parametrize("system", ["absolute", "climbing"])
def test_a_doctype_outside_the_repository_is_not_read(
    repo: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch, system: str
) -> None:
    """Outside a Paparazzi tree (no ``conf/airframes`` above), a DOCTYPE may name a DTD only
    in the repository: ``SYSTEM "/abs/path"`` and ``"../x"`` that climbs out are not read."""
    shutil.rmtree(repo / "conf")  # no Paparazzi tree
    dtd = repo.parent / "outside" / "secret.dtd"
    dtd.write_text(f"<!ELEMENT airframe EMPTY>\n<!-- {SECRET} -->\n")
    named = str(dtd) if system == "absolute" else "../outside/secret.dtd"
    (repo / "d.xml").write_text(
        f'<?xml version="1.0"?>\n<!DOCTYPE airframe SYSTEM "{named}">\n'
        '<airframe name="d">\n  <section name="S"/>\n</airframe>\n'
    )
    opened = _opened(monkeypatch)
    _, out, err = run_cli(capsys, "check", "--format", "json", "d.xml")
    assert os.path.realpath(dtd) not in opened
    assert SECRET not in out + err and "AL006" not in out


def test_a_doctype_inside_the_repository_is_read(
    repo: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The same DTD inside the repository is proved against: the bound is not a blanket refusal."""
    shutil.rmtree(repo / "conf")
    (repo / "dtd").mkdir()
    (repo / "dtd" / "a.dtd").write_text("<!ELEMENT airframe EMPTY>\n")
    (repo / "airframes").mkdir()
    (repo / "airframes" / "d.xml").write_text(
        '<?xml version="1.0"?>\n<!DOCTYPE airframe SYSTEM "../dtd/a.dtd">\n'
        '<airframe name="d">\n  <section name="S"/>\n</airframe>\n'
    )
    _, out, _ = run_cli(capsys, "check", "--format", "json", "airframes/d.xml")
    assert "AL006" in out


# --- configuration -------------------------------------------------------------------------------


@pytest.mark.parametrize("spec", ["absolute", "climbing", "symlink"])
def test_a_configured_geometry_outside_the_repository_is_refused(
    repo: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch, spec: str
) -> None:
    creds = repo.parent / "outside" / "creds.toml"
    named = {"absolute": str(creds), "climbing": "../outside/creds.toml", "symlink": "g.toml"}
    (repo / "g.toml").symlink_to(creds)
    (repo / "pyproject.toml").write_text(f'[tool.airlint.geometry]\n"**" = "{named[spec]}"\n')
    opened = _opened(monkeypatch)
    status, out, err = run_cli(capsys, "check", "conf/airframes/a.xml")
    assert status == 2 and "outside the repository" in err
    assert SECRET not in out + err and "rotor_token" not in out + err and "aws" not in out + err
    assert str(creds) not in opened


def test_a_configured_geometry_inside_the_repository_is_used(
    repo: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    (repo / "g.toml").write_text("[rotor_token]\n")
    (repo / "pyproject.toml").write_text('[tool.airlint.geometry]\n"**" = "g.toml"\n')
    status, _, err = run_cli(capsys, "check", "conf/airframes/a.xml")
    assert status == 2 and "unknown key 'rotor_token'" in err  # read, and judged


@pytest.mark.parametrize("git", [True, False], ids=["git work tree", "current folder"])
def test_configuration_discovery_stops_at_the_repository(
    repo: Path, capsys: pytest.CaptureFixture[str], git: bool
) -> None:
    """``../airlint.toml`` (above the work tree, or above the current folder outside any)
    must not silence the lint."""
    if not git:
        (repo / ".git").rmdir()
    (repo.parent / "airlint.toml").write_text('select = ["AL9"]\n')
    _, out, _ = run_cli(capsys, "check", "--format", "json", "conf/airframes/a.xml")
    assert '"AL107"' in out
    (repo / "airlint.toml").write_text('select = ["AL9"]\n')  # the repository's own is used
    assert '"AL107"' not in run_cli(capsys, "check", "--format", "json", "conf/airframes/a.xml")[1]


@pytest.mark.parametrize("kind", ["device", "fifo", "deep"])
@pytest.mark.parametrize("where", ["pyproject", "sidecar", "--geometry", "mix", "--config"])
def test_odd_toml_files_are_one_line_errors(
    repo: Path, capsys: pytest.CaptureFixture[str], kind: str, where: str
) -> None:
    """``/dev/zero`` (memory), a FIFO (a hang) and TOML nested 1000 deep (RecursionError),
    as a configuration, a sidecar, ``--geometry``, ``mix`` and ``--config FILE``."""
    name = {"pyproject": "pyproject.toml", "--config": "c.toml"}.get(where, "g.toml")
    if where == "sidecar":
        name = "conf/airframes/a.geometry.toml"
    odd = repo / name
    if kind == "deep":
        body = "x = " + "[" * 1000 + "]" * 1000 + "\n"
        odd.write_text(body if where != "pyproject" else "[tool.airlint]\n" + body)
    elif kind == "fifo":
        os.mkfifo(odd)
    else:
        odd.symlink_to("/dev/zero")
    argv = {
        "pyproject": ["check", "conf/airframes/a.xml"],
        "sidecar": ["check", "conf/airframes/a.xml"],
        "--geometry": ["check", "--geometry", name, "conf/airframes/a.xml"],
        "mix": ["mix", name],
        "--config": ["check", "--config", name, "conf/airframes/a.xml"],
    }[where]
    status, _, err = run_cli(capsys, *argv)
    if where == "pyproject" and kind == "device":  # a symlink out: not a configuration
        assert status == 0, err
        return
    assert status == 2, err
    assert "Traceback" not in err and "internal error" not in err and "no such file" not in err
    assert len([line for line in err.splitlines() if line.startswith("airlint: error")]) <= 1


def test_an_empty_geometry_is_a_usage_error(repo: Path, capsys: pytest.CaptureFixture[str]) -> None:
    status, _, err = run_cli(capsys, "check", "--geometry", "", "conf/airframes/a.xml")
    assert status == 2 and "empty geometry" in err


def test_a_fixed_file_keeps_its_extended_attributes(repo: Path) -> None:
    path = repo / "conf" / "airframes" / "a.xml"
    try:
        os.setxattr(path, "user.origin", b"upstream")
    except OSError:
        pytest.skip("this file system has no user extended attributes")
    from airlint.cli import main  # noqa: PLC0415

    assert main(["fix", str(path)]) in (0, 1)
    assert path.read_bytes() != FIXABLE.read_bytes()
    assert os.getxattr(path, "user.origin") == b"upstream"
    assert stat.S_ISREG(path.lstat().st_mode)


# --- output --------------------------------------------------------------------------------------


def _commands(text: str) -> list[str]:
    """The lines GitHub would read as workflow commands (it strips leading blanks)."""
    return [line for line in text.splitlines() if line.lstrip().startswith("::")]


@pytest.mark.parametrize("format_name", ["text", "concise"])
def test_no_output_line_is_a_workflow_command(
    repo: Path, capsys: pytest.CaptureFixture[str], format_name: str
) -> None:
    """A file named ``::warning::x.xml``, and an excerpt line that starts with ``::``."""
    data = (repo / "conf" / "airframes" / "a.xml").read_text()
    shutil.copy(repo / "conf" / "airframes" / "a.xml", "::warning::x.xml")
    lines = data.splitlines(keepends=True)
    at = next(i for i, line in enumerate(lines) if 'name="SCALE"' in line)
    lines[at] = "::error::forged " + lines[at].lstrip()
    Path("b.xml").write_text("".join(lines))
    status, out, err = run_cli(
        capsys, "check", "--format", format_name, "::warning::x.xml", "b.xml"
    )
    assert status in (0, 1), err
    assert "x.xml" in out and "b.xml" in out
    assert _commands(out) == [] and _commands(err) == []


def test_bidi_controls_in_a_path_are_escaped(
    repo: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    name = "a\u202eLMX.xml"
    shutil.copy(repo / "conf" / "airframes" / "a.xml", name)
    _, out, err = run_cli(capsys, "check", name)
    assert "\u202e" not in out + err and "a%E2%80%AELMX.xml" in out


def test_diff_headers_quote_the_path_as_git_does(
    repo: Path, capsysbinary: pytest.CaptureFixture[bytes]
) -> None:
    """A newline in a name would forge an ``::error`` line, ESC would drive the terminal: the
    header quotes the name as git does, and ``git apply`` still takes the diff."""
    name = "a\n::error file=x::forged\x1b[31m.xml"
    shutil.copy(repo / "conf" / "airframes" / "a.xml", name)
    from airlint.cli import main  # noqa: PLC0415

    assert main(["fix", "--diff", name]) == 1
    out = capsysbinary.readouterr().out
    assert b"\x1b" not in out and not any(line.startswith(b"::") for line in out.splitlines())
    assert b'--- "a/a\\n::error file=x::forged\\033[31m.xml"' in out
    git = shutil.which("git")
    if git is None:
        return
    import subprocess  # noqa: PLC0415

    done = subprocess.run([git, "apply", "--check", "-"], input=out, capture_output=True)
    assert done.returncode == 0, done.stderr


@pytest.mark.parametrize("actions", [True, False])
def test_a_diff_line_that_is_a_workflow_command_is_stopped_in_github_actions(
    repo: Path,
    capsysbinary: pytest.CaptureFixture[bytes],
    monkeypatch: pytest.MonkeyPatch,
    actions: bool,
) -> None:
    """A context line ``::error::...`` in ``fix --diff``: in GitHub Actions the diff comes
    between ``::stop-commands::TOKEN`` and ``::TOKEN::``, and ``git apply`` still takes it."""
    lines = (repo / "conf" / "airframes" / "a.xml").read_text().splitlines(keepends=True)
    at = next(i for i, line in enumerate(lines) if 'name="SCALE"' in line)
    lines.insert(at, lines[at])  # a duplicate SCALE: AL107's safe fix removes one
    lines.insert(at, "::error::forged\n")
    Path("b.xml").write_text("".join(lines))
    monkeypatch.setenv("GITHUB_ACTIONS", "true" if actions else "false")
    from airlint.cli import main  # noqa: PLC0415

    assert main(["fix", "--diff", "--isolated", "b.xml"]) == 1
    out = capsysbinary.readouterr().out.decode()
    commands = _commands(out)
    assert b"::error::forged" in out.encode() and ("@@" in out)
    if actions:
        token = commands[0].removeprefix("::stop-commands::")
        assert len(token) == 32 and commands == [
            f"::stop-commands::{token}",
            " ::error::forged",
            f"::{token}::",
        ]
    else:
        assert commands == [" ::error::forged"]
    git = shutil.which("git")
    if git is not None:
        import subprocess  # noqa: PLC0415

        done = subprocess.run(
            [git, "apply", "--check", "-"], input=out.encode(), capture_output=True
        )
        assert done.returncode == 0, done.stderr


def _airlint(*argv: str, **kwargs: Any) -> Any:
    import subprocess  # noqa: PLC0415
    import sys  # noqa: PLC0415

    return subprocess.run(
        [sys.executable, "-m", "airlint", *argv], capture_output=True, timeout=120, **kwargs
    )


def test_a_closed_or_full_standard_output_is_one_line_and_exit_2(repo: Path) -> None:
    import subprocess  # noqa: PLC0415
    import sys  # noqa: PLC0415

    closed = subprocess.run(
        [sys.executable, "-m", "airlint", "check", "conf/airframes/a.xml"],
        stderr=subprocess.PIPE,
        timeout=120,
        preexec_fn=lambda: os.close(1),
    )
    assert closed.returncode == 2 and b"Traceback" not in closed.stderr
    assert len(closed.stderr.splitlines()) == 1
    with open("/dev/full", "wb") as full:
        done = subprocess.run(
            [sys.executable, "-m", "airlint", "check", "conf/airframes/a.xml"],
            stdout=full,
            stderr=subprocess.PIPE,
            timeout=120,
        )
    assert done.returncode == 2 and b"Traceback" not in done.stderr
    assert done.stderr.splitlines() == [
        b"airlint: error: cannot write the output: No space left on device"
    ]


def test_an_ascii_terminal_gets_escapes_not_a_traceback(repo: Path) -> None:
    Path("\u00e9.xml").write_bytes(
        (repo / "conf" / "airframes" / "a.xml")
        .read_bytes()
        .replace(b'name="', b'name="\xc3\xa9', 1)
    )
    done = _airlint("check", "\u00e9.xml", env={**os.environ, "PYTHONIOENCODING": "ascii"})
    assert done.returncode in (0, 1), done.stderr
    assert b"Traceback" not in done.stderr and b"\\xe9.xml:" in done.stdout


@pytest.mark.parametrize(
    ("code", "section"),
    [
        ("AL107", '<define name="SCALE" value="{long}"/><define name="SCALE" value="2"/>'),
        ("AL104", '<define name="TYPE" value="{long}"/>'),
    ],
)
def test_a_long_value_is_quoted_in_part(code: str, section: str) -> None:
    """Messages quote at most 40 characters of a value, however long (here 1 MB)."""
    from airlint.rules.base import LintOptions  # noqa: PLC0415
    from airlint.rules.linting import lint_bytes  # noqa: PLC0415

    body = section.replace("{long}", "7" * 1_000_000)
    data = f'<airframe name="a"><section name="MIXING" prefix="MOTOR_MIXING_">{body}</section></airframe>'
    report = lint_bytes(data.encode(), "a.xml", LintOptions())
    messages = [finding.message for finding in report.findings if finding.code == code]
    assert messages and all(len(message) < 400 for message in messages)
    assert all("(1000000 characters)" in message for message in messages)


@pytest.mark.slow
def test_a_folder_3000_deep_is_walked_without_a_real_path_per_folder(
    repo: Path, capsys: pytest.CaptureFixture[str], monkeypatch: pytest.MonkeyPatch
) -> None:
    """Looking up the real path of every entry cost the depth each time: a tree 3000 deep
    took minutes. Only symlinks are looked up now (counted: none here, one link below)."""
    from airlint.run import runner  # noqa: PLC0415

    folder = os.open(repo, os.O_RDONLY)
    for _ in range(3000):
        os.mkdir("d", dir_fd=folder)
        below = os.open("d", os.O_RDONLY, dir_fd=folder)
        os.close(folder)
        folder = below
    os.close(folder)
    (repo / "d" / "link.xml").symlink_to(repo / "conf" / "airframes" / "a.xml")
    looked_up: list[str] = []
    real = runner._leads_inside

    def counting(path: str, root: str) -> bool:
        looked_up.append(path)
        return real(path, root)

    monkeypatch.setattr(runner, "_leads_inside", counting)
    try:
        status, out, err = run_cli(capsys, "check", "--format", "concise", ".")
    finally:
        monkeypatch.undo()
        _remove_chain(repo)
    # 3000 levels of "d/" outgrow the longest path the system opens: said once, exit 2
    assert status == 2 and err.count("the files below it are not checked") == 1, err
    assert "link.xml" in out and "a.xml" in out
    assert looked_up == ["./d/link.xml"]


def _remove_chain(folder: Path) -> None:
    """Remove ``folder/d/d/...`` one level at a time (a recursive removal would overflow)."""
    top = folder / "d"
    (top / "link.xml").unlink()
    while (top / "d").exists():
        (top / "d").rename(folder / "next")
        top.rmdir()
        (folder / "next").rename(top)
    shutil.rmtree(top)


# --- denial of service ---------------------------------------------------------------------------


def _nps_table(count: int) -> bytes:
    """``count`` position-named motor servos, one command law each, and NPS names for them."""
    corners = ["FRONT_LEFT", "FRONT_RIGHT", "BACK_RIGHT", "BACK_LEFT"]
    names = [f"{corners[i % 4]}_{i}" for i in range(count)]
    roll, pitch = [256, -256, -256, 256], [256, 256, -256, -256]

    def row(values: list[int]) -> str:
        return ",".join(str(values[i % len(values)]) for i in range(count))

    return (
        '<airframe name="big">\n<servos driver="Pwm">\n'
        + "".join(
            f'<servo name="{n}" no="{i}" min="1000" neutral="1000" max="2000"/>\n'
            for i, n in enumerate(names)
        )
        + '</servos>\n<command_laws>\n<call fun="motor_mixing_run(autopilot_get_motors_on(),FALSE,values)"/>\n'
        + "".join(
            f'<set servo="{n}" value="motor_mixing.commands[{i}]"/>\n' for i, n in enumerate(names)
        )
        + '</command_laws>\n<section name="MIXING" prefix="MOTOR_MIXING_">\n'
        + f'<define name="NB_MOTOR" value="{count}"/>\n<define name="SCALE" value="256"/>\n'
        + f'<define name="ROLL_COEF" value="{{{row(roll)}}}"/>\n'
        + f'<define name="PITCH_COEF" value="{{{row(pitch)}}}"/>\n'
        + f'<define name="YAW_COEF" value="{{{row([-256, 256])}}}"/>\n'
        + f'<define name="THRUST_COEF" value="{{{row([256])}}}"/>\n</section>\n'
        + '<section name="SIMULATOR" prefix="NPS_">\n'
        + f'<define name="ACTUATOR_NAMES" value="{",".join(names)}" type="string[]"/>\n'
        + "</section>\n</airframe>\n"
    ).encode()


def test_the_servos_of_each_motor_cost_linear_work(monkeypatch: pytest.MonkeyPatch) -> None:
    """Asking which servos each motor drives walked every command law per motor (AL304,
    AL501, AL305 ask for every motor): a 10 000-motor table with an NPS section took minutes.
    Counted at 200 and 400 motors: the command laws resolved grow as the table, not its square."""
    from airlint.model.wiring import Wiring  # noqa: PLC0415
    from airlint.rules.base import LintOptions  # noqa: PLC0415
    from airlint.rules.linting import lint_bytes  # noqa: PLC0415

    resolved = [0]
    real = Wiring.motor_index

    def counting(self: Wiring, *args: Any, **kwargs: Any) -> int | None:
        resolved[0] += 1
        return real(self, *args, **kwargs)

    monkeypatch.setattr(Wiring, "motor_index", counting)
    counts = []
    for count in (200, 400):
        resolved[0] = 0
        lint_bytes(_nps_table(count), "big.xml", LintOptions())
        counts.append(resolved[0])
    assert counts[0] > 200 and counts[1] <= 2.2 * counts[0]
