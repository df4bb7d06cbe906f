"""Findings, fixes and byte-span edits: what rules produce and reporters and the fixer consume."""

from __future__ import annotations

from dataclasses import dataclass
from enum import IntEnum
from typing import Literal

Applicability = Literal["safe", "unsafe"]


class Severity(IntEnum):
    """Severity of a finding; ordered so that comparisons mean 'at least as severe'."""

    INFO = 0
    WARNING = 1
    ERROR = 2

    @property
    def label(self) -> str:
        return self.name.lower()

    @classmethod
    def parse(cls, text: str) -> Severity:
        try:
            return cls[text.upper()]
        except KeyError:
            raise ValueError(f"unknown severity {text!r} (error, warning or info)") from None


@dataclass(frozen=True)
class Edit:
    """Replace the bytes ``[start, end)`` of the original file with ``content``."""

    start: int
    end: int
    content: bytes


@dataclass(frozen=True)
class Fix:
    """What a finding can change: its edits, how safe they are, and a line saying what they do."""

    applicability: Applicability
    message: str
    edits: tuple[Edit, ...]


@dataclass(frozen=True)
class Finding:
    """One problem at a byte span of one file. Lines and columns are 1-based; columns count characters."""

    path: str
    code: str
    name: str
    severity: Severity
    message: str
    start: int
    end: int
    line: int
    column: int
    end_line: int
    end_column: int
    fix: Fix | None = None
    in_broken_file: bool = False
    """Found in a file that xml-light rejects (AL002), in a part that reads without ambiguity:
    the build cannot read the file yet, and the finding carries no fix."""


EXCERPT_LENGTH = 40
"""How much of a file's value a message quotes."""


def excerpt(text: str, limit: int = EXCERPT_LENGTH, *, quoted: bool = True) -> str:
    """``text`` for a message (quoted, unless ``quoted`` is False), cut to ``limit`` characters
    with its length said: a value of thousands of characters keeps the message short."""
    short = text if len(text) <= limit else text[:limit]
    shown = repr(short) if quoted else short
    return shown if short == text else f"{shown}... ({len(text)} characters)"
