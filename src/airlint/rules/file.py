"""File rules (AL0xx): can the file be read, by strict XML tools and by Paparazzi's parser?"""

from __future__ import annotations

from typing import TYPE_CHECKING

from airlint.findings import Severity
from airlint.rules import Rule
from airlint.xmlcheck import first_error

if TYPE_CHECKING:
    from airlint.engine import Context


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


class UnreadableAirframe(Rule):
    """The file is not an airframe that Paparazzi's parser can read.

    What it does: reports an empty file, a file whose root element is not ``<airframe>``, and
    syntax that xml-light rejects too: mismatched or unclosed tags, an unterminated tag or
    comment, a ``<`` that starts no tag. airlint reads nothing else from such a file.

    Why it matters: the build stops on it, and no rule can judge a table it cannot read
    faithfully.

    Failing example::

        <airframe name="quad">
          <firmware name="rotorcraft">
            <module name="motor_mixing">
          </firmware>
        </airframe>

    Passing example::

        <airframe name="quad">
          <firmware name="rotorcraft">
            <module name="motor_mixing"/>
          </firmware>
        </airframe>

    Fix safety: no automatic fix; the file is left alone.
    """

    code = "AL002"
    name = "unreadable-airframe"
    severity = Severity.ERROR


_HINTS = {
    "not well-formed (invalid token)": (
        "raw '<' or '&' in an attribute, or bytes that are not UTF-8"
    ),
}


def check(context: Context) -> bool:
    """Report AL001/AL002. Returns whether the file should be linted further."""
    document, data = context.document, context.document.data
    if not data.strip():
        context.report(UnreadableAirframe, 0, len(data), "the file is empty")
        return False
    if document.problems:
        for problem in document.problems[:5]:
            context.report(UnreadableAirframe, problem.start, problem.end, problem.message)
        return False
    root = document.root
    assert root is not None  # a document without problems has a root
    if root.name != "airframe":
        if context.options.named:
            context.report(
                UnreadableAirframe,
                root.start,
                root.start + 1 + len(root.name),
                f"the root element is <{root.name}>, not <airframe>",
            )
        return False
    error = first_error(data)
    if error is not None:
        offset, message = error
        offset = min(offset, len(data))
        hint = _HINTS.get(message)
        text = f"strict XML parsers reject this: {message}" + (f" ({hint})" if hint else "")
        context.report(XmlNotWellFormed, offset, min(offset + 1, len(data)), text)
    return True
