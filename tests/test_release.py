"""Releases: one version, its CHANGELOG section, and the docs pinning its tag.

The docs tell users to pin ``rev: vX.Y.Z`` (pre-commit), ``uses: OWNER/airlint@vX.Y.Z`` (GitHub
Actions) and ``pip install "git+…@vX.Y.Z"``. Each pin must be the package's version, with its
section in CHANGELOG.md, and the files those set-ups read must be there at that ref: at the
tag, once the release is tagged (``git show vX.Y.Z:action.yml``); in the working tree before.
"""

from __future__ import annotations

import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

from airlint import __version__
from airlint.toml import tomllib
from tests.conftest import ROOT

SEMVER = re.compile(r"(0|[1-9]\d*)\.(0|[1-9]\d*)\.(0|[1-9]\d*)")
PINS = (
    re.compile(r"\brev:\s*([^\s#]+)"),
    re.compile(r"OWNER/airlint@([^\s\"'`)]+)"),
)
RELIED_ON = ("action.yml", ".pre-commit-hooks.yaml", "pyproject.toml", "src/airlint/__init__.py")
"""What ``uses:``, ``rev:`` and ``pip install git+…`` read at the pinned ref."""


def documents() -> list[Path]:
    return sorted(
        [
            ROOT / "README.md",
            ROOT / "CONTRIBUTING.md",
            ROOT / "action.yml",
            ROOT / ".pre-commit-hooks.yaml",
            *(ROOT / "docs").rglob("*.md"),
        ]
    )


def pins() -> list[tuple[str, str]]:
    """Every ``(document, ref)`` a document pins."""
    found = []
    for path in documents():
        text = path.read_text(encoding="utf-8")
        for pattern in PINS:
            for ref in pattern.findall(text):
                found.append((path.relative_to(ROOT).as_posix(), ref))
    return found


def changelog_sections() -> dict[str, str]:
    """The CHANGELOG's release sections: version -> date (``""`` when undated)."""
    text = (ROOT / "CHANGELOG.md").read_text(encoding="utf-8")
    sections = re.findall(r"^## \[([^\]]+)\](?: - (\S+))?\s*$", text, re.M)
    return {version: date for version, date in sections if version != "Unreleased"}


def test_the_version_is_semver_and_read_from_one_place() -> None:
    assert SEMVER.fullmatch(__version__), __version__
    project = tomllib().loads((ROOT / "pyproject.toml").read_text(encoding="utf-8"))
    assert project["project"]["dynamic"] == ["version"]
    assert project["tool"]["setuptools"]["dynamic"]["version"] == {"attr": "airlint.__version__"}
    done = subprocess.run(
        [sys.executable, "-m", "airlint", "-V"], capture_output=True, text=True, check=True
    )
    assert done.stdout.strip() == f"airlint {__version__}"


def test_every_release_has_a_dated_section_newest_first() -> None:
    sections = changelog_sections()
    assert __version__ in sections, f"CHANGELOG.md has no section for {__version__}"
    assert re.fullmatch(r"\d{4}-\d\d-\d\d", sections[__version__]), sections[__version__]
    versions = list(sections)
    assert all(SEMVER.fullmatch(version) for version in versions), versions
    numbers = [tuple(int(part) for part in version.split(".")) for version in versions]
    assert numbers == sorted(numbers, reverse=True), versions
    assert versions[0] == __version__, "the newest section is not the package's version"


def test_every_pin_is_the_current_release() -> None:
    found = pins()
    kinds = {ref for _, ref in found}
    # the pre-commit rev, the action's uses and pip's git+ URL, in README and ecosystem.md
    assert len(found) >= 6, found
    wrong = [(where, ref) for where, ref in found if ref != f"v{__version__}"]
    assert not wrong, f"pins that are not the release v{__version__}: {wrong}"
    assert kinds == {f"v{__version__}"}
    for where, ref in found:
        assert ref[1:] in changelog_sections(), f"{where}: {ref} has no CHANGELOG section"


def _git(*argv: str) -> subprocess.CompletedProcess[str]:
    return subprocess.run(
        ["git", "-C", str(ROOT), *argv], capture_output=True, text=True, check=False
    )


@pytest.mark.skipif(shutil.which("git") is None, reason="git is not installed")
def test_the_pinned_ref_holds_the_files_the_docs_rely_on() -> None:
    tag = f"v{__version__}"
    tagged = _git("rev-parse", "-q", "--verify", f"refs/tags/{tag}").returncode == 0
    for name in RELIED_ON:
        if tagged:
            shown = _git("show", f"{tag}:{name}")
            assert shown.returncode == 0, f"{name} is missing at {tag}: {shown.stderr}"
            text = shown.stdout
        else:  # not tagged yet: the release is what the working tree holds
            assert (ROOT / name).is_file(), f"{name} is missing"
            text = (ROOT / name).read_text(encoding="utf-8")
        if name == "src/airlint/__init__.py":
            assert f'__version__ = "{__version__}"' in text, f"{tag} holds another version"


def test_the_documented_hooks_exist() -> None:
    hooks = re.findall(r"^- id: (\S+)", (ROOT / ".pre-commit-hooks.yaml").read_text(), re.M)
    ecosystem = (ROOT / "docs" / "ecosystem.md").read_text(encoding="utf-8")
    remote = next(b for b in re.findall(r"```yaml\n(.*?)```", ecosystem, re.S) if "rev:" in b)
    used = re.findall(r"- id: (\S+)", remote)
    assert used and set(used) <= set(hooks), (used, hooks)


def test_no_text_names_a_package_index_release() -> None:
    """airlint is installed from a checkout or a tag: no document or message names an index."""
    texts = {path.relative_to(ROOT).as_posix(): path.read_text() for path in documents()}
    for path in sorted((ROOT / "src" / "airlint").rglob("*.py")):
        texts[path.relative_to(ROOT).as_posix()] = path.read_text(encoding="utf-8")
    for where, text in texts.items():
        assert "pypi.org" not in text, where
        assert not re.search(r"pip install ['\"]?airlint\b", text), where
        assert not re.search(r"(?<![.\w/])airlint\[render\]", text), where
