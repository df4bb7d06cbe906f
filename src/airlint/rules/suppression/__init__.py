"""Suppression rules (AL9xx): the ``<!-- airlint: ... -->`` comments themselves.

These findings are made by :func:`airlint.rules.suppressions.apply` after the other families
have run, because only then is it known which suppressions were used.
"""

from airlint.rules.suppression import al900_unused_suppression

__all__ = ["al900_unused_suppression"]
