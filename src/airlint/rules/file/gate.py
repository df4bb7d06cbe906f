"""The file family's gate: the engine runs the other families only when it says so."""

from __future__ import annotations

from typing import TYPE_CHECKING

from airlint.rules.file.al001_xml_not_well_formed import XmlNotWellFormed
from airlint.rules.file.al002_unreadable_airframe import UnreadableAirframe
from airlint.rules.file.al003_include_not_found import IncludeNotFound
from airlint.rules.file.al004_include_escapes_root import IncludeEscapesRoot
from airlint.rules.file.al005_include_uses_ac_id import IncludeUsesAcId
from airlint.rules.file.reading import include_walk, readability

if TYPE_CHECKING:
    from airlint.rules.base import Context


def check(context: Context) -> bool:
    """Report the file rules (AL001-AL005). Returns whether the file should be linted further.

    The includes are followed whenever the file is read, whatever rules are enabled: the other
    families read what they bring from ``context.included``.
    """
    UnreadableAirframe.check(context)
    if not context.shared(readability).lint:
        return False
    enabled = context.options.enabled
    if enabled(XmlNotWellFormed.code):
        XmlNotWellFormed.check(context)
    context.included = context.shared(include_walk).airframes
    for rule in (IncludeNotFound, IncludeEscapesRoot, IncludeUsesAcId):
        if enabled(rule.code):
            rule.check(context)
    return True
