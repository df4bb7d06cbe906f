"""Text that fits its surroundings: indentation, line endings, new elements and entries."""

from __future__ import annotations

import math
import re
from collections.abc import Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from airlint.findings import Edit
from airlint.model.airframe import Airframe, Define
from airlint.model.coefs import CoefArray
from airlint.model.mixing import MixingTable
from airlint.source.edits import (
    line_ending,
    line_indent,
    remove_element,
    replace_entry,
)
from airlint.source.scanner import Document, Element

if TYPE_CHECKING:
    from airlint.math.mixmath import Table  # numpy: imported where a table is analysed


@dataclass(frozen=True)
class Style:
    """How the file writes a define: quote character and ``/>`` or `` />``."""

    quote: str = '"'
    close: str = "/>"

    def element(self, tag: str, *attributes: tuple[str, str]) -> str:
        q = self.quote
        return f"<{tag}" + "".join(f" {k}={q}{v}{q}" for k, v in attributes) + self.close


def style_of(document: Document, element: Element) -> Style:
    attribute = element.attr("name") or element.attr("value")
    quote = attribute.quote.decode("ascii") if attribute is not None else '"'
    closing = document.data[element.start : element.end]
    return Style(quote, " />" if closing.endswith(b" />") else "/>")


def starts_line(document: Document, offset: int) -> bool:
    data = document.data
    return not data[data.rfind(b"\n", 0, offset) + 1 : offset].strip()


def indent_unit(document: Document) -> bytes:
    """One level of indentation, read from the first parent-child pair that shows it."""
    for root in document.roots[:1]:
        for parent in root.iter():
            for child in parent.children[:1]:
                outer = line_indent(document, parent.start)
                inner = line_indent(document, child.start)
                if (
                    starts_line(document, child.start)
                    and inner.startswith(outer)
                    and inner != outer
                ):
                    return inner[len(outer) :]
    return b"  "


def child_indent(document: Document, parent: Element) -> bytes:
    for child in parent.children:
        if starts_line(document, child.start):
            return line_indent(document, child.start)
    return line_indent(document, parent.start) + indent_unit(document)


def encode_lines(document: Document, lines: Sequence[str], indent: bytes) -> list[bytes]:
    return [indent + line.encode(document.encoding) for line in lines]


def replace_element(document: Document, element: Element, lines: Sequence[str]) -> Edit:
    """Replace an element by ``lines`` at its indentation; no lines removes it."""
    removal = remove_element(document, element)
    if not lines:
        return removal
    eol = line_ending(document)
    indent = line_indent(document, element.start)
    encoded = encode_lines(document, lines, b"")
    if (removal.start, removal.end) == (element.start, element.outer_end):  # shares its line
        return Edit(removal.start, removal.end, (eol + indent).join(encoded))
    content = b"".join(indent + line + eol for line in encoded)
    if not document.data[removal.start : removal.end].endswith(b"\n"):
        content = content[: -len(eol)]  # the last line of a file without a final newline
    return Edit(removal.start, removal.end, content)


def append_children(document: Document, parent: Element, lines: Sequence[str]) -> Edit:
    """Insert ``lines`` as the last children of ``parent`` (which may be self-closing)."""
    eol = line_ending(document)
    indent = line_indent(document, parent.start)
    children = encode_lines(document, lines, child_indent(document, parent))
    if parent.close is None:  # <command_laws/>: open it
        name = parent.name.encode("ascii")
        body = b"".join(eol + line for line in children)
        return Edit(
            parent.start, parent.end, b"<" + name + b">" + body + eol + indent + b"</" + name + b">"
        )
    close = parent.close[0]
    if starts_line(document, close):
        line_start = document.data.rfind(b"\n", 0, close) + 1
        return Edit(line_start, line_start, b"".join(line + eol for line in children))
    return Edit(close, close, b"".join(eol + line for line in children) + eol + indent)


def entry_edits(document: Document, array: CoefArray, values: Sequence[int]) -> list[Edit]:
    """Edits that set the entries of ``array`` to ``values``, keeping each column's width."""
    return [
        replace_entry(document, entry, value)
        for entry, value in zip(array.entries, values)
        if entry.value != value
    ]


def factor_text(value: float) -> str:
    if math.isnan(value):
        return "undefined"
    text = f"{value:.3g}"
    return f"{value:.4g}" if text == "1" and abs(value - 1) > 1e-9 else text


def gain_text(factors: Sequence[float], axes: Sequence[str] = ("roll", "pitch", "yaw")) -> str:
    """``multiply the stabilization gains by roll x1.41, pitch x1.41, yaw x0.5 ...``."""
    listed = ", ".join(f"{axis} x{factor_text(value)}" for axis, value in zip(axes, factors))
    return f"multiply the stabilization gains by {listed} to keep the loop gains"


def remove_all(document: Document, defines: Sequence[Define]) -> list[Edit]:
    return [remove_element(document, define.element) for define in defines]


_TRAILING_COMMENT_RE = re.compile(rb"[ \t]*<!--(?:(?!-->)[^\n])*-->[ \t]*\r?(?:\n|\Z)")


def remove_define(document: Document, element: Element) -> Edit:
    """Remove a define and what only described it: a comment after it on its own line goes with
    it, and where it shares a line, the blank before it too (no orphaned comment, no double
    space)."""
    data = document.data
    start, end = element.start, element.outer_end
    line_start = data.rfind(b"\n", 0, start) + 1
    alone_before = not data[line_start:start].strip()
    trailing = _TRAILING_COMMENT_RE.match(data, end)
    if alone_before and trailing is not None:
        return Edit(line_start, trailing.end(0), b"")
    removal = remove_element(document, element)
    if (removal.start, removal.end) != (start, end):
        return removal  # whole lines
    blank = start
    while blank > line_start and data[blank - 1] in b" \t":
        blank -= 1
    if alone_before:  # text follows on the line: drop the blank after instead
        after = end
        while after < len(data) and data[after] in b" \t":
            after += 1
        return Edit(start, after, b"")
    return Edit(blank, end, b"")


def rename_name(document: Document, define: Define, new: str) -> Edit:
    """Rename a define, taking the length change out of the spaces after its name attribute so
    that the values stay in their column (at least one space is kept)."""
    attribute = define.name_attr
    data = document.data
    after = attribute.end
    while after < len(data) and data[after] == 0x20:
        after += 1
    spaces = after - attribute.end
    growth = len(new) - len(attribute.value)
    if spaces == 0 or after >= len(data) or data[after] in b"/>":
        return Edit(attribute.value_start, attribute.value_end, new.encode(document.encoding))
    kept = max(1, spaces - growth)
    content = new.encode(document.encoding) + attribute.quote + b" " * kept
    return Edit(attribute.value_start, after, content)


def named_defines(table: MixingTable, names: Sequence[str]) -> list[Define]:
    """Every define (duplicates included) of ``names`` in the section, in document order."""
    found = [define for name in set(names) for define in table.section.all(name)]
    return sorted(found, key=lambda define: define.element.index)


def integer_table(table: MixingTable) -> Table | None:
    from airlint.math.mixmath import Table  # noqa: PLC0415 (the mixing math, only for a table)

    columns = table.columns()
    scale = table.scale
    if columns is None or scale is None or scale <= 0 or scale != int(scale):
        return None
    roll, pitch, yaw, thrust = (tuple(column) for column in columns)
    return Table(roll, pitch, yaw, thrust, int(scale))


def preset_macros(name: str) -> dict[str, int]:
    from airlint.math.geometry import PRESETS  # noqa: PLC0415 (the mixing math, only for a table)

    return {macro: index for index, macro in enumerate(PRESETS[name].motor_macros)}


def law_index_edits(document: Document, airframe: Airframe, names: dict[str, int]) -> list[Edit]:
    """Replace index macros (``MOTOR_FRONT``...) in command-law attributes by their numbers."""
    if not names:
        return []
    words = b"|".join(re.escape(name.encode("ascii")) for name in names)
    pattern = re.compile(rb"\b(" + words + rb")\b")
    edits = []
    for law in airframe.laws:
        for attribute in law.element.attributes:
            raw = document.data[attribute.value_start : attribute.value_end]
            for match in pattern.finditer(raw):
                number = str(names[match.group(1).decode("ascii")]).encode("ascii")
                start = attribute.value_start + match.start()
                edits.append(Edit(start, start + len(match.group(1)), number))
    return edits


def section_xml(columns: tuple[tuple[int, ...], ...], scale: int, comments: list[str]) -> str:
    """A paste-ready ``MIXING`` section with the four arrays aligned column by column."""
    width = max(len(str(v)) for col in columns for v in col)
    defines = [("NB_MOTOR", str(len(columns[0]))), ("SCALE", str(scale))]
    for name, col in zip(("ROLL", "PITCH", "YAW", "THRUST"), columns):
        defines.append((f"{name}_COEF", "{ " + ", ".join(str(v).rjust(width) for v in col) + " }"))
    pad = max(len(name) for name, _ in defines)
    lines = ['<section name="MIXING" prefix="MOTOR_MIXING_">']
    lines += [f"  <!-- {c} -->" for c in comments]
    lines += [
        f'  <define name="{name}"{" " * (pad - len(name))} value="{value}"/>'
        for name, value in defines
    ]
    lines.append("</section>")
    return "\n".join(lines)
