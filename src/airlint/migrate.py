"""Multi-edit unsafe fixes: the SUPERVISION_ migration, TYPE versus table, SCALE, normalization.

Every builder returns a :class:`~airlint.findings.Fix` whose edits are byte spans of the
original file, or None when there is nothing it can prove. Messages say how behaviour changes;
the migration also lists every step it left undone. What ``airlint fix`` was asked for
(``--prefer``, ``--normalization``, ``--expand-type``) reaches the rules as the current
:class:`FixRequest`, set with :func:`requesting`.
"""

from __future__ import annotations

import functools
import math
import re
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from contextvars import ContextVar
from dataclasses import dataclass
from typing import TYPE_CHECKING, Literal, Optional

from airlint.edits import line_ending, line_indent, remove_element, replace_entry, replace_value
from airlint.findings import Edit, Fix
from airlint.mixing import ARRAY_NAMES, MixingTable
from airlint.model import MIXING_PREFIX, SUPERVISION_PREFIX, Airframe, Define, Servo
from airlint.scanner import Document, Element

if TYPE_CHECKING:
    from airlint.coefs import CoefArray
    from airlint.geometry import Geometry
    from airlint.mixmath import Table

Prefer = Literal["type", "table"]
TABLE_NAMES = ("NB_MOTOR", "SCALE", *ARRAY_NAMES)
PRESET_SCALE = 256
MOTOR_MIXING_CALL = "motor_mixing_run(autopilot_get_motors_on(),FALSE,values)"
TRIMS = {"TRIM_A": "TRIM_ROLL", "TRIM_E": "TRIM_PITCH", "TRIM_R": "TRIM_YAW"}
MOVED = (("MIN_MOTOR", "neutral"), ("MAX_MOTOR", "max"), ("STOP_MOTOR", "min"))
DRIVER_UNIT_DEFINES = ("MIN_MOTOR_STARTUP", "MAX_NEGATIVE_MOTOR_STEP", "MAX_POSITIVE_MOTOR_STEP")
_LEGACY_REF_RE = re.compile(rb"\bsupervision(?=\s*\.\s*commands\b|_run\b)")
_MIXER_REF_RE = re.compile(rb"\b(?:supervision|motor_mixing)(?:_run\b|\s*\.\s*commands\b)")
_SUPERVISION_NAME_RE = re.compile(rb"\bSUPERVISION_([A-Za-z0-9_]+)")
_COMMANDS_RE = re.compile(rb"\b(?:supervision|motor_mixing)\s*\.\s*commands\s*\[\s*([^\]]*?)\s*\]")


@dataclass(frozen=True)
class FixRequest:
    """What ``airlint fix`` was asked for beyond the default fixes."""

    normalization: Optional[str] = None
    prefer: Prefer = "type"
    expand_type: bool = False


_REQUEST: ContextVar[Optional[FixRequest]] = ContextVar("airlint_fix_request", default=None)


def current_request() -> FixRequest:
    return _REQUEST.get() or FixRequest()


@contextmanager
def requesting(request: FixRequest) -> Iterator[None]:
    """Make ``request`` the one rules see while linting inside the ``with`` block."""
    token = _REQUEST.set(request)
    try:
        yield
    finally:
        _REQUEST.reset(token)


# --- formatting new text like its surroundings -------------------------------------------


@dataclass(frozen=True)
class _Style:
    """How the file writes a define: quote character and ``/>`` or `` />``."""

    quote: str = '"'
    close: str = "/>"

    def element(self, tag: str, *attributes: tuple[str, str]) -> str:
        q = self.quote
        return f"<{tag}" + "".join(f" {k}={q}{v}{q}" for k, v in attributes) + self.close


def _style(document: Document, element: Element) -> _Style:
    attribute = element.attr("name") or element.attr("value")
    quote = attribute.quote.decode("ascii") if attribute is not None else '"'
    closing = document.data[element.start : element.end]
    return _Style(quote, " />" if closing.endswith(b" />") else "/>")


def _starts_line(document: Document, offset: int) -> bool:
    data = document.data
    return not data[data.rfind(b"\n", 0, offset) + 1 : offset].strip()


def _indent_unit(document: Document) -> bytes:
    """One level of indentation, read from the first parent-child pair that shows it."""
    for root in document.roots[:1]:
        for parent in root.iter():
            for child in parent.children[:1]:
                outer = line_indent(document, parent.start)
                inner = line_indent(document, child.start)
                if (
                    _starts_line(document, child.start)
                    and inner.startswith(outer)
                    and inner != outer
                ):
                    return inner[len(outer) :]
    return b"  "


def _child_indent(document: Document, parent: Element) -> bytes:
    for child in parent.children:
        if _starts_line(document, child.start):
            return line_indent(document, child.start)
    return line_indent(document, parent.start) + _indent_unit(document)


def _encode(document: Document, lines: Sequence[str], indent: bytes) -> list[bytes]:
    return [indent + line.encode(document.encoding) for line in lines]


def replace_element(document: Document, element: Element, lines: Sequence[str]) -> Edit:
    """Replace an element by ``lines`` at its indentation; no lines removes it."""
    removal = remove_element(document, element)
    if not lines:
        return removal
    eol = line_ending(document)
    indent = line_indent(document, element.start)
    encoded = _encode(document, lines, b"")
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
    children = _encode(document, lines, _child_indent(document, parent))
    if parent.close is None:  # <command_laws/>: open it
        name = parent.name.encode("ascii")
        body = b"".join(eol + line for line in children)
        return Edit(
            parent.start, parent.end, b"<" + name + b">" + body + eol + indent + b"</" + name + b">"
        )
    close = parent.close[0]
    if _starts_line(document, close):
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


def _factor(value: float) -> str:
    if math.isnan(value):
        return "undefined"
    text = f"{value:.3g}"
    return f"{value:.4g}" if text == "1" and abs(value - 1) > 1e-9 else text


def gain_text(factors: Sequence[float], axes: Sequence[str] = ("roll", "pitch", "yaw")) -> str:
    """``multiply the stabilization gains by roll x1.41, pitch x1.41, yaw x0.5 ...``."""
    listed = ", ".join(f"{axis} x{_factor(value)}" for axis, value in zip(axes, factors))
    return f"multiply the stabilization gains by {listed} to keep the loop gains"


def _remove_all(document: Document, defines: Sequence[Define]) -> list[Edit]:
    return [remove_element(document, define.element) for define in defines]


def _named(table: MixingTable, names: Sequence[str]) -> list[Define]:
    """Every define (duplicates included) of ``names`` in the section, in document order."""
    return [define for define in table.section.defines if define.name in names]


def _int_table(table: MixingTable) -> Optional[Table]:
    from airlint.mixmath import Table

    columns = table.columns()
    scale = table.scale
    if columns is None or scale is None or scale <= 0 or scale != int(scale):
        return None
    roll, pitch, yaw, thrust = (tuple(column) for column in columns)
    return Table(roll, pitch, yaw, thrust, int(scale))


def _preset_macros(name: str) -> dict[str, int]:
    from airlint.geometry import PRESETS

    return {macro: index for index, macro in enumerate(PRESETS[name].motor_macros)}


def _law_index_edits(document: Document, airframe: Airframe, names: dict[str, int]) -> list[Edit]:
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


# --- AL106: SCALE ----------------------------------------------------------------------------


def scale_fix(document: Document, table: MixingTable) -> Optional[Fix]:
    """Set SCALE to the value the table is normalized to, when the entries show it.

    The evidence: the largest |entry| exceeds SCALE and is either every THRUST_COEF entry or
    Paparazzi's own 256.
    """
    old = _int_table(table)
    define = table.section.lookup("SCALE")
    if old is None or define is None or define.value_attr is None:
        return None
    peak = max(abs(value) for column in old.columns for value in column)
    thrust = set(old.thrust)
    if peak <= old.scale or not (thrust == {peak} or peak == PRESET_SCALE):
        return None
    evidence = (
        "every THRUST_COEF entry and the largest entry"
        if thrust == {peak}
        else ("the largest entry, Paparazzi's usual SCALE")
    )
    factor = peak / old.scale
    return Fix(
        "unsafe",
        f"set SCALE to {peak} ({evidence}): every motor command shrinks by x{_factor(1 / factor)};"
        f" {gain_text([factor] * 4, ('roll', 'pitch', 'yaw', 'thrust'))}",
        (replace_value(document, define.value_attr, str(peak)),),
    )


# --- AL103: TYPE together with a table --------------------------------------------------------


def prefer_fix(
    document: Document, airframe: Airframe, table: MixingTable, prefer: Prefer
) -> Optional[Fix]:
    """Keep TYPE and drop the table (what the build uses), or keep the table and drop TYPE."""
    preset = table.preset_name
    type_define = table.type_define
    if preset is None or type_define is None:
        return None
    overridden = _named(table, TABLE_NAMES)
    if not overridden:
        return None
    if prefer == "type":
        names = ", ".join(dict.fromkeys(define.name for define in overridden))
        return Fix(
            "unsafe",
            f"keep TYPE {preset} and remove {names}: motor_mixing already uses the preset, but "
            "code that reads only airframe.h (NPS) no longer sees them",
            tuple(_remove_all(document, overridden)),
        )
    int_table = _int_table(table)
    if int_table is None:
        return None  # an incomplete table cannot replace the preset
    style = _style(document, type_define.element)
    missing = [  # with TYPE the preset set them; the table needs its own
        style.element("define", ("name", name), ("value", str(value)))
        for name, value in (("NB_MOTOR", int_table.nb_motor), ("SCALE", int_table.scale))
        if table.section.lookup(name) is None
    ]
    dropped = [d for d in _named(table, ("TYPE", "REVERSE")) if d is not type_define]
    edits = [
        replace_element(document, type_define.element, missing),
        *_remove_all(document, dropped),
        *_law_index_edits(document, airframe, _preset_macros(preset)),
    ]
    return Fix(
        "unsafe",
        f"keep the explicit table and remove TYPE {preset}"
        + (" and REVERSE" if table.section.lookup("REVERSE") else "")
        + ": motor_mixing then mixes with the table instead of the preset"
        + _table_change(int_table, preset, table.reverse),
        tuple(sorted(edits, key=lambda edit: edit.start)),
    )


def _table_change(table: Table, preset: str, reverse: bool) -> str:
    from airlint import mixmath

    reference = preset_table(preset, reverse)
    if reference.nb_motor != table.nb_motor:
        return f" ({table.nb_motor} motors instead of {reference.nb_motor})"
    if reference.columns == table.columns:
        return " (the same coefficients)"
    factors = mixmath.gain_factors(reference, table)
    return f"; {gain_text(factors)}"


# --- AL601 / AL603: presets and explicit tables -------------------------------------------------


@functools.lru_cache(maxsize=None)
def preset_table(name: str, reverse: bool = False) -> Table:
    """The table a preset compiles to (SCALE 256), yaw flipped by REVERSE."""
    from airlint import mixmath
    from airlint.geometry import PRESETS

    table = mixmath.table_for(PRESETS[name].geometry, "paparazzi", PRESET_SCALE, "3dof")
    if not reverse:
        return table
    yaw = tuple(-value for value in table.yaw)
    return mixmath.Table(table.roll, table.pitch, yaw, table.thrust, table.scale)


def matching_preset(table: MixingTable) -> Optional[tuple[str, bool]]:
    """The preset (and whether REVERSE) whose table equals this explicit table exactly."""
    from airlint.mixing import PRESET_NAMES

    int_table = _int_table(table)
    if int_table is None or table.type_define is not None or table.legacy:
        return None
    if table.nb_motor is not None and table.nb_motor != int_table.nb_motor:
        return None
    for name in PRESET_NAMES:
        for reverse in (False, True):
            if preset_table(name, reverse) == int_table:
                return name, reverse
    return None


def preset_fix(document: Document, table: MixingTable, preset: str, reverse: bool) -> Fix:
    """Replace an explicit table that equals a preset by ``TYPE`` (and ``REVERSE``)."""
    defines = _named(table, (*TABLE_NAMES, "REVERSE"))
    style = _style(document, defines[0].element)
    lines = [style.element("define", ("name", "TYPE"), ("value", preset))]
    if reverse:
        lines.append(style.element("define", ("name", "REVERSE"), ("value", "TRUE")))
    edits = [
        replace_element(document, defines[0].element, lines),
        *_remove_all(document, defines[1:]),
    ]
    return Fix(
        "unsafe",
        f"replace the explicit table by TYPE {preset}{' with REVERSE TRUE' if reverse else ''}: "
        "motor_mixing computes the same commands and the MOTOR_<POS> index macros become "
        "defined; code that reads only airframe.h (NPS) no longer sees the arrays",
        tuple(edits),
    )


def expand_fix(document: Document, airframe: Airframe, table: MixingTable) -> Optional[Fix]:
    """Replace ``TYPE`` (and ``REVERSE``) by the preset's explicit table, in ``airlint mix``'s layout."""
    from airlint.commands.mix import format_xml

    preset, type_define = table.preset_name, table.type_define
    if preset is None or type_define is None or _named(table, TABLE_NAMES):
        return None  # with a table too, AL103 decides
    expanded = preset_table(preset, table.reverse)
    style = _style(document, type_define.element)
    text = format_xml(expanded.columns, expanded.scale, [])
    lines = [line.strip().replace('"', style.quote) for line in text.splitlines()[1:-1]]
    lines = [line[: -len("/>")] + style.close for line in lines]
    reverse = _named(table, ("REVERSE",))
    edits = [
        replace_element(document, type_define.element, lines),
        *_remove_all(document, [d for d in _named(table, ("TYPE",)) if d is not type_define]),
        *_remove_all(document, reverse),
        *_law_index_edits(document, airframe, _preset_macros(preset)),
    ]
    return Fix(
        "unsafe",
        f"expand TYPE {preset}{' with REVERSE' if reverse else ''} into its explicit table: "
        "the same coefficients, now editable; MOTOR_<POS> indices in the command laws become "
        "numbers, since the macros exist only with TYPE",
        tuple(sorted(edits, key=lambda edit: edit.start)),
    )


# --- AL602: another normalization -------------------------------------------------------------


@dataclass(frozen=True)
class Renormalization:
    """The convention a table follows and, when provable, the fix to the requested one."""

    current: str
    fix: Optional[Fix]
    why_not: str = ""


_TOLERANCE = 1.0 + 1e-6


def renormalize(
    document: Document, table: MixingTable, geometry: Optional[Geometry], target: str
) -> Optional[Renormalization]:
    """Recompute the table under ``target`` from the declared (else implied) layout, at its SCALE.

    None when the table already follows ``target`` or follows no known convention. An implied
    layout is used only where it determines the new table: a wiki table gives the layout in
    metres; paparazzi and per-axis tables give it up to scale (per-axis also up to aspect), so
    under every convention and model the table fits, the new table must be the same. From an
    implied layout, entries carry the source table's rounding: within 1 of the exact ones.
    """
    from airlint import mixmath

    old = _int_table(table)
    if old is None or table.type_define is not None or table.legacy:
        return None
    try:
        if geometry is not None:
            if len(geometry.rotors) != old.nb_motor:
                return None
            xs, ys, spins = list(geometry.xs), list(geometry.ys), list(geometry.spins)
            fits = mixmath.fits_for(old, xs, ys, spins)
        else:
            readback = mixmath.read_back(old.roll, old.pitch, old.yaw, old.thrust, old.scale)
            if readback.rank < 3:
                return None
            xs, ys = list(readback.positions[:, 0]), list(readback.positions[:, 1])
            spins, fits = list(readback.spins), readback.fits
    except (ValueError, mixmath.LayoutError):
        return None
    if not fits or fits[0].max_error > _TOLERANCE:
        return None
    if any(fit.normalization == target and fit.max_error <= _TOLERANCE for fit in fits):
        return None
    best = fits[0]
    sources = [fit for fit in fits if fit.max_error <= _TOLERANCE]
    current = " or ".join(dict.fromkeys(fit.normalization for fit in sources))
    try:
        new = mixmath.compute_table(xs, ys, spins, target, old.scale, best.model)
        doubt = ""
        for fit in sources:
            layouts = [(xs, ys)] + ([] if geometry else _unknowns(fit.normalization, xs, ys))
            if any(
                mixmath.compute_table(vx, vy, spins, target, old.scale, fit.model) != new
                for vx, vy in layouts
            ):
                doubt = (
                    f"as a {fit.normalization} table ({fit.model}) it gives another {target} table"
                )
                break
    except mixmath.LayoutError as error:
        return Renormalization(current, None, f"the layout has no {target} table: {error}")
    if doubt:
        hint = "" if geometry else "; declare the layout with --geometry"
        return Renormalization(current, None, doubt + hint)
    edits = [
        edit
        for name, values in zip(ARRAY_NAMES, new.columns)
        for edit in entry_edits(document, _array(table, name), values)
    ]
    factors = mixmath.gain_factors(old, new)
    source = geometry.source if geometry is not None else "the implied layout"
    return Renormalization(
        current,
        Fix(
            "unsafe",
            f"re-normalize the table from {best.normalization} to {target} ({source}, "
            f"{best.model} model, SCALE {old.scale}): {gain_text(factors)}",
            tuple(edits),
        ),
    )


def _array(table: MixingTable, name: str) -> CoefArray:
    array = table.arrays[name]
    assert array is not None
    return array


def _unknowns(
    normalization: str, xs: list[float], ys: list[float]
) -> list[tuple[list[float], list[float]]]:
    """Other layouts that the same table could come from under ``normalization``."""
    if normalization == "wiki":
        return []
    scaled = [([x * k for x in xs], [y * k for y in ys]) for k in (0.5, 2.0)]
    if normalization == "per-axis":
        scaled += [([x * k for x in xs], ys) for k in (0.7, 1.4)]
    return scaled


# --- AL109: SUPERVISION_ -> MOTOR_MIXING_ -------------------------------------------------------


class _Migration:
    """Collects the edits, the steps done and the steps left undone of one section's migration."""

    def __init__(self, document: Document, airframe: Airframe, table: MixingTable) -> None:
        self.document = document
        self.airframe = airframe
        self.table = table
        self.section = table.section
        self.edits: list[Edit] = []
        self.done: list[str] = []
        self.undone: list[str] = []
        self.gone: set[int] = set()  # starts of the defines removed or commented out

    def run(self) -> Fix:
        self.rename_section()
        self.rename_trims()
        referenced = self.rewrite_laws()
        motors, why = self.motor_servos(referenced)
        if why and (not referenced or any(self.section.all(name) for name, _ in MOVED)):
            laws = "" if referenced else ", so no command laws were added"
            self.undone.append(f"the motor servos are unknown ({why}){laws}")
        self.move_limits(motors)
        if not referenced and motors:
            self.add_laws(motors)
        self.rewrite_references()
        self.notes()
        message = (
            "migrate SUPERVISION_ to MOTOR_MIXING_ (the dead section becomes the mixer's "
            "configuration): " + "; ".join(self.done)
        )
        if self.undone:
            message += "; left undone: " + "; ".join(self.undone)
        return Fix("unsafe", message, tuple(sorted(self.edits, key=lambda edit: edit.start)))

    def rename_section(self) -> None:
        element = self.section.element
        prefix = element.attr("prefix")
        assert prefix is not None
        self.edits.append(replace_value(self.document, prefix, MIXING_PREFIX))
        name = element.attr("name")
        if name is None:
            q = prefix.quote.decode("ascii")
            self.edits.append(
                Edit(prefix.start, prefix.start, f"name={q}MIXING{q} ".encode("ascii"))
            )
        elif name.value != "MIXING":
            self.edits.append(replace_value(self.document, name, "MIXING"))
        self.done.append('section renamed to name="MIXING" prefix="MOTOR_MIXING_"')

    def rename_trims(self) -> None:
        renamed = [d for d in self.section.defines if d.name in TRIMS]
        for define in renamed:
            self.edits.append(replace_value(self.document, define.name_attr, TRIMS[define.name]))
        if renamed:
            names = dict.fromkeys(f"{d.name} -> {TRIMS[d.name]}" for d in renamed)
            self.done.append(", ".join(names))

    def rewrite_laws(self) -> bool:
        """Rename supervision references in the command laws; whether any law uses the mixer."""
        data, referenced, count = self.document.data, False, 0
        for law in self.airframe.laws:
            for attribute in law.element.attributes:
                raw = data[attribute.value_start : attribute.value_end]
                base = attribute.value_start
                referenced = referenced or _MIXER_REF_RE.search(raw) is not None
                for match in _LEGACY_REF_RE.finditer(raw):
                    self.edits.append(
                        Edit(base + match.start(), base + match.end(), b"motor_mixing")
                    )
                    count += 1
                for match in _COMMANDS_RE.finditer(raw):
                    index = match.group(1).decode("ascii", "replace")
                    number = _literal_index(index, self.airframe)
                    if index.startswith("SERVO_") and number is not None:
                        start, end = base + match.start(1), base + match.end(1)
                        self.edits.append(Edit(start, end, str(number).encode("ascii")))
                        count += 1
        if count:
            self.done.append(
                "command laws: supervision -> motor_mixing, SERVO_<NAME> indices -> the servo's no"
            )
        return referenced

    def rewrite_references(self) -> None:
        """``SUPERVISION_X`` in attribute values becomes ``MOTOR_MIXING_X`` where this section
        alone defines X; references to the defines moved into the servos are listed."""
        own = {d.name: d for d in self.section.defines}
        elsewhere = {
            s.prefix + d.name
            for s in self.airframe.sections
            if s is not self.section
            for d in s.defines
        }
        root, data = self.document.root, self.document.data
        stale: dict[str, None] = {}
        count = 0
        for element in root.iter() if root is not None else ():
            if element.start in self.gone or element is self.section.element:
                continue
            for attribute in element.attributes:
                raw = data[attribute.value_start : attribute.value_end]
                for match in _SUPERVISION_NAME_RE.finditer(raw):
                    name = match.group(1).decode("ascii")
                    define = own.get(name)
                    if define is None or f"SUPERVISION_{name}" in elsewhere:
                        continue
                    if define.element.start in self.gone:
                        stale[f"SUPERVISION_{name}"] = None
                        continue
                    edit = Edit(
                        attribute.value_start + match.start(),
                        attribute.value_start + match.end(),
                        (MIXING_PREFIX + TRIMS.get(name, name)).encode("ascii"),
                    )
                    if not any(e.start < edit.end and edit.start < e.end for e in self.edits):
                        self.edits.append(edit)
                        count += 1
        if count:
            self.done.append("SUPERVISION_<NAME> references -> MOTOR_MIXING_<NAME>")
        if stale:
            verb = "is" if len(stale) == 1 else "are"
            self.undone.append(f"{', '.join(stale)} {verb} still referenced but no longer defined")

    def motor_count(self) -> Optional[int]:
        columns = self.table.columns()
        if self.table.nb_motor is not None and self.table.nb_motor == int(self.table.nb_motor):
            count = int(self.table.nb_motor)
            return count if columns is None or len(columns[0]) == count else None
        return len(columns[0]) if columns else None

    def motor_servos(self, referenced: bool) -> tuple[list[Servo], str]:
        """The servos of motors 0..N-1, or [] and why they cannot be proven."""
        count = self.motor_count()
        if count is None:
            return [], "the section gives no motor count"
        if not self.airframe.servos:
            return [], "no <servos> declare the motors"
        if referenced:
            return self._servos_from_laws(count)
        by_channel: dict[int, list[Servo]] = {}
        for servo in self.airframe.servos:
            number = (servo.field("no") or "").strip()
            if number.isascii() and number.isdigit():
                by_channel.setdefault(int(number), []).append(servo)
        servos = [by_channel.get(index, []) for index in range(count)]
        if any(len(found) != 1 for found in servos):
            return [], f"servos no 0-{count - 1} are not each declared exactly once"
        taken = {law.servo for law in self.airframe.laws if law.kind == "set"}
        motors = [found[0] for found in servos]
        busy = [servo.name for servo in motors if servo.name in taken]
        if busy:
            return [], f"the command laws already set {', '.join(busy)}"
        return motors, ""

    def _servos_from_laws(self, count: int) -> tuple[list[Servo], str]:
        mapping: dict[int, Servo] = {}
        for law in self.airframe.laws:
            index = law.motor_index() if law.kind == "set" else None
            if index is None:
                continue
            servo = self.airframe.servo(law.servo or "")
            resolved = _literal_index(index, self.airframe)
            if servo is None or resolved is None or resolved in mapping:
                return [], "the command laws do not map each motor to one declared servo"
            mapping[resolved] = servo
        if sorted(mapping) != list(range(count)):
            return [], f"the command laws do not set motors 0-{count - 1} each once"
        return [mapping[index] for index in range(count)], ""

    def move_limits(self, motors: list[Servo]) -> None:
        """MIN/MAX/STOP_MOTOR (driver units) become the motor servos' neutral, max and min."""
        kept = []
        for name, field in MOVED:
            defines = self.section.all(name)
            if not defines:
                continue
            value = (defines[-1].value or "").strip()
            reason = f" ({value!r} is not a number)" if motors else ""
            self.gone.update(define.element.start for define in defines)
            if motors and re.fullmatch(r"-?\d+(\.\d*)?", value):
                for servo in motors:
                    self._set_field(servo, field, value)
                self.edits += _remove_all(self.document, defines)
                names = ", ".join(servo.name for servo in motors)
                self.done.append(f"{name} {value} -> {field} of {names}")
            elif name == "STOP_MOTOR":  # kept, it would be read in pprz units: a spinning stop
                self.edits += [self._comment_out(define, field) for define in defines]
                self.undone.append(
                    f"STOP_MOTOR {value} (driver units) became a comment: set it as the motor "
                    f"servos' min{reason}"
                )
            else:
                kept.append((name, value, field, reason))
        if kept:
            listed = ", ".join(f"{name} {value}" for name, value, _, _ in kept)
            fields = " and ".join(field for _, _, field, _ in kept)
            self.undone.append(
                f"{listed} not moved into the motor servos' {fields}{kept[0][3]}: "
                "the build stops with #error until they are"
            )

    def _set_field(self, servo: Servo, field: str, value: str) -> None:
        attribute = servo.element.attr(field)
        if attribute is None:
            anchor = servo.element.attributes[-1] if servo.element.attributes else None
            q = anchor.quote.decode("ascii") if anchor else '"'
            at = anchor.end if anchor else servo.element.start + 1 + len(servo.element.name)
            self.edits.append(Edit(at, at, f" {field}={q}{value}{q}".encode("ascii")))
        elif attribute.value.strip() != value:
            self.edits.append(replace_value(self.document, attribute, value))

    def _comment_out(self, define: Define, field: str) -> Edit:
        element = define.element
        original = self.document.data[element.start : element.outer_end].replace(b"--", b"- -")
        text = f"<!-- airlint: set the motor servos' {field} from ".encode("ascii")
        return Edit(element.start, element.outer_end, text + original + b" -->")

    def add_laws(self, motors: list[Servo]) -> None:
        """Old output i went to channel i: call the mixer and set servo ``no`` i from output i."""
        laws_elements = self.airframe.laws_elements
        servos_elements = self.airframe.servos_elements
        if laws_elements and laws_elements[0].start < servos_elements[0].start:
            self.undone.append("no command laws were added: <command_laws> comes before <servos>")
            return
        if len(laws_elements) > 1:
            self.undone.append("no command laws were added: there are several <command_laws>")
            return
        style = _style(self.document, motors[0].element)
        lines = [style.element("call", ("fun", MOTOR_MIXING_CALL))] + [
            style.element(
                "set", ("servo", servo.name), ("value", f"motor_mixing.commands[{index}]")
            )
            for index, servo in enumerate(motors)
        ]
        if laws_elements:
            self.edits.append(append_children(self.document, laws_elements[0], lines))
        else:
            self.edits.append(self._new_laws(servos_elements[-1], lines))
        self.done.append(
            f"command laws: motor_mixing_run and motor i -> the servo with no i ({len(motors)} motors)"
        )

    def _new_laws(self, servos: Element, lines: list[str]) -> Edit:
        eol = line_ending(self.document)
        indent = line_indent(self.document, servos.start)
        inner = _encode(self.document, lines, _child_indent(self.document, servos))
        block = [indent + b"<command_laws>", *inner, indent + b"</command_laws>"]
        return Edit(servos.outer_end, servos.outer_end, b"".join(eol + line for line in block))

    def notes(self) -> None:
        if any(
            m.name == "actuators" and m.type == "pwm_supervision" for m in self.airframe.modules
        ):
            self.undone.append(
                'replace the actuators subsystem type="pwm_supervision" by the motor_mixing module '
                'and actuators "pwm"'
            )
        elif not self.airframe.has_module("motor_mixing"):
            self.undone.append("load the motor_mixing module")
        for law in self.airframe.laws:
            fun = (law.fun or "").replace(" ", "")
            if (
                law.kind == "call"
                and fun.startswith("supervision_run(")
                and ("autopilot_get_motors_on()" not in fun)
            ):
                self.undone.append(
                    f"the call keeps its arguments ({law.fun}); today's first one is "
                    "autopilot_get_motors_on()"
                )
        for name in DRIVER_UNIT_DEFINES:
            define = self.section.lookup(name)
            if define is not None:
                self.undone.append(
                    f"{name} {define.value} was kept, but its unit changes from driver units to pprz [0, 9600]"
                )
        if self.motor_count() is None and not self.table.explicit_arrays():
            self.undone.append("the section has no coefficient table: set TYPE or the table")


def _literal_index(index: str, airframe: Airframe) -> Optional[int]:
    text = index.strip()
    if text.isascii() and text.isdigit():
        return int(text)
    if text.startswith("SERVO_"):
        servo = airframe.servo(text[len("SERVO_") :])
        number = (servo.field("no") or "").strip() if servo else ""
        return int(number) if number.isascii() and number.isdigit() else None
    return None


def supervision_fix(document: Document, airframe: Airframe, table: MixingTable) -> Optional[Fix]:
    """Migrate a SUPERVISION_ section per paparazzi-airframes.md §3.2 (None if MOTOR_MIXING_ exists)."""
    if (
        airframe.sections_with_prefix(MIXING_PREFIX)
        or len(airframe.sections_with_prefix(SUPERVISION_PREFIX)) > 1
    ):
        return None  # which section the build would keep is a decision for the user
    return _Migration(document, airframe, table).run()
