"""Airframe model: sections and defines, servos, command laws, firmware modules and includes.

Built from a scanned :class:`~airlint.source.scanner.Document`; every item keeps its element so that
rules can point at exact byte spans and fixes can splice them.
"""

from __future__ import annotations

import functools
import heapq
import re
from array import array as Array
from bisect import bisect_left
from collections.abc import Iterator
from dataclasses import dataclass, field

from airlint.model.coefs import CoefArray, evaluate, parse_array
from airlint.source.attributes import Attribute
from airlint.source.scanner import Document, Element

MIXING_PREFIX = "MOTOR_MIXING_"
SUPERVISION_PREFIX = "SUPERVISION_"
INDI_PREFIX = "STABILIZATION_INDI_"
KNOWN_CONSTANTS = {"MAX_PPRZ": 9600.0}


@functools.cache
def _index_re() -> re.Pattern[str]:
    return re.compile(r"(motor_mixing|supervision)\s*\.\s*commands\s*\[\s*([^\]]*?)\s*\]")


@dataclass
class Define:
    """A ``<define>`` with a name. Its attributes are the element's, parsed when read (a
    section may hold hundreds of thousands of defines: each keeps only its name and element)."""

    __slots__ = ("element", "name")

    name: str
    element: Element

    @property
    def name_attr(self) -> Attribute:
        attribute = self.element.attr("name")
        assert attribute is not None, "a Define is made only of an element with a name"
        return attribute

    @property
    def value_attr(self) -> Attribute | None:
        return self.element.attr("value")

    @property
    def value(self) -> str | None:
        return self.element.get("value")

    @property
    def unit(self) -> str | None:
        return self.element.get("unit")

    @property
    def type(self) -> str | None:
        return self.element.get("type")


@dataclass
class Section:
    """A ``<section>``: its name, its prefix (empty when it has none) and its element."""

    __slots__ = ("_index", "element", "name", "prefix")  # many: no __dict__

    name: str | None
    prefix: str
    element: Element

    @property
    def defines(self) -> Iterator[Define]:
        """The section's ``<define>`` children with a name, in order, read anew each time (a
        section may hold hundreds of thousands: none is kept)."""
        for child in self.element.children_named("define"):
            name_attr = child.attr("name")
            if name_attr is not None:
                yield Define(name_attr.value, child)

    def _names(self) -> _NameIndex:
        index: _NameIndex | None = getattr(self, "_index", None)
        if index is None:
            index = self._index = _NameIndex(self)
        return index

    def lookup(self, name: str) -> Define | None:
        """The define that wins for ``name`` (the last one, as in C)."""
        found = self._names().positions(name)
        return found[-1] if found else None

    def all(self, name: str) -> list[Define]:
        """Every define of ``name``, in document order."""
        return self._names().positions(name)

    def repeated(self) -> list[str]:
        """The names defined more than once, in the order of their first definitions."""
        return self._names().repeated()

    def number(self, name: str) -> float | None:
        """The numeric value of define ``name``, evaluating simple expressions."""
        return self.resolver().local(name)

    def resolver(self, depth: int = 0) -> _Resolver:
        return _Resolver(self, depth)

    def array(self, name: str) -> CoefArray | None:
        """The coefficient array of define ``name``, parsed from the raw bytes of its value."""
        define = self.lookup(name)
        if define is None or define.value_attr is None:
            return None
        attribute = define.value_attr
        raw = self.element.document.data[attribute.value_start : attribute.value_end]
        return parse_array(raw, attribute.value_start, self.resolver())


class _NameIndex:
    """The defines of a section by name, in 8 bytes a define: each define's key is its name's
    hash (32 bits of it) over its element's index, and the keys are sorted. A lookup bisects
    to the hash and reads the names of the few elements there (distinct names may share a
    hash)."""

    def __init__(self, section: Section) -> None:
        self.document = section.element.document
        keys = Array("Q", (_key(d.name) | d.element.index for d in section.defines))
        runs = [
            Array("Q", sorted(keys[at : at + SORTED_RUN])) for at in range(0, len(keys), SORTED_RUN)
        ]
        self.keys = (
            keys if not runs else runs[0] if len(runs) == 1 else Array("Q", heapq.merge(*runs))
        )

    def positions(self, name: str) -> list[Define]:
        """The defines of ``name``, in document order."""
        code, keys, found = _key(name), self.keys, []
        at = bisect_left(keys, code)
        while at < len(keys) and keys[at] >> 32 == code >> 32:
            element = Element(self.document, keys[at] & _INDEX_BITS)
            if element.get("name") == name:
                found.append(Define(name, element))
            at += 1
        return found

    def repeated(self) -> list[str]:
        """Names defined more than once, by first definition (only equal hashes are read)."""
        keys, at = self.keys, 0
        first: dict[str, int] = {}
        while at < len(keys):
            stop = at + 1
            while stop < len(keys) and keys[stop] >> 32 == keys[at] >> 32:
                stop += 1
            if stop - at > 1:
                seen: dict[str, int] = {}
                for key in keys[at:stop]:
                    position = key & _INDEX_BITS
                    name = Element(self.document, position).get("name") or ""
                    seen[name] = seen.get(name, 0) + 1
                    first.setdefault(name, position)
                for name, count in seen.items():
                    if count < 2:
                        del first[name]
            at = stop
        return sorted(first, key=first.__getitem__)


_INDEX_BITS = (1 << 32) - 1
"""An element's index fits in 32 bits: a file is below 4 GB, and each element takes bytes."""


SORTED_RUN = 1 << 16
"""The keys are sorted in runs of this many, then merged: no list of them all is made."""


def _key(name: str) -> int:
    return (hash(name) & _INDEX_BITS) << 32


class _Resolver:
    """Resolves names like ``MOTOR_MIXING_SCALE`` (or plain ``SCALE``) from the section."""

    def __init__(self, section: Section, depth: int) -> None:
        self.section = section
        self.depth = depth

    def __call__(self, name: str) -> float | None:
        if name in KNOWN_CONSTANTS:
            return KNOWN_CONSTANTS[name]
        prefix = self.section.prefix
        if not prefix or not name.startswith(prefix):
            return None
        return self.local(name[len(prefix) :])

    def local(self, name: str) -> float | None:
        """Evaluate the section's define ``name`` (without prefix); None if absent or not numeric."""
        define = self.section.lookup(name)
        if define is None or define.value is None or self.depth > 5:
            return None
        return evaluate(
            define.value.encode("utf-8", "replace"), _Resolver(self.section, self.depth + 1)
        )


@dataclass
class Servo:
    """A ``<servo>``, with the driver its ``<servos>`` block names (None when it names none)."""

    name: str
    element: Element
    driver: str | None

    def field(self, name: str) -> str | None:
        return self.element.get(name)


@dataclass
class Law:
    """One child of ``<command_laws>``: kind is ``set``, ``call``, ``let`` or ``ratelimit``."""

    kind: str
    element: Element

    @property
    def servo(self) -> str | None:
        return self.element.get("servo")

    @property
    def value(self) -> str | None:
        return self.element.get("value")

    @property
    def fun(self) -> str | None:
        return self.element.get("fun")

    def motor_index(self) -> str | None:
        """The raw index expression of ``motor_mixing.commands[...]`` in this law's value."""
        match = _index_re().search(self.value or "")
        return match.group(2) if match else None


@dataclass
class Module:
    """A firmware ``<module>``, ``<subsystem>`` or ``<load>``, by name and type."""

    name: str
    type: str | None
    element: Element


@dataclass
class Include:
    """An ``<include href>`` of the airframe, as written."""

    href: str
    element: Element


@dataclass
class Airframe:
    """The content of one airframe file, in document order."""

    document: Document
    root: Element | None
    sections: list[Section] = field(default_factory=list)
    servos: list[Servo] = field(default_factory=list)
    servos_elements: list[Element] = field(default_factory=list)
    laws: list[Law] = field(default_factory=list)
    laws_elements: list[Element] = field(default_factory=list)
    firmware_elements: list[Element] = field(default_factory=list)
    includes: list[Include] = field(default_factory=list)

    @property
    def is_airframe(self) -> bool:
        return self.root is not None and self.root.name == "airframe"

    def sections_with_prefix(self, *prefixes: str) -> list[Section]:
        return [section for section in self.sections if section.prefix in prefixes]

    def mixing_sections(self) -> list[Section]:
        return self.sections_with_prefix(MIXING_PREFIX, SUPERVISION_PREFIX)

    def servo(self, name: str) -> Servo | None:
        """The first servo called ``name``; an index built once keeps each lookup O(1)."""
        cached: tuple[int, dict[str, Servo]] | None = self.__dict__.get("_servo_index")
        if cached is None or cached[0] != len(self.servos):
            index: dict[str, Servo] = {}
            for servo in self.servos:
                index.setdefault(servo.name, servo)
            cached = (len(self.servos), index)
            self.__dict__["_servo_index"] = cached
        return cached[1].get(name)

    def has_module(self, name: str) -> bool:
        return any(module.name == name for module in self.modules)

    @property
    def modules(self) -> list[Module]:
        """Modules (and old subsystems) loaded in ``<firmware>``, ``<target>`` or ``<modules>``."""
        return self._firmware_contents()[0]

    @property
    def configures(self) -> dict[str, Element]:
        """``<configure>`` and ``<define>`` elements inside the firmware, by name (last wins)."""
        return self._firmware_contents()[1]

    def _firmware_contents(self) -> tuple[list[Module], dict[str, Element]]:
        cached: tuple[list[Module], dict[str, Element]] | None = self.__dict__.get("_firmware")
        if cached is None:
            cached = ([], {})
            for element in self.firmware_elements:
                _collect_modules(element, *cached)
            self.__dict__["_firmware"] = cached
        return cached


def build(document: Document) -> Airframe:
    """Build the model of a scanned document. Never raises."""
    root = document.root
    airframe = Airframe(document, root)
    if root is None:
        return airframe
    for child in items(root):
        if child.name == "section":
            airframe.sections.append(_section(child))
        elif child.name == "servos":
            airframe.servos_elements.append(child)
            driver = child.get("driver")
            for servo in child.find_all("servo"):
                airframe.servos.append(Servo(servo.get("name") or "", servo, driver))
        elif child.name == "command_laws":
            airframe.laws_elements.append(child)
            airframe.laws.extend(
                Law(law.name, law) for law in child.children if law.name in _LAW_KINDS
            )
        elif child.name in ("firmware", "modules"):
            airframe.firmware_elements.append(child)
        elif child.name == "include":
            airframe.includes.append(Include(child.get("href") or "", child))
    return airframe


_LAW_KINDS = ("set", "call", "let", "ratelimit")


def left_open(element: Element) -> bool:
    """Whether a structural error left the element open: it has no end tag of its own, so it
    holds what follows it up to the end tag that closed it for it (AL002)."""
    return element.close is None and not element.self_closing


def items(root: Element) -> list[Element]:
    """The root's children, in document order, with the children of those a structural error
    left open (:func:`left_open`), and so on down: the items that error displaced into them
    (a second ``<description>`` where ``</description>`` was meant holds the rest of the file).
    In a sound file, the root's children."""
    found: list[Element] = []
    pending = root.children[::-1]
    while pending:
        element = pending.pop()
        found.append(element)
        if left_open(element):
            pending.extend(element.children[::-1])
    return found


def _section(element: Element) -> Section:
    return Section(element.get("name"), element.get("prefix") or "", element)


_FIRMWARE_ITEMS = ("module", "subsystem", "load", "configure", "define")


def _collect_modules(
    element: Element, modules: list[Module], configures: dict[str, Element]
) -> None:
    for child in element.descendants(*_FIRMWARE_ITEMS):
        kind = child.name
        name = child.get("name")
        if not name:
            continue
        if kind in ("configure", "define"):
            configures[name] = child
        else:
            modules.append(Module(name, child.get("type"), child))


# Command-law references into motor_mixing.commands[] and actuators_pprz[] (wiring rules).

_REFERENCE_RES = {
    "motor_mixing": re.compile(rb"\bmotor_mixing\s*\.\s*commands\s*\[\s*([^\]]*?)\s*\]"),
    "supervision": re.compile(rb"\bsupervision\s*\.\s*commands\s*\[\s*([^\]]*?)\s*\]"),
    "actuators_pprz": re.compile(rb"\bactuators_pprz\s*\[\s*([^\]]*?)\s*\]"),
}


@functools.cache
def _variable_re() -> re.Pattern[str]:
    return re.compile(r"\$([_a-z0-9]+)")


@dataclass(frozen=True)
class Reference:
    """``motor_mixing.commands[i]``, legacy ``supervision.commands[i]`` or ``actuators_pprz[i]``
    in the value of a command law.

    ``start``/``end`` span the index text ``i`` in the file. ``servos`` are the servos the value
    reaches: a ``<set>``'s own servo, or for a ``<let>`` those of the later sets that use ``$var``.
    """

    law: Law
    array: str
    index: str
    start: int
    end: int
    servos: tuple[str, ...]


def law_references(airframe: Airframe) -> list[Reference]:
    """Every motor_mixing.commands / supervision.commands / actuators_pprz index in ``<set>`` and
    ``<let>`` values."""
    data = airframe.document.data
    encoding = airframe.document.encoding
    references: list[Reference] = []
    for position, law in enumerate(airframe.laws):
        attribute = law.element.attr("value")
        if law.kind not in ("set", "let") or attribute is None:
            continue
        raw = data[attribute.value_start : attribute.value_end]
        servos = _reached_servos(airframe.laws, position)
        for array, pattern in _REFERENCE_RES.items():
            for match in pattern.finditer(raw):
                references.append(
                    Reference(
                        law,
                        array,
                        match.group(1).decode(encoding, "replace"),
                        attribute.value_start + match.start(1),
                        attribute.value_start + match.end(1),
                        servos,
                    )
                )
    references.sort(key=lambda reference: reference.start)
    return references


def _reached_servos(laws: list[Law], position: int) -> tuple[str, ...]:
    law = laws[position]
    if law.kind == "set":
        return (law.servo,) if law.servo else ()
    variable = law.element.get("var") or ""
    servos: list[str] = []
    for later in laws[position + 1 :]:
        if later.kind == "let" and later.element.get("var") == variable:
            break
        uses = _variable_re().findall(later.value or "")
        if later.kind == "set" and later.servo and variable in uses:
            servos.append(later.servo)
    return tuple(dict.fromkeys(servos))


def servo_indices(airframe: Airframe) -> dict[str, int]:
    """``SERVO_<name>_IDX`` of each servo: its order of appearance in all ``<servos>`` blocks."""
    indices: dict[str, int] = {}
    for index, servo in enumerate(airframe.servos):
        indices.setdefault(servo.name, index)
    return indices
