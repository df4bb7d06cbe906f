"""What a rule is, what it sees of a file (its context and options), and the catalog by code.

A rule is a class in a module of its own under its family's package
(``airlint/rules/<family>/al304_servo_name_contradicts_table.py``). Its docstring is its
documentation (what it does, why it matters, failing and passing examples, fix safety); its
class attributes give its stable code, name, default severity and fix availability; its
:meth:`Rule.check` reports findings through :meth:`airlint.rules.linting.Context.report`.
"""

from __future__ import annotations

import functools
import importlib
from dataclasses import dataclass, field
from enum import Enum
from types import ModuleType
from typing import Any, Callable, ClassVar, TypeVar

from airlint.findings import Applicability, Finding, Fix, Severity
from airlint.fixers.request import FixRequest
from airlint.math.layout import Geometry
from airlint.model.airframe import Airframe, build
from airlint.model.includes import IncludeTrace
from airlint.model.mixing import mixing_tables
from airlint.source.scanner import Document

T = TypeVar("T")

FAMILIES = ("file", "structure", "geometry", "wiring", "indi", "nps", "presets", "suppression")
"""Rule families in the order they run; ``file`` decides whether the others run at all, and
``suppression`` is judged after every other family (by :mod:`airlint.rules.suppressions`)."""


class FixAvailability(Enum):
    """Whether a rule's findings come with a fix: never, on some findings, or on every one."""

    NEVER = "never"
    SOMETIMES = "sometimes"
    ALWAYS = "always"


class Rule:
    """Base class of all rules; subclasses are registered in :data:`RULES` by code."""

    code: ClassVar[str] = ""
    name: ClassVar[str] = ""
    severity: ClassVar[Severity] = Severity.WARNING
    fix_availability: ClassVar[FixAvailability] = FixAvailability.NEVER
    fix_applicability: ClassVar[Applicability | None] = None
    """How safe the rule's fix is, when it has one; for display only (each fix carries its own)."""

    def __init_subclass__(cls) -> None:
        super().__init_subclass__()
        if cls.code in RULES:
            raise ValueError(f"duplicate rule code {cls.code}")
        RULES[cls.code] = cls

    @classmethod
    def check(cls, context: Context) -> None:
        """Report this rule's findings on one airframe."""
        raise NotImplementedError(f"{cls.code} is checked by its family")

    @classmethod
    def documentation(cls) -> str:
        import inspect  # noqa: PLC0415 (10 ms to import; only rule documentation needs it)

        return inspect.cleandoc(cls.__doc__ or "")

    @classmethod
    def summary(cls) -> str:
        """The first line of the documentation: what the rule reports, in one sentence."""
        return cls.documentation().split("\n", 1)[0]

    @classmethod
    def family(cls) -> str:
        """The family package (or, for rules not yet in a room of their own, module) of the rule."""
        return cls.__module__.split(".")[2]


RULES: dict[str, type[Rule]] = {}


@dataclass
class LintOptions:
    """What a lint run of one file knows besides its bytes."""

    geometry: Geometry | None = None
    named: bool = True  # named on the command line: a root that is not <airframe> is reported
    # (AL002), unless it is one of Paparazzi's other documents (rules.file.facts.OTHER_DOCUMENTS)
    severities: dict[str, Severity] = field(default_factory=dict)
    enabled: Callable[[str], bool] = lambda code: True
    normalization: str | None = None  # configured normalization (paparazzi, wiki, per-axis)
    paparazzi_home: str | None = None  # configured Paparazzi tree, as an absolute path
    fix_request: FixRequest = field(default_factory=FixRequest)  # what `fix` asked beyond defaults


class Context:
    """What a rule family sees: the file, its model, the declared layout, and a way to report."""

    def __init__(self, path: str, document: Document, options: LintOptions) -> None:
        self.path = path
        self.document = document
        self.options = options
        self.airframe = build(document)
        self.included: list[Airframe] = []  # airframes its includes bring, once resolved
        self.include_trace: IncludeTrace | None = None
        """What following the includes saw of the file system, once they are followed: with
        the file's bytes and the options, all the findings rest on (the result cache's check)."""
        self.findings: list[Finding] = []
        self.notes: set[str] = set()
        """What the run says once about this file besides its findings (see ``run.notes``)."""
        self._shared: dict[Callable[[Context], Any], Any] = {}

    def shared(self, compute: Callable[[Context], T]) -> T:
        """``compute(self)``, computed once per file: how rules share an analysis."""
        if compute not in self._shared:
            self._shared[compute] = compute(self)
        value: T = self._shared[compute]
        return value

    @property
    def geometry(self) -> Geometry | None:
        return self.options.geometry

    def report(
        self,
        rule: type[Rule],
        start: int,
        end: int,
        message: str,
        fix: Fix | None = None,
        severity: Severity | None = None,
    ) -> None:
        """Report a finding of ``rule``; ``severity`` lowers or raises this one finding from the
        rule's default (a severity configured for the code still wins)."""
        if not self.options.enabled(rule.code):
            return
        line, column = self.document.position(start)
        end_line, end_column = self.document.position(max(end, start))
        self.findings.append(
            Finding(
                path=self.path,
                code=rule.code,
                name=rule.name,
                severity=self.options.severities.get(
                    rule.code, rule.severity if severity is None else severity
                ),
                message=message,
                start=start,
                end=end,
                line=line,
                column=column,
                end_line=end_line,
                end_column=end_column,
                fix=fix,
            )
        )


def family_package(family: str) -> ModuleType:
    """The package of one family: its ``MODULES`` (the rules' modules, imported only when
    asked for) and, for a family that has one, its ``applies`` gate (see :func:`applies`)."""
    return importlib.import_module(f"airlint.rules.{family}")


def family_codes(family: str) -> tuple[str, ...]:
    """The codes of one family's rules, in order, read from the names of their modules
    (``al201_uncontrollable_table`` holds AL201) without importing them."""
    modules: tuple[str, ...] = family_package(family).MODULES
    return tuple(module[:5].upper() for module in modules)


@functools.cache
def rule_codes() -> tuple[str, ...]:
    """Every rule code, in order, without importing the rules."""
    return tuple(sorted(code for family in FAMILIES for code in family_codes(family)))


@functools.cache
def rule_names() -> dict[str, str]:
    """Every rule's code by its name, read from the names of the rule modules
    (``al203_inconsistent_yaw`` holds AL203 inconsistent-yaw) without importing them."""
    return {
        module[6:].replace("_", "-"): module[:5].upper()
        for family in FAMILIES
        for module in family_package(family).MODULES
    }


def family_rules(family: str) -> list[type[Rule]]:
    """The rules of one family, by code, their modules imported (and so registered)."""
    package = family_package(family)
    for module in package.MODULES:
        importlib.import_module(f"{package.__name__}.{module}")
    return [RULES[code] for code in family_codes(family)]


def load_all() -> dict[str, type[Rule]]:
    """Import every family so that all rules are registered; returns the catalog by code
    (built once, and again only if a rule registers later; callers do not change it)."""
    if not _catalog or len(_catalog) != len(RULES):
        for family in FAMILIES:
            family_rules(family)
        _catalog.clear()
        _catalog.update(sorted(RULES.items()))
    return _catalog


_catalog: dict[str, type[Rule]] = {}


def applies(family: str, context: Context) -> bool:
    """Whether ``family`` can report anything on this file: its package's ``applies`` gate,
    where it has one, says whether the file has the one input that each of its rules reads
    first (a mixing table, INDI arrays, ...); a family without a gate always runs. A family
    that does not apply is not imported: a one-file run loads only what the file can use."""
    gate: Callable[[Context], bool] | None = getattr(family_package(family), "applies", None)
    return gate is None or gate(context)


def has_mixing_table(context: Context) -> bool:
    """Whether the airframe has a MOTOR_MIXING_ or SUPERVISION_ section: the structure,
    geometry and preset rules read nothing before its tables (their families' gate)."""
    return bool(mixing_tables(context.airframe))
