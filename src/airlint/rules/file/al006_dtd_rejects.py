"""AL006: the DTD the DOCTYPE names rejects the airframe, as Paparazzi's parser proves it."""

from __future__ import annotations

import os

from airlint.findings import Severity
from airlint.rules.base import Context, Rule
from airlint.rules.file.reading import dtd_proof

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
    xml-light's own message. xml-light's prover is greedy and compares names without regard
    to case; where it and a strict validator (libxml2) disagree, airlint follows xml-light,
    because that is what the build runs. A DTD that xml-light cannot use at all (it declares
    entities, or names an element it never declares) is one finding at the DOCTYPE. An
    internal subset (``<!DOCTYPE airframe [ ... ]>``) is proved too, as xml-light proves it,
    with the airframe's own line numbers; one that xml-light's lexer cannot read is AL002's.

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
            where = f" (line {proof.error.line})" if proof.error.line else ""
            context.report(
                cls,
                proof.doctype.system_start,
                proof.doctype.system_end,
                f"xml-light cannot prove the file against {shown}{where}: {proof.error.message}",
            )
            return
        for rejection in proof.rejections[:MAX_REJECTIONS]:
            rule = (
                f"{shown} line {rejection.line}: {rejection.declaration}"
                if rejection.line
                else f"the DOCTYPE and {shown}"
            )
            context.report(
                cls,
                rejection.start,
                rejection.end,
                f"{rejection.message} ({rule}); xml-light: {rejection.xml_light}",
            )
