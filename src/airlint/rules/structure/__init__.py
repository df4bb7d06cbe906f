"""Mixing-structure rules (AL1xx): the defines of MOTOR_MIXING_ and SUPERVISION_ sections."""

from airlint.rules.base import has_mixing_table as applies

MODULES = (
    "al101_coef_count_mismatch",
    "al102_mixing_define_missing",
    "al103_type_overrides_table",
    "al104_unknown_mixing_type",
    "al105_removed_define",
    "al106_coef_exceeds_scale",
    "al107_duplicate_define",
    "al108_unevaluated_coef",
    "al109_legacy_supervision_section",
    "al110_bad_scale",
    "al111_coef_out_of_range",
)
"""The modules of the family's rules, one per rule, named by its code (imported when the
family runs)."""

__all__ = ["MODULES", "applies"]
