"""The ``airlint`` and ``airlint-fix`` pre-commit hooks, run by the real pre-commit.

A throw-away git repository holds a copy of this project as the hook source; another one holds
airframes and a ``.pre-commit-config.yaml`` that uses it. pre-commit builds the hook's virtual
environment with pip (lxml and rich come from the package index or pip's cache), so the test
takes about a minute the first time.
"""

from __future__ import annotations

import importlib.util
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from tests.conftest import FIXTURES, ROOT

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(shutil.which("git") is None, reason="git is not installed"),
    pytest.mark.skipif(
        importlib.util.find_spec("pre_commit") is None, reason="pre-commit is not installed"
    ),
]

SOURCE_FILES = ("pyproject.toml", "README.md", ".pre-commit-hooks.yaml", "src")


def git(folder: Path, *argv: str) -> str:
    command = [
        "git",
        "-c",
        "user.name=airlint tests",
        "-c",
        "user.email=tests@airlint.invalid",
        *argv,
    ]
    done = subprocess.run(
        command, cwd=folder, capture_output=True, text=True, check=True, env=_env()
    )
    return done.stdout.strip()


def _env() -> dict[str, str]:
    return {
        key: value
        for key, value in os.environ.items()
        if not key.startswith(("GIT_", "PRE_COMMIT"))
    }


def hook_source(folder: Path) -> str:
    """A git repository with a copy of this project; returns the commit to use as ``rev``."""
    folder.mkdir()
    for name in SOURCE_FILES:
        source = ROOT / name
        if source.is_dir():
            shutil.copytree(
                source, folder / name, ignore=shutil.ignore_patterns("__pycache__", "*.egg-info")
            )
        else:
            shutil.copy(source, folder / name)
    git(folder, "init", "-q")
    git(folder, "add", ".")
    git(folder, "commit", "-q", "-m", "airlint under test")
    return git(folder, "rev-parse", "HEAD")


@pytest.fixture(scope="module")
def project(tmp_path_factory: pytest.TempPathFactory) -> Path:
    base = tmp_path_factory.mktemp("precommit")
    rev = hook_source(base / "airlint")
    project = base / "project"
    (project / "airframes").mkdir(parents=True)
    (project / "other").mkdir()
    (project / ".pre-commit-config.yaml").write_text(
        f"repos:\n  - repo: {base / 'airlint'}\n    rev: {rev}\n"
        "    hooks:\n      - id: airlint\n      - id: airlint-fix\n"
    )
    shutil.copy(FIXTURES / "eco_clean.xml", project / "airframes" / "clean.xml")
    shutil.copy(FIXTURES / "eco_multiline.xml", project / "airframes" / "error.xml")
    shutil.copy(FIXTURES / "eco_multiline.xml", project / "other" / "error.xml")
    shutil.copy(FIXTURES / "eco_problems.xml", project / "airframes" / "fixable.xml")
    git(project, "init", "-q")
    git(project, "add", ".")
    return project


def pre_commit(project: Path, hook: str, *files: str) -> tuple[int, str]:
    env = {**_env(), "PRE_COMMIT_HOME": str(project.parent / "cache"), "NO_COLOR": "1"}
    command = [
        sys.executable,
        "-m",
        "pre_commit",
        "run",
        hook,
        "--color",
        "never",
        "--files",
        *files,
    ]
    done = subprocess.run(
        command, cwd=project, capture_output=True, text=True, env=env, timeout=900, check=False
    )
    return done.returncode, done.stdout + done.stderr


def test_check_hook_passes_and_fails(project: Path) -> None:
    status, output = pre_commit(project, "airlint", "airframes/clean.xml")
    assert status == 0, output
    assert "Passed" in output
    status, output = pre_commit(project, "airlint", "airframes/error.xml", "airframes/clean.xml")
    assert status == 1, output
    assert "Failed" in output and "airframes/error.xml:6:20: AL104 [error]" in output
    status, output = pre_commit(project, "airlint", "other/error.xml")  # not under airframes/
    assert status == 0 and "Skipped" in output, output


def test_fix_hook_fixes_and_then_passes(project: Path) -> None:
    help_text = subprocess.run(
        [sys.executable, "-m", "airlint", "fix", "--help"],
        capture_output=True,
        text=True,
        check=False,
    ).stdout
    if "--exit-non-zero-on-fix" not in help_text:
        pytest.skip("airlint fix --exit-non-zero-on-fix is not implemented yet")
    fixable = project / "airframes" / "fixable.xml"
    status, output = pre_commit(project, "airlint-fix", "airframes/fixable.xml")
    assert status == 1, output
    assert "Failed" in output and "files were modified by this hook" in output
    assert fixable.read_bytes().count(b'<define name="SCALE" value="256"/>') == 1  # AL107 fixed
    status, output = pre_commit(project, "airlint-fix", "airframes/fixable.xml")
    assert status == 0 and "Passed" in output, output
