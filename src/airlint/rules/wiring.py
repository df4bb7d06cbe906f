"""(family not yet implemented)"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from airlint.engine import Context


def check(context: Context) -> None:
    """Report this family's findings."""
