"""airlint.paths: the folders above a path, and what lies within a root."""

from __future__ import annotations

import os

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
