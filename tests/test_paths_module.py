"""airlint.paths against its oracle, pathlib: the same spelling, suffix, ancestors and
relative paths for the paths airlint builds."""

from __future__ import annotations

import os
from pathlib import Path, PurePosixPath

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
def test_lexical_spells_a_path_as_pathlib(path: str) -> None:
    assert paths.lexical(path) == str(PurePosixPath(path))


@given(PATHS)
def test_without_suffix_is_with_suffix_of_nothing(path: str) -> None:
    pure = PurePosixPath(path)
    if pure.name:  # pathlib refuses a path without a name
        assert paths.without_suffix(path) == str(pure.with_suffix(""))


@given(PATHS)
def test_ancestors_are_the_path_and_its_parents(path: str) -> None:
    absolute = Path(os.path.abspath(path))
    assert list(paths.ancestors(path)) == [str(absolute), *map(str, absolute.parents)]


@given(PATHS, PATHS)
def test_relative_and_within_are_relative_to(path: str, root: str) -> None:
    """For real paths, as airlint passes them (a real path never begins with //)."""
    path, root = os.path.realpath(path), os.path.realpath(root)
    try:
        expected: str | None = PurePosixPath(path).relative_to(root).as_posix()
    except ValueError:
        expected = None
    assert paths.relative(path, root) == expected
    assert paths.within(path, root) == (expected is not None)
