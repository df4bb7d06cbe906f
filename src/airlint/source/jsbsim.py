"""JSBSim aircraft models: the ``<external_reactions>`` and ``<propulsion>`` of a model file,
read with lxml (a JSBSim file is ordinary well-formed XML), with every external reference
refused.

NPS, Paparazzi's simulator, loads ``conf/simulator/jsbsim/aircraft/<NPS_JSBSIM_MODEL>.xml`` and
each step sets the property ``fcs/<ACTUATOR_NAMES[i]>`` to output ``i``
(``sw/simulator/nps/nps_fdm_jsbsim.cpp``, ``feed_jsbsim``). This module reads what those
properties drive: each force and moment whose ``<function>`` reads an ``fcs/`` property, with its
location and direction, and each engine's thruster location and sense.
"""

from __future__ import annotations

import os
from dataclasses import dataclass
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from lxml import etree

from airlint.source.regular_files import TooBig, read_regular

MAX_MODEL_BYTES = 8 * 1024 * 1024
INCHES_PER_UNIT = {"IN": 1.0, "FT": 12.0, "M": 1 / 0.0254, "CM": 1 / 2.54, "MM": 1 / 25.4}
"""Lengths in JSBSim's units, as inches (JSBSim's default unit of location)."""


class ModelError(Exception):
    """A model file that cannot be read: missing, too large, or not well-formed XML."""


@dataclass(frozen=True)
class Reaction:
    """One force or moment of ``<external_reactions>``: what it is, where it acts (inches, in
    JSBSim's structural frame: x aft, y right, z up), its direction (in the body frame: x
    forward, y right, z down), and its ``<function>`` element, evaluated by the model layer."""

    kind: str  # "force" or "moment"
    name: str
    location: tuple[float, float, float] | None
    direction: tuple[float, float, float]
    function: etree._Element | None
    properties: frozenset[str]
    """The ``fcs/`` properties its function reads, without the ``fcs/`` prefix."""


@dataclass(frozen=True)
class Engine:
    """One ``<engine>`` of ``<propulsion>``: its index (the ``[i]`` of NPS's throttle command),
    the thruster's location (inches, structural frame) and sense (+1 or -1, None if unsaid)."""

    index: int
    location: tuple[float, float, float] | None
    sense: int | None


@dataclass(frozen=True)
class JsbsimModel:
    """What airlint reads of a JSBSim model: its CG, external forces, engines and fcs components."""

    path: str
    cg: tuple[float, float, float]
    reactions: tuple[Reaction, ...]
    engines: tuple[Engine, ...]
    properties: frozenset[str]
    """Every ``fcs/`` property the model declares or reads."""
    components: tuple[etree._Element, ...]
    """The ``<flight_control>`` and ``<system>`` components, in the order JSBSim runs them."""
    complete: bool
    """False when the model reads other files (systems, engines), whose properties this reading
    does not know."""


def _parser() -> etree.XMLParser:
    from lxml import etree  # noqa: PLC0415 (lxml, only when a model is read)

    return etree.XMLParser(
        resolve_entities=False,
        no_network=True,
        load_dtd=False,
        dtd_validation=False,
        huge_tree=False,
        remove_comments=True,
    )


def _vector(element: etree._Element | None, scale: bool) -> tuple[float, float, float] | None:
    if element is None:
        return None
    factor = INCHES_PER_UNIT.get((element.get("unit") or "IN").upper(), 1.0) if scale else 1.0
    values = []
    for axis in ("x", "y", "z"):
        child = element.find(axis)
        try:
            values.append(float((child.text or "0").strip()) * factor if child is not None else 0.0)
        except ValueError:
            return None
    return values[0], values[1], values[2]


def _fcs_properties(element: etree._Element | None) -> frozenset[str]:
    if element is None:
        return frozenset()
    return frozenset(
        text[4:]
        for node in element.iter("property")
        if (text := (node.text or "").strip()).startswith("fcs/")
    )


def read_model(path: str) -> JsbsimModel:
    """The model at ``path``; :class:`ModelError` when it cannot be read."""
    try:  # a regular file only (a FIFO swapped in would block), never past the cap
        data = read_regular(path, MAX_MODEL_BYTES)
    except TooBig:
        raise ModelError(f"larger than {MAX_MODEL_BYTES // (1024 * 1024)} MB") from None
    except OSError as error:
        raise ModelError(error.strerror or str(error)) from None
    try:
        from lxml import etree  # noqa: PLC0415 (lxml, only when a model is read)

        root = etree.fromstring(data, _parser())
    except etree.XMLSyntaxError as error:
        raise ModelError(f"not well-formed XML: {error}") from None
    cg = _vector(root.find("mass_balance/location[@name='CG']"), scale=True) or (0.0, 0.0, 0.0)
    reactions = []
    for element in root.iterfind("external_reactions/*"):
        if element.tag not in ("force", "moment"):
            continue
        direction = _vector(element.find("direction"), scale=False)
        if direction is None:
            continue
        function = element.find("function")
        reactions.append(
            Reaction(
                str(element.tag),
                element.get("name") or "",
                _vector(element.find("location"), scale=True),
                direction,
                function,
                _fcs_properties(function),
            )
        )
    engines = []
    for index, engine in enumerate(root.iterfind("propulsion/engine")):
        thruster = engine.find("thruster")
        sense = None
        if thruster is not None and thruster.find("sense") is not None:
            try:
                sense = 1 if float((thruster.findtext("sense") or "1").strip()) >= 0 else -1
            except ValueError:
                sense = None
        location = _vector(thruster.find("location"), scale=True) if thruster is not None else None
        engines.append(Engine(index, location, sense))
    declared = set(_fcs_properties(root))  # a property any element reads exists in JSBSim
    for node in root.iter():
        name = node.get("name") if isinstance(node.tag, str) else None
        if name and name.startswith("fcs/"):
            declared |= {name[4:]}
    components = tuple(
        component
        for channel in root.iterfind("flight_control/channel")
        for component in channel
        if isinstance(component.tag, str)
    ) + tuple(
        component
        for channel in root.iterfind("system/channel")
        for component in channel
        if isinstance(component.tag, str)
    )
    for component in components:
        declared |= set(_outputs(component))
    complete = root.find(".//*[@file]") is None and root.find("propulsion/engine") is None
    return JsbsimModel(
        os.path.abspath(path),
        cg,
        tuple(reactions),
        tuple(engines),
        frozenset(declared),
        components,
        complete,
    )


def _outputs(component: etree._Element) -> list[str]:
    """The ``fcs/`` properties a flight-control component writes: its name and its outputs."""
    names = [(component.get("name") or "").strip()]
    names += [(output.text or "").strip() for output in component.iterfind("output")]
    found = []
    for name in names:
        if not name:
            continue
        path = name if "/" in name else f"fcs/{name}"
        if path.startswith("fcs/"):
            found.append(path[4:])
    return found


def component_outputs(component: etree._Element) -> list[str]:
    """The ``fcs/`` properties (without the prefix) that ``component`` writes."""
    return _outputs(component)
