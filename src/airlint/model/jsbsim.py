"""What each NPS actuator does in a JSBSim model: the force and moment on the body that a unit
command of ``fcs/<name>`` adds, in steady state.

NPS sets ``fcs/<ACTUATOR_NAMES[i]>`` to output ``i``. The model's flight-control components
carry that value on (a ``lag_filter`` or ``actuator`` passes it in steady state, a
``washout_filter`` gives 0, a ``pure_gain`` scales it, a ``summer`` adds, an ``fcs_function``
computes), and its ``<external_reactions>`` turn properties into forces and moments. This module
runs the components in JSBSim's order with the actuator at 1 and at 0, every other ``fcs/``
property at 0, and takes the difference: the effect of a unit command. A component or function
it does not evaluate (a table, another kind of property) makes what depends on it unknown.

Locations are in JSBSim's structural frame (x aft, y right, z up, inches); the body frame is x
forward, y right, z down, about the CG: ``x_b = -(x_s - x_cg)``, ``y_b = y_s - y_cg``,
``z_b = -(z_s - z_cg)``. A force's or moment's ``direction`` is in the body frame. A rotor's
place is where its moments put it, ``x = M_pitch / T`` and ``y = -M_roll / T`` for its lift T,
and its spin is the sign of its yaw moment (a reaction torque that yaws the nose right, +z,
comes from a rotor turning counter-clockwise seen from above).
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import TYPE_CHECKING

from airlint.source.jsbsim import JsbsimModel, component_outputs

if TYPE_CHECKING:
    from lxml import etree

METRES_PER_INCH = 0.0254
THRUST_SHARE = 0.1
"""An actuator is a rotor when its lift is at least this share of the strongest one's."""
SPIN_SHARE = 0.05
"""A yaw moment smaller than this share of the actuator's largest moment tells no spin."""

Vector = tuple[float, float, float]
Values = Mapping[str, "float | None"]


@dataclass(frozen=True)
class ActuatorEffect:
    """Force and moment (body frame, N-like units of the model, moment arms in metres) of a
    unit command of ``fcs/<name>``."""

    name: str
    force: Vector
    moment: Vector

    @property
    def lift(self) -> float:
        return -self.force[2]

    @property
    def place(self) -> tuple[float, float] | None:
        """Where the rotor's lift acts (x forward, y right, metres), None without lift."""
        if self.lift <= 0:
            return None
        return self.moment[1] / self.lift, -self.moment[0] / self.lift

    @property
    def spin(self) -> int | None:
        """+1 counter-clockwise, -1 clockwise (seen from above), None when the yaw moment is
        too small to tell."""
        largest = max(abs(component) for component in self.moment)
        if largest == 0 or abs(self.moment[2]) < SPIN_SHARE * largest:
            return None
        return 1 if self.moment[2] > 0 else -1


def _lookup(text: str, values: Values) -> float | None:
    text = text.strip()
    sign = -1.0 if text.startswith("-") else 1.0
    text = text.lstrip("-").strip()
    if not text.startswith("fcs/"):
        return None
    value = values.get(text[4:], 0.0)
    return None if value is None else sign * value


def _evaluate(element: etree._Element, values: Values) -> float | None:
    """The value of a JSBSim function element, or None for one not evaluated here."""
    tag = element.tag
    text = (element.text or "").strip()
    if tag == "value":
        try:
            return float(text)
        except ValueError:
            return None
    if tag == "property":
        return _lookup(text, values)
    parts = [_evaluate(child, values) for child in element if isinstance(child.tag, str)]
    if not parts or any(part is None for part in parts):
        return None
    numbers = [part for part in parts if part is not None]
    operations: dict[str, Callable[[list[float]], float | None]] = {
        "function": lambda n: n[0] if len(n) == 1 else None,
        "product": math.prod,
        "sum": math.fsum,
        "difference": lambda n: n[0] - math.fsum(n[1:]),
        "quotient": lambda n: n[0] / n[1] if len(n) == 2 and n[1] != 0 else None,
        "pow": lambda n: n[0] ** n[1] if len(n) == 2 and n[0] > 0 else None,
        "sin": lambda n: math.sin(n[0]) if len(n) == 1 else None,
        "cos": lambda n: math.cos(n[0]) if len(n) == 1 else None,
        "abs": lambda n: abs(n[0]) if len(n) == 1 else None,
    }
    operation = operations.get(str(tag))
    return None if operation is None else operation(numbers)


def _number(element: etree._Element | None, default: float) -> float | None:
    if element is None:
        return default
    try:
        return float((element.text or "").strip())
    except ValueError:
        return None


def _component(component: etree._Element, values: Values) -> float | None:
    """A component's steady-state output, or None when it is not evaluated here."""
    inputs = [_lookup(node.text or "", values) for node in component.iterfind("input")]
    if any(value is None for value in inputs):
        return None
    known = [value for value in inputs if value is not None]
    kind = component.tag
    if kind in ("lag_filter", "actuator"):
        return known[0] if len(known) == 1 else None
    if kind == "washout_filter":
        return 0.0
    if kind == "pure_gain":
        gain = _number(component.find("gain"), 1.0)
        return None if gain is None or len(known) != 1 else known[0] * gain
    if kind == "summer":
        bias = _number(component.find("bias"), 0.0)
        return None if bias is None else math.fsum(known) + bias
    if kind == "fcs_function":
        function = component.find("function")
        return None if function is None else _evaluate(function, values)
    return None


def _state(model: JsbsimModel, name: str, command: float) -> dict[str, float | None]:
    """Every ``fcs/`` property in steady state with ``fcs/<name>`` at ``command``."""
    values: dict[str, float | None] = {name: command}
    for _ in range(2):  # a component may read one that JSBSim runs after it
        for component in model.components:
            output = _component(component, values)
            for written in component_outputs(component):
                if written != name:
                    values[written] = output
    return values


def actuator_effect(model: JsbsimModel, name: str) -> ActuatorEffect | None:
    """The effect of a unit command of ``fcs/<name>``; None when a reaction it drives cannot be
    evaluated."""
    on, off = _state(model, name, 1.0), _state(model, name, 0.0)
    changed = {key for key in on.keys() | off.keys() if on.get(key, 0.0) != off.get(key, 0.0)}
    force = [0.0, 0.0, 0.0]
    moment = [0.0, 0.0, 0.0]
    for reaction in model.reactions:
        if not reaction.properties & changed or reaction.function is None:
            continue
        high, low = _evaluate(reaction.function, on), _evaluate(reaction.function, off)
        if high is None or low is None:
            return None
        vector = [(high - low) * component for component in reaction.direction]
        if reaction.kind == "moment":
            moment = [m + v for m, v in zip(moment, vector)]
            continue
        if reaction.location is None:
            return None
        x, y, z = (value - centre for value, centre in zip(reaction.location, model.cg))
        arm = (-x * METRES_PER_INCH, y * METRES_PER_INCH, -z * METRES_PER_INCH)
        force = [f + v for f, v in zip(force, vector)]
        torque = (
            arm[1] * vector[2] - arm[2] * vector[1],
            arm[2] * vector[0] - arm[0] * vector[2],
            arm[0] * vector[1] - arm[1] * vector[0],
        )
        moment = [m + t for m, t in zip(moment, torque)]
    return ActuatorEffect(name, (force[0], force[1], force[2]), (moment[0], moment[1], moment[2]))


@functools.lru_cache(maxsize=64)
def rotors(model: JsbsimModel) -> tuple[ActuatorEffect, ...] | None:
    """The actuators whose command lifts the model (its rotors), by name; None when some
    reaction cannot be evaluated. Only the properties the model's own components and
    reactions read are candidates: those NPS can set. Computed once per model a process reads
    (many airframes fly one model)."""
    sources = {name for reaction in model.reactions for name in reaction.properties}
    for component in model.components:
        for node in component.iter("input", "property"):
            text = (node.text or "").strip().lstrip("-").strip()
            if text.startswith("fcs/"):
                sources.add(text[4:])
    written = {name for component in model.components for name in component_outputs(component)}
    effects = []
    for name in sorted(sources - written):
        effect = actuator_effect(model, name)
        if effect is None:
            return None
        effects.append(effect)
    strongest = max((effect.lift for effect in effects), default=0.0)
    if strongest <= 0:
        return ()
    return tuple(effect for effect in effects if effect.lift >= THRUST_SHARE * strongest)


AXIS_SHARE = 0.1
"""A rotor's roll or pitch moment below this share of the largest one's on that axis says
nothing of its side (a rotor on the axis)."""


@dataclass(frozen=True)
class SimulatedOutput:
    """What NPS does with output ``index``: the actuator ``name`` it writes, that actuator's
    rotor in the model (None: it lifts nothing), and the signs of the rotor's roll, pitch and
    yaw moments (0 where the model tells none), comparable with a table row's signs."""

    index: int
    name: str
    effect: ActuatorEffect | None
    signs: tuple[int, int, int] | None

    def against(self, table: tuple[int, int, int]) -> bool:
        """Whether the model's rotor rolls, pitches or yaws the other way than ``table``."""
        if self.signs is None:
            return True
        return any(t and m and t != m for t, m in zip(table, self.signs))


def simulated_outputs(lifting: Sequence[ActuatorEffect], names: list[str]) -> list[SimulatedOutput]:
    """Output ``i`` of ``names`` (the ACTUATOR_NAMES NPS reaches) against the model's rotors."""
    by_name = {effect.name: effect for effect in lifting}
    largest = [max((abs(e.moment[axis]) for e in lifting), default=0.0) for axis in (0, 1)]
    outputs = []
    for index, name in enumerate(names):
        effect = by_name.get(name)
        signs = None
        if effect is not None:
            roll, pitch, _ = effect.moment
            signs = (
                _sign(roll) if abs(roll) >= AXIS_SHARE * largest[0] else 0,
                _sign(pitch) if abs(pitch) >= AXIS_SHARE * largest[1] else 0,
                effect.spin or 0,
            )
        outputs.append(SimulatedOutput(index, name, effect, signs))
    return outputs


def _sign(value: float) -> int:
    return (value > 0) - (value < 0)
