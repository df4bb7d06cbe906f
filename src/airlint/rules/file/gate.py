"""The file family's gate: the engine runs the other families only when it says so."""

from __future__ import annotations

from dataclasses import replace

from airlint.findings import Finding
from airlint.model.mixing import mixing_tables
from airlint.rules.base import RULES, Context, Rule
from airlint.rules.file.al001_xml_not_well_formed import XmlNotWellFormed
from airlint.rules.file.al002_unreadable_airframe import UnreadableAirframe
from airlint.rules.file.al003_include_not_found import IncludeNotFound
from airlint.rules.file.al004_include_escapes_root import IncludeEscapesRoot
from airlint.rules.file.al005_include_uses_ac_id import IncludeUsesAcId
from airlint.rules.file.al006_dtd_rejects import DtdRejects
from airlint.rules.file.al007_doctype_not_found import DoctypeNotFound
from airlint.rules.file.facts import (
    BROKEN_FILE_CHECKED,
    include_walk,
    readability,
    readable_parts,
    syntax_error,
)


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


IN_BROKEN_FILE = " (in a file the build cannot read yet, see AL002)"
"""The mark of a finding read from a file that xml-light rejects (:attr:`Finding.in_broken_file`)."""
TABLE_FAMILIES = ("structure", "geometry", "presets")
"""The families that judge a mixing section on its own: they judge the one intact section of
a file whose other parts do not read (:attr:`ReadableParts.table`)."""
NEEDS_WHOLE_FILE = frozenset({"AL109"})
"""Table rules that read more than the section: AL109 reads the firmware and the makefile."""


def settle(context: Context) -> None:
    """After a structural error (AL002), keep only the findings read without ambiguity.

    Where every item of the file reads (:attr:`ReadableParts.whole`), the findings inside its
    intact items; else, in the one intact mixing section, those of the structure, geometry and
    preset rules that need nothing else (no AL109; no geometry finding on a table with an axis
    of zeros, which the command laws may drive). They are marked (:data:`IN_BROKEN_FILE`),
    carry no fix, and the file's report notes them once (:data:`BROKEN_FILE_CHECKED`). Called
    by the engine after every family.
    """
    if not context.shared(readability).damaged:
        return
    parts = context.shared(readable_parts)
    spans = parts.spans if parts.whole else (() if parts.table is None else (parts.table,))
    kept = []
    for finding in context.findings:
        family = RULES[finding.code].family()
        if family == "file":
            kept.append(finding)
            continue
        inside = any(start <= finding.start and finding.end <= end for start, end in spans)
        if inside and (parts.whole or _table_finding(context, finding, family)):
            kept.append(
                replace(
                    finding, message=finding.message + IN_BROKEN_FILE, fix=None, in_broken_file=True
                )
            )
            context.notes.add(BROKEN_FILE_CHECKED)
    context.findings[:] = kept


def _table_finding(context: Context, finding: Finding, family: str) -> bool:
    """Whether a finding rests on the mixing section alone."""
    if family not in TABLE_FAMILIES or finding.code in NEEDS_WHOLE_FILE:
        return False
    if family != "geometry":
        return True
    from airlint.analysis.tables import (  # noqa: PLC0415 (a table's)
        columns_of,
        miscounted_columns,
        zero_axes,
    )

    (table,) = mixing_tables(context.airframe)  # the one section: ReadableParts.table
    columns = columns_of(table) or miscounted_columns(table)
    return columns is None or not zero_axes(columns.values)
