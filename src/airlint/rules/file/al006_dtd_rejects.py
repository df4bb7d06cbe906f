"""AL006: the DTD the DOCTYPE names rejects the airframe, as Paparazzi's parser proves it."""

from __future__ import annotations

import os

from airlint.findings import Severity
from airlint.rules.base import Context, Rule
from airlint.rules.file.facts import dtd_proof
from airlint.source.dtd import DtdError

MAX_REJECTIONS = 20
"""At most this many per file: the build stops at the first, and a DTD of another Paparazzi
version can reject hundreds of elements for one cause."""


class DtdRejects(Rule):
    """The DTD that the DOCTYPE names rejects the airframe, as Paparazzi's parser proves it.

    What it does: when the file has ``<!DOCTYPE airframe SYSTEM "path">`` and the DTD is
    found where xml-light looks for it (``path`` relative to the airframe's own folder), proves
    the airframe against it the way xml-light 2.4's prover does: elements the DTD does not
    declare or allow at that place, children the content model requires and the file lacks,
    text where only elements may come, attributes the DTD does not declare, required
    attributes that are missing, and values outside an enumeration or a ``#FIXED`` value.
    Each finding names the element or attribute, the DTD line that rules it out, and
    xml-light's own message; the one xml-light stops at is marked when a finding before it in
    the file comes later in xml-light's order. xml-light's prover is greedy and compares names
    without regard to case; where it and a strict validator (libxml2) disagree, airlint
    follows xml-light, because that is what the build runs. The DTD is read by xml-light's own
    DTD reader too: one it cannot use (a processing instruction, a byte order mark, an
    ``<!ENTITY>``, a ``.`` in a name, an element named but never declared, ...) is one finding
    at the DOCTYPE with xml-light's message and position, even when the file also has a
    syntax error further on, since the build reads the DTD first. An internal subset
    (``<!DOCTYPE airframe [ ... ]>``) is checked and proved too, with the airframe's own line
    numbers; one that xml-light's lexer cannot read is AL002's.

    Why it matters: Paparazzi's generators read the airframe with ``ExtXml.parse_file``, which
    proves it against this DTD; the first rejection stops the build. The DTD changes with the
    Paparazzi version: a v6 tree's ``airframe.dtd`` has ``module`` and ``description`` and no
    longer ``subsystem``, ``makefile`` or ``linear``, so an airframe written for an older tree
    fails in a newer one.

    Failing example (against a v6-era DTD)::

        <firmware name="rotorcraft">
          <subsystem name="radio_control" type="ppm"/>
        </firmware>

    Passing example::

        <firmware name="rotorcraft">
          <module name="radio_control" type="ppm"/>
        </firmware>

    Fix safety: no automatic fix; which element replaces a rejected one depends on the
    Paparazzi version (see the migrations).
    """

    code = "AL006"
    name = "dtd-rejects"
    severity = Severity.ERROR

    @classmethod
    def check(cls, context: Context) -> None:
        proof = context.shared(dtd_proof)
        if proof.doctype is None or proof.path is None:
            return
        shown = os.path.normpath(str(proof.path))
        if proof.state == "unusable" and proof.error is not None:
            error, declared = proof.error, proof.doctype
            message = f"xml-light cannot use {shown}, and the build stops there: "
            message += _explanation(error)
            if error.kind != "refused":
                message += "; xml-light: " + _xml_light(error, context.document.data, declared.end)
            context.report(cls, declared.system_start, declared.system_end, message)
            return
        shown_rejections = proof.rejections[:MAX_REJECTIONS]
        for rejection in shown_rejections:
            rule = (
                f"{shown} line {rejection.line}: {rejection.declaration}"
                if rejection.line
                else f"the DOCTYPE and {shown}"
            )
            # findings are listed by position; xml-light stops at the first in its own order
            first = rejection is shown_rejections[0] and any(
                other.start < rejection.start for other in shown_rejections
            )
            context.report(
                cls,
                rejection.start,
                rejection.end,
                f"{rejection.message} ({rule}){_FIRST if first else ''}; "
                f"xml-light: {rejection.xml_light}",
            )


_FIRST = ", where the build stops first"
"""Said of the rejection xml-light reports when a finding before it in the file comes later in
xml-light's order (a missing child is found at the element's end, a missing attribute after
the undeclared ones)."""

_PARSE_EXPLANATIONS = {
    "DTD item expected": (
        "its DTD reader takes only <!ELEMENT>, <!ATTLIST> and comments (no processing "
        "instruction, byte order mark, parameter entity reference or text)"
    ),
    "Invalid DTD tag": (
        "its DTD reader takes no declaration but <!ELEMENT> and <!ATTLIST> (no <!ENTITY>, "
        "<!NOTATION> or conditional section)"
    ),
    "Invalid DOCTYPE declaration": (
        "the declaration's name is missing or has a character other than letters, digits, "
        "'_', ':' and '-'"
    ),
    "Invalid DTD element declaration": (
        "xml-light cannot read this content model (names of letters, digits, '_', ':' and "
        "'-'; one separator per group)"
    ),
    "Invalid DTD attribute declaration": (
        "xml-light cannot read this attribute declaration (types CDATA, NMTOKEN, ID, IDREF "
        "and enumerations of names of letters, digits, '_', ':' and '-')"
    ),
}
_EXPLANATIONS = {
    "xml": "a comment in it is never closed",
    "check": "Dtd.check refuses it",
    "read": "it cannot be read",
    "refused": "airlint does not read it",
}


def _explanation(error: DtdError) -> str:
    """What the error means, in words."""
    if error.kind == "parse":
        return f"line {error.line}: " + _PARSE_EXPLANATIONS[error.message.rsplit(" line ", 1)[0]]
    if error.kind in ("read", "refused"):
        return f"{_EXPLANATIONS[error.kind]} ({error.message})"
    where = f" (line {error.line})" if error.line else ""
    return _EXPLANATIONS[error.kind] + where


def _xml_light(error: DtdError, data: bytes, doctype_end: int) -> str:
    """What xml-light says, as Paparazzi's ``ExtXml.parse_file`` prints it (without the
    airframe's name)."""
    if error.kind == "xml":  # xml-light's lexer stands after the DOCTYPE and its blanks
        at = doctype_end + len(data[doctype_end:]) - len(data[doctype_end:].lstrip(b" \t\r\n"))
        return f"XML error: {error.xml_text(at)}"
    if error.kind == "read":  # a Sys_error
        return f"Error loading xml file: {error.message}"
    return f"DTD {error.kind} error: {error.message}"
