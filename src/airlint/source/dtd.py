"""The DTD an airframe's DOCTYPE names, found and read the way Paparazzi's parser does.

Paparazzi reads an airframe with ``Xml.parse_file`` (xml-light 2.4), which looks the DTD of a
``<!DOCTYPE airframe SYSTEM "path">`` up by gluing ``path`` to the airframe's own folder
(``dirname file ^ "/" ^ path``), reads it and proves the document against it. This module
finds the DOCTYPE (:func:`doctype`), resolves it (:func:`dtd_path`) and reads the DTD into
the model that xml-light's prover works on (:func:`load_dtd`). libxml2, through lxml, reads
the declarations; the few things xml-light's own DTD reader refuses, or checks beyond
libxml2, are judged here as xml-light does (see ``docs/design/xml-light.md``).

lxml is imported only when a DTD is actually read.
"""

from __future__ import annotations

import functools
import io
import os
import re
from pathlib import Path

from airlint.records import field, record
from airlint.source.scanner import Document

TYPE_CHECKING = False
if TYPE_CHECKING:
    from typing import Any

MAX_DTD_BYTES = 4 * 1024 * 1024


@functools.cache
def _doctype_re() -> re.Pattern[bytes]:
    return re.compile(
        rb"<!DOCTYPE[ \t\r\n]*([A-Za-z_0-9:-]+)[ \t\r\n]*"
        rb"(?:SYSTEM[ \t\r\n]*(\"[^\"]*\"|'[^']*')|PUBLIC[ \t\r\n]*(?:\"[^\"]*\"|'[^']*')[ \t\r\n]*"
        rb"(\"[^\"]*\"|'[^']*')|(\[))"
    )


@functools.cache
def doctype_system_re() -> re.Pattern[bytes]:
    """Any DOCTYPE naming a file, wherever it is (a superset of the one xml-light reads)."""
    return re.compile(
        rb"<!DOCTYPE[ \t\r\n]*[A-Za-z_0-9:-]+[ \t\r\n]*(?:SYSTEM|PUBLIC[ \t\r\n]*(?:\"[^\"]*\"|'[^']*'))"
        rb"[ \t\r\n]*(\"[^\"]*\"|'[^']*')"
    )


@record(frozen=True)
class Doctype:
    """A DOCTYPE: the root it names, and the DTD file (``system``, as written; None for an
    internal subset). ``start``/``end`` span the declaration, ``system_start``/``system_end``
    the quoted path."""

    root: str
    system: str | None
    start: int
    end: int
    system_start: int
    system_end: int


def doctype(document: Document) -> Doctype | None:
    """The document's DOCTYPE, if it has one that xml-light reads (before the root element)."""
    if document.doctype_span is None:
        return None
    begin, end = document.doctype_span
    match = _doctype_re().match(document.data, begin, end)
    if match is None:
        return None
    root = match.group(1).decode("ascii")
    group = 2 if match.group(2) is not None else 3 if match.group(3) is not None else 0
    if group == 0:
        return Doctype(root, None, begin, end, begin, end)
    literal = match.group(group)
    start = match.start(group) + 1
    system = literal[1:-1].decode(document.encoding, "replace")
    return Doctype(root, system, begin, end, start, start + len(literal) - 2)


def dtd_path(airframe: str, system: str) -> Path:
    """Where xml-light looks for the DTD: ``system`` glued to the airframe's folder, even when
    it is absolute (``Xml.parse_file`` does ``dirname f ^ "/" ^ file``)."""
    folder = os.path.dirname(airframe)
    return Path(system if folder in ("", ".") else folder + "/" + system)


# -- The model xml-light proves with ----------------------------------------------------------


@record(frozen=True)
class Particle:
    """A content particle as xml-light holds it: ``kind`` is ``tag`` (``name`` upper-cased, as
    xml-light compares), ``pcdata``, ``opt``, ``star``, ``plus`` (one item), ``choice`` or
    ``seq`` (a list of items)."""

    kind: str
    name: str = ""
    items: tuple[Particle, ...] = ()
    label: str = ""
    """The name as the DTD spells it (xml-light's "Child expected" quotes it so)."""

    def tags(self) -> list[str]:
        """Every element name the particle refers to."""
        if self.kind == "tag":
            return [self.name]
        return [tag for item in self.items for tag in item.tags()]


@record(frozen=True)
class ElementDecl:
    """``<!ELEMENT name ...>``: ``kind`` is ``empty``, ``any`` or ``children`` (then ``model``
    is its content particle); ``text`` is the declaration as written, ``line`` its line."""

    name: str
    kind: str
    model: Particle | None
    text: str
    line: int


@record(frozen=True)
class AttributeDecl:
    """One attribute of an ``<!ATTLIST>``: ``type`` (``cdata``, ``nmtoken``, ``enumeration``,
    ``id``, ``idref``), ``default`` (``required``, ``implied``, ``fixed``, ``none``: a default
    value), ``value`` the default or fixed value, ``values`` the enumeration."""

    element: str
    name: str
    type: str
    default: str
    value: str | None
    values: tuple[str, ...]
    line: int


@record
class Dtd:
    """A DTD as xml-light's prover sees it: names are upper-cased (xml-light compares element
    and attribute names case-insensitively). ``path`` is where it was read from."""

    path: Path
    elements: dict[str, ElementDecl] = field(default_factory=dict)
    attributes: dict[str, dict[str, AttributeDecl]] = field(default_factory=dict)
    attlist_lines: dict[str, int] = field(default_factory=dict)
    """The line of each element's first ``<!ATTLIST>``."""
    lines: list[str] = field(default_factory=list)

    def line_text(self, line: int, limit: int = 120) -> str:
        """The DTD's ``line`` (1-based) as written, blanks squeezed, cut at ``limit``."""
        text = " ".join(self.lines[line - 1].split()) if 0 < line <= len(self.lines) else ""
        return text if len(text) <= limit else text[: limit - 3] + "..."


@record(frozen=True)
class DtdError:
    """xml-light cannot use the DTD at all: ``message`` says why (``line`` of the DTD, or 0)."""

    path: Path
    message: str
    line: int = 0


_COMMENT = rb"<!--.*?-->"
_DECL = rb"<!([A-Za-z]*)[ \t\r\n]*([A-Za-z_0-9:-]*)([^>]*)>"
_ATTDEF = (
    rb"([A-Za-z_0-9:-]+)[ \t\r\n]+(\([^)]*\)|[A-Z]+(?:[ \t\r\n]*\([^)]*\))?)[ \t\r\n]*"
    rb"(#REQUIRED|#IMPLIED|(?:#FIXED[ \t\r\n]*)?(?:\"[^\"]*\"|'[^']*'))"
)
"""The declarations xml-light reads; compiled in :func:`_parse_dtd`, as a DTD is read at most
once per process and most runs read none."""
_XML_LIGHT_TYPES = {"cdata", "nmtoken", "enumeration", "id", "idref"}


_loaded: dict[tuple[str, int, int, int, int], Dtd | DtdError] = {}
"""DTDs already read in this process, keyed by path and file identity: a tree's airframes
mostly share one DTD, read once."""


def load_dtd(path: Path) -> Dtd | DtdError:
    """Read the DTD at ``path`` into xml-light's model, or say why xml-light cannot use it."""
    try:
        status = path.stat()
    except OSError as error:
        return DtdError(path, f"the DTD cannot be read: {error.strerror or error}")
    key = (str(path), status.st_dev, status.st_ino, status.st_size, status.st_mtime_ns)
    loaded = _loaded.get(key)
    if loaded is None:
        if len(_loaded) >= 64:
            _loaded.clear()
        loaded = _loaded[key] = _read_dtd(path, status.st_size)
    return loaded


def _read_dtd(path: Path, size: int) -> Dtd | DtdError:
    """:func:`load_dtd` without the memo."""
    try:
        if size > MAX_DTD_BYTES:
            return DtdError(path, "the DTD is unreasonably large")
        data = path.read_bytes()
    except OSError as error:
        return DtdError(path, f"the DTD cannot be read: {error.strerror or error}")
    return _parse_dtd(path, data)


def internal_dtd(document: Document, declared: Doctype) -> Dtd | DtdError:
    """The DOCTYPE's internal subset (``<!DOCTYPE airframe [ ... ]>``) as a DTD, which
    xml-light proves the file against as it does a DTD file. Its lines are the airframe's."""
    data = document.data
    opening = data.index(b"[", declared.start, declared.end)
    closing = data.rindex(b"]", opening, declared.end)
    head = re.sub(rb"[^\n]", b" ", data[: opening + 1])  # keep the airframe's line numbers
    return _parse_dtd(INTERNAL_SUBSET, head + data[opening + 1 : closing])


INTERNAL_SUBSET = Path("the DOCTYPE's internal subset")
"""The path an internal subset's DTD is said to come from."""


def _parse_dtd(path: Path, data: bytes) -> Dtd | DtdError:
    """The DTD text ``data`` (read from ``path``) in xml-light's model."""
    attdefs = re.compile(_ATTDEF).finditer
    blanked = re.compile(_COMMENT, re.DOTALL).sub(
        lambda m: re.sub(rb"[^\n]", b" ", m.group(0)), data
    )
    lines: dict[str, int] = {}
    texts: dict[str, str] = {}
    attribute_lines: dict[tuple[str, str], int] = {}
    attlist_lines: dict[str, int] = {}
    for match in re.compile(_DECL, re.DOTALL).finditer(blanked):
        line = blanked.count(b"\n", 0, match.start()) + 1
        keyword = match.group(1).decode("ascii", "replace")
        name = match.group(2).decode("ascii", "replace").upper()
        if keyword not in ("ELEMENT", "ATTLIST") or not name:
            return DtdError(path, f"xml-light reads no <!{keyword}> declaration", line)
        if b"%" in match.group(0):
            return DtdError(path, "xml-light reads no parameter entity (%name;)", line)
        if keyword == "ELEMENT":
            if name in lines:
                return DtdError(path, f"element {name!r} is declared twice", line)
            lines[name] = line
            texts[name] = " ".join(match.group(0).decode("utf-8", "replace").split())
            continue
        attlist_lines.setdefault(name, line)
        for attdef in attdefs(match.group(3)):
            key = (name, attdef.group(1).decode("ascii").upper())
            if key in attribute_lines:
                return DtdError(
                    path, f"attribute {key[1]!r} of element {name!r} is declared twice", line
                )
            attribute_lines[key] = line + match.group(0).count(b"\n", 0, attdef.start())
    from lxml import etree  # noqa: PLC0415 (lxml: the C DTD reader, needed only here)

    try:
        parsed: Any = etree.DTD(io.BytesIO(data))
    except etree.DTDParseError as error:
        first = error.error_log[0] if len(error.error_log) else None
        return DtdError(path, f"the DTD is not well formed: {error}", first.line if first else 0)
    dtd = Dtd(path, attlist_lines=attlist_lines)
    dtd.lines = data.decode("utf-8", "replace").splitlines()
    for declared in parsed.iterelements():
        name = (declared.name or "").upper()
        if declared.type not in ("empty", "any", "mixed", "element"):
            continue
        kind = declared.type if declared.type in ("empty", "any") else "children"
        model = _particle(declared.content) if kind == "children" else None
        text = texts.get(name, f"<!ELEMENT {declared.name} ...>")
        dtd.elements[name] = ElementDecl(name, kind, model, text, lines.get(name, 0))
        for attribute in declared.iterattributes():
            kind_of = attribute.type or "cdata"
            aname = (attribute.name or "").upper()
            line = attribute_lines.get((name, aname), 0)
            if kind_of not in _XML_LIGHT_TYPES:
                return DtdError(
                    path, f"xml-light reads no attribute of type {kind_of.upper()}", line
                )
            dtd.attributes.setdefault(name, {})[aname] = AttributeDecl(
                name,
                aname,
                kind_of,
                attribute.default or "implied",
                attribute.default_value,
                tuple(attribute.values()),
                line,
            )
    for element, aname in attribute_lines:
        if element not in dtd.elements:
            return DtdError(
                path,
                f"element {element!r} has attributes but is not declared",
                attribute_lines[(element, aname)],
            )
    for decl in dtd.elements.values():
        for tag in decl.model.tags() if decl.model is not None else []:
            if tag not in dtd.elements:
                return DtdError(
                    path, f"element {tag!r} referenced by {decl.name!r} is not declared", decl.line
                )
    return dtd


def _particle(content: Any) -> Particle:
    """libxml2's binary content tree as xml-light's particle: lists for sequences and choices."""
    kind = content.type
    occur = content.occur
    inner: Particle
    if kind == "pcdata":
        inner = Particle("pcdata")
    elif kind == "element":
        inner = Particle("tag", (content.name or "").upper(), label=content.name or "")
    else:
        items: list[Particle] = []
        stack = [content.right, content.left]
        while stack:
            node = stack.pop()
            if node is None:
                continue
            if node.type == kind and node.occur == "once":
                stack.extend([node.right, node.left])
            else:
                items.append(_particle(node))
        inner = Particle("seq" if kind == "seq" else "choice", items=tuple(items))
    wrapper = {"opt": "opt", "mult": "star", "plus": "plus"}.get(occur)
    return inner if wrapper is None else Particle(wrapper, items=(inner,))
