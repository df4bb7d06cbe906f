"""AL501's search for the orders of the names that fit: exactly what trying every permutation
finds, in the same order, in polynomial work (no search exponential in the rotors)."""

from __future__ import annotations

import itertools
from typing import Any

import pytest
from hypothesis import given
from hypothesis import strategies as st

from airlint.rules.nps import al501_nps_actuator_order as al501


def _orders(matrix: list[list[bool]]) -> list[tuple[int, ...]]:
    """The search on slots 0..n-1, where name j fits output k when ``matrix[k][j]``."""
    slots: list[Any] = list(range(len(matrix)))  # the search only passes slots back to fits

    def fits(name: Any, output: Any) -> bool:
        return matrix[int(output)][int(name)]

    return al501._orders(slots, fits)


def _every_permutation(matrix: list[list[bool]]) -> list[tuple[int, ...]]:
    count = len(matrix)
    fitting = (
        order
        for order in itertools.permutations(range(count))
        if all(matrix[k][order[k]] for k in range(count))
    )
    return list(itertools.islice(fitting, al501._MAX_ORDERS))


@given(
    st.integers(0, 7).flatmap(
        lambda n: st.lists(st.lists(st.booleans(), min_size=n, max_size=n), min_size=n, max_size=n)
    )
)
def test_the_orders_are_those_of_every_permutation(matrix: list[list[bool]]) -> None:
    assert _orders(matrix) == _every_permutation(matrix)


def _reversed_pairs(count: int) -> list[list[bool]]:
    """Each name fits two outputs, and the last output fits no name: no order fits, the case
    that took a backtracking search through every permutation (16 rotors: minutes)."""
    return [
        [k < count - 1 and j in (count - 1 - k, (count - k) % count) for j in range(count)]
        for k in range(count)
    ]


@pytest.mark.parametrize("count", [16, 200, 1000])
def test_the_work_is_polynomial_and_nothing_recurses(
    count: int, monkeypatch: pytest.MonkeyPatch
) -> None:
    """Counted, not timed: the augmenting-path searches made, for a table with no order that
    fits and for one where every order fits (1000 rotors: no RecursionError either)."""
    searches = [0]
    real = al501._augment

    def counting(*args: Any, **kwargs: Any) -> bool:
        searches[0] += 1
        return real(*args, **kwargs)

    monkeypatch.setattr(al501, "_augment", counting)
    assert _orders(_reversed_pairs(count)) == []
    assert searches[0] <= count
    searches[0] = 0
    everything = [[True] * count for _ in range(count)]
    found = _orders(everything)
    assert len(found) == al501._MAX_ORDERS and found[0] == tuple(range(count))
    assert searches[0] <= count + al501._MAX_ORDERS * count * count
