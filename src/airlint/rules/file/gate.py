"""The file family's gate: the engine runs the other families only when it says so."""

from __future__ import annotations

from dataclasses import replace

from airlint.rules.base import RULES, Context, Rule
from airlint.rules.file.al001_xml_not_well_formed import XmlNotWellFormed
from airlint.rules.file.al002_unreadable_airframe import UnreadableAirframe
from airlint.rules.file.al003_include_not_found import IncludeNotFound
from airlint.rules.file.al004_include_escapes_root import IncludeEscapesRoot
from airlint.rules.file.al005_include_uses_ac_id import IncludeUsesAcId
from airlint.rules.file.al006_dtd_rejects import DtdRejects
from airlint.rules.file.al007_doctype_not_found import DoctypeNotFound
from airlint.rules.file.facts import include_walk, intact_sections, readability, syntax_error


def check(context: Context) -> bool:
    """Report the file rules (AL001-AL007). Returns whether the file should be linted further.

    The includes are followed whenever the file is read, whatever rules are enabled: the other
    families read what they bring from ``context.included``.
    """
    UnreadableAirframe.check(context)
    readable = context.shared(readability)
    enabled = context.options.enabled
    dtd_rules: tuple[type[Rule], ...] = (DoctypeNotFound, DtdRejects)
    if context.shared(syntax_error) is not None:  # the build reads the DTD before the error
        for rule in dtd_rules:
            if enabled(rule.code):
                rule.check(context)
        dtd_rules = ()
    if not readable.lint:
        return False
    if readable.damaged:  # strict XML and includes would only repeat or guess: AL002 first
        _follow_includes(context)
        return True
    if enabled(XmlNotWellFormed.code):
        XmlNotWellFormed.check(context)
    _follow_includes(context)
    rules: tuple[type[Rule], ...] = (IncludeNotFound, IncludeEscapesRoot, IncludeUsesAcId)
    for rule in rules + dtd_rules:
        if enabled(rule.code):
            rule.check(context)
    return True


def _follow_includes(context: Context) -> None:
    walk = context.shared(include_walk)
    context.included, context.include_trace = walk.airframes, walk.trace


READ_FROM_DAMAGED_FILE = (
    " (read from a section that is intact in a file with a structural error: repair the file"
    " first, see AL002)"
)
MIXING_FAMILIES = ("structure", "geometry", "presets")
"""The families that judge a mixing section on its own, so that an intact section of a damaged
file still tells them all they read."""


def settle(context: Context) -> None:
    """After a structural error (AL002), keep only the findings read without ambiguity.

    These are the findings of the mixing families inside an intact ``<section>``; they say that
    the file must be repaired first and carry no fix. Called by the engine after every family.
    """
    if not context.shared(readability).damaged:
        return
    intact = intact_sections(context)
    kept = []
    for finding in context.findings:
        family = RULES[finding.code].family()
        if family == "file":
            kept.append(finding)
        elif family in MIXING_FAMILIES and any(
            start <= finding.start and finding.end <= end for start, end in intact
        ):
            kept.append(
                replace(finding, message=finding.message + READ_FROM_DAMAGED_FILE, fix=None)
            )
    context.findings[:] = kept
