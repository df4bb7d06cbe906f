"""AL001: strict XML parsers reject the file."""

from __future__ import annotations

from typing import TYPE_CHECKING

from airlint.findings import Severity
from airlint.source.xmlcheck import first_error
from airlint.rules.base import Rule

if TYPE_CHECKING:
    from airlint.rules.base import Context


class XmlNotWellFormed(Rule):
    """Strict XML tools reject the file, though Paparazzi's parser may accept it.

    What it does: runs a strict XML parser (expat) over the file and points at the first byte it
    rejects. Typical causes are a raw ``<`` or ``&`` inside an attribute value, undeclared
    Latin-1 bytes, and ``--`` inside a comment.

    Why it matters: Paparazzi's build (OCaml xml-light) accepts raw ``<`` and ``&`` in attributes,
    but its Python tools (the Paparazzi Center, ``paparazzi_health.py``) and every editor or CI
    tool that uses a real XML parser reject the file.

    Failing example::

        <set servo="AILERON" value="($roll < 0 ? 1 : AILERON_DIFF) * $roll"/>

    Passing example::

        <set servo="AILERON" value="(0 > $roll ? 1 : AILERON_DIFF) * $roll"/>

    Fix safety: no automatic fix. Escaping to ``&lt;`` would change the C code that command laws
    generate, because xml-light does not decode entities there.
    """

    code = "AL001"
    name = "xml-not-well-formed"
    severity = Severity.WARNING

    @classmethod
    def check(cls, context: Context) -> None:
        data = context.document.data
        error = first_error(data)
        if error is None:
            return
        offset, message = error
        offset = min(offset, len(data))
        hint = _HINTS.get(message)
        text = f"strict XML parsers reject this: {message}" + (f" ({hint})" if hint else "")
        context.report(cls, offset, min(offset + 1, len(data)), text)


_HINTS = {
    "not well-formed (invalid token)": (
        "raw '<' or '&' in an attribute, or bytes that are not UTF-8"
    ),
}
