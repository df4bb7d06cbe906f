"""Simulator rules (AL5xx): does NPS simulate the rotors in the order the autopilot drives them?"""

from __future__ import annotations

from airlint.model.nps import nps_define
from airlint.rules.base import Context


def applies(context: Context) -> bool:
    """Whether an NPS_ section defines ACTUATOR_NAMES or JSBSIM_MODEL, what the family checks."""
    airframe = context.airframe
    return (
        nps_define(airframe, "ACTUATOR_NAMES") is not None
        or nps_define(airframe, "JSBSIM_MODEL") is not None
    )


MODULES = ("al501_nps_actuator_order", "al502_nps_model_missing", "al503_nps_model_mismatch")
"""The modules of the family's rules, one per rule, named by its code (imported when the
family runs)."""

__all__ = ["MODULES", "applies"]
