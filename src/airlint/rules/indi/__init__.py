"""INDI rules (AL4xx): the effectiveness arrays of STABILIZATION_INDI_, alone and against the rest.

The arrays are modelled by :class:`airlint.model.indi.IndiTable`; which servo each actuator
drives, by :class:`airlint.model.wiring.Wiring`.
"""

from __future__ import annotations

from airlint.rules.base import Context
from airlint.rules.indi.shared import indi_of


def applies(context: Context) -> bool:
    """Whether the file has INDI arrays: every rule of the family reads them first."""
    return context.shared(indi_of) is not None


MODULES = (
    "al401_indi_count_mismatch",
    "al402_indi_g2_sign",
    "al403_indi_thrust_sign",
    "al404_indi_contradicts_mixing",
    "al405_indi_name_sign",
)
"""The modules of the family's rules, one per rule, named by its code (imported when the
family runs)."""

__all__ = ["MODULES", "applies"]
