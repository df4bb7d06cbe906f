"""File rules (AL0xx): can the file be read, by strict XML tools and by Paparazzi's parser?"""

from __future__ import annotations

from typing import TYPE_CHECKING

from airlint.findings import Severity
from airlint.rules.base import Rule
from airlint.source.xmlcheck import first_error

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


class IncludeNotFound(Rule):
    """An ``<include href>`` names a file that is not in the Paparazzi root.

    What it does: resolves each include relative to the Paparazzi root (``--paparazzi-home``,
    ``PAPARAZZI_HOME``, or the nearest folder above the airframe that holds ``conf/airframes``),
    as the build does, and reports the ones that are missing.

    Why it matters: the build stops with ``File not found``; airlint cannot see the servos or
    sections the include would bring.

    Failing example::

        <include href="conf/airframes/mine/calib/imu_missing.xml"/>

    Passing example::

        <include href="conf/airframes/mine/calib/imu_present.xml"/>

    Fix safety: no automatic fix.
    """

    code = "AL003"
    name = "include-not-found"
    severity = Severity.WARNING


class IncludeEscapesRoot(Rule):
    """An include leads outside the Paparazzi root, through ``..`` or a symlink, or into a cycle.

    What it does: refuses to follow an include whose real path is not under the Paparazzi root,
    and a chain of includes that comes back to a file already on it.

    Why it matters: a cycle makes the generator recurse forever; a path outside the tree builds
    on one machine only, and airlint never reads files beyond the tree it was given.

    Failing example::

        <include href="../../../etc/passwd"/>

    Passing example::

        <include href="conf/airframes/mine/calib/imu.xml"/>

    Fix safety: no automatic fix.
    """

    code = "AL004"
    name = "include-escapes-root"
    severity = Severity.ERROR


class IncludeUsesAcId(Rule):
    """An include's path depends on ``$AC_ID``, which only the build knows.

    What it does: reports includes whose ``href`` contains ``$AC_ID``; airlint does not guess an
    aircraft id and does not follow them.

    Why it matters: what the airframe contains then depends on the aircraft it is built for, so
    the checks of airlint cover only the part they can see.

    Failing example::

        <include href="conf/airframes/mine/calib/imu_$AC_ID.xml"/>

    Passing example::

        <include href="conf/airframes/mine/calib/imu_7.xml"/>

    Fix safety: no automatic fix.
    """

    code = "AL005"
    name = "include-uses-ac-id"
    severity = Severity.INFO


_INCLUDE_RULES: dict[str, type[Rule]] = {
    "ac-id": IncludeUsesAcId,
    "missing": IncludeNotFound,
    "escapes": IncludeEscapesRoot,
    "cycle": IncludeEscapesRoot,
}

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
    if context.airframe.includes:
        check_includes(context)
    return True


def check_includes(context: Context) -> None:
    """Follow the includes, transitively, inside the Paparazzi root; report what cannot be followed.

    The airframes that could be read are kept in ``context.included`` for the other rules.
    """
    from pathlib import Path

    from airlint.model.airframe import build
    from airlint.model.includes import find_home, read_include, resolve
    from airlint.source.scanner import scan

    home = find_home(context.path, context.options.paparazzi_home)
    if home is None:
        return
    own = Path(context.path).resolve() if context.path != "-" else None
    followed: set[Path] = set()  # each file is read and followed once: a lattice of includes
    for include in context.airframe.includes:  # (each including the next twice) is not exponential
        pending: list[tuple[str, tuple[Path, ...]]] = [(include.href, (own,) if own else ())]
        while pending:
            href, chain = pending.pop()
            resolution = resolve(href, home, chain)
            if resolution.kind != "ok":
                hops = [path.name for path in chain[1:]]
                via = f" (through {' -> '.join(hops)})" if hops else ""
                element = include.element
                context.report(
                    _INCLUDE_RULES[resolution.kind],
                    element.start,
                    element.end,
                    resolution.problem + via,
                )
                continue
            assert resolution.path is not None
            if resolution.path in followed:
                continue  # already followed, its problems reported; a cycle is caught above
            followed.add(resolution.path)
            data = read_include(resolution.path)
            if data is None:
                continue
            included = build(scan(data))
            context.included.append(included)
            pending.extend(
                (nested.href, (*chain, resolution.path)) for nested in reversed(included.includes)
            )
