"""The rule catalog.

A rule is a class whose docstring is its documentation (what it does, why it matters, failing
and passing examples, fix safety) and whose attributes give its stable code, name and default
severity. Rules are grouped in one module per family; each family module has a ``check(context)``
function that reports findings through :meth:`airlint.engine.Context.report`.
"""

from __future__ import annotations

import inspect
from typing import ClassVar

from airlint.findings import Severity


class Rule:
    """Base class of all rules; subclasses are registered in :data:`RULES` by code."""

    code: ClassVar[str] = ""
    name: ClassVar[str] = ""
    severity: ClassVar[Severity] = Severity.WARNING

    def __init_subclass__(cls) -> None:
        super().__init_subclass__()
        if cls.code in RULES:
            raise ValueError(f"duplicate rule code {cls.code}")
        RULES[cls.code] = cls

    @classmethod
    def documentation(cls) -> str:
        return inspect.cleandoc(cls.__doc__ or "")

    @classmethod
    def summary(cls) -> str:
        """The first line of the documentation: what the rule reports, in one sentence."""
        return cls.documentation().split("\n", 1)[0]

    @classmethod
    def family(cls) -> str:
        return cls.__module__.rsplit(".", 1)[-1]


RULES: dict[str, type[Rule]] = {}


def load_all() -> dict[str, type[Rule]]:
    """Import every family module so that all rules are registered; returns the catalog by code."""
    import importlib

    from airlint.engine import FAMILIES

    for family in ("file", *FAMILIES, "suppression"):
        importlib.import_module(f"airlint.rules.{family}")

    return dict(sorted(RULES.items()))
