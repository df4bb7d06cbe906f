"""Geometry rules (AL2xx): does the table come from a real rotor layout, and from the declared one?

The judgements the rules share (read-back, best fit, repairs) are in
:mod:`airlint.analysis.judgements`.
"""

from airlint.rules.base import has_mixing_table as applies

MODULES = (
    "al201_uncontrollable_table",
    "al202_thrust_coupling",
    "al203_inconsistent_yaw",
    "al204_table_geometry_mismatch",
    "al205_spin_imbalance",
    "al206_hover_infeasible",
    "al207_thrust_inconsistent",
)
"""The modules of the family's rules, one per rule, named by its code (imported when the
family runs)."""

__all__ = ["MODULES", "applies"]
