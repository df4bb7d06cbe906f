"""xml-light 2.4's lexer and parser, for their first error: message and position, as the build.

Paparazzi reads an airframe with OCaml's xml-light 2.4, which stops at the first error and
reports it as ``Xml.error`` does: ``"<message> line <n> characters <a>-<b>"``. This module
follows xml-light's lexer (``xml_lexer.mll``) and parser (``xmlParser.ml``) rule by rule, with
the same four positions the lexer keeps (line, line start, ``last_pos`` and the start of the
last lexeme), so the message, the line and the character range are xml-light's own, odd ones
included (see ``docs/design/xml-light.md``). It builds no tree: :mod:`airlint.source.scanner`
does that. The DTD is not loaded (as with ``XmlParser.prove p false``), but an internal subset
is lexed, as xml-light lexes it even then.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from airlint.source.lexbuf import Lexbuf
from airlint.source.tokens import NAME_RE

MESSAGES = {
    "UnterminatedComment": "Unterminated comment",
    "UnterminatedString": "Unterminated string",
    "UnterminatedEntity": "Unterminated entity",
    "IdentExpected": "Ident expected",
    "CloseExpected": "Element close expected",
    "NodeExpected": "Xml node expected",
    "AttributeNameExpected": "Attribute name expected",
    "AttributeValueExpected": "Attribute value expected",
    "EOFExpected": "End of file expected",
}
"""``Xml.error_msg`` of each error but ``EndOfTagExpected``, which quotes the open tag."""

DTD_MESSAGES = {
    "InvalidDTDDecl": "Invalid DOCTYPE declaration",
    "InvalidDTDTag": "Invalid DTD tag",
    "DTDItemExpected": "DTD item expected",
    "InvalidDTDElement": "Invalid DTD element declaration",
    "InvalidDTDAttribute": "Invalid DTD attribute declaration",
}
"""``Dtd.parse_error_msg`` texts: an internal subset xml-light's lexer cannot read."""


@dataclass(frozen=True)
class XmlLightError:
    """xml-light's first error. ``message`` is ``Xml.error_msg`` (or ``Dtd.parse_error_msg``
    when ``dtd``); ``line`` is ``Xml.line``; ``first``/``last`` are ``Xml.abs_range`` (byte
    offsets) and ``line_start`` the offset ``Xml.range`` counts from; ``subset``: the error is
    inside the DOCTYPE's internal subset; ``after_root``: it comes after the root element was
    read, when xml-light has already proved the root against the DTD."""

    message: str
    line: int
    line_start: int
    first: int
    last: int
    dtd: bool = False
    subset: bool = False
    after_root: bool = False

    @property
    def range(self) -> tuple[int, int]:
        """``Xml.range``: the characters (bytes) counted from the line's start; may be
        negative when xml-light's line moved on after ``first``."""
        return self.first - self.line_start, self.last - self.line_start

    def where(self) -> str:
        """The position as ``Xml.error`` words it: ``line 3 character 4`` or ``characters 4-6``."""
        first, last = self.range
        if first == last:
            return f"line {self.line} character {first}"
        return f"line {self.line} characters {first}-{last}"

    def text(self) -> str:
        """``Xml.error`` (or ``Dtd.parse_error``): the message and the position."""
        return f"{self.message} {self.where()}"


class _Raised(Exception):
    def __init__(self, kind: str, dtd: bool = False) -> None:
        self.kind = kind
        self.dtd = dtd


_BLANKS = re.compile(rb"[ \t\r]+")
_TEXT = re.compile(rb"[^\r\n<>&]+")  # space* pcchar+: pcchar holds the blanks
_ENTITY = re.compile(rb"[A-Za-z0-9]+;|#[0-9]+;")
_CDATA = re.compile(rb"<!\[[cC][dD][aA][tT][aA]\[")
_END_TAG = re.compile(rb"<[ \t]*/[ \t]*")
_START_TAG = re.compile(rb"<[ \t]*")
_EQUALS = re.compile(rb"[ \t]*=[ \t]*([\"'])")
_DTD_TOKEN = re.compile(rb"[()|,*+?>]|#PCDATA|[A-Za-z_0-9:-]+")
_DTD_PUNCTUATION = frozenset((b"(", b")", b"|", b",", b"*", b"+", b"?", b">"))


class _Lexer(Lexbuf):
    """xml_lexer.mll's rules, each method the rule of the same name."""

    def __init__(self, data: bytes) -> None:
        super().__init__(data)
        self.subset = False  # the lexer is inside the DOCTYPE's internal subset

    def error(self, kind: str, dtd: bool = False) -> _Raised:
        """``error lexbuf e``: ``last_pos`` moves to the failing lexeme."""
        self.last = self.start
        return _Raised(kind, dtd)

    def fail(self) -> _Raised:
        """A rule's ``_ | eof`` case: one byte (or none at the end) is the lexeme."""
        self.match(self.at, min(self.at + 1, len(self.data)))
        return _Raised("")

    # -- rule token ------------------------------------------------------------------------

    def token(self) -> tuple[str, str]:
        """The next token: ``("tag", name)``, ``("stag", name)`` (self-closing),
        ``("end", name)``, ``("text", "")``, ``("doctype", "")`` or ``("eof", "")``."""
        data = self.data
        while True:
            at = self.at
            if at >= len(data):
                self.match(at, at)
                return "eof", ""
            byte = data[at]
            if byte == 0x0A:
                self.match(at, at + 1)
                self.newline()
                continue
            if byte in b" \t\r":
                blanks = _BLANKS.match(data, at)
                text = _TEXT.match(data, at)
                assert blanks is not None
                if text is None or blanks.end() >= text.end():
                    self.match(at, blanks.end())
                    self.last = self.at
                    continue
            if byte == 0x3C:  # '<'
                return self.markup(at)
            if byte == 0x26:  # '&'
                self.match(at, at + 1)
                self.last = at
                self.entity()
                self.pcdata()
                return "text", ""
            text = _TEXT.match(data, at)
            if text is not None:
                self.match(at, text.end())
                self.last = at
                self.pcdata()
                return "text", ""
            self.match(at, at + 1)  # '>'
            raise self.error("NodeExpected")

    def markup(self, at: int) -> tuple[str, str]:
        data = self.data
        if data.startswith(b"<!DOCTYPE", at):
            self.match(at, at + 9)
            self.last = at
            self.ignore_spaces()
            self.ident_name()
            self.ignore_spaces()
            self.dtd_data()
            return "doctype", ""
        cdata = _CDATA.match(data, at)
        if cdata is not None:
            self.match(at, cdata.end())
            self.last = at
            self.cdata()
            return "text", ""
        if data.startswith(b"<!--", at):
            self.match(at, at + 4)
            self.last = at
            self.comment()
            return self.token()
        if data.startswith(b"<?", at):
            self.match(at, at + 2)
            self.last = at
            self.header()
            return self.token()
        end = _END_TAG.match(data, at)
        if end is not None:
            self.match(at, end.end())
            self.last = at
            name = self.ident_name()
            self.ignore_spaces()
            if data[self.at : self.at + 1] != b">":
                raise self.fail_with("CloseExpected")
            self.match(self.at, self.at + 1)
            return "end", name
        start = _START_TAG.match(data, at)
        assert start is not None
        self.match(at, start.end())
        self.last = at
        name = self.ident_name()
        self.ignore_spaces()
        return ("stag" if self.attributes() else "tag"), name

    def fail_with(self, kind: str) -> _Raised:
        self.fail()
        return self.error(kind)

    # -- the sub-rules ---------------------------------------------------------------------

    def skip_or_raise(self, terminator: bytes, kind: str, *, error: bool) -> None:
        """comment, header: :meth:`skip_to` ``terminator``; at the end of the file, ``kind``
        is raised with (``error``) or without ``last_pos`` moving."""
        if not self.skip_to(terminator):
            raise self.error(kind) if error else _Raised(kind)

    def comment(self) -> None:
        self.skip_or_raise(b"-->", "UnterminatedComment", error=False)

    def header(self) -> None:
        self.skip_or_raise(b"?>", "CloseExpected", error=True)

    def cdata(self) -> None:
        data = self.data
        while True:
            found = data.find(b"]]>", self.at)
            newline = data.find(b"\n", self.at, len(data) if found < 0 else found)
            if newline >= 0:
                self.match(newline, newline + 1)
                self.newline()
                continue
            if found < 0:
                self.match(len(data), len(data))
                raise self.error("CloseExpected")
            self.match(found, found + 3)
            return

    def pcdata(self) -> None:
        data = self.data
        while True:
            text = _TEXT.match(data, self.at)
            if text is not None:
                self.match(self.at, text.end())
            elif data[self.at : self.at + 1] == b"&":
                self.match(self.at, self.at + 1)
                self.entity()
            else:
                self.match(self.at, self.at)
                return

    def entity(self) -> None:
        entity = _ENTITY.match(self.data, self.at)
        if entity is None:
            self.fail()
            raise _Raised("UnterminatedEntity")
        self.match(self.at, entity.end())

    def ident_name(self, kind: str = "IdentExpected", dtd: bool = False) -> str:
        ident = NAME_RE.match(self.data, self.at)
        if ident is None:
            self.fail()
            raise self.error(kind, dtd)
        self.match(self.at, ident.end())
        return ident.group().decode("ascii")

    def attributes(self) -> bool:
        """Whether the tag closes itself."""
        data = self.data
        while True:
            if data.startswith(b"/>", self.at):
                self.match(self.at, self.at + 2)
                return True
            if data.startswith(b">", self.at):
                self.match(self.at, self.at + 1)
                return False
            self.match(self.at, self.at)
            self.ident_name("AttributeNameExpected")
            quote = self.attribute_data()
            self.string(quote, "UnterminatedString")
            self.ignore_spaces()

    def attribute_data(self) -> bytes:
        equals = _EQUALS.match(self.data, self.at)
        if equals is None:
            self.fail()
            raise self.error("AttributeValueExpected")
        self.match(self.at, equals.end())
        self.last = self.at
        return equals.group(1)

    def string(self, quote: bytes, kind: str, dtd: bool = False) -> None:
        """dq_string, q_string: to the closing quote; ``\\`` escapes the quote and itself."""
        data, begin = self.data, self.at
        at = begin
        while True:
            close = data.find(quote, at)
            if close < 0:
                self.match(len(data), len(data))
                raise _Raised(kind, dtd)
            run = close
            while run > begin and data[run - 1] == 0x5C:
                run -= 1
            if (close - run) % 2 == 0:  # not escaped: the closing quote is a lexeme
                self.match(close, close + 1)
                return
            at = close + 1

    # -- the DOCTYPE (rule dtd_data and the internal subset's rules) ------------------------

    def dtd_error(self, kind: str) -> _Raised:
        return self.error(kind, dtd=True)

    def dtd_fail(self, kind: str = "InvalidDTDDecl") -> _Raised:
        self.fail()
        return self.dtd_error(kind)

    def dtd_data(self) -> None:
        data = self.data
        if data.startswith(b"PUBLIC", self.at) or data.startswith(b"SYSTEM", self.at):
            files = 2 if data.startswith(b"PUBLIC", self.at) else 1
            self.match(self.at, self.at + 6)
            self.ignore_spaces()
            for _ in range(files):
                quote = data[self.at : self.at + 1]
                if quote not in (b'"', b"'"):
                    raise self.dtd_fail()
                self.match(self.at, self.at + 1)
                self.string(quote, "UnterminatedString")
                self.ignore_spaces()
        elif data.startswith(b"[", self.at):
            self.match(self.at, self.at + 1)
            self.subset = True
            self.ignore_spaces()
            self.dtd_intern()
            self.subset = False
        else:
            raise self.dtd_fail()
        self.dtd_end(">", "InvalidDTDDecl")

    def dtd_end(self, text: str, kind: str) -> None:
        if not self.data.startswith(text.encode(), self.at):
            raise self.dtd_fail(kind)
        self.match(self.at, self.at + len(text))
        self.ignore_spaces()

    def dtd_intern(self) -> None:
        data = self.data
        while not data.startswith(b"]", self.at):
            self.match(self.at, self.at)
            if data.startswith(b"<!--", self.at):  # no blank is skipped after a comment
                self.match(self.at, self.at + 4)
                self.comment()
            elif data.startswith(b"<!", self.at):
                self.match(self.at, self.at + 2)
                self.ignore_spaces()
                self.dtd_declaration()
            else:
                raise self.dtd_fail("DTDItemExpected")
        self.match(self.at, self.at + 1)
        self.ignore_spaces()

    def dtd_declaration(self) -> None:
        data = self.data
        for keyword in (b"ELEMENT", b"ATTLIST"):
            if data.startswith(keyword, self.at):
                break
        else:
            raise self.dtd_fail("InvalidDTDTag")
        self.match(self.at, self.at + 7)
        self.ignore_spaces()
        self.ident_name("InvalidDTDDecl", dtd=True)
        self.ignore_spaces()
        if keyword == b"ELEMENT":
            self.dtd_element()
        else:
            self.dtd_attributes()

    def dtd_element(self) -> None:
        data = self.data
        for kind in (b"ANY", b"EMPTY"):
            if data.startswith(kind, self.at):
                self.match(self.at, self.at + len(kind))
                self.ignore_spaces()
                self.dtd_end(">", "InvalidDTDElement")
                return
        if not data.startswith(b"(", self.at):
            raise self.dtd_fail("InvalidDTDElement")
        self.match(self.at, self.at + 1)
        if self.content_sequence(self.content_token()) != b">":
            raise self.dtd_error("InvalidDTDElement")
        self.ignore_spaces()

    # The content model's grammar (xml_parser.mly), by recursive descent on one token of
    # lookahead; an error is raised at the token that cannot follow, as the LALR parser does.

    def content_token(self) -> bytes:
        self.ignore_spaces()
        token = _DTD_TOKEN.match(self.data, self.at)
        if token is None:
            raise self.dtd_fail("InvalidDTDElement")
        self.match(self.at, token.end())
        return token.group()

    def content_sequence(self, token: bytes) -> bytes:
        """``dtd_seq CLOSE dtd_op?``: the lookahead after it."""
        token = self.content_item(token)
        separator = token
        while token in (b",", b"|") and token == separator:
            token = self.content_item(self.content_token())
        if token != b")":
            raise self.dtd_error("InvalidDTDElement")
        return self.content_operators(self.content_token())

    def content_item(self, token: bytes) -> bytes:
        if token == b"(":
            return self.content_sequence(self.content_token())
        if token not in _DTD_PUNCTUATION:
            return self.content_operators(self.content_token())
        raise self.dtd_error("InvalidDTDElement")

    def content_operators(self, token: bytes) -> bytes:
        while token in (b"*", b"+", b"?"):
            token = self.content_token()
        return token

    def dtd_attributes(self) -> None:
        data = self.data
        while not data.startswith(b">", self.at):
            self.match(self.at, self.at)
            self.ident_name("InvalidDTDAttribute", dtd=True)
            self.ignore_spaces()
            self.dtd_attribute_type()
            self.dtd_attribute_default()
        self.match(self.at, self.at + 1)
        self.ignore_spaces()

    def dtd_attribute_type(self) -> None:
        data = self.data
        for kind in (b"CDATA", b"NMTOKEN", b"IDREF", b"ID"):
            if data.startswith(kind, self.at):
                self.match(self.at, self.at + len(kind))
                self.ignore_spaces()
                return
        if not data.startswith(b"(", self.at):
            raise self.dtd_fail("InvalidDTDAttribute")
        self.match(self.at, self.at + 1)
        self.ignore_spaces()
        while True:
            self.ident_name("InvalidDTDAttribute", dtd=True)
            self.ignore_spaces()
            if data[self.at : self.at + 1] not in (b")", b"|"):
                raise self.dtd_fail("InvalidDTDAttribute")
            closing = data[self.at] == 0x29
            self.match(self.at, self.at + 1)
            self.ignore_spaces()
            if closing:
                return

    def dtd_attribute_default(self) -> None:
        data = self.data
        for keyword in (b"#REQUIRED", b"#IMPLIED", b"#FIXED", b"#DEFAULT"):
            if data.startswith(keyword, self.at):
                self.match(self.at, self.at + len(keyword))
                self.ignore_spaces()
                if keyword in (b"#REQUIRED", b"#IMPLIED"):
                    return
                break
        quote = data[self.at : self.at + 1]
        if quote not in (b'"', b"'"):
            raise self.dtd_fail("InvalidDTDAttribute")
        self.match(self.at, self.at + 1)
        self.string(quote, "InvalidDTDAttribute", dtd=True)
        self.ignore_spaces()


class _Parser:
    """xmlParser.ml: a one-token pushback over the lexer, and the nesting of elements."""

    def __init__(self, lexer: _Lexer) -> None:
        self.lexer = lexer
        self.pushed: tuple[str, str] | None = None
        self.root_read = False

    def pop(self) -> tuple[str, str]:
        if self.pushed is not None:
            token, self.pushed = self.pushed, None
            return token
        return self.lexer.token()

    def read_node(self) -> None:
        """xmlParser.ml's ``read_node`` and ``read_elems``, with the open elements on a stack
        of ours rather than Python's (a file may nest a hundred thousand deep)."""
        open_tags: list[str] = []
        while True:
            kind, name = self.pop()
            if kind == "tag":
                open_tags.append(name)  # read_elems: read nodes until one is not a node
                continue
            if kind not in ("stag", "text"):
                self.pushed = (kind, name)
                if not open_tags:
                    raise _Raised("NodeExpected")
                tag = open_tags.pop()  # read_elems stops at a non-node: its end tag is due
                kind, name = self.pop()
                if kind != "end" or name != tag:
                    raise _Raised(f"EndOfTagExpected:{tag}")
            if not open_tags:
                return

    def document(self) -> None:
        kind, name = self.pop()
        bom = kind == "text" and self.lexer.data[self.lexer.last : self.lexer.at] == _BOM
        if not bom:
            self.pushed = (kind, name)
        kind, name = self.pop()
        if kind != "doctype":
            self.pushed = (kind, name)
        self.read_node()
        self.root_read = True
        if self.pop()[0] != "eof":
            raise _Raised("EOFExpected")


_BOM = b"\xef\xbb\xbf"


def first_error(data: bytes) -> XmlLightError | None:
    """xml-light 2.4's first error on ``data`` (DTD not loaded), or None when it reads it."""
    lexer = _Lexer(data)
    parser = _Parser(lexer)
    try:
        parser.document()
    except _Raised as raised:
        kind = raised.kind
        if kind.startswith("EndOfTagExpected:"):
            message = f"End of tag expected : '{kind.split(':', 1)[1]}'"
        else:
            message = (DTD_MESSAGES if raised.dtd else MESSAGES)[kind]
        return XmlLightError(
            message,
            lexer.line,
            lexer.line_start,
            lexer.last,
            lexer.start,
            raised.dtd,
            raised.dtd and lexer.subset,
            parser.root_read,
        )
    return None
