"""The position that xml-light's lexer (``xml_lexer.mll``) keeps while it reads, shared by the
two readers that follow its rules: the document's (:mod:`airlint.source.xmllight`) and the
DTD's (:mod:`airlint.source.dtd`)."""

from __future__ import annotations

import re

from airlint.source.tokens import BLANKS

_SPACES_RE = re.compile(BLANKS + rb"+")


class Lexbuf:
    """``at`` is the lexbuf position, ``start`` the start of the last lexeme
    (``lexeme_start``), ``last`` xml-light's ``last_pos``, ``line`` and ``line_start`` its line
    and where that line starts."""

    def __init__(self, data: bytes, at: int = 0, line: int = 1, line_start: int = 0) -> None:
        self.data = data
        self.at = self.start = at
        self.last = self.line_start = line_start
        self.line = line

    def match(self, start: int, end: int) -> None:
        self.start, self.at = start, end

    def newline(self) -> None:
        self.line += 1
        self.last = self.line_start = self.at

    def ignore_spaces(self) -> None:
        """Rule ``ignore_spaces``: blanks and line breaks, each break counted."""
        blanks = _SPACES_RE.match(self.data, self.at)
        if blanks is not None:
            end = blanks.end()
            breaks = self.data.count(b"\n", self.at, end)
            if breaks:
                self.line += breaks
                self.last = self.line_start = self.data.rindex(b"\n", self.at, end) + 1
            self.at = end
        self.start = self.at

    def skip_to(self, terminator: bytes) -> bool:
        """Rules ``comment`` and ``header``: to just past ``terminator``, each line break on
        the way counted; False, at the end of the data, where there is none."""
        data = self.data
        found = data.find(terminator, self.at)
        stop = len(data) if found < 0 else found
        newline = data.find(b"\n", self.at, stop)
        while newline >= 0:
            self.match(newline, newline + 1)
            self.newline()
            newline = data.find(b"\n", self.at, stop)
        if found < 0:
            self.match(len(data), len(data))
            return False
        self.match(found, found + len(terminator))
        return True
