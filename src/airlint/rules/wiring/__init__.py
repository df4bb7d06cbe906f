"""Command-law and servo rules (AL3xx): do the ``<set>`` lines drive the motors the table means?

The wiring itself (which servo each mixing index drives, and where) is modelled by
:class:`airlint.model.wiring.Wiring`, shared with the INDI and simulator rules.
"""

MODULES = (
    "al301_mixing_not_run",
    "al302_motor_index_invalid",
    "al303_motor_macro_undefined",
    "al304_servo_name_contradicts_table",
    "al305_removed_servo_macro",
    "al306_servo_range_order",
    "al307_undeclared_servo",
    "al308_motor_index_unused",
    "al309_output_path_unused",
)
"""The modules of the family's rules, one per rule, named by its code (imported when the
family runs)."""
