"""Coefficient arrays: C initialisers such as ``{ 25, -25, 97.0, -0 }``, entry by entry, with spans."""

from __future__ import annotations

import functools
import math
import re
from dataclasses import dataclass
from typing import Callable, Optional


@functools.cache
def _token_re() -> re.Pattern[bytes]:
    return re.compile(
        rb"\s*(?:(?P<number>0[xX][0-9a-fA-F]+|(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?)[fFlLuU]*"
        rb"|(?P<name>[A-Za-z_]\w*)|(?P<op>[-+*/()]))"
    )


_OCTAL_RE = re.compile(rb"0\d+")
"""An integer literal with a leading zero: octal in C (``010`` is 8; ``08`` does not compile)."""


@functools.cache
def _name_re() -> re.Pattern[str]:
    """A name in an expression, not a literal's suffix or hex digits (``256u``, ``0x10``)."""
    return re.compile(r"(?<![\w.])[A-Za-z_]\w*")


INT32_MIN = -(2**31)
INT32_MAX = 2**31 - 1

Resolver = Callable[[str], Optional[float]]


@dataclass(frozen=True)
class Entry:
    """One array entry: its exact text, absolute byte span, and value (None if not evaluable)."""

    text: str
    start: int
    end: int
    value: float | None
    overflow: bool = False
    """The entry evaluates to a number no ``int32_t`` holds (or no double: ``1e999``). Its value
    is then None: the compiler wraps or saturates it, and nothing computes with it."""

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
        value = evaluate_unbounded(text, resolve) if text else None
        overflow = value is not None and not fits_int32(value)
        entries.append(
            Entry(
                text=text.decode("latin-1"),
                start=offset + begin,
                end=offset + begin + len(text),
                value=None if overflow else value,
                overflow=overflow,
            )
        )
    return CoefArray(tuple(entries), braced, offset + lead, offset + lead + len(stripped))


def names_something(text: str) -> bool:
    """Whether ``text`` contains a name (a macro, perhaps defined outside the file)."""
    return _name_re().search(text) is not None


def fits_int32(value: float) -> bool:
    """Whether ``value``, truncated toward zero as a C conversion does, fits an ``int32_t``."""
    return math.isfinite(value) and INT32_MIN <= math.trunc(value) <= INT32_MAX


def evaluate(text: bytes, resolve: Resolver) -> float | None:
    """Evaluate a small C constant expression (numbers, names, + - * / and parentheses).

    None when it is not one, or when it overflows a double (``1e999``, ``1e308 * 10``).
    """
    value = evaluate_unbounded(text, resolve)
    return value if value is not None and math.isfinite(value) else None


def evaluate_unbounded(text: bytes, resolve: Resolver) -> float | None:
    """Like :func:`evaluate`, but an expression that overflows a double gives ``inf`` (or
    ``nan``) rather than None, so that callers can tell an overflow from a foreign name."""
    tokens: list[tuple[str, bytes]] = []
    position, token_at = 0, _token_re().match
    while position < len(text):
        match = token_at(text, position)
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
    if parser.position != len(tokens):
        return None  # trailing tokens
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
            return _literal(text)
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


def _literal(text: bytes) -> float:
    """The value of a C number literal (without its suffix): decimal, hexadecimal (``0x10``),
    octal (``010``) or floating. An integer beyond a double gives ``inf``; ``08`` raises
    ValueError, as it does not compile."""
    if text[:2] in (b"0x", b"0X"):
        return _as_float(int(text[2:], 16))
    if _OCTAL_RE.fullmatch(text):
        return _as_float(int(text, 8))  # ValueError on the digits 8 and 9
    return float(text)  # a 5000-digit decimal gives inf, without the int() digit limit


def _as_float(number: int) -> float:
    try:
        return float(number)
    except OverflowError:
        return math.inf
