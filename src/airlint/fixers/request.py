"""What ``airlint fix`` was asked for beyond the default fixes; rules read it from their options."""

from __future__ import annotations

from dataclasses import dataclass
from typing import Literal

Prefer = Literal["type", "table"]


@dataclass(frozen=True)
class FixRequest:
    """The fix options that change which fixes rules offer."""

    normalization: str | None = None
    prefer: Prefer = "type"
    expand_type: bool = False
