"""The DTD an airframe's DOCTYPE names, found and read the way Paparazzi's parser does.

Paparazzi reads an airframe with ``Xml.parse_file`` (xml-light 2.4), which looks the DTD of a
``<!DOCTYPE airframe SYSTEM "path">`` up by gluing ``path`` to the airframe's own folder
(``dirname file ^ "/" ^ path``), reads it with its own DTD reader (the DTD rules of
``xml_lexer.mll`` and the content-model grammar of ``xml_parser.mly``), checks it
(``Dtd.check``) and proves the document against it. This module finds the DOCTYPE
(:func:`doctype`), resolves it (:func:`dtd_path`) and reads the DTD as xml-light does
(:func:`load_dtd`, :func:`read_dtd`): the same items, the same first error, in the same words
and at the same position. Like xml-light, it knows only ``<!ELEMENT>``, ``<!ATTLIST>`` and
comments: anything else is an error, so no entity is ever declared, let alone loaded.
``docs/design/xml-light.md`` lists what was checked against the real library.
"""

from __future__ import annotations

import errno
import functools
import os
import re
import stat
from dataclasses import dataclass, field

from airlint.source.lexbuf import Lexbuf
from airlint.source.scanner import Document
from airlint.source.tokens import NAME_RE

MAX_DTD_BYTES = 4 * 1024 * 1024


@functools.cache
def _doctype_re() -> re.Pattern[bytes]:
    string = rb"(?:\"(?:\\[\"\\]|[^\"])*\"|'(?:\\['\\]|[^'])*')"  # dq_string, q_string
    return re.compile(
        rb"<!DOCTYPE[ \t\r\n]*([A-Za-z_0-9:-]+)[ \t\r\n]*"
        rb"(?:SYSTEM[ \t\r\n]*(" + string + rb")|PUBLIC[ \t\r\n]*" + string + rb"[ \t\r\n]*"
        rb"(" + string + rb")|(\[))"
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
    quote = literal[:1]
    unescaped = re.sub(rb"\\([" + quote + rb"\\])", rb"\1", literal[1:-1])  # as xml-light reads it
    system = unescaped.decode(document.encoding, "replace")
    return Doctype(root, system, begin, end, start, start + len(literal) - 2)


def dtd_path(airframe: str, system: str) -> str:
    """Where xml-light looks for the DTD: ``system`` glued to the airframe's folder, even when
    it is absolute (``Xml.parse_file`` does ``dirname f ^ "/" ^ file``)."""
    folder = os.path.dirname(airframe)
    return system if folder in ("", ".") else folder + "/" + system


# -- The model xml-light proves with ----------------------------------------------------------


@dataclass(frozen=True)
class Particle:
    """A content particle as xml-light holds it (``Dtd.dtd_child``): ``kind`` is ``tag``
    (``name`` upper-cased, as xml-light compares), ``pcdata``, ``opt``, ``star``, ``plus`` (one
    item), ``choice`` or ``seq`` (a list of items), nested as the DTD writes it."""

    kind: str
    name: str = ""
    items: tuple[Particle, ...] = ()
    label: str = ""
    """The name as the DTD spells it (xml-light's "Child expected" quotes it so)."""

    def tags(self) -> list[str]:
        """Every element name the particle refers to, upper-cased, in the DTD's order."""
        if self.kind == "tag":
            return [self.name]
        return [tag for item in self.items for tag in item.tags()]

    def written(self) -> str:
        """The particle in one line (``seq(tag:a,star(tag:b))``), as the tests' oracle prints
        ``Dtd.dtd_child``."""
        if self.kind == "tag":
            return f"tag:{self.label}"
        if self.kind == "pcdata":
            return "pcdata"
        return f"{self.kind}({','.join(item.written() for item in self.items)})"


@dataclass(frozen=True)
class ElementDecl:
    """``<!ELEMENT name ...>``: ``kind`` is ``empty``, ``any`` or ``children`` (then ``model``
    is its content particle); ``text`` is the declaration as written, ``line`` its line."""

    name: str
    kind: str
    model: Particle | None
    text: str
    line: int
    written: str = ""
    """The name as the DTD spells it."""


@dataclass(frozen=True)
class AttributeDecl:
    """One attribute of an ``<!ATTLIST>``: ``type`` (``cdata``, ``nmtoken``, ``enumeration``,
    ``id``, ``idref``), ``default`` (``required``, ``implied``, ``fixed``, ``none``: a default
    value, written as a string or after ``#DEFAULT``), ``value`` the default or fixed value,
    ``values`` the enumeration."""

    element: str
    name: str
    type: str
    default: str
    value: str | None
    values: tuple[str, ...]
    line: int
    written: tuple[str, str] = ("", "")
    """The element's and the attribute's names as the DTD spells them."""


@dataclass
class Dtd:
    """A DTD as xml-light's prover sees it: names are upper-cased (xml-light compares element
    and attribute names case-insensitively). ``path`` is where it was read from; ``items``
    the declarations in the DTD's order (xml-light's ``Dtd.dtd``)."""

    path: str
    elements: dict[str, ElementDecl] = field(default_factory=dict)
    attributes: dict[str, dict[str, AttributeDecl]] = field(default_factory=dict)
    attlist_lines: dict[str, int] = field(default_factory=dict)
    """The line of each element's first ``<!ATTLIST>``."""
    lines: list[str] = field(default_factory=list)
    items: list[ElementDecl | AttributeDecl] = field(default_factory=list)

    def line_text(self, line: int, limit: int = 120) -> str:
        """The DTD's ``line`` (1-based) as written, blanks squeezed, cut at ``limit``."""
        text = " ".join(self.lines[line - 1].split()) if 0 < line <= len(self.lines) else ""
        return text if len(text) <= limit else text[: limit - 3] + "..."


@dataclass(frozen=True)
class DtdError:
    """xml-light cannot use the DTD at all. ``kind`` says which stage stops:

    - ``parse``: its DTD reader (``Dtd.Parse_error``; ``message`` is ``Dtd.parse_error``);
    - ``xml``: its lexer, inside the DTD (an unterminated comment: an ``Xml.Error``, whose
      range ends at a position of the airframe, see :meth:`xml_text`);
    - ``check``: ``Dtd.check`` (``Dtd.check_error``);
    - ``read``: the file cannot be read (``Sys_error``: a directory);
    - ``refused``: airlint does not read the file (not a regular file, or too large).

    ``line`` is the DTD's line (0 when there is none)."""

    path: str
    kind: str
    message: str
    line: int = 0
    line_start: int = 0
    first: int = 0

    def xml_text(self, document_position: int) -> str:
        """``Xml.error`` of an ``xml`` error: its range ends at ``document_position``, where
        the airframe's lexer stands after the DOCTYPE (xml-light's positions are global)."""
        first, last = self.first - self.line_start, document_position - self.line_start
        where = f"character {first}" if first == last else f"characters {first}-{last}"
        return f"{self.message} line {self.line} {where}"


# -- xml-light's DTD reader (xml_lexer.mll's DTD rules, xml_parser.mly, Dtd.check) -------------

_CONTENT_TOKEN = re.compile(rb"[()|,*+?>]|#PCDATA|[A-Za-z_0-9:-]+")
_OCCURS = {b"?": "opt", b"*": "star", b"+": "plus"}
_PARSE_MESSAGES = {
    "InvalidDTDDecl": "Invalid DOCTYPE declaration",
    "InvalidDTDElement": "Invalid DTD element declaration",
    "InvalidDTDAttribute": "Invalid DTD attribute declaration",
    "InvalidDTDTag": "Invalid DTD tag",
    "DTDItemExpected": "DTD item expected",
}
"""``Dtd.parse_error_msg``."""


class _Stop(Exception):
    """A DTD error of xml-light's lexer: ``kind`` is a ``Dtd.parse_error_msg`` constructor, or
    ``UnterminatedComment`` (an ``Xml_lexer.Error``)."""

    def __init__(self, kind: str) -> None:
        self.kind = kind


class _Reader(Lexbuf):
    """xml_lexer.mll's DTD rules on ``data``, from ``at`` (on ``line``, which starts at
    ``line_start``). Each method is the rule of the same name; the content model is read by
    recursive descent on one token of lookahead, failing at the token that xml_parser.mly's
    parser fails at."""

    def __init__(self, data: bytes, at: int = 0, line: int = 1, line_start: int = 0) -> None:
        super().__init__(data, at, line, line_start)
        self.items: list[ElementDecl | AttributeDecl] = []

    def fail(self, kind: str) -> _Stop:
        """A rule's ``_ | eof`` case with ``dtd_error``: one byte (none at the end) is the
        lexeme, and ``last_pos`` moves to it."""
        self.match(self.at, min(self.at + 1, len(self.data)))
        self.last = self.start
        return _Stop(kind)

    def looking_at(self, text: bytes) -> bool:
        if self.data.startswith(text, self.at):
            self.match(self.at, self.at + len(text))
            return True
        return False

    def dtd(self) -> None:
        """Rule ``dtd``: a DTD file, item after item to the end (blanks and line breaks
        between items are skipped as ``ignore_spaces`` skips them)."""
        while True:
            self.ignore_spaces()
            if self.at >= len(self.data):
                return
            self.dtd_item()

    def dtd_intern(self) -> int:
        """Rule ``dtd_intern``: an internal subset, to its ``]`` (no blank skipped between
        items but those after a declaration). Returns where the ``]`` is."""
        while self.data[self.at : self.at + 1] != b"]":
            self.match(self.at, self.at)
            self.dtd_item()
        return self.at

    def comment(self) -> None:
        if not self.skip_to(b"-->"):
            raise _Stop("UnterminatedComment")

    def dtd_item(self) -> None:
        if self.looking_at(b"<!--"):
            self.comment()
            return
        if not self.looking_at(b"<!"):
            raise self.fail("DTDItemExpected")
        begin, line = self.start, self.line
        self.ignore_spaces()
        if self.looking_at(b"ELEMENT"):
            element = True
        elif self.looking_at(b"ATTLIST"):
            element = False
        else:
            raise self.fail("InvalidDTDTag")
        self.ignore_spaces()
        name = self.ident_name("InvalidDTDDecl")
        self.ignore_spaces()
        if element:
            kind, model, end = self.dtd_element_type()
            text = " ".join(self.data[begin:end].decode("utf-8", "replace").split())
            self.items.append(ElementDecl(name.upper(), kind, model, text, line, name))
        else:
            self.dtd_attributes(name)

    def ident_name(self, kind: str) -> str:
        ident = NAME_RE.match(self.data, self.at)
        if ident is None:
            raise self.fail(kind)
        self.match(self.at, ident.end())
        return ident.group().decode("ascii")

    def dtd_element_type(self) -> tuple[str, Particle | None, int]:
        """The content specification: its kind, its particle, and where the ``>`` ends."""
        for keyword in (b"EMPTY", b"ANY"):
            if self.looking_at(keyword):
                self.ignore_spaces()
                if not self.looking_at(b">"):
                    raise self.fail("InvalidDTDElement")
                end = self.at
                self.ignore_spaces()
                return keyword.decode().lower(), None, end
        if not self.looking_at(b"("):
            raise self.fail("InvalidDTDElement")
        model, token = self.sequence(self.token())
        if token != b">":
            raise self.parse_error()
        end = self.at
        self.ignore_spaces()
        return "children", model, end

    def parse_error(self) -> _Stop:
        """``Parsing.Parse_error``: ``dtd_error`` at the lookahead token."""
        self.last = self.start
        return _Stop("InvalidDTDElement")

    def token(self) -> bytes:
        """Rule ``dtd_element_token``."""
        self.ignore_spaces()
        token = _CONTENT_TOKEN.match(self.data, self.at)
        if token is None:
            raise self.fail("InvalidDTDElement")
        self.match(self.at, token.end())
        return token.group()

    def sequence(self, token: bytes) -> tuple[Particle, bytes]:
        """``dtd_full_seq``: items joined by one separator, ``)``, operators; the particle and
        the lookahead after it."""
        item, token = self.item(token)
        items, separator = [item], token
        while token in (b",", b"|") and token == separator:
            item, token = self.item(self.token())
            items.append(item)
        if token != b")":
            raise self.parse_error()
        particle = items[0]
        if len(items) > 1:
            particle = Particle("seq" if separator == b"," else "choice", items=tuple(items))
        return self.operators(particle, self.token())

    def item(self, token: bytes) -> tuple[Particle, bytes]:
        """``dtd_item``: a group, a name or ``#PCDATA``, with its operators."""
        if token == b"(":
            return self.sequence(self.token())
        if token == b"#PCDATA":
            return self.operators(Particle("pcdata"), self.token())
        if NAME_RE.fullmatch(token):
            name = token.decode("ascii")
            return self.operators(Particle("tag", name.upper(), label=name), self.token())
        raise self.parse_error()

    def operators(self, particle: Particle, token: bytes) -> tuple[Particle, bytes]:
        """``dtd_op``: the first operator applies first (``a*?`` is optional zero-or-more)."""
        while token in _OCCURS:
            particle = Particle(_OCCURS[token], items=(particle,))
            token = self.token()
        return particle, token

    def dtd_attributes(self, element: str) -> None:
        while not self.looking_at(b">"):
            self.match(self.at, self.at)
            line = self.line
            name = self.ident_name("InvalidDTDAttribute")
            self.ignore_spaces()
            kind, values = self.dtd_attr_type()
            default, value = self.dtd_attr_default()
            self.items.append(
                AttributeDecl(
                    element.upper(),
                    name.upper(),
                    kind,
                    default,
                    value,
                    values,
                    line,
                    (element, name),
                )
            )
        self.ignore_spaces()

    def dtd_attr_type(self) -> tuple[str, tuple[str, ...]]:
        for keyword in (b"CDATA", b"NMTOKEN", b"IDREF", b"ID"):  # the longest match first
            if self.looking_at(keyword):
                self.ignore_spaces()
                return keyword.decode().lower(), ()
        if not self.looking_at(b"("):
            raise self.fail("InvalidDTDAttribute")
        self.ignore_spaces()
        values = []
        while True:
            values.append(self.ident_name("InvalidDTDAttribute"))
            self.ignore_spaces()
            if self.looking_at(b")"):
                self.ignore_spaces()
                return "enumeration", tuple(values)
            if not self.looking_at(b"|"):
                raise self.fail("InvalidDTDAttribute")
            self.ignore_spaces()

    def dtd_attr_default(self) -> tuple[str, str | None]:
        for keyword, default in ((b"#REQUIRED", "required"), (b"#IMPLIED", "implied")):
            if self.looking_at(keyword):
                self.ignore_spaces()
                return default, None
        default = "fixed" if self.looking_at(b"#FIXED") else "none"
        if default == "fixed" or self.looking_at(b"#DEFAULT"):
            self.ignore_spaces()
        quote = self.data[self.at : self.at + 1]
        if quote not in (b'"', b"'"):
            raise self.fail("InvalidDTDAttribute")
        self.match(self.at, self.at + 1)
        value = self.string(quote)
        self.ignore_spaces()
        return default, value

    def string(self, quote: bytes) -> str:
        """Rules ``dq_string``, ``q_string``: to the closing quote; ``\\`` escapes the quote
        and itself; line breaks are not counted. At the end of the file, xml-light's
        ``EUnterminatedString`` becomes ``InvalidDTDAttribute`` with ``last_pos`` unmoved."""
        data, at = self.data, self.at
        value = bytearray()
        while True:
            if at >= len(data):
                self.match(at, at)
                raise _Stop("InvalidDTDAttribute")
            byte = data[at : at + 1]
            if byte == quote:
                self.match(at, at + 1)
                return value.decode("utf-8", "surrogateescape")
            if byte == b"\\" and data[at + 1 : at + 2] in (quote, b"\\"):
                value += data[at + 1 : at + 2]
                at += 2
                continue
            value += byte
            at += 1


def parse_dtd(path: str, data: bytes) -> list[ElementDecl | AttributeDecl] | DtdError:
    """``Dtd.parse``: the declarations of the DTD text ``data`` (read from ``path``) in its
    order, or xml-light's first error on it."""
    reader = _Reader(data)
    try:
        reader.dtd()
    except _Stop as stop:
        return _stopped(path, reader, stop)
    return reader.items


def read_dtd(path: str, data: bytes) -> Dtd | DtdError:
    """The DTD text ``data`` (read from ``path``) as xml-light reads and checks it
    (``Dtd.parse_file``, then ``Dtd.check``), or its first error."""
    items = parse_dtd(path, data)
    if isinstance(items, DtdError):
        return items
    return check_dtd(path, items, data.decode("utf-8", "replace").splitlines())


def internal_dtd(document: Document, declared: Doctype) -> Dtd | DtdError | None:
    """The DOCTYPE's internal subset (``<!DOCTYPE airframe [ ... ]>``) as a DTD, which
    xml-light checks and proves the file against as it does a DTD file; its lines are the
    airframe's. None when xml-light's lexer cannot read it (AL002 says so)."""
    data = document.data
    opening = data.index(b"[", declared.start, declared.end)
    line = data.count(b"\n", 0, opening) + 1
    reader = _Reader(data, opening + 1, line, data.rfind(b"\n", 0, opening) + 1)
    reader.ignore_spaces()
    try:
        reader.dtd_intern()
    except _Stop:
        return None
    return check_dtd(INTERNAL_SUBSET, reader.items, data.decode("utf-8", "replace").splitlines())


INTERNAL_SUBSET = "the DOCTYPE's internal subset"
"""The path an internal subset's DTD is said to come from."""


def _stopped(path: str, reader: _Reader, stop: _Stop) -> DtdError:
    """The error ``stop`` as ``Dtd.parse_error`` (or ``Xml.error``) words it."""
    if stop.kind == "UnterminatedComment":
        return DtdError(
            path, "xml", "Unterminated comment", reader.line, reader.line_start, reader.last
        )
    first, last = reader.last - reader.line_start, reader.start - reader.line_start
    where = f"character {first}" if first == last else f"characters {first}-{last}"
    message = f"{_PARSE_MESSAGES[stop.kind]} line {reader.line} {where}"
    return DtdError(path, "parse", message, reader.line, reader.line_start, reader.last)


def check_dtd(
    path: str, items: list[ElementDecl | AttributeDecl], lines: list[str]
) -> Dtd | DtdError:
    """``Dtd.check``: the DTD of ``items``, or the first error it raises, in its order (an
    error about one item at once; an undeclared element at the end, the first by name)."""
    dtd = Dtd(path, lines=lines, items=items)
    todo: dict[str, str | None] = {}
    """The elements named but not yet declared, with the element naming them (None: only an
    ATTLIST)."""
    for item in items:
        if isinstance(item, AttributeDecl):
            tag = item.element
            if tag not in dtd.elements and todo.get(tag) is None:
                todo[tag] = None
            if item.type == "id" and item.default not in ("required", "implied"):
                return DtdError(
                    path,
                    "check",
                    f"Attribute '{item.name}' of type ID of element '{tag}' not defined with "
                    "implicit value #REQUIRED or #IMPLIED",
                    item.line,
                )
            declared = dtd.attributes.setdefault(tag, {})
            if item.name in declared:
                return DtdError(
                    path,
                    "check",
                    f"Attribute '{item.name}' of element '{tag}' defined twice",
                    item.line,
                )
            declared[item.name] = item
            dtd.attlist_lines.setdefault(tag, item.line)
            continue
        if item.name in dtd.elements:
            return DtdError(path, "check", f"Element '{item.name}' defined twice", item.line)
        todo.pop(item.name, None)
        dtd.elements[item.name] = item
        for tag in item.model.tags() if item.model is not None else []:
            if tag not in dtd.elements and todo.get(tag) is None:
                todo[tag] = item.name
    if todo:
        tag = min(todo)  # OCaml's Map iterates in the order of its keys
        referrer = todo[tag]
        line = dtd.elements[referrer].line if referrer is not None else dtd.attlist_lines[tag]
        if referrer is None:
            return DtdError(path, "check", f"Element '{tag}' needed but is not declared", line)
        return DtdError(
            path, "check", f"Element '{tag}' referenced by '{referrer}' is not declared", line
        )
    return dtd


# -- Reading the DTD file, as xml-light opens it, without what it would hang on ---------------

_loaded: dict[tuple[str, int, int, int, int], Dtd | DtdError] = {}
"""DTDs already read in this process, keyed by path and file identity: a tree's airframes
mostly share one DTD, read once."""


def load_dtd(path: str) -> Dtd | DtdError | None:
    """Read the DTD at ``path`` as xml-light does, or say why it cannot be used; None when
    xml-light cannot open it (``File_not_found``: the build stops there).

    xml-light opens any file; airlint opens only a regular file of at most
    :data:`MAX_DTD_BYTES`, without blocking (should a FIFO take its place), and says of a
    directory what xml-light fails with, ``Is a directory``."""
    try:
        status = os.stat(path)  # looked at before anything is opened
        if not stat.S_ISREG(status.st_mode):
            return _unread(path, status)
        descriptor = os.open(path, os.O_RDONLY | os.O_NONBLOCK | getattr(os, "O_CLOEXEC", 0))
    except OSError:
        return None
    try:
        status = os.fstat(descriptor)  # what was opened, should the path have changed
        if not stat.S_ISREG(status.st_mode) or status.st_size > MAX_DTD_BYTES:
            return _unread(path, status)
        key = (path, status.st_dev, status.st_ino, status.st_size, status.st_mtime_ns)
        loaded = _loaded.get(key)
        if loaded is None:
            with os.fdopen(descriptor, "rb", closefd=False) as file:
                data = file.read(MAX_DTD_BYTES + 1)
            if len(data) > MAX_DTD_BYTES:  # it grew since it was looked at
                return _unread(path, status)
            if len(_loaded) >= 64:
                _loaded.clear()
            loaded = _loaded[key] = read_dtd(path, data)
        return loaded
    except OSError as error:
        return DtdError(path, "read", error.strerror or str(error))
    finally:
        os.close(descriptor)


def _unread(path: str, status: os.stat_result) -> DtdError:
    """Why the file at ``path`` is not read: a directory fails in xml-light too (``Sys_error``);
    airlint refuses any other special file (a FIFO, a device: xml-light would wait on it or
    read forever) and a file larger than :data:`MAX_DTD_BYTES`."""
    if stat.S_ISDIR(status.st_mode):
        return DtdError(path, "read", os.strerror(errno.EISDIR))
    if not stat.S_ISREG(status.st_mode):
        return DtdError(path, "refused", "not a regular file: xml-light would wait on it")
    return DtdError(path, "refused", f"larger than {MAX_DTD_BYTES} bytes")
