"""Simulator rules (AL5xx): does NPS simulate the rotors in the order the autopilot drives them?"""

from __future__ import annotations

from airlint.model.nps import nps_define
from airlint.rules.base import Context


def applies(context: Context) -> bool:
    """Whether an NPS_ section defines ACTUATOR_NAMES, the list the family's one rule checks."""
    return nps_define(context.airframe, "ACTUATOR_NAMES") is not None


MODULES = ("al501_nps_actuator_order",)
"""The modules of the family's rules, one per rule, named by its code (imported when the
family runs)."""

__all__ = ["MODULES", "applies"]
