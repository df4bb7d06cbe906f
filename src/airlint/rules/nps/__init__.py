"""Simulator rules (AL5xx): does NPS simulate the rotors in the order the autopilot drives them?"""

from airlint.rules.nps import al501_nps_actuator_order

__all__ = ["al501_nps_actuator_order"]
