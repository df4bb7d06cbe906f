"""What ``airlint show`` explains: a preset, or each mixing table of an airframe file, read
and linted as ``check`` would (with its sidecar geometry, if it has one)."""

from __future__ import annotations

from dataclasses import replace
from pathlib import Path

from airlint.analysis import explain
from airlint.analysis.explain import Explanation, explain_table
from airlint.errors import UsageError
from airlint.math.layout import Geometry
from airlint.model.airframe import Airframe
from airlint.model.jsbsim import SimulatedOutput, rotors, simulated_outputs
from airlint.model.mixing import mixing_tables
from airlint.model.nps import actuator_names, nps_define, without_mixing
from airlint.model.wiring import Wiring
from airlint.rules.base import LintOptions
from airlint.rules.linting import lint_bytes
from airlint.rules.nps.al503_nps_model_mismatch import describe
from airlint.rules.nps.shared import find_model, read_found
from airlint.run.runner import Target, load_geometry_spec, read_target, sidecar_for
from airlint.source.jsbsim import JsbsimModel


def geometry_of(spec: str | None) -> Geometry | None:
    """The geometry a ``--geometry`` names (a preset or a TOML file), or None."""
    return None if spec is None else load_geometry_spec(spec)


def preset_name(spec: str) -> str:
    """The name of the preset (or coaxial layout) ``spec`` names."""
    from airlint.math.geometry import (  # noqa: PLC0415 (the mixing math, only for a table)
        COAXIAL_LAYOUTS,
        PRESETS,
        find_preset,
    )

    preset = find_preset(spec)
    if preset is not None:
        return preset.name
    if spec.strip().upper() in COAXIAL_LAYOUTS:
        return spec.strip().upper()
    names = ", ".join([*PRESETS, *COAXIAL_LAYOUTS])
    raise UsageError(f"unknown preset {spec!r} (one of {names} or 1-6)")


def explain_preset(spec: str, declared: Geometry | None = None) -> Explanation:
    """A preset's own table (by name or TYPE number) or a coaxial layout's (X8, Y6), compared
    with ``declared`` if given."""
    return explain.explain_preset(preset_name(spec), declared)


def explain_file(
    path: str, geometry_spec: str | None, only: int | None = None
) -> tuple[str, list[Explanation]]:
    """The airframe's name and an explanation of each of its mixing tables (or the ``only``-th)."""

    try:
        shown, data = read_target(Target(path, True), None)
    except OSError as error:
        raise UsageError(f"{path}: {error.strerror or error}") from None
    spec = geometry_spec or sidecar_for(path)
    geometry = geometry_of(spec)
    report = lint_bytes(data, shown, LintOptions(geometry=geometry))
    airframe = report.airframe
    assert airframe is not None
    name = (airframe.root.get("name") if airframe.root is not None else None) or Path(shown).name
    tables = mixing_tables(airframe) if airframe.is_airframe else []
    if only is not None:
        if not 1 <= only <= len(tables):
            raise UsageError(f"--table {only}: {shown} has {len(tables)} mixing table(s)")
        tables = [tables[only - 1]]
    if not tables:
        why = "not an airframe"
        if airframe.is_airframe:
            why = "no MOTOR_MIXING_ or SUPERVISION_ section"
        return name, [Explanation("", problem=why)]
    simulator, simulated = _simulated(shown, airframe, geometry)
    explanations = [explain_table(t, airframe, geometry, report.findings) for t in tables]
    if simulated:
        fact = ("simulator", _simulator_fact(simulator, simulated))
        explanations = [
            replace(e, simulator=simulator, simulated=simulated, facts=[*e.facts, fact])
            for e in explanations
        ]
    return name, explanations


def _simulator_fact(model: str, simulated: tuple[tuple[SimulatedOutput, bool], ...]) -> str:
    against = [output for output, wrong in simulated if wrong]
    if not against:
        return f"NPS flies model {model}: every output drives the model's rotor at its place"
    listed = ", ".join(
        f"output {output.index} -> {output.name} ("
        + (describe(output.signs) if output.signs is not None else "no rotor")
        + ")"
        for output in against
    )
    return f"NPS flies model {model}, against the table: {listed} (AL503)"


def _simulated(
    path: str, airframe: Airframe, geometry: Geometry | None
) -> tuple[str, tuple[tuple[SimulatedOutput, bool], ...]]:
    """The JSBSim model NPS flies (found as AL503 finds it), and what each output NPS feeds
    reaches in it, with whether that is against the table's row."""
    lookup = find_model(path, airframe, None)
    model = read_found(lookup)
    define = nps_define(airframe, "ACTUATOR_NAMES")
    if not isinstance(model, JsbsimModel) or define is None or without_mixing(airframe):
        return "", ()
    lifting = rotors(model)
    wiring = Wiring(airframe, geometry)
    if not lifting or wiring.nb_motor is None:
        return "", ()
    names = [name.text for name in actuator_names(define)][: wiring.nb_motor]
    shown = []
    for output in simulated_outputs(lifting, names):
        signs = wiring.motor_signs(output.index)
        shown.append((output, signs is not None and output.against(signs)))
    return (lookup.name if lookup is not None else ""), tuple(shown)
