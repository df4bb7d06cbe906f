"""The DTD an airframe's DOCTYPE names, found and read the way Paparazzi's parser does.

Paparazzi reads an airframe with ``Xml.parse_file`` (xml-light 2.4), which looks the DTD of a
``<!DOCTYPE airframe SYSTEM "path">`` up by gluing ``path`` to the airframe's own folder
(``dirname file ^ "/" ^ path``), reads it and proves the document against it. This module
finds the DOCTYPE (:func:`doctype`), resolves it (:func:`dtd_path`) and reads the DTD into
the model that xml-light's prover works on (:func:`load_dtd`). libxml2, through lxml, reads
the declarations; the few things xml-light's own DTD reader refuses, or checks beyond
libxml2, are judged here as xml-light does (see ``docs/design/xml-light.md``).

The DTDs of Paparazzi's trees are read in pure Python (:func:`_plain_declarations`); lxml is
imported only for a DTD outside that plain grammar.
"""

from __future__ import annotations

import functools
import io
import os
import re
from dataclasses import dataclass, field
from typing import TYPE_CHECKING, Any, Optional

from airlint.source.scanner import Document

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


@dataclass(frozen=True)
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


def dtd_path(airframe: str, system: str) -> str:
    """Where xml-light looks for the DTD: ``system`` glued to the airframe's folder, even when
    it is absolute (``Xml.parse_file`` does ``dirname f ^ "/" ^ file``)."""
    folder = os.path.dirname(airframe)
    return system if folder in ("", ".") else folder + "/" + system


# -- The model xml-light proves with ----------------------------------------------------------


@dataclass(frozen=True)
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


@dataclass(frozen=True)
class ElementDecl:
    """``<!ELEMENT name ...>``: ``kind`` is ``empty``, ``any`` or ``children`` (then ``model``
    is its content particle); ``text`` is the declaration as written, ``line`` its line."""

    name: str
    kind: str
    model: Particle | None
    text: str
    line: int


@dataclass(frozen=True)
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


@dataclass
class Dtd:
    """A DTD as xml-light's prover sees it: names are upper-cased (xml-light compares element
    and attribute names case-insensitively). ``path`` is where it was read from."""

    path: str
    elements: dict[str, ElementDecl] = field(default_factory=dict)
    attributes: dict[str, dict[str, AttributeDecl]] = field(default_factory=dict)
    attlist_lines: dict[str, int] = field(default_factory=dict)
    """The line of each element's first ``<!ATTLIST>``."""
    lines: list[str] = field(default_factory=list)

    def line_text(self, line: int, limit: int = 120) -> str:
        """The DTD's ``line`` (1-based) as written, blanks squeezed, cut at ``limit``."""
        text = " ".join(self.lines[line - 1].split()) if 0 < line <= len(self.lines) else ""
        return text if len(text) <= limit else text[: limit - 3] + "..."


@dataclass(frozen=True)
class DtdError:
    """xml-light cannot use the DTD at all: ``message`` says why (``line`` of the DTD, or 0)."""

    path: str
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


def load_dtd(path: str) -> Dtd | DtdError:
    """Read the DTD at ``path`` into xml-light's model, or say why xml-light cannot use it."""
    try:
        status = os.stat(path)
    except OSError as error:
        return DtdError(path, f"the DTD cannot be read: {error.strerror or error}")
    key = (path, status.st_dev, status.st_ino, status.st_size, status.st_mtime_ns)
    loaded = _loaded.get(key)
    if loaded is None:
        if len(_loaded) >= 64:
            _loaded.clear()
        loaded = _loaded[key] = _read_dtd(path, status.st_size)
    return loaded


def _read_dtd(path: str, size: int) -> Dtd | DtdError:
    """:func:`load_dtd` without the memo."""
    try:
        if size > MAX_DTD_BYTES:
            return DtdError(path, "the DTD is unreasonably large")
        with open(path, "rb") as file:
            data = file.read()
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


INTERNAL_SUBSET = "the DOCTYPE's internal subset"
"""The path an internal subset's DTD is said to come from."""


def _parse_dtd(path: str, data: bytes) -> Dtd | DtdError:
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
    declared = _plain_declarations(data) or _libxml2_declarations(path, data)
    if isinstance(declared, DtdError):
        return declared
    dtd = Dtd(path, attlist_lines=attlist_lines)
    dtd.lines = data.decode("utf-8", "replace").splitlines()
    for written, content, model, attributes in declared:
        name = written.upper()
        if content not in ("empty", "any", "mixed", "element"):
            continue
        kind = content if content in ("empty", "any") else "children"
        text = texts.get(name, f"<!ELEMENT {written} ...>")
        dtd.elements[name] = ElementDecl(
            name, kind, model if kind == "children" else None, text, lines.get(name, 0)
        )
        for attribute_name, kind_of, default, value, values in attributes:
            aname = attribute_name.upper()
            line = attribute_lines.get((name, aname), 0)
            if kind_of not in _XML_LIGHT_TYPES:
                return DtdError(
                    path, f"xml-light reads no attribute of type {kind_of.upper()}", line
                )
            dtd.attributes.setdefault(name, {})[aname] = AttributeDecl(
                name, aname, kind_of, default, value, values, line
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


# An element declaration as libxml2 reports it: the name as written, its content type (empty,
# any, mixed, element, or undefined for one only an ATTLIST names), its content particle, and
# its attributes (name, type, default, default value, enumeration) in libxml2's order.
if TYPE_CHECKING:
    Attributes = list[tuple[str, str, str, Optional[str], tuple[str, ...]]]
    Declared = tuple[str, str, Optional[Particle], Attributes]


def _libxml2_declarations(path: str, data: bytes) -> list[Declared] | DtdError:
    """The declarations of ``data`` as libxml2 (lxml) reads them, or why it cannot."""
    from lxml import etree  # noqa: PLC0415 (lxml: libxml2's DTD reader, for unusual DTDs only)

    try:
        parsed: Any = etree.DTD(io.BytesIO(data))
    except etree.DTDParseError as error:
        first = error.error_log[0] if len(error.error_log) else None
        return DtdError(path, f"the DTD is not well formed: {error}", first.line if first else 0)
    return [
        (
            declared.name or "",
            declared.type,
            _particle(declared.content) if declared.type in ("mixed", "element") else None,
            [
                (
                    attribute.name or "",
                    attribute.type or "cdata",
                    attribute.default or "implied",
                    attribute.default_value,
                    tuple(attribute.values()),
                )
                for attribute in declared.iterattributes()
            ],
        )
        for declared in parsed.iterelements()
    ]


def _plain_declarations(data: bytes) -> list[Declared] | None:
    """The declarations of a DTD written in the plain grammar Paparazzi's DTDs use, as
    :func:`_libxml2_declarations` gives them, without importing lxml (some 20 ms); None for
    anything outside it, which libxml2 then reads: a text declaration, a processing
    instruction, an entity or conditional section, a comment holding ``--``, a name that is
    not ASCII or has a prefix, attribute types other than CDATA, ID, IDREF, NMTOKEN and
    enumerations, a default value with a reference or a blank other than a space or for a type
    other than CDATA, an ATTLIST before or without its element. A property test compares both
    readers on generated DTDs."""
    position, end = 0, len(data)
    order: list[str] = []
    elements: dict[str, tuple[str, Particle | None]] = {}
    attributes: dict[str, Attributes] = {}
    pattern = _plain_patterns()
    while True:
        blank = pattern.blank(data, position)
        position = blank.end() if blank else position
        if position >= end:
            break
        comment = pattern.comment(data, position)
        if comment is not None:
            position = comment.end()
            continue
        declaration = pattern.declaration(data, position)
        if declaration is None:
            return None
        position = declaration.end()
        keyword, name, body = (
            declaration.group(1),
            declaration.group(2).decode(),
            (declaration.group(3) or b""),
        )
        if keyword == b"ELEMENT":
            content = _content_spec(body.strip(b" \t\r\n"))
            if content is None or name in elements:
                return None
            elements[name] = content
            order.append(name)
            continue
        if name not in elements:
            return None
        declared = _attribute_list(body)
        if declared is None:
            return None
        listed = attributes.setdefault(name, [])
        for attribute in declared:
            if any(attribute[0] == seen[0] for seen in listed):
                continue  # libxml2 keeps the first declaration of an attribute
            listed.insert(1 if listed else 0, attribute)  # libxml2 inserts after the first
    return [(name, *elements[name], attributes.get(name, [])) for name in order]


class _PlainPatterns:
    def __init__(self) -> None:
        blank = rb"[ \t\r\n]"
        name = rb"[A-Za-z_][-A-Za-z0-9_.]*"  # no prefix: libxml2 reports a:b as b
        self.blank = re.compile(blank + rb"*").match
        self.comment = re.compile(rb"<!--(?:[^-]|-(?!-))*-->").match
        self.declaration = re.compile(
            rb"<!(ELEMENT|ATTLIST)" + blank + rb"+(" + name + rb")(" + blank + rb"[^<>%&]*)?>"
        ).match
        self.token = re.compile(blank + rb"*(" + name + rb"|#PCDATA|[(),|?*+])").match
        self.attdef = re.compile(
            rb"%(s)s+(%(name)s)"
            rb"%(s)s+(CDATA|IDREF|ID|NMTOKEN|\(%(s)s*%(token)s(?:%(s)s*\|%(s)s*%(token)s)*%(s)s*\))"
            rb"%(s)s+(#REQUIRED|#IMPLIED|(?:#FIXED%(s)s+)?(?:\"([^\"]*)\"|'([^']*)'))"
            % {b"s": blank, b"name": name, b"token": rb"[-A-Za-z0-9_.:]+"}
        ).match
        self.tail = re.compile(blank + rb"*\Z").match


_plain_patterns = functools.cache(_PlainPatterns)


def _content_spec(body: bytes) -> tuple[str, Particle | None] | None:
    """``EMPTY``, ``ANY``, mixed or element content, as libxml2 types and shapes it."""
    if body in (b"EMPTY", b"ANY"):
        return body.decode().lower(), None
    tokens = _tokens(body)
    if tokens is None or not tokens or tokens[0] != b"(":
        return None
    if len(tokens) > 1 and tokens[1] == b"#PCDATA":
        return _mixed(tokens)
    parsed = _group(tokens, 0)
    if parsed is None or parsed[1] != len(tokens):
        return None
    return "element", parsed[0]


def _tokens(body: bytes) -> list[bytes] | None:
    token, position = _plain_patterns().token, 0
    found: list[bytes] = []
    while position < len(body):
        match = token(body, position)
        if match is None:
            return None if body[position:].strip(b" \t\r\n") else found
        found.append(match.group(1))
        position = match.end()
    return found


def _mixed(tokens: list[bytes]) -> tuple[str, Particle | None] | None:
    """``(#PCDATA)``, ``(#PCDATA)*`` or ``(#PCDATA|a|b)*``."""
    if tokens == [b"(", b"#PCDATA", b")"]:
        return "mixed", Particle("pcdata")
    if tokens == [b"(", b"#PCDATA", b")", b"*"]:
        return "mixed", Particle("star", items=(Particle("pcdata"),))
    names = tokens[3:-2:2]
    if (
        len(tokens) < 6
        or tokens[-2:] != [b")", b"*"]
        or any(bar != b"|" for bar in tokens[2:-2:2])
        or any(not _is_name(name) for name in names)
    ):
        return None
    items = (Particle("pcdata"), *(_tag(name) for name in names))
    return "mixed", Particle("star", items=(Particle("choice", items=items),))


def _is_name(token: bytes) -> bool:
    return token[:1].isalpha() or token[:1] == b"_"


def _tag(token: bytes) -> Particle:
    label = token.decode()
    return Particle("tag", label.upper(), label=label)


_OCCURS = {b"?": "opt", b"*": "star", b"+": "plus"}


def _group(tokens: list[bytes], at: int) -> tuple[Particle, int] | None:
    """The content particle from ``tokens[at]`` (a name or a group, with its occurrence), and
    where it ends; libxml2 splices a group of the same kind without occurrence into its
    parent, and a one-item group is its item."""
    if at >= len(tokens):
        return None
    token = tokens[at]
    if _is_name(token):
        particle, at = _tag(token), at + 1
    elif token == b"(":
        items: list[Particle] = []
        separator: bytes | None = None
        at += 1
        while True:
            parsed = _group(tokens, at)
            if parsed is None:
                return None
            items.append(parsed[0])
            at = parsed[1]
            if at >= len(tokens):
                return None
            if tokens[at] == b")":
                at += 1
                break
            if tokens[at] not in (b",", b"|") or (separator and tokens[at] != separator):
                return None
            separator = tokens[at]
            at += 1
        if len(items) == 1:
            particle = items[0]
        else:
            kind = "seq" if separator == b"," else "choice"
            flat: list[Particle] = []
            for item in items:
                flat.extend(item.items if item.kind == kind else (item,))
            particle = Particle(kind, items=tuple(flat))
    else:
        return None
    if at < len(tokens) and tokens[at] in _OCCURS:
        if particle.kind in _OCCURS.values() or (
            particle.kind == "choice" and any(i.kind in _OCCURS.values() for i in particle.items)
        ):
            return None  # libxml2 rewrites these: (a*)+, (a | b?)* is (a | b)*
        particle, at = Particle(_OCCURS[tokens[at]], items=(particle,)), at + 1
    return particle, at


def _attribute_list(body: bytes) -> Attributes | None:
    """An ATTLIST's attribute definitions in declaration order, or None outside the grammar."""
    patterns, position = _plain_patterns(), 0
    found: Attributes = []
    while not patterns.tail(body, position):
        match = patterns.attdef(body, position)
        if match is None:
            return None
        position = match.end()
        kind = match.group(2)
        value = match.group(4) if match.group(4) is not None else match.group(5)
        default = match.group(3)
        if value is None:
            default_kind = "required" if default == b"#REQUIRED" else "implied"
        else:
            default_kind = "fixed" if default.startswith(b"#FIXED") else "none"
            if b"&" in value or b"<" in value or any(c in value for c in b"\t\r\n"):
                return None
            if kind != b"CDATA":  # libxml2 normalizes, or drops, such a default
                return None
        if kind.startswith(b"("):
            values = tuple(item.strip(b" \t\r\n").decode() for item in kind[1:-1].split(b"|"))
            type_name = "enumeration"
        else:
            values, type_name = (), kind.decode().lower()
        found.append(
            (
                match.group(1).decode(),
                type_name,
                default_kind,
                None if value is None else value.decode(),
                values,
            )
        )
    return found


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
