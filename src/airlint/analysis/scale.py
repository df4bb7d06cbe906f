"""Judgements about a mixing table's SCALE that several rules share."""

from __future__ import annotations

from airlint.model.coefs import CoefArray


def thrust_spreads_around_scale(array: CoefArray | None, scale: float | None) -> bool:
    """Whether a THRUST_COEF column averages SCALE (within 1): a thrust-decoupled column,
    whose entries spread around SCALE by design."""
    values = array.values() if array is not None else None
    if not values or scale is None:
        return False
    return abs(sum(values) / len(values) - scale) <= 1
