"""Configuration files, command-line overrides and exit statuses."""

from __future__ import annotations

import argparse
import json
import os
import shutil
from pathlib import Path

import pytest

from airlint.commands import check as check_command
from airlint.findings import Severity
from airlint.run.config import Glob
from tests.conftest import FIXTURES, run_cli

STABLE = "AL0,AL1,AL2,AL9"  # the families these tests use; others may add findings


@pytest.fixture
def project(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> Path:
    """A project folder with airframes/problems.xml (AL107, AL202 warnings) and error.xml (AL104)."""
    airframes = tmp_path / "airframes"
    airframes.mkdir()
    shutil.copy(FIXTURES / "eco_problems.xml", airframes / "problems.xml")
    shutil.copy(FIXTURES / "eco_multiline.xml", airframes / "error.xml")
    monkeypatch.chdir(tmp_path)
    monkeypatch.delenv("GITHUB_ACTIONS", raising=False)
    return tmp_path


def codes(capsys: pytest.CaptureFixture[str], *argv: str) -> tuple[int, list[str]]:
    """Exit status and the codes found, by path name: ``problems.xml:AL107``."""
    status, out, err = run_cli(capsys, "check", "--format", "json", *argv)
    assert err == "" or status == 2, err
    findings = json.loads(out)["findings"] if out else []
    return status, [f"{Path(f['path']).name}:{f['code']}" for f in findings]


def write(path: Path, text: str) -> Path:
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")
    return path


def test_defaults_without_configuration(project: Path, capsys: pytest.CaptureFixture[str]) -> None:
    status, found = codes(capsys, "--select", STABLE, "airframes")
    assert status == 1  # AL104 is an error
    assert found == ["error.xml:AL104", "problems.xml:AL107", "problems.xml:AL202"]


def test_select_and_ignore_prefixes(project: Path, capsys: pytest.CaptureFixture[str]) -> None:
    write(project / "airlint.toml", 'select = ["AL1", "AL2"]\nignore = ["AL104"]\n')
    assert codes(capsys, "airframes") == (0, ["problems.xml:AL107", "problems.xml:AL202"])


def test_command_line_beats_the_file(project: Path, capsys: pytest.CaptureFixture[str]) -> None:
    write(
        project / "pyproject.toml",
        f'[project]\nname = "x"\n\n[tool.airlint]\nselect = {json.dumps(STABLE.split(","))}\n'
        'ignore = ["AL1"]\n',
    )
    assert codes(capsys, "airframes")[1] == ["problems.xml:AL202"]
    assert codes(capsys, "--ignore", "AL202", "airframes")[1] == []  # both ignores apply
    # --select on the command line starts the selection afresh, then --ignore removes
    status, found = codes(capsys, "--select", "AL1", "--ignore", "AL104", "airframes")
    assert (status, found) == (0, ["problems.xml:AL107"])


def test_config_key_value_overrides(project: Path, capsys: pytest.CaptureFixture[str]) -> None:
    write(project / "airlint.toml", 'select = ["AL104"]\nfail-on = "error"\n')
    assert codes(capsys, "airframes") == (1, ["error.xml:AL104"])
    status, found = codes(
        capsys, "--config", 'select = ["AL107"]', "--config", "fail-on='warning'", "airframes"
    )
    assert (status, found) == (1, ["problems.xml:AL107"])


def test_config_file_option_and_isolated(project: Path, capsys: pytest.CaptureFixture[str]) -> None:
    write(project / "airlint.toml", 'select = ["AL104"]\n')
    other = write(project / "elsewhere" / "strict.toml", 'select = ["AL202"]\n')
    assert codes(capsys, "--config", str(other), "airframes")[1] == ["problems.xml:AL202"]
    assert codes(capsys, "--isolated", "--select", STABLE, "airframes")[1] == [
        "error.xml:AL104", "problems.xml:AL107", "problems.xml:AL202",
    ]  # fmt: skip
    status, _out, err = run_cli(capsys, "check", "--isolated", "--config", str(other), "airframes")
    assert status == 2 and "cannot be combined" in err


def test_closest_configuration_wins(project: Path, capsys: pytest.CaptureFixture[str]) -> None:
    write(project / "airlint.toml", 'select = ["AL104"]\n')
    write(project / "airframes" / "pyproject.toml", '[tool.airlint]\nselect = ["AL107"]\n')
    assert codes(capsys, "airframes")[1] == ["problems.xml:AL107"]  # not merged with the parent
    # a pyproject.toml without [tool.airlint] does not count; airlint.toml beats it in a folder
    write(project / "airframes" / "pyproject.toml", '[project]\nname = "x"\n')
    assert codes(capsys, "airframes")[1] == ["error.xml:AL104"]
    write(project / "airframes" / "pyproject.toml", '[tool.airlint]\nselect = ["AL107"]\n')
    write(project / "airframes" / "airlint.toml", 'select = ["AL202"]\n')
    assert codes(capsys, "airframes")[1] == ["problems.xml:AL202"]


def test_a_pyproject_table_named_with_escapes_is_found(
    project: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    """The quick test for the word "airlint" before parsing a pyproject.toml does not miss a
    table whose name TOML spells with escapes."""
    write(project / "airlint.toml", 'select = ["AL104"]\n')
    write(
        project / "airframes" / "pyproject.toml",
        '[tool."\\u0061irl\\U00000069nt"]\nselect = ["AL107"]\n',
    )
    assert codes(capsys, "airframes")[1] == ["problems.xml:AL107"]


def test_per_file_ignores(project: Path, capsys: pytest.CaptureFixture[str]) -> None:
    write(
        project / "airlint.toml",
        f"select = {json.dumps(STABLE.split(','))}\n"
        '[per-file-ignores]\n"airframes/prob*.xml" = ["AL107"]\n"error.xml" = ["AL1"]\n',
    )
    assert codes(capsys, "airframes")[1] == ["problems.xml:AL202"]


def test_globs() -> None:
    root = "/p"
    assert Glob(root, "airframes/*.xml").matches("/p/airframes/a.xml")
    assert not Glob(root, "airframes/*.xml").matches("/p/airframes/sub/a.xml")
    assert Glob(root, "airframes/**/*.xml").matches("/p/airframes/sub/deep/a.xml")
    assert Glob(root, "**/a.xml").matches("/p/a.xml")
    assert Glob(root, "a?.xml").matches("/p/x/ab.xml")  # no '/': the name anywhere
    assert Glob(root, "[!b]*.xml").matches("/p/a.xml")
    assert not Glob(root, "*.xml").matches("/elsewhere/a.xml")


def test_severity_and_fail_on(project: Path, capsys: pytest.CaptureFixture[str]) -> None:
    write(project / "airlint.toml", 'select = ["AL107", "AL202"]\n')
    assert codes(capsys, "airframes")[0] == 0  # warnings only
    assert codes(capsys, "--strict", "airframes")[0] == 1
    write(project / "airlint.toml", 'select = ["AL107", "AL202"]\n[severity]\nAL107 = "error"\n')
    status, out, _ = run_cli(capsys, "check", "--format", "json", "airframes")
    assert status == 1
    assert [f["severity"] for f in json.loads(out)["findings"]] == ["error", "warning"]
    write(
        project / "airlint.toml",
        'select = ["AL107", "AL202"]\nfail-on = "warning"\n[severity]\nAL1 = "info"\n',
    )
    assert codes(capsys, "airframes")[0] == 1  # AL202 is still a warning
    assert codes(capsys, "--fail-on", "error", "airframes")[0] == 0  # the command line wins
    assert codes(capsys, "--ignore", "AL202", "airframes")[0] == 0  # AL107 is info now


def test_format_from_configuration(project: Path, capsys: pytest.CaptureFixture[str]) -> None:
    write(project / "airlint.toml", 'format = "concise"\nselect = ["AL104"]\n')
    status, out, _ = run_cli(capsys, "check", "airframes")
    assert status == 1 and out.startswith("airframes/error.xml:6:20: AL104 [error] ")
    assert run_cli(capsys, "check", "--format", "json", "airframes")[1].startswith("{")


def test_geometry_per_glob(project: Path, capsys: pytest.CaptureFixture[str]) -> None:
    shutil.copy(FIXTURES / "eco_clean.xml", project / "airframes" / "quad.xml")
    write(
        project / "airlint.toml",
        'select = ["AL2"]\n[geometry]\n"airframes/quad.xml" = "QUAD_PLUS"\n',
    )
    assert codes(capsys, "airframes/quad.xml") == (1, ["quad.xml:AL204", "quad.xml:AL204"])
    assert codes(capsys, "--geometry", "QUAD_X", "airframes/quad.xml") == (0, [])  # CLI wins
    # a geometry file is relative to the configuration file, not to the current folder
    rotors = [(0.2, -0.2, "CW"), (0.2, 0.2, "CCW"), (-0.2, 0.2, "CW"), (-0.2, -0.2, "CCW")]
    write(
        project / "layouts" / "x.toml",
        "".join(f'[[rotor]]\nx = {x}\ny = {y}\nspin = "{s}"\n' for x, y, s in rotors),
    )
    write(project / "airlint.toml", '[geometry]\n"quad.xml" = "layouts/x.toml"\n')
    os.chdir(project / "airframes")
    assert codes(capsys, "--select", "AL2", "quad.xml") == (0, [])


def test_lint_options_for_other_commands(project: Path) -> None:
    (project / "paparazzi").mkdir(exist_ok=True)
    write(
        project / "airlint.toml",
        'ignore = ["AL2"]\nnormalization = "wiki"\npaparazzi-home = "paparazzi"\n'
        '[severity]\nAL107 = "error"\n[per-file-ignores]\n"error.xml" = ["AL104"]\n',
    )
    parser = argparse.ArgumentParser()
    check_command.add_lint_arguments(parser)
    args = parser.parse_args(["--select", "AL1,AL2", "airframes"])
    settings = check_command.settings_from(args)
    options = settings.lint_options("airframes/problems.xml")
    assert options.enabled("AL107") and options.enabled("AL202") and not options.enabled("AL001")
    assert options.severities["AL107"] is Severity.ERROR
    assert options.normalization == "wiki"
    assert options.paparazzi_home == str(project.resolve() / "paparazzi")
    assert not settings.lint_options("airframes/error.xml").enabled("AL104")


@pytest.mark.parametrize(
    ("config", "message"),
    [
        ('selct = ["AL1"]\nformats = "json"\n', "unknown keys selct, formats"),
        ('select = ["AL1", "AL777", "XY"]\n', "select: unknown rule codes or names AL777, XY"),
        ('[per-file-ignores]\n"*.xml" = ["AL3000"]\n', "unknown rule code or name AL3000"),
        ('[severity]\nAL107 = "fatal"\n', "severity: AL107 must be error, warning or info"),
        ('[severity]\nAL1077 = "info"\n', "unknown rule code AL1077"),
        ('fail-on = "never"\n', "fail-on must be error, warning or info"),
        ('normalization = "metric"\n', "normalization must be paparazzi or wiki or per-axis"),
        ('format = "xml"\n', "format must be text or concise"),
        ("select = 'AL1'\n", "select must be a list of rule codes"),
        ("select = [\n", "invalid TOML"),
    ],
)
def test_bad_configuration_is_a_usage_error(
    project: Path, capsys: pytest.CaptureFixture[str], config: str, message: str
) -> None:
    write(project / "airlint.toml", config)
    status, out, err = run_cli(capsys, "check", "airframes")
    assert status == 2 and out == ""
    assert err.count("\n") == 1 and err.startswith("airlint: error: ") and message in err
    assert "Traceback" not in err


@pytest.mark.parametrize(
    "argv",
    [
        ["--select", "AL1,ZZ9"],
        ["--ignore", "AL9999"],
        ["--config", "bogus"],
        ["--config", "select = ["],
        ["--config", "colour = 'red'"],
    ],
)
def test_bad_command_line_is_a_usage_error(
    project: Path, capsys: pytest.CaptureFixture[str], argv: list[str]
) -> None:
    status, out, err = run_cli(capsys, "check", *argv, "airframes")
    assert status == 2 and out == "" and err.count("\n") == 1


def test_unreadable_paths_exit_2_and_the_rest_is_checked(
    project: Path, capsys: pytest.CaptureFixture[str]
) -> None:
    status, out, err = run_cli(
        capsys,
        "check",
        "--select",
        "AL104",
        "--format",
        "concise",
        "missing.xml",
        "airframes/error.xml",
    )
    assert status == 2
    assert out.startswith("airframes/error.xml:6:20: AL104")
    assert err == "airlint: error: missing.xml: no such file or folder\n"


def test_exit_zero_when_nothing_fails(project: Path, capsys: pytest.CaptureFixture[str]) -> None:
    assert codes(capsys, "--select", "AL107", "airframes")[0] == 0
    assert codes(capsys, "--select", "AL107", "--fail-on", "info", "airframes")[0] == 1
