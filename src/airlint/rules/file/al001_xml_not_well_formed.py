"""AL001: strict XML parsers reject the file."""

from __future__ import annotations

import functools
import re
from bisect import bisect_right

from airlint.findings import Severity
from airlint.rules.base import Context, Rule
from airlint.source.scanner import Document
from airlint.source.xmlcheck import first_error


class XmlNotWellFormed(Rule):
    """Strict XML tools reject the file, though Paparazzi's parser may accept it.

    What it does: runs a strict XML parser (expat) over the file and points at the first byte it
    rejects, and names the cause it reads at that byte: a raw ``<`` or ``&`` inside an attribute
    value, a backslash-escaped quote (``\\"``, which only xml-light reads), bytes that are not
    UTF-8 (undeclared Latin-1), or ``--`` inside a comment.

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
        # The fast builder parsed the whole file with the same expat set-up: it is well-formed.
        error = None if context.document.fast else first_error(data)
        if error is None:
            return
        offset, message = error
        offset = min(offset, len(data))
        hint = _hint(context.document, offset) if message == _INVALID_TOKEN else None
        text = f"strict XML parsers reject this: {message}" + (f" ({hint})" if hint else "")
        context.report(cls, offset, min(offset + 1, len(data)), text)


_INVALID_TOKEN = "not well-formed (invalid token)"


@functools.cache
def _entity_head_re() -> re.Pattern[bytes]:
    """A ``&`` and a name up to the error: expat points just past the name of a broken entity."""
    return re.compile(rb"&[-A-Za-z0-9_:.#]*\Z")


def _hint(document: Document, offset: int) -> str | None:
    """The cause of an invalid token, read from the bytes at ``offset``; None when unsure."""
    data = document.data
    byte = data[offset] if offset < len(data) else None
    tokens = document.tokens
    index = bisect_right([token.start for token in tokens], offset) - 1
    kind = tokens[index].kind if index >= 0 else None
    if byte is not None and byte >= 0x80:
        return "bytes that are not UTF-8: re-encode the file as UTF-8 or declare its encoding"
    if kind == "comment":
        token = tokens[index]
        if b"--" in data[token.start + 4 : token.end - 3]:
            return "'--' inside a comment"
        return None
    if kind == "start":
        if data[max(offset - 2, 0) : offset] in (b'\\"', b"\\'"):
            return (
                "a backslash-escaped quote, which only xml-light reads; write &quot; instead, "
                "which Paparazzi decodes in define values"
            )
        if byte == ord("<"):
            return "a raw '<' in an attribute value; swap the operands and use '>' instead"
        if byte == ord("&") or _entity_head_re().search(data, max(offset - 64, 0), offset):
            return "a raw '&' in an attribute value"
    return None
