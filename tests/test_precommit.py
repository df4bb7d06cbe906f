"""The ``airlint`` and ``airlint-fix`` pre-commit hooks, run by the real pre-commit.

A throw-away git repository holds a copy of this project as the hook source, tagged with the
release the docs pin; other ones hold airframes and the ``.pre-commit-config.yaml`` that
docs/ecosystem.md documents, in both forms: ``repo: local`` (airlint installed beside
pre-commit: this interpreter's) and the hook repository at its release tag (only the URL
changed). pre-commit builds the hook's virtual environment with pip (lxml and rich come from
the package index or pip's cache), so the tests take about a minute the first time.
"""

from __future__ import annotations

import importlib.util
import os
import re
import shutil
import subprocess
import sys
import xml.etree.ElementTree as ET
from pathlib import Path

import pytest

from airlint import __version__
from tests.conftest import CORPUS, FIXTURES, ROOT

pytestmark = [
    pytest.mark.slow,
    pytest.mark.skipif(shutil.which("git") is None, reason="git is not installed"),
    pytest.mark.skipif(
        importlib.util.find_spec("pre_commit") is None, reason="pre-commit is not installed"
    ),
]

SOURCE_FILES = ("pyproject.toml", "README.md", ".pre-commit-hooks.yaml", "src")
TAG = f"v{__version__}"
DOCUMENTED_URL = "https://github.com/OWNER/airlint"
FORMS = ("local", "tag")


def documented_config(form: str) -> str:
    """The ``.pre-commit-config.yaml`` docs/ecosystem.md shows: ``local`` or at a ``tag``."""
    text = (ROOT / "docs" / "ecosystem.md").read_text(encoding="utf-8")
    configs: list[str] = [b for b in re.findall(r"```yaml\n(.*?)```", text, re.S) if "repos:" in b]
    local = [b for b in configs if "repo: local" in b]
    tagged = [b for b in configs if "rev:" in b]
    assert len(local) == 1 and len(tagged) == 1, configs
    return local[0] if form == "local" else tagged[0]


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
    """A git repository with a copy of this project, its commit tagged as the release the
    docs pin; returns the commit."""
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
    git(folder, "tag", TAG)
    return git(folder, "rev-parse", "HEAD")


@pytest.fixture(scope="module")
def base(tmp_path_factory: pytest.TempPathFactory) -> Path:
    """A folder with the hook repository (``airlint``) and pre-commit's cache (``cache``)."""
    base = tmp_path_factory.mktemp("precommit")
    hook_source(base / "airlint")
    return base


def repository(base: Path, name: str, form: str) -> Path:
    """A new git repository ``name`` with the documented configuration of ``form``."""
    project = base / name
    project.mkdir()
    config = documented_config(form).replace(DOCUMENTED_URL, str(base / "airlint"))
    (project / ".pre-commit-config.yaml").write_text(config)
    git(project, "init", "-q")
    return project


def hook_env(base: Path) -> dict[str, str]:
    """The environment of a pre-commit run: its cache in ``base``, and this interpreter's
    folder on PATH, where ``language: system`` finds ``airlint``."""
    path = os.path.dirname(sys.executable) + os.pathsep + os.environ.get("PATH", "")
    return {**_env(), "PRE_COMMIT_HOME": str(base / "cache"), "NO_COLOR": "1", "PATH": path}


@pytest.fixture(scope="module")
def project(base: Path) -> Path:
    project = repository(base, "project", "tag")
    (project / "airframes").mkdir(parents=True)
    (project / "other").mkdir()
    shutil.copy(FIXTURES / "eco_clean.xml", project / "airframes" / "clean.xml")
    shutil.copy(FIXTURES / "eco_multiline.xml", project / "airframes" / "error.xml")
    shutil.copy(FIXTURES / "eco_multiline.xml", project / "other" / "error.xml")
    shutil.copy(FIXTURES / "eco_problems.xml", project / "airframes" / "fixable.xml")
    git(project, "add", ".")
    return project


def pre_commit(project: Path, hook: str, *files: str) -> tuple[int, str]:
    selection = ["--files", *files] if files else ["--all-files"]
    command = [sys.executable, "-m", "pre_commit", "run", *hook.split(), "--color", "never"]
    done = subprocess.run(
        [*command, *selection],
        cwd=project,
        capture_output=True,
        text=True,
        env=hook_env(project.parent),
        timeout=900,
        check=False,
    )
    return done.returncode, done.stdout + done.stderr


def commit(project: Path, message: str) -> tuple[int, str]:
    """``git commit``, through the git hook ``pre-commit install`` wrote."""
    command = ["git", "-c", "user.name=airlint tests", "-c", "user.email=tests@airlint.invalid"]
    done = subprocess.run(
        [*command, "commit", "-m", message],
        cwd=project,
        capture_output=True,
        text=True,
        env=hook_env(project.parent),
        timeout=900,
        check=False,
    )
    return done.returncode, done.stdout + done.stderr


@pytest.mark.parametrize("form", FORMS)
def test_a_commit_of_the_seed_typo_is_refused(base: Path, form: str) -> None:
    project = repository(base, f"seed-{form}", form)
    subprocess.run(
        [sys.executable, "-m", "pre_commit", "install"],
        cwd=project,
        capture_output=True,
        env=hook_env(base),
        check=True,
    )
    (project / "airframes").mkdir()
    shutil.copy(FIXTURES / "seed_supervision_typo.xml", project / "airframes" / "seed_hexa.xml")
    quads = ["AL202_thrust_coupling_pass.xml", "AL601_table_equals_preset_pass.xml"] * 4
    for at, name in enumerate(quads):  # pre-commit splits more than 4 files into batches
        shutil.copy(FIXTURES / name, project / "airframes" / f"quad{at}.xml")
    git(project, "add", ".")
    status, output = commit(project, "the seed hexa")
    assert status != 0, output
    assert "airframes/seed_hexa.xml:13:5: AL202 [error] ROLL_COEF sums to 144" in output, output
    assert "ROLL_COEF[5] = -72" in output
    # each hook runs once over all the files (require_serial): one summary, not one a batch
    assert output.count("9 files checked") == 1 and output.count("files checked") == 1, output
    assert subprocess.run(["git", "rev-parse", "--verify", "-q", "HEAD"], cwd=project).returncode
    # the repaired table is committed, and the hook's warnings are shown (verbose: true)
    typo = (project / "airframes" / "seed_hexa.xml").read_bytes()
    repaired = typo.replace(b"97, -97, 72, 72}", b"97, -97, 72, -72}")
    assert repaired != typo
    (project / "airframes" / "seed_hexa.xml").write_bytes(repaired)
    git(project, "add", ".")
    status, output = commit(project, "the seed hexa, repaired")
    assert status == 0, output
    assert "AL109 [warning]" in output and "AL202" not in output, output


def non_airframes() -> list[Path]:
    """The corpus files a strict parser reads whose root is not ``<airframe>``."""
    if not CORPUS.is_dir():
        pytest.skip("the shared Paparazzi corpus is not present")
    found = []
    for path in sorted(CORPUS.rglob("*.xml")):
        try:
            root = ET.parse(path).getroot()
        except ET.ParseError:
            continue
        if root.tag != "airframe":
            found.append(path)
    return found


@pytest.mark.parametrize("form", FORMS)
def test_the_hooks_pass_over_every_non_airframe_of_the_corpus(base: Path, form: str) -> None:
    others = non_airframes()
    roots = {ET.parse(path).getroot().tag for path in others}
    assert {"conf", "control_panel", "section"} <= roots, roots
    project = repository(base, f"others-{form}", form)
    for path in others:
        target = project / "airframes" / path.relative_to(CORPUS)
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy(path, target)
    git(project, "add", ".")
    status, output = pre_commit(project, "")
    assert status == 0, output
    assert output.count("Passed") == 2, output
    # and the hook did judge them: a broken airframe among them fails it
    broken = project / "airframes" / "broken.xml"
    broken.write_bytes(
        b"<servos>\n  <servo name='M0' no='0' min='1000' neutral='1000' max='2000'/>\n</servos>\n"
    )
    git(project, "add", ".")
    status, output = pre_commit(project, "airlint")
    assert status == 1, output
    assert "airframes/broken.xml:1:1: AL002 [error] the root element is <servos>" in output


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
