"""The control paths that compute a rotorcraft's actuator outputs, and what reads each of them.

* **The mixer.** ``motor_mixing_run(...)`` in the command laws computes
  ``motor_mixing.commands[i]`` from the roll, pitch, yaw and thrust commands; a law reads it as
  ``motor_mixing.commands[i]``.
* **Full INDI** (``<module name="stabilization" type="indi"/>`` with per-actuator G1 rows,
  ``stabilization_indi.c``) computes ``actuators_pprz[j]`` itself, and sets the roll, pitch and
  yaw stabilization commands to the constant 42, "to indicate that it is not used"; a law reads
  ``actuators_pprz[j]``. The ``type="indi"`` of the era before 2017 had scalar gains
  (``G1_P``, ``G1_Q``, ``G1_R``), was renamed ``indi_simple``, and goes through the mixer.
* **The simulator.** NPS feeds its model ``motor_mixing.commands``, or ``actuators_pprz`` when
  ``NPS_NO_MOTOR_MIXING`` is set.
"""

from __future__ import annotations

from dataclasses import dataclass

from airlint.model.airframe import Airframe, Law, Module, Reference
from airlint.model.indi import indi_table
from airlint.model.nps import no_motor_mixing, nps_target
from airlint.model.wiring import mixing_loaded, run_calls
from airlint.source.scanner import Element

_FULL_INDI = (("stabilization", "indi"), ("stabilization_indi", None))
_WITH_FULL_INDI = ("rate_indi",)
"""Stabilization types that run beside full INDI on its actuators (its rate loop)."""


@dataclass(frozen=True)
class Outputs:
    """What computes actuator outputs in one airframe, and which command laws read them.

    ``simulator`` is what NPS feeds its model (``motor_mixing`` or ``actuators_pprz``), None
    when the file compiles no simulator or what it feeds cannot be told. ``mixer_named`` and
    ``indi_named`` say whether any law besides the run call names the array at all (a call
    may hand the whole array to a module).
    """

    run: Law | None
    mixer_reads: tuple[Reference, ...]
    mixer_named: bool
    indi: Module | None
    indi_reads: tuple[Reference, ...]
    indi_named: bool
    simulator: str | None
    simulator_element: Element | None
    mixer_loaded: bool


def outputs(airframe: Airframe, included: list[Airframe], references: list[Reference]) -> Outputs:
    """The control paths of ``airframe`` (with the airframes its includes bring), from the
    command laws' ``references``."""
    calls = run_calls(airframe)
    target = nps_target(airframe)
    simulator = None
    if target is not None and len(included) >= len(airframe.includes):
        unset = no_motor_mixing([airframe, *included])
        simulator = None if unset is None else "actuators_pprz" if unset else "motor_mixing"
    run_ids = {id(call) for call in calls}
    texts = [
        law.element.get("fun" if law.kind == "call" else "value") or ""
        for law in airframe.laws
        if id(law) not in run_ids
    ]
    return Outputs(
        calls[0] if calls else None,
        tuple(r for r in references if r.array == "motor_mixing"),
        any("motor_mixing" in text for text in texts),
        full_indi(airframe),
        tuple(r for r in references if r.array == "actuators_pprz"),
        any("actuators_pprz" in text for text in texts),
        simulator,
        target,
        any(mixing_loaded(a) for a in (airframe, *included)),
    )


def full_indi(airframe: Airframe) -> Module | None:
    """The module that makes full INDI the stabilization, when it is the only stabilization the
    file loads (its rate loop aside) and the file has per-actuator G1 rows; else None."""
    found = None
    for module in airframe.modules:
        name = module.name.strip().lower()
        kind = (module.type or "").strip().lower() or None
        if (name, kind) in _FULL_INDI:
            found = found or module
        elif name.startswith("stabilization") and kind not in _WITH_FULL_INDI:
            return None  # another stabilization too (another target's, or an older one)
    return found if found is not None and indi_table(airframe) is not None else None
