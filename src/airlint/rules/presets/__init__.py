"""Preset and convention rules (AL6xx): tables that equal a preset, TYPE expansion, normalization.

AL602 reports only when a normalization is configured (``normalization = "paparazzi"``) or
asked for (``airlint fix --normalization``), AL603 only with ``airlint fix --expand-type``; both
carry the unsafe fixes that do it.
"""

from airlint.rules.base import has_mixing_table as applies

MODULES = (
    "al601_table_equals_preset",
    "al602_other_normalization",
    "al603_expandable_type",
)
"""The modules of the family's rules, one per rule, named by its code (imported when the
family runs)."""

__all__ = ["MODULES", "applies"]
