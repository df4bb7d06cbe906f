"""xml-light 2.4's DTD prover (``Dtd.prove``), over a scanned document.

The prover is what Paparazzi's build runs, so its verdict is the one that counts, and it is not
libxml2's: it matches a content model greedily and never backtracks (``(x?, x)`` rejects a
single ``<x/>``, which libxml2 accepts), compares element and attribute names without regard to
case, ignores text made of blanks only, and reads adjacent text, CDATA and the text around a
comment as one ``#PCDATA`` node. ``docs/design/xml-light.md`` lists the differences.

xml-light stops at the first rejection. This prover reports each one and goes on: a child that
does not fit is skipped (the content model stays where it was), so that each cause gives one
:class:`Rejection`, and the first one is what the build prints.
"""

from __future__ import annotations

import re
from dataclasses import dataclass

from airlint.source.dtd import AttributeDecl, Doctype, Dtd, ElementDecl, Particle
from airlint.source.scanner import Document, Element
from airlint.source.tokens import tokens_between

_BLANK = b" \t\r\n"


@dataclass(frozen=True)
class Rejection:
    """One thing the prover rejects, at ``[start, end)`` of the airframe. ``message`` says it in
    words, ``xml_light`` is xml-light's own message, ``line`` the DTD line that rules it out (0
    when it is the DOCTYPE itself) and ``declaration`` what that line declares."""

    start: int
    end: int
    message: str
    xml_light: str
    line: int
    declaration: str


@dataclass(frozen=True)
class _Text:
    """A text node: the non-blank character data between two tags, by byte span."""

    start: int
    end: int


def prove(document: Document, dtd: Dtd, declared: Doctype) -> list[Rejection]:
    """Everything xml-light's prover rejects in ``document`` against ``dtd``."""
    prover = _Prover(document, dtd)
    root = document.root
    name = declared.root.upper()
    if name not in dtd.elements:
        return [
            Rejection(
                declared.start,
                declared.end,
                f"the DOCTYPE names the root <{declared.root}>, which the DTD does not declare",
                f"Element '{declared.root}' needed but is not declared",
                0,
                "",
            )
        ]
    text = _text_first(document.data, declared.end)
    if text is not None:  # xml-light proves its first node: a text, which the root cannot be
        return [
            Rejection(
                text,
                text + 1,
                f"text comes before the root element <{declared.root}>",
                "Unexpected PCData",
                0,
                "",
            )
        ]
    if root is None:
        return []
    state = _State(Particle("tag", name), "DOCTYPE", None)
    prover.child(state, root)
    prover.check_ids()
    return prover.found


_SKIPPED = re.compile(rb"(?:[ \t\r\n]+|<!--.*?-->|<\?.*?\?>)*", re.DOTALL)


def _text_first(data: bytes, at: int) -> int | None:
    """Where the document's first node starts when it is text (or CDATA), not an element:
    xml-light's lexer skips blanks, comments and processing instructions after the DOCTYPE."""
    skipped = _SKIPPED.match(data, at)
    begin = skipped.end() if skipped is not None else at
    if begin >= len(data):
        return None
    if data[begin] != 0x3C or re.match(rb"<!\[[cC][dD][aA][tT][aA]\[", data[begin : begin + 9]):
        return begin
    return None


class _State:
    """Where the prover is in one element's content model (xml-light's ``dtd.current``):
    ``current`` is a particle, ``"empty"`` (nothing more may come) or ``"any"``."""

    def __init__(self, current: Particle | str, owner: str, decl: ElementDecl | None) -> None:
        self.current = current
        self.owner = owner
        self.decl = decl


class _Prover:
    def __init__(self, document: Document, dtd: Dtd) -> None:
        self.document = document
        self.dtd = dtd
        self.found: list[Rejection] = []
        self.ids: set[str] = set()
        self.idrefs: list[tuple[str, int, int, AttributeDecl]] = []
        self.contents = _contents(document)

    def reject(
        self,
        start: int,
        end: int,
        message: str,
        xml_light: str,
        decl: ElementDecl | AttributeDecl | None,
    ) -> None:
        if isinstance(decl, AttributeDecl):
            line, text = decl.line, self.dtd.line_text(decl.line)
        else:
            line, text = (decl.line, decl.text) if decl is not None else (0, "")
        self.found.append(Rejection(start, end, message, xml_light, line, text))

    def place(self, state: _State, tag: str | None) -> bool:
        """xml-light's ``prove_child``: can a child ``tag`` (None: text) come next?"""
        current = state.current
        if current == "empty":
            return False
        if current == "any":
            return True
        assert isinstance(current, Particle)
        result = _update(current, tag)
        if isinstance(result, Particle):
            state.current = result
            return True
        if result is _MATCHED:
            state.current = "empty"
            return True
        return False

    def child(self, state: _State, element: Element) -> None:
        tag = element.name.upper()
        name_end = element.start + 1 + len(element.name)
        decl = self.dtd.elements.get(tag)
        if not self.place(state, tag):
            where = "at the root" if state.owner == "DOCTYPE" else f"in <{state.owner}>"
            if state.current == "empty" and state.decl is not None:
                message = f"<{element.name}> is not allowed {where}: nothing more may come there"
                xml_light = "No more children expected"
            else:
                message = f"<{element.name}> is not allowed {where}"
                xml_light = f"Unexpected tag : '{tag}'"
            if decl is None:
                message += "; the DTD does not declare it"
            self.reject(element.start, name_end, message, xml_light, state.decl)
            if decl is None:
                return
        elif decl is None:  # under an ANY element
            self.reject(
                element.start,
                name_end,
                f"<{element.name}> is not declared by the DTD",
                f"Unexpected tag : '{element.name}'",
                state.decl,
            )
            return
        self.attributes(element, decl)
        inner = _State(
            decl.model if decl.kind == "children" and decl.model is not None else decl.kind,
            element.name,
            decl,
        )
        children = self.contents.get(element.start, [])
        for node in children:
            if isinstance(node, Element):
                self.child(inner, node)
            elif not self.place(inner, None):
                xml_light = (
                    "No more children expected" if inner.current == "empty" else "Unexpected PCData"
                )
                self.reject(
                    node.start,
                    min(node.end, node.start + 1),
                    f"text is not allowed in <{element.name}>",
                    xml_light,
                    decl,
                )
        if isinstance(inner.current, Particle):
            missing = _missing(inner.current, has_children=bool(children))
            if missing is not None:
                what = "text" if missing == "#PCDATA" else f"a <{missing}>"
                self.reject(
                    element.start,
                    name_end,
                    f"<{element.name}> lacks {what} that the DTD requires",
                    f"Child expected : '{missing}'",
                    decl,
                )

    def attributes(self, element: Element, decl: ElementDecl) -> None:
        declared = self.dtd.attributes.get(decl.name, {})
        given: dict[str, str] = {}
        attlist = self.dtd.attlist_lines.get(decl.name)
        cited = (
            decl
            if attlist is None
            else ElementDecl(decl.name, decl.kind, None, self.dtd.line_text(attlist), attlist)
        )
        for attribute in element.attributes:
            key = attribute.name.upper()
            given.setdefault(key, attribute.value)
            if key not in declared:
                self.reject(
                    attribute.start,
                    attribute.start + len(attribute.name),
                    f"<{element.name}> has no attribute {attribute.name!r} in the DTD",
                    f"Unexpected attribute : '{key}'",
                    cited,
                )
        name_end = element.start + 1 + len(element.name)
        for key in sorted(declared):
            attribute_decl = declared[key]
            value = given.get(key)
            shown = attribute_decl
            where = self._attribute_span(element, key) or (element.start, name_end)
            if value is not None and not _value_allowed(attribute_decl, value):
                self.reject(
                    *where,
                    f"{key.lower()}={value!r} is not a value the DTD allows for <{element.name}>",
                    f"Invalid attribute value for '{key}'",
                    shown,
                )
            if attribute_decl.default == "required" and value is None:
                self.reject(
                    *where,
                    f"<{element.name}> lacks the attribute {key.lower()!r}, which the DTD requires",
                    f"Required attribute not found : '{key}'",
                    shown,
                )
            if value is not None and attribute_decl.type == "id":
                if value in self.ids:
                    self.reject(
                        *where,
                        f"the ID {value!r} is used twice",
                        f"ID '{value}' used several times",
                        shown,
                    )
                self.ids.add(value)
            if value is not None and attribute_decl.type == "idref":
                self.idrefs.append((value, where[0], where[1], attribute_decl))

    def _attribute_span(self, element: Element, key: str) -> tuple[int, int] | None:
        for attribute in element.attributes:
            if attribute.name.upper() == key:
                return attribute.start, attribute.start + len(attribute.name)
        return None

    def check_ids(self) -> None:
        """The IDREFs that match no ID, in the order of their values (xml-light walks a map)."""
        first: dict[str, tuple[str, int, int, AttributeDecl]] = {}
        for idref in self.idrefs:
            first.setdefault(idref[0], idref)
        for value, start, end, decl in (first[value] for value in sorted(first)):
            if value not in self.ids:
                self.reject(
                    start,
                    end,
                    f"no ID {value!r} exists for this IDREF",
                    f"missing ID value for IDREF '{value}'",
                    decl,
                )


_NMTOKEN = frozenset(b"ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789.-_:")


def _value_allowed(decl: AttributeDecl, value: str) -> bool:
    if decl.type == "nmtoken" and not all(ord(c) in _NMTOKEN for c in value):
        return False
    if decl.type == "enumeration" and value not in decl.values:
        return False
    return not (decl.default == "fixed" and value != decl.value)


class _Result:
    def __init__(self, name: str) -> None:
        self.name = name


_NEXT = _Result("next")
_NOT_MATCHED = _Result("not matched")
_MATCHED = _Result("matched")


def _update(particle: Particle, tag: str | None) -> _Result | Particle:
    """One step of xml-light's greedy matcher: the particle left once ``tag`` (None: text) is
    consumed (a :class:`Particle`), or ``_MATCHED`` (consumed, nothing left), ``_NEXT``
    (skippable, not consumed) or ``_NOT_MATCHED``."""
    kind = particle.kind
    if kind == "tag":
        return _MATCHED if tag is not None and tag == particle.name else _NOT_MATCHED
    if kind == "pcdata":
        return _MATCHED if tag is None else _NOT_MATCHED
    if kind in ("opt", "star", "plus"):
        result = _update(particle.items[0], tag)
        if result is _NOT_MATCHED or result is _NEXT:
            return _NOT_MATCHED if kind == "plus" else _NEXT
        if kind == "opt":
            return _MATCHED
        return Particle("star", items=particle.items)
    if kind == "choice":
        for item in particle.items:
            result = _update(item, tag)
            if isinstance(result, Particle):
                return result
            if result is _MATCHED:
                return _MATCHED
        return _NOT_MATCHED
    # a sequence
    items = particle.items
    while items:
        head, rest = items[0], items[1:]
        result = _update(head, tag)
        if result is _NEXT:
            if not rest:
                return _NOT_MATCHED
            items = rest
            continue
        if result is _NOT_MATCHED:
            return _NOT_MATCHED
        if isinstance(result, Particle):
            return Particle("seq", items=(result, *rest))
        return Particle("seq", items=rest) if rest else _MATCHED
    raise AssertionError("an empty sequence")  # the DTD reader never makes one


def _missing(particle: Particle, has_children: bool) -> str | None:
    """xml-light's end-of-element check: None when what is left may be empty, else the name of
    the child it expects (``#PCDATA`` for text)."""
    name = [""]
    filled = [has_children]  # xml-light gives a childless element an empty text, once

    def check(node: Particle) -> bool:
        kind = node.kind
        if kind == "tag":
            name[0] = node.label or node.name
            return False
        if kind == "pcdata":
            if not filled[0]:
                filled[0] = True
                return True
            name[0] = "#PCDATA"
            return False
        if kind in ("opt", "star"):
            return True
        if kind == "plus":
            check(node.items[0])
            return False
        if kind == "choice":
            return any(check(item) for item in node.items)
        return all(check(item) for item in node.items)

    return None if check(particle) else name[0]


def _contents(document: Document) -> dict[int, list[Element | _Text]]:
    """Each element's content as xml-light reads it, keyed by the element's start: its child
    elements, and its non-blank runs of text and CDATA (comments and PIs vanish, and the text
    on both sides of one is a single node)."""
    if document.problems:
        return _contents_from_tokens(document)
    data = document.data
    contents: dict[int, list[Element | _Text]] = {}
    for root in document.roots:
        for element in root.iter():
            if element.close is None:
                continue
            nodes: list[Element | _Text] = []
            begin = element.end
            for child in element.children:
                _gap_text(data, begin, child.start, nodes)
                nodes.append(child)
                begin = child.outer_end
            _gap_text(data, begin, element.close[0], nodes)
            if nodes:
                contents[element.start] = nodes
    return contents


def _gap_text(data: bytes, start: int, end: int, nodes: list[Element | _Text]) -> None:
    """Append the one text node that the content between two tags makes, if it is not blank:
    from the first non-blank text or CDATA to the end of the last one."""
    if not data[start:end].strip(_BLANK):
        return
    if data.find(b"<", start, end) < 0:
        text = data[start:end]
        nodes.append(_Text(start + len(text) - len(text.lstrip(_BLANK)), end))
        return
    first = last = -1
    for token in tokens_between(data, start, end):
        if token.kind not in ("text", "cdata"):
            continue
        if token.kind == "text":
            text = data[token.start : token.end]
            if not text.strip(_BLANK):
                continue
            if first < 0:
                first = token.start + len(text) - len(text.lstrip(_BLANK))
        elif first < 0:
            first = token.start
        last = token.end
    if first >= 0:
        nodes.append(_Text(first, last))


def _contents_from_tokens(document: Document) -> dict[int, list[Element | _Text]]:
    """:func:`_contents` for a file with structural problems, read from its token list."""
    by_start = {element.start: element for root in document.roots for element in root.iter()}
    data = document.data
    contents: dict[int, list[Element | _Text]] = {}
    stack: list[Element] = []
    for token in document.tokens:
        kind = token.kind
        if kind == "start":
            element = by_start.get(token.start)
            if element is None:
                continue
            if stack:
                contents.setdefault(stack[-1].start, []).append(element)
            if not element.self_closing:
                stack.append(element)
        elif kind == "end":
            if stack:
                stack.pop()
        elif kind in ("text", "cdata") and stack:
            if kind == "text" and not data[token.start : token.end].strip(_BLANK):
                continue
            nodes = contents.setdefault(stack[-1].start, [])
            if nodes and isinstance(nodes[-1], _Text):
                nodes[-1] = _Text(nodes[-1].start, token.end)
                continue
            start = token.start
            if kind == "text":
                start += len(data[token.start : token.end]) - len(
                    data[token.start : token.end].lstrip(_BLANK)
                )
            nodes.append(_Text(start, token.end))
    return contents
