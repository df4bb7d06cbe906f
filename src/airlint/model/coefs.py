"""Coefficient arrays: C initialisers such as ``{ 25, -25, 97.0, -0 }``, entry by entry, with spans."""

from __future__ import annotations

import math
import re
from dataclasses import dataclass
from typing import Callable, Optional

_TOKEN_RE = re.compile(
    rb"\s*(?:(?P<number>(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)[fFlLuU]*|(?P<name>[A-Za-z_]\w*)|(?P<op>[-+*/()]))"
)

Resolver = Callable[[str], Optional[float]]


@dataclass(frozen=True)
class Entry:
    """One array entry: its exact text, absolute byte span, and value (None if not evaluable)."""

    text: str
    start: int
    end: int
    value: float | None

    @property
    def c_value(self) -> int | None:
        """The value a ``static const int32_t`` initialiser gets: truncated toward zero."""
        return None if self.value is None else int(self.value)


@dataclass(frozen=True)
class CoefArray:
    """A parsed array. ``braced`` tells whether it was written with ``{ }``."""

    entries: tuple[Entry, ...]
    braced: bool
    start: int
    end: int

    def values(self) -> list[int] | None:
        """The C values of all entries, or None if any entry cannot be evaluated."""
        values = [entry.c_value for entry in self.entries]
        return None if any(value is None for value in values) else values  # type: ignore[return-value]


def parse_array(raw: bytes, offset: int, resolve: Resolver) -> CoefArray | None:
    """Parse ``raw`` (the inner bytes of a value attribute, found at ``offset`` in the file).

    Returns None when the text is not an array initialiser at all (unbalanced braces).
    """
    stripped = raw.strip()
    braced = stripped.startswith(b"{")
    if braced != stripped.endswith(b"}") or (braced and stripped.count(b"{") != 1):
        return None
    lead = len(raw) - len(raw.lstrip())
    inner_start = lead + 1 if braced else lead
    inner_end = lead + len(stripped) - (1 if braced else 0)
    entries: list[Entry] = []
    position = inner_start
    for piece in raw[inner_start:inner_end].split(b","):
        piece_start, piece_end = position, position + len(piece)
        position = piece_end + 1
        text = piece.strip()
        if not text:
            if piece_end == inner_end and entries:
                continue  # a trailing comma, as C allows
            if not entries and piece_end == inner_end:
                continue  # an empty initialiser
        begin = piece_start + (len(piece) - len(piece.lstrip()))
        entries.append(
            Entry(
                text=text.decode("latin-1"),
                start=offset + begin,
                end=offset + begin + len(text),
                value=evaluate(text, resolve) if text else None,
            )
        )
    return CoefArray(tuple(entries), braced, offset + lead, offset + lead + len(stripped))


def evaluate(text: bytes, resolve: Resolver) -> float | None:
    """Evaluate a small C constant expression (numbers, names, + - * / and parentheses)."""
    tokens: list[tuple[str, bytes]] = []
    position = 0
    while position < len(text):
        match = _TOKEN_RE.match(text, position)
        if match is None or match.end() == position:
            if text[position:].strip() == b"":
                break
            return None
        kind = match.lastgroup or ""
        tokens.append((kind, match.group(kind)))
        position = match.end()
    parser = _Expression(tokens, resolve)
    try:
        value = parser.sum()
    except (ValueError, ZeroDivisionError):
        return None
    if parser.position != len(tokens) or not math.isfinite(value):
        return None  # trailing tokens, or 1e999 and the like: no int32 initialiser
    return value


class _Expression:
    """Recursive-descent evaluation over a token list; raises ValueError on anything unknown."""

    def __init__(self, tokens: list[tuple[str, bytes]], resolve: Resolver) -> None:
        self.tokens = tokens
        self.position = 0
        self.resolve = resolve
        self.depth = 0

    def peek(self) -> tuple[str, bytes]:
        return self.tokens[self.position] if self.position < len(self.tokens) else ("", b"")

    def take(self) -> tuple[str, bytes]:
        token = self.peek()
        if not token[0]:
            raise ValueError("unexpected end")
        self.position += 1
        return token

    def sum(self) -> float:
        value = self.product()
        while self.peek() in (("op", b"+"), ("op", b"-")):
            sign = self.take()[1]
            value = value + self.product() if sign == b"+" else value - self.product()
        return value

    def product(self) -> float:
        value = self.unary()
        while self.peek() in (("op", b"*"), ("op", b"/")):
            operator = self.take()[1]
            value = value * self.unary() if operator == b"*" else value / self.unary()
        return value

    def unary(self) -> float:
        kind, text = self.take()
        negative = False
        while kind == "op" and text in (b"-", b"+"):  # a loop: a long run of signs cannot recurse
            negative ^= text == b"-"
            kind, text = self.take()
        value = self.primary(kind, text)
        return -value if negative else value

    def primary(self, kind: str, text: bytes) -> float:
        if kind == "number":
            return float(text)
        if kind == "name":
            resolved = self.resolve(text.decode("ascii"))
            if resolved is None:
                raise ValueError("unknown name")
            return resolved
        if (kind, text) == ("op", b"("):
            self.depth += 1
            if self.depth > 50:
                raise ValueError("too deep")
            value = self.sum()
            if self.take() != ("op", b")"):
                raise ValueError("unbalanced")
            self.depth -= 1
            return value
        raise ValueError("unexpected token")
