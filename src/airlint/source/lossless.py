"""The lossless builder: for any input, the tokens, the element tree, and the places where
the input is not what xml-light accepts.

Structural problems that xml-light rejects too (mismatched or unclosed tags, an end tag in
another case, a stray ``<``, an unterminated comment or tag, text outside the root element, a
``>`` or a ``&`` that starts no entity in text, no root element) are reported as
:class:`Problem` data; strict XML well-formedness is judged separately by
:mod:`airlint.source.xmlcheck`.
"""

from __future__ import annotations

from collections import Counter
from dataclasses import dataclass

from airlint.source.attributes import parse_tag_attributes
from airlint.source.elements import ElementTable
from airlint.source.text import BOM
from airlint.source.tokens import (
    BARE_AMPERSAND_RE,
    END_NAME_RE,
    START_NAME_RE,
    Tokens,
    token_pattern,
)

_BLANK_BYTES = b" \t\r\n"
NAMES_LISTED = 5
"""How many of the elements one cause leaves open a message names (a file may nest millions)."""


@dataclass(frozen=True)
class Problem:
    """A place where the input is not what xml-light accepts. ``[start, end)`` are byte offsets."""

    start: int
    end: int
    message: str


class LosslessBuilder:
    """Tokenizes ``data`` into ``tokens`` and builds its element tree into ``table``, recording
    :attr:`problems` and the :attr:`doctype_span` as it goes."""

    def __init__(self, data: bytes, encoding: str, tokens: Tokens, table: ElementTable) -> None:
        self.data = data
        self.encoding = encoding
        self.tokens = tokens
        self.table = table
        self.problems: list[Problem] = []
        self.doctype_span: tuple[int, int] | None = None
        """The DOCTYPE declaration before the first start tag, as xml-light reads it."""
        self.stack: list[int] = []  # the open elements' indices
        self.open_names: Counter[str] = Counter()  # names on the stack: O(1) end-tag matching
        self.broken_tag = False  # the last token was bytes that form no construct
        self.sealed: Counter[str] = Counter()  # names the last mismatched end tag closed

    def run(self, build: bool = True) -> None:
        """Tokenize the data and, with ``build``, build its tree and record its problems."""
        data, tokens, problem = self.data, self.tokens, self.problem
        add = tokens.add
        position, length, token_at = 0, len(data), token_pattern().match
        while position < length:
            match = token_at(data, position)
            assert match is not None  # the alternatives cover every byte
            kind = match.lastgroup or "stray"
            end = match.end()
            if kind == "start":
                if build:
                    name = START_NAME_RE.match(data, position)
                    assert name is not None
                    self.open(position, end, name.span(1), data[end - 2] == 0x2F)
            elif kind == "slowtag":
                name_end = match.end()
                _, closing = parse_tag_attributes(data, name_end, self.encoding)
                if closing is None:
                    kind = "error"
                    end = position + 1
                    if build:
                        problem(position, name_end, "start tag is not terminated properly")
                else:
                    kind = "start"
                    end = closing[0]
                    if build:
                        name = START_NAME_RE.match(data, position)
                        assert name is not None
                        self.open(position, end, name.span(1), closing[1])
            elif kind == "unterminated":
                kind = "error"
                if build:
                    problem(position, min(end, position + 4), "construct is not terminated")
            elif kind == "stray":
                kind = "error"
                if build:
                    problem(position, end, "'<' does not start a tag")
            elif not build:
                pass
            elif kind == "end":
                self.close(position, end)
            elif kind == "text":
                self.text(position, end)
            elif kind == "doctype" and not self.table.roots and self.doctype_span is None:
                self.doctype_span = (position, end)
            elif kind == "cdata" and not self.stack and not self.broken_tag:
                problem(position, position + 1, "text outside the root element (a CDATA section)")
            add(kind, end)
            self.broken_tag = kind == "error"
            position = end
        if not build:
            return
        table = self.table
        if self.stack:  # one cause: the end of the file leaves them all open
            for index in self.stack:
                table.seal(index)
            innermost = self.stack[-1]
            problem(
                table.starts[innermost],
                table.ends[innermost],
                f"element <{self.name(innermost)}> is never closed"
                + self.around(self.stack[:-1], "nor is", "nor are"),
            )
        if not table.roots:
            if not self.problems:  # else a consequence of the problems already found
                problem(0, min(length, 1), "no root element")
        else:
            for extra in table.roots[1:]:
                problem(table.starts[extra], table.ends[extra], "more than one root element")

    def problem(self, start: int, end: int, message: str) -> None:
        self.problems.append(Problem(start, end, message))

    def text(self, start: int, end: int) -> None:
        """Character data: xml-light rejects any outside the root element, a ``>`` and a ``&``
        that starts no entity."""
        data = self.data
        if self.broken_tag:  # the rest of a tag already reported: one cause, one problem
            return
        if start == 0 and data.startswith(BOM):
            start = len(BOM)
        if not self.stack:
            if data[start:end].strip(_BLANK_BYTES):
                offset = start + len(data[start:end]) - len(data[start:end].lstrip(_BLANK_BYTES))
                self.problem(offset, offset + 1, "text outside the root element")
            return
        greater = data.find(b">", start, end)
        if greater >= 0:
            stray = "a stray '/>' after an element" if data[greater - 1] == 0x2F else "a stray '>'"
            self.problem(greater, greater + 1, f"'>' outside a tag ({stray})")
        ampersand = BARE_AMPERSAND_RE.search(data, start, end)
        if ampersand is not None:
            at = ampersand.start()
            self.problem(at, at + 1, "'&' in text starts no entity (write &amp;)")

    def name(self, index: int) -> str:
        return self.table.names[self.table.name_ids[index]]

    def open(self, start: int, end: int, name_span: tuple[int, int], self_closing: bool) -> None:
        """Open the element whose start tag spans ``[start, end)``, its name ``name_span``."""
        name = self.data[name_span[0] : name_span[1]].decode("ascii")
        parent = self.stack[-1] if self.stack else -1
        index = self.table.open(name, start, end, parent, self_closing)
        if not self_closing:
            self.stack.append(index)
            self.open_names[name] += 1

    def close(self, start: int, end: int) -> None:
        head = END_NAME_RE.match(self.data, start)
        assert head is not None
        name = head.group(1).decode("ascii")
        table, stack = self.table, self.stack
        if not self.open_names[name]:
            if self.sealed[name]:  # the end tag of an element an earlier one sealed: one cause
                self.sealed[name] -= 1
                return
            if stack and self.name(stack[-1]).lower() == name.lower():
                index = stack.pop()  # read as meant, so that one cause is one problem
                self.open_names[self.name(index)] -= 1
                table.close(index, start, end)
                self.problem(
                    start, end, f"end tag </{name}> closes <{self.name(index)}> in another case"
                )
                return
            self.problem(start, end, f"end tag </{name}> matches no open element")
            return
        sealed = []
        while stack:
            index = stack.pop()
            self.open_names[self.name(index)] -= 1
            if self.name(index) == name:
                table.close(index, start, end)
                break
            table.seal(index)
            sealed.append(index)
        if sealed:  # one cause, one problem: at the innermost element the end tag closes
            self.sealed = Counter(self.name(index) for index in sealed)
            self.problem(
                table.starts[sealed[0]],
                table.ends[sealed[0]],
                f"element <{self.name(sealed[0])}> is closed by </{name}>"
                + self.around(sealed[:0:-1], "as is", "as are"),
            )

    def around(self, outer: list[int], one: str, many: str) -> str:
        """``, as is the <a> around it``: the other elements (outermost first) that the same
        cause leaves open, the first :data:`NAMES_LISTED` of them by name, or nothing."""
        if not outer:
            return ""
        names = ", ".join(f"<{self.name(index)}>" for index in outer[:NAMES_LISTED])
        if len(outer) > NAMES_LISTED:
            names += f" and {len(outer) - NAMES_LISTED} more"
        return f", {one if len(outer) == 1 else many} the {names} around it"
