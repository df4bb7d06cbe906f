"""airlint.paths: the folders above a path, and what lies within a root."""

from __future__ import annotations

import os
from pathlib import Path

import pytest
from hypothesis import given
from hypothesis import strategies as st

from airlint import paths

PARTS = st.sampled_from(["a", "b.xml", ".", "..", "", ".hidden", "x.geometry.toml", "c.", "é"])
PATHS = st.builds(
    lambda head, parts, tail: head + "/".join(parts) + tail,
    st.sampled_from(["", "/", "//", "///", "./"]),
    st.lists(PARTS, max_size=5),
    st.sampled_from(["", "/", "//"]),
)


@given(PATHS)
def test_a_path_lies_within_each_of_its_ancestors_and_joins_back(path: str) -> None:
    real = os.path.realpath(path)
    found = list(paths.ancestors(real))
    assert found[0] == real and found[-1] == "/"
    assert all(os.path.dirname(child) == parent for child, parent in zip(found, found[1:]))
    for folder in found:
        inside = paths.relative(real, folder)
        assert inside is not None and paths.within(real, folder)
        assert os.path.normpath(os.path.join(folder, inside)) == real


def test_a_sibling_that_shares_a_prefix_is_not_within() -> None:
    assert not paths.within("/repo/airframes-old/a.xml", "/repo/airframes")
    assert paths.relative("/repo/airframes-old/a.xml", "/repo/airframes") is None
    assert paths.relative("/repo/airframes", "/repo/airframes") == "."
    assert paths.relative("/repo/airframes/x/a.xml", "/repo") == "airframes/x/a.xml"
    assert paths.within("/a.xml", "/") and not paths.within("/", "/repo")


def _tree(root: str) -> None:
    """Folders and files with symlinks among them: to a folder, to a file, up, and dangling."""
    for folder in ("a/b", "c"):
        os.makedirs(os.path.join(root, folder), exist_ok=True)
    for file in ("a/b/f.xml", "c/g.xml"):
        with open(os.path.join(root, file), "w", encoding="utf-8") as handle:
            handle.write("<airframe/>")
    for link, target in (("a/up", ".."), ("a/to_c", "../c"), ("c/f.xml", "../a/b/f.xml")):
        if not os.path.lexists(os.path.join(root, link)):
            os.symlink(target, os.path.join(root, link))
    if not os.path.lexists(os.path.join(root, "c/gone")):
        os.symlink("nowhere", os.path.join(root, "c/gone"))


NAMES = st.sampled_from(["a", "b", "c", "up", "to_c", "f.xml", "g.xml", "gone", ".", "..", ""])


@given(st.lists(NAMES, max_size=6), st.booleans())
def test_real_is_what_realpath_says(
    tmp_path_factory: pytest.TempPathFactory, parts: list[str], relative: bool
) -> None:
    root = os.path.realpath(tmp_path_factory.getbasetemp() / "real-tree")
    _tree(root)
    path = os.path.join(root, *parts) if parts else root
    here = os.getcwd()
    try:
        if relative:
            os.chdir(root)
            path = os.path.relpath(path, root)
        assert paths.real(path) == os.path.realpath(path)
        assert paths.real(path) == os.path.realpath(path)  # from the folders kept
    finally:
        os.chdir(here)


def test_a_folder_swapped_for_a_symlink_is_seen_in_the_next_run(tmp_path: Path) -> None:
    (tmp_path / "kept").mkdir()
    (tmp_path / "elsewhere").mkdir()
    paths.forget_folders()
    path = str(tmp_path / "kept" / "f.xml")
    assert paths.real(path) == path
    (tmp_path / "kept").rmdir()
    (tmp_path / "kept").symlink_to(tmp_path / "elsewhere")
    paths.forget_folders()
    assert paths.real(path) == str(tmp_path / "elsewhere" / "f.xml")


def test_an_absolute_path_resolves_where_the_current_folder_is_gone(tmp_path: Path) -> None:
    gone = tmp_path / "gone"
    gone.mkdir()
    here = os.getcwd()
    try:
        os.chdir(gone)
        gone.rmdir()
        assert paths.real(str(tmp_path / "f.xml")) == os.path.realpath(tmp_path / "f.xml")
    finally:
        os.chdir(here)
