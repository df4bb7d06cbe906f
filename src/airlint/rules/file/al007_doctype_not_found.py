"""AL007: the DTD that the DOCTYPE names is not where Paparazzi's parser looks for it."""

from __future__ import annotations

import os

from airlint.findings import Severity
from airlint.rules.base import Context, Rule
from airlint.rules.file.facts import dtd_proof


class DoctypeNotFound(Rule):
    """The DTD that the DOCTYPE names is not where Paparazzi's parser looks for it.

    What it does: resolves ``<!DOCTYPE airframe SYSTEM "path">`` as xml-light does, relative
    to the airframe's own folder (not to the Paparazzi root), and reports the DOCTYPE when no
    file is there. It reports only in a whole Paparazzi tree (the root has ``conf/modules``
    and ``sw``); elsewhere, such as a copy of ``conf/airframes`` alone, ``airlint check`` says
    once on standard error that the DTDs could not be checked.

    Why it matters: Paparazzi reads airframes with ``ExtXml.parse_file``, which loads the DTD
    before it reads the file, and fails with ``File not found`` when it is missing, so the
    build stops. The usual cause is a file moved into a subfolder (``old/``, ``obsolete/``)
    whose DOCTYPE still says ``../airframe.dtd``.

    Failing example (in ``conf/airframes/mine/old/``)::

        <!DOCTYPE airframe SYSTEM "../airframe.dtd">

    Passing example::

        <!DOCTYPE airframe SYSTEM "../../airframe.dtd">

    Fix safety: no automatic fix.
    """

    code = "AL007"
    name = "doctype-not-found"
    severity = Severity.ERROR

    @classmethod
    def check(cls, context: Context) -> None:
        proof = context.shared(dtd_proof)
        if proof.state != "missing" or proof.doctype is None or proof.path is None:
            return
        shown = os.path.normpath(str(proof.path))
        context.report(
            cls,
            proof.doctype.system_start,
            proof.doctype.system_end,
            f"the DTD {proof.doctype.system!r} is not at {shown}, where Paparazzi's parser looks "
            "for it (relative to the airframe's folder): the build stops with File not found",
        )
