"""The command line a new user meets: version, usage errors, what an empty run says, the options
``check`` and ``fix`` share, ``--paparazzi-home``, and which files a folder gives."""

from __future__ import annotations

import argparse
import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from airlint import __version__, cli
from airlint.fixes import writer
from airlint.reporters import github
from tests.conftest import FIXTURES, GEOMETRIES, run_cli

AIRFRAME = FIXTURES / "AL107_duplicate_define_fail.xml"
NOT_AN_AIRFRAME = b'<?xml version="1.0"?>\n<flight_plan name="x"/>\n'


# Version and usage ---------------------------------------------------------------------------


@pytest.mark.parametrize("flag", ["-V", "--version"])
def test_version(capsys: pytest.CaptureFixture[str], flag: str) -> None:
    with pytest.raises(SystemExit) as exit_info:
        run_cli(capsys, flag)
    assert exit_info.value.code == 0
    assert capsys.readouterr().out == f"airlint {__version__}\n"


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        ((), "airlint: error: no command given"),
        (("--verison",), "unknown option --verison (did you mean --version?)"),
        (("chek", "x.xml"), "unknown command 'chek' (did you mean check?)"),
    ],
)
def test_no_command_or_a_typo_prints_the_usage_and_a_help_hint(
    capsys: pytest.CaptureFixture[str], argv: tuple[str, ...], message: str
) -> None:
    status, out, err = run_cli(capsys, *argv)
    assert status == 2 and out == ""
    lines = err.splitlines()
    assert lines[0].startswith("usage: airlint ")
    assert message in err
    assert lines[-1] == "Run 'airlint --help' for more information."


@pytest.mark.parametrize(
    ("argv", "message"),
    [
        (("check", "--strcit"), "unrecognized arguments: --strcit (did you mean --strict?)"),
        (("check", "--add"), "unrecognized arguments: --add (did you mean --add-suppressions?)"),
        (("fix", "--unsafe"), "unrecognized arguments: --unsafe (did you mean --unsafe-fixes?)"),
        (("fix", "--selct=AL1"), "unrecognized arguments: --selct=AL1 (did you mean --select?)"),
        (("check", "--bogus"), "unrecognized arguments: --bogus"),
        (("show", "--tabel"), "unrecognized arguments: --tabel (did you mean --table?)"),
        (("check", "--jobs", "x"), "argument -j/--jobs: 'x' is not a number of processes"),
        (("rule", "--format", "html"), "argument --format: invalid choice: 'html'"),
    ],
)
def test_a_mistyped_option_of_a_command_prints_its_usage_and_a_help_hint(
    capsys: pytest.CaptureFixture[str], argv: tuple[str, ...], message: str
) -> None:
    status, out, err = run_cli(capsys, *argv, str(AIRFRAME))
    assert status == 2 and out == ""
    lines = err.splitlines()
    assert lines[0].startswith(f"usage: airlint {argv[0]} ")
    assert f"airlint {argv[0]}: error: {message}" in err
    assert "did you mean" in message or "did you mean" not in err  # no implausible guess
    assert lines[-1] == f"Run 'airlint {argv[0]} --help' for more information."


@pytest.mark.parametrize(
    "argv",
    [
        ("check", "--add", "FILE"),  # not --add-suppressions, which would rewrite the file
        ("check", "--sel", "AL1", "FILE"),
        ("fix", "--unsafe", "FILE"),  # not --unsafe-fixes
        ("fix", "--exit-non", "FILE"),
        ("fix", "--norm", "wiki", "FILE"),
        ("show", "FILE", "--tab", "1"),
        ("rule", "--al"),
        ("mix", "--pres", "QUAD_X"),
    ],
)
def test_an_abbreviated_option_is_refused_and_changes_nothing(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, argv: tuple[str, ...]
) -> None:
    target = tmp_path / "a.xml"
    shutil.copyfile(AIRFRAME, target)
    before = target.read_bytes()
    status, out, err = run_cli(capsys, *(str(target) if a == "FILE" else a for a in argv))
    assert status == 2 and out == "" and "unrecognized arguments" in err
    assert target.read_bytes() == before


def test_every_parser_refuses_abbreviations() -> None:
    parser = cli.build_parser()
    parsers = [parser, *cli.commands_of(parser).values()]
    assert len(parsers) == 6 and not any(p.allow_abbrev for p in parsers)


@pytest.mark.parametrize("jobs", ["0", "-1", "1.5", "two"])
def test_jobs_must_be_at_least_one(capsys: pytest.CaptureFixture[str], jobs: str) -> None:
    status, out, err = run_cli(capsys, "check", "-j", jobs, str(AIRFRAME))
    assert status == 2 and out == ""
    assert f"argument -j/--jobs: {jobs!r} is not a number of processes (1 or more)" in err


def test_one_job_checks(capsys: pytest.CaptureFixture[str]) -> None:
    assert run_cli(capsys, "check", "-j", "1", str(AIRFRAME))[0] in (0, 1)


def test_help_says_check_lints_the_current_folder_without_a_path(
    capsys: pytest.CaptureFixture[str],
) -> None:
    with pytest.raises(SystemExit):
        run_cli(capsys, "check", "--help")
    text = " ".join(capsys.readouterr().out.split())
    assert "the current folder when no PATH is given" in text
    assert "default: the current folder" in text


def test_check_without_a_path_lints_the_current_folder(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    shutil.copy(AIRFRAME, tmp_path / "quad.xml")
    monkeypatch.chdir(tmp_path)
    status, out, _ = run_cli(capsys, "check", "--isolated", "--format", "concise")
    assert status == 0 and out.startswith("quad.xml:")


# Nothing checked, nothing claimed --------------------------------------------------------------


def test_a_missing_file_prints_no_success_line(capsys: pytest.CaptureFixture[str]) -> None:
    status, out, err = run_cli(capsys, "check", "nope.xml")
    assert status == 2 and out == ""
    assert err == "airlint: error: nope.xml: no such file or folder\n"


def test_an_empty_folder_and_a_folder_of_other_xml_are_both_errors(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    empty, other = tmp_path / "empty", tmp_path / "other"
    empty.mkdir()
    other.mkdir()
    (other / "plan.xml").write_bytes(NOT_AN_AIRFRAME)
    status, out, err = run_cli(capsys, "check", str(empty))
    assert (status, out) == (2, "") and "no XML files in this folder" in err
    status, out, err = run_cli(capsys, "check", str(other))
    assert (status, out) == (2, "")
    assert err == (
        f"airlint: error: {other}: no airframe in this folder (1 XML file skipped: "
        "not an airframe)\n"
    )
    # beside an airframe, other XML is skipped and counted, as before
    shutil.copy(AIRFRAME, other / "quad.xml")
    status, out, err = run_cli(capsys, "check", "--select", "AL107", str(other))
    assert status == 0 and "(1 non-airframe XML file skipped)" in out and err == ""


def test_fix_on_a_read_only_file_prints_no_success_line(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    target = tmp_path / "quad.xml"
    shutil.copy(AIRFRAME, target)

    def refuse(*args: object, **kwargs: object) -> None:
        raise writer.WriteError("the file is read-only")

    monkeypatch.setattr(writer, "write_locked", refuse)
    status, out, err = run_cli(capsys, "fix", "--isolated", str(target))
    assert status == 2 and out == ""
    assert "no problems" not in err and "Fixed" not in err
    assert "the file is read-only" in err


# fix shares check's report options ---------------------------------------------------------


@pytest.fixture
def duplicate(tmp_path: Path) -> Path:
    target = tmp_path / "quad.xml"
    shutil.copy(AIRFRAME, target)
    return target


def test_fix_format(capsys: pytest.CaptureFixture[str], duplicate: Path) -> None:
    status, out, err = run_cli(capsys, "fix", "--isolated", "--format", "json", str(duplicate))
    document = json.loads(out)
    assert document["files_checked"] == 1
    assert "AL107" not in {finding["code"] for finding in document["findings"]}
    assert "Fixed 1 finding in 1 file" in err
    status, _, err = run_cli(capsys, "fix", "--format", "yaml", str(duplicate))
    assert status == 2 and "unknown format 'yaml'" in err


def test_fix_fail_on_and_strict(capsys: pytest.CaptureFixture[str], tmp_path: Path) -> None:
    source = FIXTURES / "seed_supervision_typo.xml"  # AL109 (warning) stays after fixing
    geometry = str(GEOMETRIES / "seed_hexa.toml")  # AL204 fixes the typo, safely
    for argv, expected in (([], 0), (["--strict"], 1), (["--fail-on", "warning"], 1)):
        target = tmp_path / f"seed{len(argv)}.xml"
        shutil.copy(source, target)
        status, _, _ = run_cli(
            capsys, "fix", "--isolated", "--geometry", geometry, *argv, str(target)
        )
        assert status == expected, argv


def test_fix_accepts_no_cache(capsys: pytest.CaptureFixture[str], duplicate: Path) -> None:
    status, _, err = run_cli(capsys, "fix", "--isolated", "--no-cache", str(duplicate))
    assert status == 0 and "Fixed 1 finding" in err


def test_asking_for_an_unsafe_fix_by_name_applies_it(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    target = tmp_path / "type.xml"
    shutil.copy(FIXTURES / "AL603_expandable_type_fail.xml", target)
    status, _, err = run_cli(capsys, "fix", "--isolated", "--expand-type", str(target))
    assert status == 0 and "left out" not in err
    assert b"ROLL_COEF" in target.read_bytes() and b'name="TYPE"' not in target.read_bytes()

    target = tmp_path / "norm.xml"
    shutil.copy(FIXTURES / "AL602_other_normalization_fail.xml", target)
    before = target.read_bytes()
    status, _, err = run_cli(
        capsys, "fix", "--isolated", "--normalization", "per-axis", str(target)
    )
    assert "left out" not in err and target.read_bytes() != before
    # other unsafe fixes still need --unsafe-fixes
    target = tmp_path / "legacy.xml"
    shutil.copy(FIXTURES / "AL109_legacy_supervision_fail.xml", target)
    _, _, err = run_cli(capsys, "fix", "--isolated", "--expand-type", str(target))
    assert "left out (--unsafe-fixes)" in err


# --paparazzi-home ------------------------------------------------------------------------------


@pytest.mark.parametrize("command", ["check", "fix"])
def test_a_paparazzi_home_that_does_not_exist_is_a_usage_error(
    capsys: pytest.CaptureFixture[str], command: str, duplicate: Path
) -> None:
    status, out, err = run_cli(
        capsys, command, "--paparazzi-home", "/does/not/exist", str(duplicate)
    )
    assert (status, out) == (2, "")
    assert err == "airlint: error: --paparazzi-home /does/not/exist: no such folder\n"


def test_a_configured_paparazzi_home_that_does_not_exist_is_a_usage_error(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    shutil.copy(AIRFRAME, tmp_path / "quad.xml")
    (tmp_path / "airlint.toml").write_text('paparazzi-home = "../paparazzi"\n')
    monkeypatch.chdir(tmp_path)
    status, out, err = run_cli(capsys, "check", "quad.xml")
    assert (status, out) == (2, "")
    assert err == "airlint: error: airlint.toml: paparazzi-home: '../paparazzi': no such folder\n"


def test_config_errors_show_the_file_relative_to_the_current_folder(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    (tmp_path / "lab").mkdir()
    shutil.copy(AIRFRAME, tmp_path / "lab" / "quad.xml")
    (tmp_path / "lab" / "airlint.toml").write_text('selct = ["AL1"]\n')
    monkeypatch.chdir(tmp_path)
    _, _, err = run_cli(capsys, "check", "lab")
    assert err.startswith("airlint: error: lab/airlint.toml: unknown key selct (known: select, ")


# Discovery -------------------------------------------------------------------------------------


@pytest.fixture
def tree(tmp_path: Path) -> Path:
    root = tmp_path / "tree"
    for folder in ("airframes", ".git", ".hidden", "node_modules/pkg", "build"):
        (root / folder).mkdir(parents=True)
    for name in (
        "airframes/quad.xml",
        ".hidden/quad.xml",
        "node_modules/pkg/quad.xml",
        "build/quad.xml",
        "airframes/.backup.xml",
    ):
        shutil.copy(AIRFRAME, root / name)
    return root


def _checked(capsys: pytest.CaptureFixture[str], *argv: str) -> set[str]:
    status, out, err = run_cli(
        capsys, "check", "--isolated", "--select", "AL107", "--format", "concise", *argv
    )
    assert status == 0, err
    return {line.split(":", 1)[0] for line in out.splitlines()}


def test_discovery_skips_hidden_folders_and_node_modules(
    capsys: pytest.CaptureFixture[str], tree: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    monkeypatch.chdir(tree)
    assert _checked(capsys, ".") == {"airframes/quad.xml", "build/quad.xml"}
    assert _checked(capsys, "--no-ignore", ".") == {
        "airframes/quad.xml",
        "airframes/.backup.xml",
        ".hidden/quad.xml",
        "node_modules/pkg/quad.xml",
        "build/quad.xml",
    }
    assert _checked(capsys, ".hidden") == {".hidden/quad.xml"}  # a named folder is searched
    assert _checked(capsys, "node_modules/pkg/quad.xml") == {"node_modules/pkg/quad.xml"}


@pytest.mark.skipif(shutil.which("git") is None, reason="git is not installed")
def test_discovery_honours_gitignore(
    capsys: pytest.CaptureFixture[str], tree: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    shutil.rmtree(tree / ".git")
    subprocess.run(["git", "init", "-q", str(tree)], check=True)
    (tree / ".gitignore").write_text("build/\n")
    monkeypatch.chdir(tree)
    assert _checked(capsys, ".") == {"airframes/quad.xml"}
    assert _checked(capsys, "--no-ignore", ".") >= {"airframes/quad.xml", "build/quad.xml"}
    assert _checked(capsys, "build/quad.xml") == {"build/quad.xml"}  # a named file is checked


# GitHub job summary ----------------------------------------------------------------------------


def test_job_summary_cells_escape_html_and_markdown() -> None:
    cell = github._cell("no <module> before </firmware> & *bold* | `code` [link](x)\nnext")
    assert "<" not in cell and ">" not in cell.replace("&gt;", "")
    assert "&lt;module&gt;" in cell and "&lt;/firmware&gt;" in cell and "&amp;" in cell
    assert r"\*bold\*" in cell and r"\|" in cell and r"\`code\`" in cell
    assert r"\[link\]\(x\)" in cell and "\n" not in cell


# The command's exit ---------------------------------------------------------------------------


def run_module(*argv: str, code: str = "") -> subprocess.CompletedProcess[bytes]:
    """``python -m airlint ARGV`` in a fresh process (the command's own exit path), after
    running ``code``."""
    program = f"import runpy, sys\n{code}\nsys.argv[0] = 'airlint'\nrunpy.run_module('airlint', run_name='__main__')\n"
    return subprocess.run([sys.executable, "-c", program, *argv], capture_output=True, check=False)


@pytest.mark.slow
@pytest.mark.parametrize(
    "argv",
    [
        ("check", "--no-cache", "--isolated", str(FIXTURES)),
        ("check", "--no-cache", "--isolated", "--format", "json", str(AIRFRAME)),
        ("check", "--no-cache", "--isolated", str(FIXTURES / "AL101_coef_count_pass.xml")),
        ("chek",),
        ("rule", "--all"),
    ],
)
def test_the_command_writes_what_main_returns(
    capsys: pytest.CaptureFixture[str], argv: tuple[str, ...]
) -> None:
    """All of the output and the exit status, as the in-process ``main`` gives them."""
    try:
        status, out, err = run_cli(capsys, *argv)
    except SystemExit as exit_info:  # argparse's own exits
        status, out, err = int(exit_info.code or 0), *capsys.readouterr()
    done = run_module(*argv)
    assert (done.returncode, done.stdout.decode(), done.stderr.decode()) == (status, out, err)
    assert len(done.stdout) > 0 or len(done.stderr) > 0


def test_the_command_runs_the_exit_handlers() -> None:
    done = run_module(
        "check", "--no-cache", "--isolated", str(AIRFRAME),
        code="import atexit\natexit.register(lambda: print('handler ran'))",
    )  # fmt: skip
    assert done.returncode == 0 and done.stdout.endswith(b"handler ran\n")


@pytest.mark.slow
def test_a_reader_that_goes_away_still_ends_quietly() -> None:
    reader = subprocess.Popen(  # reads one byte, then closes the pipe
        [sys.executable, "-c", "import sys; sys.stdin.buffer.read(1)"], stdin=subprocess.PIPE
    )
    program = (
        "import runpy, sys\nsys.argv[0] = 'airlint'\n"
        "runpy.run_module('airlint', run_name='__main__')\n"
    )
    argv = ["check", "--no-cache", "--isolated", str(FIXTURES), str(FIXTURES), str(FIXTURES)]
    done = subprocess.run(
        [sys.executable, "-c", program, *argv], stdout=reader.stdin, stderr=subprocess.PIPE,
        check=False,
    )  # fmt: skip
    assert reader.stdin is not None
    reader.stdin.close()
    reader.wait()
    assert done.returncode == 1 and b"Traceback" not in done.stderr


# The help formatter that needs no shutil ------------------------------------------------------


@given(st.one_of(st.none(), st.integers(-5, 300).map(str), st.text(max_size=4)))
def test_terminal_columns_are_what_shutil_says(columns: str | None) -> None:
    saved = os.environ.get("COLUMNS")
    try:
        if columns is None:
            os.environ.pop("COLUMNS", None)
        elif "\0" not in columns:
            os.environ["COLUMNS"] = columns
        assert cli.terminal_columns() == shutil.get_terminal_size().columns
    finally:
        if saved is None:
            os.environ.pop("COLUMNS", None)
        else:
            os.environ["COLUMNS"] = saved


@pytest.mark.parametrize("columns", ["40", "80", "132"])
def test_help_reads_as_argparse_writes_it(monkeypatch: pytest.MonkeyPatch, columns: str) -> None:
    """Every command's help, wrapped by airlint's formatter and by argparse's own."""
    monkeypatch.setenv("COLUMNS", columns)
    ours = cli.build_parser()
    monkeypatch.setattr(cli, "_Formatter", argparse.HelpFormatter)
    stock = cli.build_parser()
    assert ours.format_help() == stock.format_help()
    for name, parser in cli.commands_of(ours).items():
        assert parser.formatter_class is not argparse.HelpFormatter
        assert parser.format_help() == cli.commands_of(stock)[name].format_help()


# Rule selection and configuration on the command line ----------------------------------------


def test_select_and_ignore_take_rule_names_as_rule_does(
    capsys: pytest.CaptureFixture[str],
) -> None:
    by_code = run_cli(
        capsys, "check", "--isolated", "--select", "AL107", "--format", "json", str(AIRFRAME)
    )
    by_name = run_cli(
        capsys,
        "check",
        "--isolated",
        "--select",
        "Duplicate-Define",
        "--format",
        "json",
        str(AIRFRAME),
    )
    assert by_name == by_code and json.loads(by_code[1])["findings"]
    ignored = run_cli(
        capsys,
        "check",
        "--isolated",
        "--select",
        "al1",
        "--ignore",
        "duplicate-define",
        str(AIRFRAME),
    )
    assert ignored[:2] == (0, "no problems in 1 file\n")


@pytest.mark.parametrize("option", ["--select", "--ignore"])
def test_an_unknown_selector_is_quoted_as_written(
    capsys: pytest.CaptureFixture[str], option: str
) -> None:
    status, out, err = run_cli(capsys, "check", option, "al1, Bogus-Name,al2x", str(AIRFRAME))
    assert (status, out) == (2, "")
    assert err == (
        f"airlint: error: {option}: unknown rule codes or names Bogus-Name, al2x "
        "(airlint rule --all lists them)\n"
    )


@pytest.mark.parametrize(
    ("override", "example"),
    [
        ("format=json", 'format="json"'),
        ("select=AL1,AL2", 'select=["AL1", "AL2"]'),
        ("fail-on = warning", 'fail-on="warning"'),
    ],
)
def test_a_bare_word_in_config_is_told_to_be_quoted(
    capsys: pytest.CaptureFixture[str], override: str, example: str
) -> None:
    status, out, err = run_cli(capsys, "check", "--config", override, str(AIRFRAME))
    assert (status, out) == (2, "") and err.count("\n") == 1
    assert err.rstrip().endswith(f"; a string needs quotes in TOML, e.g. --config '{example}'")
    assert run_cli(capsys, "check", "--config", example, str(AIRFRAME))[0] in (0, 1)


@pytest.mark.parametrize("override", ["fail-on = 3", "select = [", "format = true"])
def test_no_quoting_hint_where_quotes_are_not_the_problem(
    capsys: pytest.CaptureFixture[str], override: str
) -> None:
    status, _, err = run_cli(capsys, "check", "--config", override, str(AIRFRAME))
    assert status == 2 and "needs quotes" not in err


DTD_NOTE = "a DTD in"


def _notes_of_copies(
    capsys: pytest.CaptureFixture[str],
    folder: Path,
    monkeypatch: pytest.MonkeyPatch,
    fixture: str,
    count: int,
    marker: str,
) -> tuple[list[str], list[str]]:
    """The names of ``count`` copies of ``fixture`` made in ``folder`` (the current folder,
    outside any Paparazzi tree), and the run's notes that hold ``marker``."""
    monkeypatch.chdir(folder)
    monkeypatch.delenv("PAPARAZZI_HOME", raising=False)
    names = [f"a{i}.xml" for i in range(count)]
    for name in names:
        shutil.copyfile(FIXTURES / fixture, folder / name)
    _, _, err = run_cli(capsys, "check", "--isolated", *names)
    return names, [line for line in err.splitlines() if marker in line]


@pytest.mark.parametrize("count", [1, 2])
def test_the_dtd_note_is_grammatical_and_can_be_silenced(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch, count: int
) -> None:
    names, notes = _notes_of_copies(
        capsys, tmp_path, monkeypatch, "AL007_doctype_not_found_fail.xml", count, DTD_NOTE
    )
    if count == 1:
        assert notes == [
            "airlint: note: 1 file names a DTD in its DOCTYPE that is not there (outside a "
            "whole Paparazzi tree), so it was not validated against it (AL006) and its DOCTYPE "
            "was not reported (AL007); lint in a Paparazzi checkout to check it, or set "
            "dtd-note = false to silence this note"
        ]
    else:
        assert notes and notes[0].startswith(
            "airlint: note: 2 files name a DTD in their DOCTYPE that is not there (outside a "
            "whole Paparazzi tree), so they were not validated against it"
        )
    (tmp_path / "airlint.toml").write_text("dtd-note = false\n")
    assert DTD_NOTE not in run_cli(capsys, "check", *names)[2]
    assert (
        DTD_NOTE
        not in run_cli(capsys, "check", "--isolated", "--config", "dtd-note=false", *names)[2]
    )


def test_a_bare_word_in_a_config_file_is_told_to_be_quoted(
    capsys: pytest.CaptureFixture[str], tmp_path: Path
) -> None:
    config = tmp_path / "airlint.toml"
    config.write_text("format = json\n")
    status, out, err = run_cli(capsys, "check", "--config", str(config), str(AIRFRAME))
    assert (status, out) == (2, "") and err.count("\n") == 1
    assert "invalid TOML: Invalid value (at line 1, column 10)" in err
    assert err.rstrip().endswith('; a string needs quotes in TOML, e.g. format = "json"')
    config.write_text('format = "json"\n')
    assert run_cli(capsys, "check", "--config", str(config), str(AIRFRAME))[0] in (0, 1)


@pytest.mark.parametrize(("given", "kept"), [(None, "1"), ("3", "3")])
def test_the_command_runs_openblas_on_one_thread_unless_told(given: str | None, kept: str) -> None:
    """The mixing math's matrices are tiny: OpenBLAS's thread per core would cost each process
    some 0.1 s of CPU at numpy's import. A value the user set is left alone."""
    env = {k: v for k, v in os.environ.items() if k != "OPENBLAS_NUM_THREADS"}
    if given is not None:
        env["OPENBLAS_NUM_THREADS"] = given
    code = (
        "import os, sys\n"
        "from airlint import cli\n"
        "sys.argv = ['airlint', '--version']\n"
        "try:\n    cli.run()\n"
        "except SystemExit:\n    print(os.environ['OPENBLAS_NUM_THREADS'], file=sys.stderr)\n"
    )
    done = subprocess.run(
        [sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True
    )
    assert done.stderr.strip().splitlines()[-1] == kept


@pytest.mark.parametrize("count", [1, 2])
def test_the_simulator_note_is_grammatical(
    capsys: pytest.CaptureFixture[str], tmp_path: Path, monkeypatch: pytest.MonkeyPatch, count: int
) -> None:
    _, notes = _notes_of_copies(
        capsys, tmp_path, monkeypatch, "AL502_nps_model_missing_fail.xml", count, "a JSBSim model"
    )
    files, them = ("1 file names", "it") if count == 1 else ("2 files name", "them")
    assert notes == [
        f"airlint: note: {files} a JSBSim model (NPS_JSBSIM_MODEL) that is not there, outside "
        "a whole Paparazzi tree, so the simulator was not checked against it (AL502, AL503); "
        f"lint {them} in a Paparazzi checkout to check {them}"
    ]
