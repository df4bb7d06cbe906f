"""What the file rules find out once per file and share with the other rules.

:func:`readability` decides whether the file can be read as an airframe; :func:`include_walk`
follows its includes, so that the other families see what they bring (``context.included``)
even when AL003-AL005 are not enabled; :func:`dtd_proof` finds the DTD the DOCTYPE names and
proves the file against it as xml-light does (AL006, AL007); :func:`readable_parts` says what of
a file xml-light rejects still reads without ambiguity.
"""

from __future__ import annotations

import bisect
import os
import re
from dataclasses import dataclass, field, replace

from airlint.model.airframe import items, left_open
from airlint.model.includes import Home, IncludeWalk, locate_home, walk_includes
from airlint.paths import real, repository, within
from airlint.rules.base import Context
from airlint.source.dtd import (
    INTERNAL_SUBSET,
    Doctype,
    Dtd,
    DtdError,
    doctype,
    doctype_system_re,
    dtd_path,
    internal_dtd,
    load_dtd,
)
from airlint.source.dtdprove import Rejection
from airlint.source.lossless import Problem
from airlint.source.scanner import Document, Element
from airlint.source.xmllight import XmlLightError

MAX_STRUCTURE_PROBLEMS = 5
"""At most this many structural problems are reported per file: the first ones tell the cause."""


@dataclass(frozen=True)
class Readability:
    """Whether the other families may lint the file, and the AL002 findings ``(start, end,
    message)`` that say why not. ``damaged``: the file has structural errors but its root is
    ``<airframe>``, so the other families lint what was read without ambiguity. ``other``: the
    file is another of Paparazzi's documents (:data:`OTHER_DOCUMENTS`), skipped even when named."""

    lint: bool
    problems: list[tuple[int, int, str]] = field(default_factory=list)
    damaged: bool = False
    other: bool = False


OTHER_DOCUMENTS = frozenset(
    {
        "autopilot",  # conf/autopilot: a state machine
        "conf",  # conf.xml: the aircraft list (many are kept beside the airframes)
        "control_panel",  # the ground station's programs and sessions
        "fdm_config",  # a JSBSim aircraft model (conf/simulator/jsbsim)
        "flight_plan",
        "joystick",
        "layout",  # a GCS layout (conf/gcs)
        "module",  # conf/modules: a module's description
        "procedure",  # a flight plan procedure
        "protocol",  # messages.xml, abi.xml
        "radio",
        "section",  # a fragment to paste into an airframe (IMU calibrations)
        "settings",
        "telemetry",
    }
)
"""The roots of Paparazzi's other XML documents: a well-formed file whose root is one of them
is not an airframe, and is skipped and counted whether it was named or found in a folder (see
docs/design/airframe-format.md §1.6). Any other root is a broken airframe when named (AL002)."""


def readability(context: Context) -> Readability:
    """Judge the file as Paparazzi's parser would: empty, structurally broken, or not an airframe.

    The first finding of a file that xml-light rejects carries xml-light's own message and
    position (:func:`airlint.source.xmllight.first_error`) with airlint's word for the cause;
    the causes after it keep airlint's position, as xml-light stops at the first.
    """
    document, data = context.document, context.document.data
    if document.blank:  # at xml-light's position: the end of the file, past the blanks
        error = context.shared(xml_light_error)
        start = error.first if error is not None else 0
        return Readability(False, [(start, len(data), _xml_light(error, "the file is empty"))])
    root = document.root
    error = syntax_error(context)
    if document.problems:
        causes = document.problems
        if not any(element.name == "airframe" for element in document.roots):
            orphan = next((p for p in causes if p.message.startswith(_ORPHAN_AIRFRAME_END)), None)
            broken = any(
                _BROKEN_AIRFRAME_START.match(data, p.start) is not None
                and p.message == _UNTERMINATED_TAG
                for p in causes
            )  # the start tag is there, unreadable: that is the cause
            if broken:  # its </airframe> is then no cause of its own
                causes = [p for p in causes if not p.message.startswith(_ORPHAN_AIRFRAME_END)]
            elif orphan is not None:  # one cause: the roots and the end tag follow
                causes = [replace(orphan, message=_NO_AIRFRAME_START)]
        problems = _problems(document, causes[:MAX_STRUCTURE_PROBLEMS], error)
        damaged = root is not None and root.name == "airframe"
        return Readability(damaged, problems, damaged)
    if error is not None:  # only the DOCTYPE's internal subset: the tree is read as is
        return Readability(True, _problems(document, [], error))
    assert root is not None  # a document without problems has a root
    if root.name != "airframe":
        if root.name in OTHER_DOCUMENTS:
            return Readability(False, other=True)
        problems = []
        if context.options.named:
            problems.append(
                (
                    root.start,
                    root.name_end,
                    f"the root element is <{root.name}>, not <airframe>",
                )
            )
        return Readability(False, problems)
    return Readability(True)


def xml_light_error(context: Context) -> XmlLightError | None:
    """xml-light's first error on the file, or None when it reads it (once per file: AL002 and
    the internal-subset proof both ask). The port of xml-light is imported only here: most
    files are read by expat, which proves xml-light reads them too."""
    from airlint.source.xmllight import first_error  # noqa: PLC0415

    return first_error(context.document.data)


def _problems(
    document: Document, causes: list[Problem], error: XmlLightError | None
) -> list[tuple[int, int, str]]:
    """The AL002 findings: xml-light's first error, worded with the first cause, where
    xml-light puts it; then the other causes where airlint finds them."""
    if error is None:  # xml-light reads what the scanner does not: the scanner's word stands
        return [(p.start, p.end, p.message) for p in causes]
    first = causes[0] if causes else None
    explanation = first.message if first is not None else _unnamed_cause(error)
    end = max(error.last, min(error.first + 1, len(document.data)))
    if first is not None and not error.first <= first.start < end:
        line, column = document.position(first.start)
        explanation += f" (at line {line}, column {column})"
    found = [(error.first, end, _xml_light(error, explanation))]
    for cause in causes[1:]:
        found.append(
            (
                cause.start,
                cause.end,
                f"{cause.message} (after xml-light's first error, line {error.line})",
            )
        )
    return found


def _xml_light(error: XmlLightError | None, explanation: str) -> str:
    """``xml-light: <Xml.error_msg> (line <n>, characters <a>-<b>): <explanation>``."""
    if error is None:
        return explanation
    where = error.where().replace(" character", ", character", 1)
    return f"xml-light: {error.message} ({where}): {explanation}"


_NO_AIRFRAME_START = "the file has no <airframe> start tag: this </airframe> closes nothing"


def _unnamed_cause(error: XmlLightError) -> str:
    """airlint's word for an error its own reading does not see: the DOCTYPE's."""
    if not error.dtd:
        return "the file is not what xml-light reads"
    if error.subset:
        return "xml-light cannot read the DOCTYPE's internal subset"
    return (
        'xml-light reads a DOCTYPE only as <!DOCTYPE root SYSTEM "file">, '
        '<!DOCTYPE root PUBLIC "id" "file"> or <!DOCTYPE root [subset]>, '
        "its root a name of letters, digits, '_', ':' and '-'"
    )


_ORPHAN_AIRFRAME_END = "end tag </airframe> matches no open element"
_UNTERMINATED_TAG = "start tag is not terminated properly"
_BROKEN_AIRFRAME_START = re.compile(rb"<[ \t]*airframe(?![A-Za-z0-9_:-])")


@dataclass(frozen=True)
class ReadableParts:
    """What of a file the build cannot read (AL002) reads without ambiguity, where the other
    families may judge it.

    An item (a child of the root, or one that a structural error displaced into an element it
    left open, :func:`airlint.model.airframe.items`) is *intact* when it and every element
    inside it are closed by their own end tags (or self-closing) and no structural problem
    falls inside its span. ``table`` is the span of the file's mixing section when it is the
    only MOTOR_MIXING_ or SUPERVISION_ section in the file's bytes (outside comments) and it
    is intact: the structure, geometry and preset rules judge it (see :func:`settle
    <airlint.rules.file.gate.settle>`). ``whole`` says that every item reads so: no problem
    hides a tag (an unterminated tag or construct, a ``<`` that starts none, a second root)
    and every ``<section>``, ``<servos>``, ``<command_laws>``, ``<firmware>``, ``<modules>``,
    ``<include>`` and ``<makefile>`` is intact; the model then holds all the file holds, in
    the places its repair will leave them, and every family judges it, inside ``spans``, the
    intact items."""

    table: tuple[int, int] | None
    whole: bool
    spans: tuple[tuple[int, int], ...]


READ_ITEMS = frozenset(
    {"section", "servos", "command_laws", "firmware", "modules", "include", "makefile"}
)
"""The items of an airframe that the model reads (:func:`airlint.model.airframe.build`)."""
_HIDING_PROBLEMS = (
    _UNTERMINATED_TAG,
    "construct is not terminated",
    "'<' does not start a tag",
    "more than one root element",
)
_MIXING_PREFIX_RE = re.compile(
    rb"""(?i:prefix)[ \t\r\n]*=[ \t\r\n]*["'](?:MOTOR_MIXING_|SUPERVISION_)["']"""
)


def readable_parts(context: Context) -> ReadableParts:
    """The parts of a damaged file (:attr:`Readability.damaged`) that read without ambiguity."""
    document = context.document
    root = document.root
    if root is None:
        return ReadableParts(None, False, ())
    problems = sorted(problem.start for problem in document.problems)
    whole = not any(problem.message.startswith(_HIDING_PROBLEMS) for problem in document.problems)
    spans = []
    for item in items(root):
        if _intact(item, problems):
            spans.append((item.start, item.outer_end))
        elif item.name in READ_ITEMS:
            whole = False
    tables = [section.element for section in context.airframe.mixing_sections()]
    table = None
    if len(tables) == 1 and _mixing_prefixes(document) == 1:
        span = (tables[0].start, tables[0].outer_end)
        table = span if span in spans else None
    return ReadableParts(table, whole, tuple(spans))


def _intact(item: Element, problems: list[int]) -> bool:
    """Closed by its own end tag, as is everything inside it, with no problem inside."""
    at = bisect.bisect_left(problems, item.start)
    if at < len(problems) and problems[at] < item.outer_end:
        return False
    return not any(left_open(element) for element in item.iter())


def _mixing_prefixes(document: Document) -> int:
    """How many MOTOR_MIXING_ or SUPERVISION_ prefixes the file's bytes hold outside comments:
    a section whose start tag an error hides is counted too."""
    data = document.data
    comments = [(token.start, token.end) for token in document.comments()]
    return sum(
        not any(start <= match.start() < end for start, end in comments)
        for match in _MIXING_PREFIX_RE.finditer(data)
    )


def include_walk(context: Context) -> IncludeWalk:
    """The airframe's includes, followed inside the Paparazzi root."""
    return walk_includes(context.airframe, context.path, context.options.paparazzi_home)


@dataclass(frozen=True)
class DtdProof:
    """What became of the DTD the DOCTYPE names or holds (an internal subset: ``path`` is
    :data:`INTERNAL_SUBSET`): ``state`` is ``none`` (no DOCTYPE, one xml-light cannot read,
    or a file xml-light stops reading before its DTD), ``proved`` (found and proved:
    ``rejections`` holds what the prover rejects), ``read`` (found and usable, but xml-light
    stops at the file's own syntax error before it proves), ``unusable`` (found, but
    xml-light cannot use it: ``error``), ``missing`` (not found in a whole Paparazzi tree: the
    build fails) or ``unchecked`` (not found, in a partial tree or with no tree at all: the
    file alone cannot tell)."""

    state: str
    doctype: Doctype | None = None
    path: str | None = None
    rejections: list[Rejection] = field(default_factory=list)
    error: DtdError | None = None


def dtd_proof(context: Context) -> DtdProof:
    """Find the DTD as xml-light does (relative to the airframe's folder), read it as
    xml-light does, and prove the file against it, in the build's order: xml-light reads the
    DTD as soon as it has read the DOCTYPE, so a missing or unusable DTD stops the build
    before a syntax error further on, and it proves the file's first node as soon as it has
    read it, so a syntax error inside it comes first, one after it last."""
    declared = doctype(context.document)
    if declared is None:
        return DtdProof("none")
    syntax = syntax_error(context)
    if syntax is not None and syntax.first < declared.end:  # the build stops before the DTD
        return DtdProof("none", declared)
    if declared.system is None:  # an internal subset: read, checked and proved too
        internal = internal_dtd(context.document, declared)
        if internal is None:  # xml-light's lexer cannot read it: AL002 says so
            return DtdProof("none", declared)
        if isinstance(internal, DtdError):
            return DtdProof("unusable", declared, INTERNAL_SUBSET, error=internal)
        return _proved(context, internal, declared, INTERNAL_SUBSET, syntax)
    if context.path in ("", "-"):
        return DtdProof("none", declared)
    path = dtd_path(context.path, declared.system)
    home = locate_home(context.path, context.options.paparazzi_home)
    # never read beyond the tree airlint was given, or else the airframe's repository
    inside = within(real(path), _dtd_bound(context.path, home))
    loaded = load_dtd(path) if inside else None
    if loaded is None:  # xml-light's File_not_found
        if home is None or not home.complete:
            if syntax is None:
                context.notes.add(DTD_UNCHECKED)
            return DtdProof("unchecked", declared, path)
        return DtdProof("missing", declared, path)
    if isinstance(loaded, DtdError):
        return DtdProof("unusable", declared, path, error=loaded)
    return _proved(context, loaded, declared, path, syntax)


def _dtd_bound(path: str, home: Home | None) -> str:
    """Where the DTD of the airframe at ``path`` may be read: the Paparazzi tree, else the
    airframe's repository (:func:`airlint.paths.repository`)."""
    return home.path if home is not None else repository(path)


def syntax_error(context: Context) -> XmlLightError | None:
    """xml-light's first error on the file, where there may be one: a file that expat reads
    on the fast path is read by xml-light too."""
    document = context.document
    return context.shared(xml_light_error) if document.problems or not document.fast else None


def _proved(
    context: Context, dtd: Dtd, declared: Doctype, path: str, syntax: XmlLightError | None
) -> DtdProof:
    # xml-light proves the first node as soon as it has read it: it stops before on a syntax
    # error inside it, after on whatever comes after it (text, elements, a stray ">")
    if syntax is not None and not syntax.after_root:
        return DtdProof("read", declared, path)
    from airlint.source.dtdprove import prove  # noqa: PLC0415 (only where a DTD is read)

    return DtdProof("proved", declared, path, prove(context.document, dtd, declared))


DTD_UNCHECKED = "dtd-unchecked"
"""The note of a file whose DOCTYPE names a DTD that is not there, outside a whole Paparazzi
tree: the run says once how many files it could not prove (AL006, AL007)."""
BROKEN_FILE_CHECKED = "broken-file-checked"
"""The note of a file that xml-light rejects (AL002) whose readable parts have findings of
their own: the run says once how many files it judged so, and what their marks mean."""
KNOWN_NOTES = frozenset({DTD_UNCHECKED, BROKEN_FILE_CHECKED})
"""Every note a file report may carry."""


def dtd_identity(path: str, data: bytes, configured: str | None) -> str | None:
    """What the DTD findings of the file at ``path`` depend on besides its bytes: the identity
    of every file its DOCTYPEs may name, and the Paparazzi root (a result cache keys on it).
    None when that cannot be told from the bytes alone (a DTD path that is not ASCII)."""
    if b"<!DOCTYPE" not in data or path in ("", "-"):
        return ""
    home = locate_home(path, configured)
    parts = [repr((home.path, home.complete) if home is not None else None)]
    bound = _dtd_bound(path, home)
    for match in doctype_system_re().finditer(data):
        if not match.group(1).isascii():
            return None
        system = match.group(1)[1:-1].decode("ascii")
        try:
            located = dtd_path(path, system)
            status = os.stat(located)
            inside = within(os.path.realpath(located), bound)
            parts.append(f"{system}:{status.st_ino}:{status.st_size}:{status.st_mtime_ns}:{inside}")
        except (OSError, ValueError):
            parts.append(f"{system}:absent")
    return "\n".join(parts)
