"""Suppression rules (AL9xx): the ``<!-- airlint: ... -->`` comments themselves.

These findings are made by :func:`airlint.rules.suppressions.apply` after the other families
have run, because only then is it known which suppressions were used.
"""

MODULES = ("al900_unused_suppression",)
"""The modules of the family's rules, one per rule, named by its code (imported when the
family runs)."""
