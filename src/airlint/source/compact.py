"""Compact arrays of offsets: what the token list, the element table and the line starts are
made of."""

from __future__ import annotations

from array import array


def offsets(limit: int) -> array[int]:
    """An empty array for offsets (or indices) up to ``limit``: 4 bytes an item when they
    fit, else 8."""
    small = array("I")
    return small if small.itemsize == 4 and limit < 1 << 32 else array("q")
